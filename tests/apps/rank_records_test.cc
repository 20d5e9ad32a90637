// apps/commands/rank_records.h: the record of a candidate whose evaluation threw carries a reproducer file
// and command that reproduce the candidate's scoring outside `graspq rank` (`graspq score` for a contact
// set, `graspq rank` for a hand configuration). (No valid input is known to make the library throw, so the
// failure itself cannot be provoked end to end; the catch in rank.cc turns any exception into this record.)
#include "commands/rank_records.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "scratch_dir.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string WithoutProgramName(const std::string& command) {
  EXPECT_EQ(command.rfind("graspq ", 0), 0u) << command;
  return command.substr(7);
}

TEST(RankRecords, AContactSetFailureHasAReproducerThatGraspqScoreScoresTheSame) {
  const std::string dir = test_support::ScratchDir();
  const app::CandidateSettings settings;
  app::CandidateParser parser(dir, settings);
  const json c = {{"id", "fig1"}, {"grasp", ReadJson(std::string(GRASPQ_DATA_DIR) + "/grasps/fig1_three_contacts.json")}};
  app::Candidate cand = parser.Parse(c, 7, "x.jsonl: line 9");
  cand.line = 9;
  app::RankScoring s;
  s.measures = {"Q_S", "Q_F"};
  s.cone = "linear";  // overrides are baked into the reproducer
  s.edges = 5;
  s.force_bound = "magnitude";
  const std::string path = app::WriteReproducer(cand, s, dir + "failures");
  ASSERT_FALSE(path.empty());
  EXPECT_NE(path.find("candidate_7.grasp.json"), std::string::npos) << path;
  const json record = app::FailureRecord(cand, "qhull failed (exit code 4)", path, s);
  EXPECT_EQ(record["status"], "numerical_failure");
  EXPECT_EQ(record["error"], "qhull failed (exit code 4)");
  EXPECT_EQ(record["index"], 7);
  EXPECT_EQ(record["line"], 9);
  EXPECT_EQ(record["id"], "fig1");
  EXPECT_EQ(record["reproducer"], path);
  const json scored = app::ScoreCandidate(cand, s);
  const CliResult r = RunCli(WithoutProgramName(record["reproduce"].get<std::string>()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json score = json::parse(r.out).at("measures");
  for (const char* m : {"Q_S", "Q_F"}) {
    EXPECT_EQ(score.at(m).at("value"), scored["measures"][m]["value"]) << m;
  }
  EXPECT_EQ(app::RecordCsvFields(record, {"Q_S", "Q_F"}, false)[3], "numerical_failure");
}

TEST(RankRecords, AHandConfigurationFailureHasAOneCandidateReproducer) {
  const std::string dir = test_support::ScratchDir();
  const app::CandidateSettings settings;
  app::CandidateParser parser(dir, settings);
  parser.SetDefaults({{"hand", std::string(GRASPQ_DATA_DIR) + "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf"},
                      {"object", "sphere:0.03"}},
                     "defaults");
  const json c = {{"id", "far"}, {"wrist_pose", {{"position", {1, 1, 1}}}}, {"q", json::object()}};
  const app::Candidate cand = parser.Parse(c, 3, "x.json: candidates[3]");
  app::RankScoring s;
  s.measures = {"Q_F"};
  const std::string path = app::WriteReproducer(cand, s, dir + "failures_hand");
  ASSERT_FALSE(path.empty());
  const json record = app::FailureRecord(cand, "boom", path, s);
  const CliResult r = RunCli(WithoutProgramName(record["reproduce"].get<std::string>()) + " --measures Q_F --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json list = json::parse(r.out).at("candidates");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], "far");
  EXPECT_EQ(list[0]["status"], app::ScoreCandidate(cand, s)["status"]);
}

}  // namespace
}  // namespace graspq::testing
