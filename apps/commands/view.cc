// `graspq view RESULT --out FILE [--grasp N|all]`: a glTF scene (.glb) or the self-contained browser viewer
// (.html) of a plan result, a rank result or a grasp document (apps/io/result_scene.h, graspq::scene).
#include <filesystem>
#include <memory>

#include "commands/command.h"
#include "graspq/common/error.h"
#include "io/grasp_json.h"
#include "io/output.h"
#include "io/result_scene.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

struct ViewArgs {
  std::string result;
  std::string out;
  ViewOptions options;
};

int RunView(const ViewArgs& a, const CommandContext& ctx) {
  CheckSceneFileName(a.out, "--out");
  const std::string source = a.result == "-" ? "<stdin>" : a.result;
  const nlohmann::json doc = ParseJsonText(ReadFileOrStdin(a.result), source);
  ViewOptions options = a.options;
  if (a.result != "-") options.base_dir = std::filesystem::absolute(a.result).parent_path().string();
  const ResultScene r = LoadResultScene(doc, source, options);
  for (const auto& w : r.warnings) *ctx.err << "graspq view: warning: " << w << "\n";
  const std::string title = std::filesystem::path(source).filename().string() +
                            (r.input.object_label.empty() ? "" : " — " + r.input.object_label);
  WriteSceneFile(a.out, r.input, title, source);
  *ctx.out << "wrote " << a.out << " (" << r.input.grasps.size() << " of " << r.grasp_count << " grasp(s))\n";
  return 0;
}

}  // namespace

void RegisterViewCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "view", "Write a glTF scene (.glb) or a self-contained 3D viewer page (.html) of a plan or rank result or a "
              "grasp file: hand at the grasp, object, table, contacts, normals, friction cones, weakest wrench");
  auto a = std::make_shared<ViewArgs>();
  cmd->add_option("result", a->result, "Output of graspq plan or graspq rank, or a grasp file for graspq score ('-' = stdin)")
      ->required();
  cmd->add_option("--out", a->out, "Output file: FILE.glb (glTF 2.0 binary) or FILE.html (viewer page)")->required();
  cmd->add_option("--grasp", a->options.grasp, "Grasp to show: an index (0 = the first/best) or all (default 0)");
  cmd->add_flag("--pregrasp", a->options.pregrasp, "Also draw the hand at the pre-grasp (plan results)");
  cmd->add_option("--object-scale", a->options.object_scale, "The plan's/rank's --object-scale for a mesh-file object")
      ->check(app::Positive());
  cmd->callback([selected, a]() { *selected = [a](const CommandContext& ctx) { return RunView(*a, ctx); }; });
}

}  // namespace graspq::app
