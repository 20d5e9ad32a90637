// `graspq view` and `graspq plan --scene`: every written .glb is validated structurally (tests/scene/
// glb_check.h); the scene's contents are compared with the result it was made from; bad input is exit 2
// with nothing written.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../scene/glb_check.h"
#include "cli_runner.h"
#include "scratch_dir.h"

namespace graspq {
namespace {

using nlohmann::json;
using testing::CliResult;
using testing::RunCli;

std::string Data(const std::string& f) { return std::string(GRASPQ_DATA_DIR) + "/" + f; }
std::string Quote(const std::string& s) { return "'" + s + "'"; }
std::string Temp(const std::string& name) { return test_support::ScratchDir() + "view_" + name; }
std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int CountKind(const json& doc, std::size_t scene, const std::string& kind) {
  int count = 0;
  std::vector<std::size_t> stack;
  for (const auto& r : doc["scenes"][scene]["nodes"]) stack.push_back(r);
  while (!stack.empty()) {
    const auto& n = doc["nodes"][stack.back()];
    stack.pop_back();
    if (n.contains("extras") && n["extras"].value("graspq_kind", "") == kind) ++count;
    for (const auto& c : n.value("children", json::array())) stack.push_back(c);
  }
  return count;
}

/// One small plan (parallel jaw on a box), shared by the tests of this process.
const std::string& PlanFile() {
  static const std::string path = [] {
    const std::string p = Temp("plan.json");
    const CliResult r = RunCli("plan --hand " + Quote(Data("hands/parallel_jaw/parallel_jaw.urdf")) +
                               " --object box:0.06x0.04x0.08 --samples 200 --grasps 2 --seed 1 --threads 1 --no-refine "
                               "--quiet --out " + Quote(p) + " --scene " + Quote(Temp("plan_scene.glb")));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

TEST(ViewCli, PlanResultBecomesAValidGlbWithItsContactsAndLinks) {
  const json plan = json::parse(Slurp(PlanFile()));
  ASSERT_FALSE(plan["grasps"].empty());
  const std::string out = Temp("one.glb");
  const CliResult r = RunCli("view " + Quote(PlanFile()) + " --out " + Quote(out) + " --grasp 0 --pregrasp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = test_support::CheckGlb(Slurp(out));
  ASSERT_TRUE(doc.is_object());
  ASSERT_EQ(doc["scenes"].size(), 1u);
  const int nc = static_cast<int>(plan["grasps"][0]["hand_contacts"].size());
  EXPECT_EQ(CountKind(doc, 0, "contact"), nc);
  EXPECT_EQ(CountKind(doc, 0, "cone"), nc);
  EXPECT_EQ(CountKind(doc, 0, "normal"), nc);
  EXPECT_EQ(CountKind(doc, 0, "object"), 1);
  EXPECT_EQ(CountKind(doc, 0, "obstacle"), 1);  // the table
  EXPECT_GT(CountKind(doc, 0, "link"), 0);
  EXPECT_EQ(CountKind(doc, 0, "pregrasp_link"), CountKind(doc, 0, "link"));
  const json& extras = doc["scenes"][0]["extras"];
  EXPECT_EQ(extras["measures"]["Q_U"]["value"], plan["grasps"][0]["measures"]["Q_U"]["value"]);
  EXPECT_EQ(extras["conventions"]["friction"], plan["conventions"]["friction"]);
  // Contact points as in the plan (world frame, below the z-up root).
  for (const auto& n : doc["nodes"]) {
    if (!n.contains("extras") || n["extras"].value("graspq_kind", "") != "contact") continue;
    const std::size_t i = n["extras"]["index"];
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(n["translation"][k].get<double>(), plan["grasps"][0]["hand_contacts"][i]["point"][k].get<double>());
    }
  }
}

TEST(ViewCli, AllGraspsGiveOneGltfSceneEachAndPlanSceneWritesTheSame) {
  const json plan = json::parse(Slurp(PlanFile()));
  const std::string out = Temp("all.glb");
  const CliResult r = RunCli("view " + Quote(PlanFile()) + " --out " + Quote(out) + " --grasp all");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string glb = Slurp(out);
  const json doc = test_support::CheckGlb(glb);
  EXPECT_EQ(doc["scenes"].size(), plan["grasps"].size());
  // plan --scene wrote the same scene from the models in memory.
  EXPECT_EQ(Slurp(Temp("plan_scene.glb")), glb);
}

TEST(ViewCli, GraspDocumentShowsItsContactsOnly) {
  const std::string out = Temp("score.glb");
  const CliResult r = RunCli("view " + Quote(Data("grasps/fig1_three_contacts.json")) + " --out " + Quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json grasp = json::parse(Slurp(Data("grasps/fig1_three_contacts.json")));
  const json doc = test_support::CheckGlb(Slurp(out));
  EXPECT_EQ(CountKind(doc, 0, "contact"), static_cast<int>(grasp["contacts"].size()));
  EXPECT_EQ(CountKind(doc, 0, "link"), 0);
}

TEST(ViewCli, RankResultOfHandConfigurations) {
  const json plan = json::parse(Slurp(PlanFile()));
  json c = json::array();
  for (const auto& g : plan["grasps"]) c.push_back({{"wrist_pose", g["wrist_pose"]}, {"q", g["q"]}, {"close", false}});
  const std::string cands = Temp("cands.json"), ranked = Temp("ranked.json");
  std::ofstream(cands) << json({{"defaults", {{"hand", Data("hands/parallel_jaw/parallel_jaw.urdf")},
                                              {"object", "box:0.06x0.04x0.08"}, {"table_height", 0.0}}},
                                {"candidates", c}})
                              .dump();
  const CliResult rank = RunCli("rank " + Quote(cands) + " --measures Q_U --sort-by Q_U --out-json " + Quote(ranked));
  ASSERT_EQ(rank.exit_code, 0) << rank.err;
  const std::string out = Temp("rank.glb");
  const CliResult r = RunCli("view " + Quote(ranked) + " --out " + Quote(out) + " --grasp all");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = test_support::CheckGlb(Slurp(out));
  const json list = json::parse(Slurp(ranked))["candidates"];
  ASSERT_EQ(doc["scenes"].size(), list.size());
  for (std::size_t s = 0; s < list.size(); ++s) {
    EXPECT_EQ(CountKind(doc, s, "contact"), static_cast<int>(list[s]["hand_contacts"].size()));
    // The record states where the object was (on the table), so the scene puts it where the hand grasped it.
    EXPECT_EQ(list[s]["X_WO"]["position"], plan["problem"]["X_WO"]["position"]) << s;
  }
  // `rank --scene` writes the same scene as `view --grasp all` on rank's output.
  const std::string ranked2 = Temp("ranked2.json"), scene = Temp("rank_scene.glb");
  const CliResult with_scene = RunCli("rank " + Quote(cands) + " --measures Q_U --sort-by Q_U --out-json " +
                                      Quote(ranked2) + " --scene " + Quote(scene));
  ASSERT_EQ(with_scene.exit_code, 0) << with_scene.err;
  EXPECT_EQ(Slurp(scene), Slurp(out));
  // A scored stream without the ranked document has nothing to draw: refused before any work.
  const std::string refused = Temp("refused.glb");
  const CliResult bad = RunCli("rank " + Quote(cands) + " --measures Q_U --sort-by Q_U --stream " + Quote(Temp("stream")) +
                               " --scene " + Quote(refused));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--scene needs the ranked document"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::ifstream(refused).good());
}

TEST(ViewCli, BadInputIsExitTwoWithNothingWritten) {
  const std::string out = Temp("bad.glb");
  const std::string other = Temp("other.json");
  std::ofstream(other) << json({{"command", "study"}}).dump();
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {Quote(other) + " --out " + Quote(out), "not a graspq plan result"},
      {Quote(PlanFile()) + " --out " + Quote(out) + " --grasp 99", "--grasp 99: out of range"},
      {Quote(PlanFile()) + " --out " + Quote(out) + " --grasp=-1", "(valid: 0"},
      {Quote(PlanFile()) + " --out " + Quote(out) + " --grasp first", "not an index or 'all'"},
      {Quote(PlanFile()) + " --out " + Quote(Temp("bad.png")), "must end in .glb"},
      {Quote(Temp("missing.json")) + " --out " + Quote(out), "missing.json"},
  };
  for (const auto& c : cases) {
    const CliResult r = RunCli("view " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  // The range names the document's grasp count.
  const json plan = json::parse(Slurp(PlanFile()));
  const CliResult r = RunCli("view " + Quote(PlanFile()) + " --out " + Quote(out) + " --grasp 99");
  EXPECT_NE(r.err.find("has " + std::to_string(plan["grasps"].size()) + " grasp(s)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace graspq
