// `graspq hand init`: a sidecar drafted from the URDF alone (kinematics/sidecar_draft.h), checked by loading
// the hand with it before anything is written.
#include "commands/hand_init.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/hand_options.h"
#include "graspq/common/error.h"
#include "graspq/kinematics/kinematics.h"
#include "io/output.h"
#include "io/number_text.h"

namespace graspq::app {
namespace {

struct InitArgs {
  std::string urdf, out, palm, approach;
  std::vector<std::string> package_path;
};

Eigen::Vector3d ParseVector3(const std::string& text, const std::string& what) {
  const std::optional<std::vector<double>> v = ParseNumberList(text, ',');
  GRASPQ_THROW_UNLESS(v && v->size() == 3, what, ": '", text, "' is not X,Y,Z (three numbers)");
  return {(*v)[0], (*v)[1], (*v)[2]};
}

// Loads the hand with the drafted sidecar (written to a private temporary file) to prove the draft valid.
kinematics::HandModel LoadWithDraft(const InitArgs& a, const std::string& yaml) {
  char path[] = "/tmp/graspq_hand_init_XXXXXX";
  const int fd = ::mkstemp(path);
  GRASPQ_DEMAND(fd >= 0, "mkstemp failed");
  ::close(fd);
  const std::string file = std::string(path);
  { std::ofstream(file) << yaml; }
  try {
    kinematics::HandModel m = kinematics::LoadHand(a.urdf, HandLoadOptions(file, a.package_path));
    std::remove(file.c_str());
    return m;
  } catch (const std::exception& e) {
    std::remove(file.c_str());
    throw InternalError(std::string("hand init drafted a sidecar that does not load: ") + e.what());
  }
}

}  // namespace

void RegisterHandInitCommand(CLI::App& hand, CommandAction* selected) {
  auto a = std::make_shared<InitArgs>();
  auto* init = hand.add_subcommand("init", "Draft the actuation sidecar of a URDF (every guess marked in a comment)");
  init->add_option("urdf", a->urdf, "Hand URDF file")->required();
  init->add_option("--out", a->out, "Write the sidecar here (atomically) and print a JSON summary; default: the "
                                    "sidecar to stdout");
  init->add_option("--palm", a->palm, "Palm link (default: the link where the fingers branch)");
  init->add_option("--approach", a->approach, "Approach direction X,Y,Z in the root frame (default: palm towards "
                                              "the mean fingertip)");
  AddPackagePathOption(*init, &a->package_path);
  init->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      kinematics::DraftOptions options;
      options.palm_link = a->palm;
      if (!a->approach.empty()) options.approach_H = ParseVector3(a->approach, "--approach");
      options.load = HandLoadOptions("", a->package_path);
      options.mesh_vertices = ReadShapeVertices;
      const kinematics::HandModel urdf_only = kinematics::LoadHand(a->urdf, [&] {
        kinematics::LoadOptions o = options.load;
        o.ignore_sidecar = true;
        return o;
      }());
      CheckHandMeshes(urdf_only);  // a broken mesh is named here, with its element and URI
      const kinematics::SidecarDraft draft = kinematics::DraftSidecar(a->urdf, options);
      const kinematics::HandModel m = LoadWithDraft(*a, draft.yaml);
      if (a->out.empty()) {
        *ctx.out << draft.yaml;
        return 0;
      }
      WriteFileAtomically(a->out, draft.yaml);
      nlohmann::json fingers = nlohmann::json::array(), actuators = nlohmann::json::array();
      for (const auto& f : m.fingers) fingers.push_back(f.name);
      for (const auto& act : m.actuators) actuators.push_back(act.name);
      const nlohmann::json summary = {{"command", "hand init"},
                                      {"urdf", a->urdf},
                                      {"sidecar", a->out},
                                      {"hand", m.name},
                                      {"fingers", fingers},
                                      {"actuators", actuators},
                                      {"guesses", draft.guesses},
                                      {"unresolved", draft.unresolved}};
      *ctx.out << summary.dump(2) << "\n";
      return 0;
    };
  });
}

}  // namespace graspq::app
