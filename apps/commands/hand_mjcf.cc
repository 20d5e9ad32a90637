#include "commands/hand_mjcf.h"

#include <memory>
#include <string>
#include <vector>

#include "commands/hand_options.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/simulation/mjcf_export.h"
#include "graspq/simulation/mujoco_model.h"
#include "io/output.h"

namespace graspq::app {

void RegisterHandMjcfCommand(CLI::App& hand, CommandAction* selected) {
  struct Args {
    std::string urdf, sidecar, pose, out;
    std::vector<std::string> package_path;
    simulation::MjcfOptions options;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = hand.add_subcommand("mjcf",
                                  "The hand as a MuJoCo model (MJCF, one self-contained file), "
                                  "checked by compiling it with MuJoCo");
  cmd->add_option("urdf", args->urdf, "Hand URDF file")->required();
  cmd->add_option("--sidecar", args->sidecar,
                  "Actuation sidecar (default: <stem>.actuation.yaml beside the URDF)");
  cmd->add_option("--pose", args->pose,
                  "Pose of the welded root body X_WH: x,y,z,roll,pitch,yaw or x,y,z,qw,qx,qy,qz "
                  "(default identity)");
  cmd->add_option("--density", args->options.density,
                  "Link density for inertia from the collision geoms [kg/m^3]")
      ->capture_default_str();
  cmd->add_option("--damping", args->options.joint_damping, "Joint damping [N*m*s/rad | N*s/m]")
      ->capture_default_str();
  cmd->add_option("--armature", args->options.joint_armature, "Joint armature [kg*m^2 | kg]")
      ->capture_default_str();
  cmd->add_option("--timestep", args->options.timestep, "MuJoCo timestep [s]")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Write the MJCF to this file (atomically) instead of stdout");
  AddPackagePathOption(*cmd, &args->package_path);
  cmd->callback([selected, args]() {
    *selected = [args](const CommandContext& ctx) -> int {
      const kinematics::HandModel hand =
          kinematics::LoadHand(args->urdf, HandLoadOptions(args->sidecar, args->package_path));
      simulation::MjcfOptions options = args->options;
      if (!args->pose.empty()) options.X_WH = ParseWristPose(args->pose, "--pose");
      const simulation::MjcfDocument doc = simulation::ExportMjcf(hand, options);
      simulation::CompileMjcf(
          doc);  // throws (exit 2) naming the generated element if MuJoCo rejects it
      if (args->out.empty()) {
        *ctx.out << doc.xml;
      } else {
        WriteFileAtomically(args->out, doc.xml);
      }
      return 0;
    };
  });
}

}  // namespace graspq::app
