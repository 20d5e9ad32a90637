// End-to-end runs of `graspq plan`: output format, re-scoring with `graspq score`, errors, determinism.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "scratch_dir.h"
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq {
namespace {

using graspq::testing::RunCli;
using json = nlohmann::json;

std::string Hand(const std::string& name) {
  return std::string("--hand '") + GRASPQ_DATA_DIR + "/hands/" + name + "/" + name + ".urdf'";
}

const std::string kJawOnBox =
    "plan " + Hand("parallel_jaw") + " --object box:0.06x0.04x0.08 --samples 300 --grasps 2 --seed 1";

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class PlanRescore : public ::testing::TestWithParam<std::string> {};

// Default force limits (paper) and the hand's statics (issue 22): every grasp re-scores identically.
INSTANTIATE_TEST_SUITE_P(ForceLimits, PlanRescore, ::testing::Values("paper", "statics"));

TEST_P(PlanRescore, WritesGraspsThatGraspqScoreReproduces) {
  const std::string out = test_support::ScratchDir() + "plan_cli_out_" + GetParam() + ".json";
  const auto r = RunCli(kJawOnBox + " --force-limits " + GetParam() + " --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "no progress bar when stderr is not a terminal: " << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(json::parse(Slurp(out)), doc);  // --out holds the same document
  EXPECT_EQ(doc["command"], "plan");
  EXPECT_EQ(doc["status"], "success");
  EXPECT_EQ(doc["conventions"]["force_limits"], GetParam());
  ASSERT_EQ(doc["grasps"].size(), 2u);
  const json& summary = doc["summary"];
  EXPECT_EQ(summary["samples"], 300);
  EXPECT_EQ(summary["seed"], 1);
  EXPECT_TRUE(summary["rejections"].is_object());
  EXPECT_GT(summary["evaluations_per_second"].get<double>(), 0.0);
  EXPECT_LE(summary["distinct_force_closure"].get<std::uint64_t>(), summary["force_closure"].get<std::uint64_t>());
  EXPECT_GE(summary["distinct_force_closure"].get<std::uint64_t>(), 1u);
  EXPECT_TRUE(summary["versions"].contains("ompl"));
  for (const json& g : doc["grasps"]) {
    for (const char* field : {"wrist_pose", "pregrasp_pose", "joint_values", "activation", "hand_contacts",
                              "measures", "approach", "grasp", "force_closure", "score"}) {
      EXPECT_TRUE(g.contains(field)) << field;
    }
    EXPECT_TRUE(g["force_closure"].get<bool>());
    for (const json& c : g["hand_contacts"]) {
      for (const char* field : {"point", "normal", "link", "actuator"}) EXPECT_TRUE(c.contains(field)) << field;
    }
    // Feed the grasp back to `graspq score`: the same numbers.
    const std::string grasp_file = test_support::ScratchDir() + "plan_cli_grasp_" + GetParam() + ".json";
    std::ofstream(grasp_file) << g["grasp"].dump();
    const auto s = RunCli("score '" + grasp_file + "'");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const json scored = json::parse(s.out);
    for (const char* m : {"Q_S", "Q_F", "Q_U"}) {
      ASSERT_TRUE(scored["measures"].contains(m)) << m;
      EXPECT_EQ(scored["measures"][m]["value"].get<double>(), g["measures"][m]["value"].get<double>()) << m;
      EXPECT_EQ(scored["measures"][m]["status"], g["measures"][m]["status"]) << m;
    }
    for (const char* m : {"PCR", "PGR"}) {
      if (scored["measures"].contains(m) && g["measures"].contains(m)) {
        EXPECT_EQ(scored["measures"][m]["value"].get<double>(), g["measures"][m]["value"].get<double>()) << m;
      }
    }
  }
}

TEST(PlanCli, FailedCandidatesAreListedWithScoreableReproducersAndExitThree) {
  // Fault injection (hidden --test-fail-contacts): every candidate with 4 contacts throws while scored.
  const std::string out = test_support::ScratchDir() + "plan_cli_failures_" + std::to_string(::getpid()) + ".json";
  std::filesystem::remove_all(out + ".failures");
  const auto r = RunCli(kJawOnBox + " --out '" + out + "' --test-fail-contacts 4");
  ASSERT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("completed with"), std::string::npos) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(json::parse(Slurp(out)), doc);
  EXPECT_EQ(doc["result"], "completed with failures");
  ASSERT_FALSE(doc["failures"].empty());
  EXPECT_EQ(doc["summary"]["numerical_failures"].get<std::size_t>(), doc["failures"].size());
  EXPECT_GT(doc["summary"]["rejections"]["numerical_failure"].get<int>(), 0);
  for (const json& g : doc["grasps"]) EXPECT_NE(g["hand_contacts"].size(), 4u);
  for (const json& f : doc["failures"]) {
    EXPECT_EQ(f["status"], "numerical_failure");
    EXPECT_NE(f["error"].get<std::string>().find("injected failure"), std::string::npos) << f.dump();
    EXPECT_TRUE(f.contains("X_WH") && f.contains("candidate") && f.contains("phase")) << f.dump();
  }
  // The reproducer is beside --out and scores (nothing is injected there): the same 4-contact grasp.
  const json& first = doc["failures"][0];
  ASSERT_TRUE(first.contains("reproducer")) << first.dump();
  const std::string reproducer = first["reproducer"].get<std::string>();
  EXPECT_EQ(reproducer.rfind(out + ".failures/", 0), 0u) << reproducer;
  const auto s = RunCli("score '" + reproducer + "'");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(json::parse(s.out)["contacts"].size(), 4u);
  // Without the injection: exit 0, "completed", no failures.
  const auto ok = RunCli(kJawOnBox);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const json clean = json::parse(ok.out);
  EXPECT_EQ(clean["result"], "completed");
  EXPECT_TRUE(clean["failures"].empty());
}

TEST(PlanCli, PgrObjectiveOnTheAnthropomorphicHandAndTheMugWithOneStatePerLink) {
  // PGR combinations range over one contact state per hand link (3^links, not 3^contacts: the hand's
  // patch points could exceed any 3^nc budget); the grasp document carries pgr_groups, so `graspq
  // score` reproduces the planner's PGR. The independent sampler (no opposition, no local search) gives a
  // grasp of few enough links that PGR's search completes within its evaluation budget.
  const auto r = RunCli("plan " + Hand("anthropomorphic20") +
                        " --object mug --objective pgr --samples 64 --grasps 1 --no-approach --no-refine --seed 1"
                        " --opposition-ratio 0 --local-search 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["result"], "completed");
  ASSERT_FALSE(doc["grasps"].empty()) << doc["message"];
  for (const json& g : doc["grasps"]) {
    std::set<std::string> links;
    for (const json& c : g["hand_contacts"]) links.insert(c["link"].get<std::string>());
    const json& pgr = g["measures"]["PGR"];
    EXPECT_EQ(pgr["status"], "optimal");
    EXPECT_EQ(pgr["total"].get<double>(), std::pow(3.0, static_cast<double>(links.size())));
    ASSERT_EQ(g["grasp"]["pgr_groups"].size(), g["hand_contacts"].size());
    const std::string grasp_file = test_support::ScratchDir() + "plan_cli_pgr_grasp.json";
    std::ofstream(grasp_file) << g["grasp"].dump();
    const auto s = RunCli("score '" + grasp_file + "'");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(json::parse(s.out)["measures"]["PGR"]["value"].get<double>(), pgr["value"].get<double>());
  }
}

TEST(PlanCli, SameSeedSameGraspsWhateverTheThreads) {
  const auto a = RunCli(kJawOnBox + " --threads 1");
  const auto b = RunCli(kJawOnBox + " --threads 2");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  json ga = json::parse(a.out)["grasps"], gb = json::parse(b.out)["grasps"];
  for (json* g : {&ga, &gb}) {
    for (json& x : *g) {
      x.erase("timings_s");
      x["approach"].erase("seconds");
      for (auto& [name, m] : x["measures"].items()) m.erase("seconds");
    }
  }
  EXPECT_EQ(ga, gb);
}

TEST(PlanCli, NoForceClosureIsReportedWithStatisticsAndExitZero) {
  const auto r = RunCli("plan " + Hand("parallel_jaw") + " --object sphere:0.1 --samples 64 --no-approach");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["status"], "no_grasp_found");
  EXPECT_TRUE(doc["grasps"].empty());
  EXPECT_NE(doc["message"].get<std::string>().find("no grasp"), std::string::npos);
  EXPECT_EQ(doc["summary"]["samples"], 64);
  EXPECT_FALSE(doc["summary"]["rejections"].empty());
}

TEST(PlanCli, PlacementIsRecordedAndTheRetreatSamplerStaysSelectable) {
  const auto clear = RunCli(kJawOnBox + " --no-approach --no-refine");
  ASSERT_EQ(clear.exit_code, 0) << clear.err;
  const json c = json::parse(clear.out);
  EXPECT_EQ(c["options"]["placement"], "clearance");
  EXPECT_EQ(c["summary"]["rejections"].count("preshape_hits_obstacle"), 0u);  // clear of the table by construction
  EXPECT_TRUE(c["summary"]["timings_s"].contains("sampling_thread_sum"));
  const auto retreat = RunCli(kJawOnBox + " --no-approach --no-refine --placement retreat");
  ASSERT_EQ(retreat.exit_code, 0) << retreat.err;
  EXPECT_EQ(json::parse(retreat.out)["options"]["placement"], "retreat");
  const auto bad = RunCli(kJawOnBox + " --placement sideways");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--placement"), std::string::npos) << bad.err;
}

TEST(PlanCli, OppositionRatioIsRecordedAndRangeChecked) {
  const auto plain = RunCli(kJawOnBox + " --no-approach --no-refine --opposition-ratio 0");
  const auto opposed = RunCli(kJawOnBox + " --no-approach --no-refine --opposition-ratio 1");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(opposed.exit_code, 0) << opposed.err;
  const json p = json::parse(plain.out), o = json::parse(opposed.out);
  EXPECT_EQ(p["options"]["opposition_ratio"], 0.0);
  EXPECT_EQ(o["options"]["opposition_ratio"], 1.0);
  // The closing's inscribed friction cone: μ = 0.5 times cos(π/8) for the default 8-edge cone.
  EXPECT_NEAR(o["options"]["opposition_cone_rad"].get<double>(), std::atan(0.5 * std::cos(M_PI / 8)), 1e-12);
  EXPECT_NE(p["grasps"], o["grasps"]);  // other draws
  const auto bad = RunCli(kJawOnBox + " --opposition-ratio 1.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--opposition-ratio"), std::string::npos) << bad.err;
}

// Issue 17's bad input: budgets that make the search impossible are invalid options (exit 2, the option and
// the requirement named in words, not CLI11's range with the largest double); an object no grasp can hold is
// an outcome (exit 0, no_grasp_found with the statistics).
TEST(PlanCli, ImpossibleBudgetsAreNamedAndAnUngraspableObjectIsAnOutcome) {
  for (const auto& [flag, message] : std::vector<std::pair<std::string, std::string>>{
           {" --samples 0", "--samples: must be > 0, got 0"},
           {" --time 0", "--time: must be > 0, got 0"},
           {" --time soon", "--time: expected a number, got \"soon\""},
           {" --grasps -1", "--grasps: must be > 0, got -1"},
           {" --opposition-ratio -0.5", "--opposition-ratio: must be in [0, 1], got -0.5"}}) {
    const auto r = RunCli(kJawOnBox + flag);
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("179769"), std::string::npos) << r.err;
  }
  const auto big = RunCli("plan " + Hand("parallel_jaw") + " --object sphere:0.5 --samples 64 --no-approach --quiet");
  ASSERT_EQ(big.exit_code, 0) << big.err;
  const json doc = json::parse(big.out);
  EXPECT_EQ(doc["status"], "no_grasp_found");
  EXPECT_EQ(doc["summary"]["samples"], 64);
  EXPECT_FALSE(doc["summary"]["rejections"].empty());
}

