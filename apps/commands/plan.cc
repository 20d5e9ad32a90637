// `graspq plan --hand H --object O ...`: the planner (graspq::planner::PlanGrasps) from the command line.
// Builds the whole JSON document (apps/io/plan_json.h) or table before printing; progress bar on stderr when
// it is a TTY. The planning options live in commands/plan_request.h (shared with the Python package).
#include <sys/stat.h>

#include <cmath>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/hand_options.h"
#include "commands/object_options.h"
#include "commands/plan_request.h"
#include "commands/tool_frame.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/planner.h"
#include "io/grasp_json.h"
#include "io/number_text.h"
#include "io/output.h"
#include "io/plan_json.h"
#include "io/planner_reproducer.h"
#include "io/reproducer.h"
#include "io/result_scene.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

struct PlanArgs {
  std::string hand;
  std::string sidecar;
  std::string object;
  double object_scale = 1.0;
  ObjectLoadArgs object_load;  // --repair, --object-size
  PlanRequest request;  // the planning options (commands/plan_request.h)
  std::string out;
  std::string scene;  // --scene FILE.glb|FILE.html
  OutputFormat format = OutputFormat::kJson;
  bool no_table = false;
  bool no_refine = false;
  bool no_approach = false;
  bool quiet = false;
  std::vector<std::string> package_path;
  std::string tcp;
  std::string failures_dir;     // --failures-dir (default OUT.failures or ./graspq_plan_failures)
  int test_fail_contacts = -1;  // hidden fault injection (tests of the failure handling)
};

bool FileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& what) {
  std::vector<double> v;
  for (const std::string& token : SplitList(text, 'x')) {
    const std::optional<double> x = ParseFiniteNumber(token);
    GRASPQ_THROW_UNLESS(x && *x > 0, "--object ", what, ": '", token,
                        "' is not a positive number (sizes in metres, separated by 'x')");
    v.push_back(*x);
  }
  return v;
}


}  // namespace

namespace {
objects::ObjectModel LoadPlanObject(const std::string& spec, double scale, const ObjectLoadArgs& load,
                                    const HandScale& hand) {
  // Generated objects: sphere:R, box:XxYxZ, cylinder:RxH, capsule:RxL, mug, bottle, banana (metres).
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string params = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (!FileExists(spec)) {
    if (kind == "sphere" || kind == "box" || kind == "cylinder" || kind == "capsule") {
      const std::vector<double> v = ParseNumbers(params, kind);
      const std::size_t want = kind == "sphere" ? 1 : kind == "box" ? 3 : 2;
      GRASPQ_THROW_UNLESS(v.size() == want, "--object ", spec, ": ", kind, " needs ", want,
                          " size(s) in metres, e.g. sphere:0.04, box:0.06x0.04x0.08, cylinder:0.03x0.1, capsule:0.02x0.08");
      if (kind == "sphere") return objects::MakeSphere(v[0]);
      if (kind == "box") return objects::MakeBox({v[0], v[1], v[2]});
      if (kind == "cylinder") return objects::MakeCylinder(v[0], v[1]);
      return objects::MakeCapsule(v[0], v[1]);
    }
    if (spec == "mug") return objects::MakeMug();
    if (spec == "bottle") return objects::MakeBottle();
    if (spec == "banana") return objects::MakeBanana();
    throw InputError("--object: '" + spec +
                     "' is neither a mesh file nor a generated object (sphere:R, box:XxYxZ, cylinder:RxH, "
                     "capsule:RxL, mug, bottle, banana)");
  }
  return objects::LoadObject(spec, ObjectLoadOptions(load, scale, &hand));
}

}  // namespace

void RegisterPlanCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "plan", "Plan grasps: sample wrist poses and pre-shapes, close the hand, score, refine, check the approach");
  auto a = std::make_shared<PlanArgs>();
  cmd->add_option("--hand", a->hand, "Hand URDF (actuation sidecar beside it, e.g. data/hands/<h>/<h>.urdf)")
      ->required();
  cmd->add_option("--sidecar", a->sidecar, "Actuation sidecar (default: <urdf stem>.actuation.yaml beside it)");
  cmd->add_option("--object", a->object,
                  "Object mesh file (OBJ/STL/OFF/PLY) or generated object: sphere:R, box:XxYxZ, cylinder:RxH, "
                  "capsule:RxL, mug, bottle, banana (metres)")
      ->required();
  cmd->add_option("--object-scale", a->object_scale, "Mesh file units to metres (0.001 for mm)")
      ->check(app::Positive());
  AddObjectLoadOptions(*cmd, &a->object_load);
  cmd->add_option("--objective", a->request.objective, "qu (default), qf, qs, pcr, pgr, fc_pgr (force closure, then PGR) or robust_qu (the certified "
                  "worst case of Q_U under contact uncertainty)")
      ->check(CLI::IsMember({"qu", "qf", "qs", "pcr", "pgr", "fc_pgr", "robust_qu"}));
  cmd->add_option("--uncertainty", a->request.uncertainty_position,
                  "robust_qu: contact position uncertainty [m] (default 0.001, the closing's contact tolerance)")
      ->check(app::NonNegative());
  cmd->add_option("--normal-uncertainty", a->request.uncertainty_normal_angle,
                  "robust_qu: floor of each contact's normal uncertainty [rad] (otherwise the normal spread of its "
                  "link's patch)")
      ->check(app::InRange(0, 1.5707));
  cmd->add_option("--object-translation-uncertainty", a->request.uncertainty_object_translation,
                  "robust_qu: the object's position error relative to the hand [m], on top of the contact uncertainty "
                  "(default 0)")
      ->check(app::NonNegative());
  cmd->add_option("--object-rotation-uncertainty", a->request.uncertainty_object_rotation,
                  "robust_qu: the object's orientation error relative to the hand [rad] about the grasp's reference "
                  "point (default 0)")
      ->check(app::InRange(0, 1.5707));
  cmd->add_option("--grasps", a->request.grasps, "Number of distinct grasps to return")->check(app::Positive());
  cmd->add_option("--time", a->request.time, "Time budget [s]")->check(app::Positive());
  cmd->add_option("--samples", a->request.samples, "Sample budget")->check(app::Positive());
  cmd->add_option("--seed", a->request.seed, "Seed (same seed, same output, whatever --threads)");
  cmd->add_option("--threads", a->request.threads, "Worker threads (0 = all cores)")->check(app::NonNegative());
  cmd->add_option("--out", a->out, "Write the JSON result to this file (atomically) as well");
  cmd->add_option("--scene", a->scene, "Also write the grasps as a glTF scene (FILE.glb) or viewer page (FILE.html)");
  cmd->add_option("--friction", a->request.friction, "Friction coefficient of every contact")->check(app::NonNegative());
  cmd->add_option("--force-limits", a->request.force_limits,
                  "Force limits of Q_S/Q_F/Q_U: paper (Sec. III-C scalars, default) or statics (the hand's statics)")
      ->check(CLI::IsMember({"statics", "paper"}));
  cmd->add_option("--statics-actuation", a->request.statics_actuation,
                  "Under --force-limits statics: hand (its actuators, default) or synergies (the synergy pre-shape's "
                  "nz synergies drive the hand: the synergy-aware wrench space)")
      ->check(CLI::IsMember({"hand", "synergies"}));
  cmd->add_option("--table-height", a->request.table_height, "The object rests on a table top at this height [m]");
  cmd->add_flag("--no-table", a->no_table, "No table: the object floats at the origin");
  cmd->add_flag("--no-refine", a->no_refine, "Skip the NLopt refinement");
  cmd->add_flag("--no-approach", a->no_approach, "Skip the OMPL approach check");
  cmd->add_option("--preshape", a->request.preshape, "auto (synergies if the hand has them), actuators, or a synergy basis");
  cmd->add_option("--synergies", a->request.synergies, "Synergies of a synergy pre-shape (nz; 0 = min(2, basis columns))")
      ->check(app::NonNegative());
  cmd->add_option("--placement", a->request.placement,
                  "How sampled pre-grasps are made collision-free: clearance (default: the open hand comes in along "
                  "its approach axis to the first touch, then backs off a little) or retreat (before issue 17)")
      ->check(CLI::IsMember({"clearance", "retreat"}));
  cmd->add_option("--adaptive-closing", a->request.adaptive_closing,
                  "How an adaptive finger closes once a link touches: block_link (default: the link and every joint "
                  "moving it stop) or quasi_static (the tendon keeps pulling; touching links stick or slip by "
                  "Coulomb friction until the finger is in static equilibrium; docs/planner.md)")
      ->check(CLI::IsMember({"block_link", "quasi_static"}));
  cmd->add_option("--opposition-ratio", a->request.opposition_ratio,
                  "Share of surface samples drawn as opposition samples: two opposite surface points within the "
                  "friction cone that the open fingers span, the hand's opposition axis along them (default 0.5; 0: approach "
                  "and uniform samples only; docs/planner.md)")
      ->check(app::InRange(0, 1));
  cmd->add_option("--local-search", a->request.local_search,
                  "Share of candidates drawn near the best distinct grasps found so far (elite resampling, "
                  "in [0, 1); default 0.5; 0: independent samples only; docs/planner.md)")
      ->check(app::InRange(0, 1, true));
  cmd->add_flag("--quiet", a->quiet, "No progress bar");
  AddPackagePathOption(*cmd, &a->package_path);
  cmd->add_option("--tcp", a->tcp, "Also report each grasp's pose of this tool frame: LINK or LINK:x,y,z (offset in "
                                   "the link frame, m)");
  cmd->add_option("--failures-dir", a->failures_dir,
                  "Where reproducer grasp files of failed candidates go (default OUT.failures beside --out, else "
                  "./graspq_plan_failures); exit code 3 when some candidate failed");
  cmd->add_option("--test-fail-contacts", a->test_fail_contacts,
                  "Fault injection for tests: candidates with N contacts fail")
      ->group("");  // hidden
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      const kinematics::LoadOptions hand_options = HandLoadOptions(a->sidecar, a->package_path);
      GRASPQ_THROW_UNLESS(FileExists(a->hand), "--hand: no such file '", a->hand, "'");
      if (!a->scene.empty()) CheckSceneFileName(a->scene, "--scene");
      const kinematics::HandModel hand = kinematics::LoadHand(a->hand, hand_options);
      const std::optional<ToolFrame> tool =
          a->tcp.empty() ? std::nullopt : std::optional<ToolFrame>(ParseToolFrame(hand, a->tcp));
      const HandScale hand_scale = ComputeHandScale(hand);
      const objects::ObjectModel object = LoadPlanObject(a->object, a->object_scale, a->object_load, hand_scale);
      const std::vector<std::string> scale_warnings = ScaleWarnings(object, hand_scale);
      for (const auto& w : scale_warnings) *ctx.err << "graspq plan: warning: " << w << "\n";
      PlanRequest request = a->request;
      request.table = !a->no_table;
      request.refine = !a->no_refine;
      request.approach = !a->no_approach;
      const planner::PlanningScene scene = MakePlanningScene(object, request);
      planner::PlannerOptions options = MakePlannerOptions(request);
      if (a->test_fail_contacts >= 0) {
        options.before_objective = [n = a->test_fail_contacts](const planner::GraspModel& m) {
          InjectFailureIfContacts(n, m.grasp.contacts.size());
        };
      }

      const bool bar = ctx.err_is_tty && !a->quiet;
      planner::ProgressCallback progress;
      if (bar) {
        progress = [&ctx](const planner::PlanProgress& p) {
          const int width = 30;
          const int filled = static_cast<int>(std::round(p.fraction * width));
          std::ostringstream line;
          line << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
               << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << std::setw(3)
               << static_cast<int>(std::round(100 * p.fraction)) << "%  samples " << p.samples << "  accepted "
               << p.accepted << "  best " << std::setprecision(4) << p.best_score << "   ";
          *ctx.err << line.str() << std::flush;
        };
      }
      const planner::PlanResult result = planner::PlanGrasps(hand, object, scene, options, progress);
      if (bar) *ctx.err << "\n";

      PlanJsonInput input{hand, object, scene, options, result, a->hand, a->object, a->package_path};
      nlohmann::json doc = PlanResultToJson(input);
      std::vector<Eigen::Isometry3d> wrists;
      std::vector<Eigen::VectorXd> joints;
      for (const auto& g : result.grasps) {
        wrists.push_back(g.X_WH);
        joints.push_back(g.q);
      }
      AddPoseConventions(hand, tool ? &*tool : nullptr, wrists, joints, &doc);
      // Failures stay local: listed with a `graspq score` reproducer each; exit 3.
      const std::string failures_dir =
          !a->failures_dir.empty() ? a->failures_dir : (!a->out.empty() ? a->out + ".failures" : "graspq_plan_failures");
      WritePlannerReproducers(result.failures, options.scoring, failures_dir, "", &doc["failures"]);
      const std::string json_text = doc.dump(2) + "\n";
      if (!a->out.empty()) WriteFileAtomically(a->out, json_text);
      if (!a->scene.empty() && !doc["grasps"].empty()) {
        WriteSceneFile(a->scene, PlanSceneInput(doc, hand, object, SelectGrasps("all", static_cast<int>(doc["grasps"].size()), "plan"), false, "plan"),
                       "graspq plan: " + hand.name + " on " + a->object, a->out.empty() ? "graspq plan" : a->out);
      } else if (!a->scene.empty()) {
        *ctx.err << "graspq plan: warning: no grasp found, --scene " << a->scene << " not written\n";
      }
      if (a->format == OutputFormat::kTable) {
        *ctx.out << PlanResultTable(doc);
      } else {
        *ctx.out << json_text;
      }
      if (!result.failures.empty()) {
        *ctx.err << "graspq plan: completed with " << result.failures.size()
                 << " failed candidate evaluation(s) (numerical_failure); first: candidate "
                 << result.failures.front().candidate << " (" << result.failures.front().phase
                 << "): " << result.failures.front().message << "; reproducers in " << failures_dir << "\n";
        return kExitCompletedWithFailures;
      }
      return 0;
    };
  });
}

}  // namespace graspq::app