TEST(PlanCli, LocalSearchIsRecordedCountedAndRangeChecked) {
  const auto local = RunCli(kJawOnBox + " --no-approach --no-refine");  // the default: 0.5
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const json l = json::parse(local.out);
  EXPECT_EQ(l["options"]["local_search"]["ratio"], 0.5);
  EXPECT_EQ(l["options"]["local_search"]["elites"], 8);
  EXPECT_EQ(l["options"]["opposition_ratio"], 0.5);  // the default
  EXPECT_GT(l["summary"]["local_samples"].get<int>(), 0);
  EXPECT_LT(l["summary"]["local_samples"].get<int>(), l["summary"]["samples"].get<int>());
  const auto off = RunCli(kJawOnBox + " --no-approach --no-refine --local-search 0");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_EQ(json::parse(off.out)["summary"]["local_samples"], 0);
  const auto bad = RunCli(kJawOnBox + " --local-search 1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--local-search"), std::string::npos) << bad.err;
}

// The quasi-static closing applies to adaptive actuators only: the parallel jaw (one rigid coupling)
// closes exactly as with block_link, and the run records the closing model and its friction.
TEST(PlanCli, AdaptiveClosingIsRecordedAndLeavesRigidCouplingsAlone) {
  const auto block = RunCli(kJawOnBox + " --no-approach --no-refine");
  const auto qs = RunCli(kJawOnBox + " --no-approach --no-refine --adaptive-closing quasi_static");
  ASSERT_EQ(block.exit_code, 0) << block.err;
  ASSERT_EQ(qs.exit_code, 0) << qs.err;
  const json b = json::parse(block.out), q = json::parse(qs.out);
  EXPECT_EQ(b["options"]["closing"]["adaptive"], "block_link");
  EXPECT_EQ(q["options"]["closing"]["adaptive"], "quasi_static");
  EXPECT_NEAR(q["options"]["closing"]["friction"].get<double>(), 0.5 * std::cos(M_PI / 8), 1e-12);
  ASSERT_EQ(b["grasps"].size(), q["grasps"].size());
  for (std::size_t i = 0; i < b["grasps"].size(); ++i) {
    EXPECT_EQ(b["grasps"][i]["joint_values"], q["grasps"][i]["joint_values"]);
    EXPECT_EQ(b["grasps"][i]["score"], q["grasps"][i]["score"]);
  }
  const auto bad = RunCli(kJawOnBox + " --adaptive-closing sliding");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--adaptive-closing"), std::string::npos) << bad.err;
}

TEST(PlanCli, TableFormatListsTheGrasps) {
  const auto r = RunCli(kJawOnBox + " --format table");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("rank"), std::string::npos);
  EXPECT_NE(r.out.find("Q_U"), std::string::npos);
  EXPECT_NE(r.out.find("status: success"), std::string::npos);
}

TEST(PlanCli, BadInputGivesClearErrorsAndExitTwo) {
  auto r = RunCli("plan --hand /nonexistent.urdf --object sphere:0.04");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent.urdf"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = RunCli("plan " + Hand("parallel_jaw") + " --object teapot");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("teapot"), std::string::npos) << r.err;
  r = RunCli("plan " + Hand("parallel_jaw") + " --object box:0.06x0.04");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("box needs 3"), std::string::npos) << r.err;
  r = RunCli("plan " + Hand("parallel_jaw") + " --object sphere:0.04 --objective best");
  EXPECT_EQ(r.exit_code, 2);
  r = RunCli("plan " + Hand("parallel_jaw") + " --object sphere:0.04 --samples 0");
  EXPECT_EQ(r.exit_code, 2);
  r = RunCli("plan " + Hand("parallel_jaw") + " --object sphere:0.04 --preshape nosuchbasis");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nosuchbasis"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace graspq
