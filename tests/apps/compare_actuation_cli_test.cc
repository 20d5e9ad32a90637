// `graspq compare-actuation`: two schemes x two primitive objects with small budgets run end to end; the
// CSV has the expected rows; re-runs resume; other settings on the same output are refused.
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

std::string Quote(const std::string& s) { return "'" + s + "'"; }
std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::vector<std::vector<std::string>> Rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

class CompareActuationCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_support::ScratchDir() + "compare_actuation_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    schemes_ = dir_ + "_schemes.yaml";
    std::ofstream(schemes_) << "format: graspq-schemes/1\nschemes:\n  - {name: own, kind: actuators}\n"
                               "  - name: one_motor\n    kind: custom\n    inputs:\n"
                               "      - {name: all, ratios: {finger_a_j1: 1, finger_a_j2: 0.8, finger_b_j1: 1, "
                               "finger_b_j2: 0.8, finger_c_j1: 1, finger_c_j2: 0.8}}\n";
  }
  std::string Args(const std::string& objects, int samples = 16) const {
    return "compare-actuation --hand " + Quote(std::string(GRASPQ_DATA_DIR) + "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf") +
           " --schemes " + Quote(schemes_) + " --objects " + objects + " --out " + Quote(dir_) + " --samples " +
           std::to_string(samples) + " --grasps 1 --no-table --pgr-max-evaluations 50";
  }
  std::string dir_, schemes_;
};

TEST_F(CompareActuationCli, RunsEveryPairResumesAndRefusesOtherSettings) {
  const std::string objects = "box:0.05x0.05x0.05,cylinder:0.03x0.1";
  const CliResult r = RunCli(Args(objects));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["runs"]["this_call"], 4);
  const std::string runs = ReadText(dir_ + "/runs.csv");
  const auto rows = Rows(runs);
  ASSERT_EQ(rows.size(), 5u);  // header + 2 schemes x 2 objects
  EXPECT_EQ(rows[0][0], "scheme");
  std::set<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size()) << runs;
    pairs.insert({rows[i][0], rows[i][1]});
    EXPECT_EQ(rows[i][2], "1");             // seed
    EXPECT_EQ(rows[i][10], "16");           // samples
    EXPECT_EQ(rows[i][13], "sample_budget");  // stop reason
  }
  EXPECT_EQ(pairs, (std::set<std::pair<std::string, std::string>>{{"own", "box:0.05x0.05x0.05"},
                                                                  {"own", "cylinder:0.03x0.1"},
                                                                  {"one_motor", "box:0.05x0.05x0.05"},
                                                                  {"one_motor", "cylinder:0.03x0.1"}}));
  EXPECT_EQ(rows[1][3], "4");  // the gripper's own actuators: 3 tendons + scissor
  EXPECT_EQ(rows[3][3], "1");
  // Summary: one row per scheme; plots in PNG and SVG.
  const auto summary = Rows(ReadText(dir_ + "/summary.csv"));
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[1][0], "own");
  EXPECT_EQ(summary[1][2], "2");
  ASSERT_EQ(doc["summary"].size(), 2u);
  EXPECT_EQ(doc["summary"][0]["runs"], 2);
  EXPECT_TRUE(doc["summary"][0]["best_q_u_N"].contains("median"));
  EXPECT_TRUE(doc["plots"]["made"].get<bool>()) << doc["plots"].dump();
  EXPECT_GT(std::filesystem::file_size(dir_ + "/actuation.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir_ + "/actuation.svg"), 1000u);

  // Re-run on the same output: nothing to do, runs.csv unchanged.
  const CliResult again = RunCli(Args(objects) + " --no-plots");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out)["runs"]["this_call"], 0);
  EXPECT_EQ(json::parse(again.out)["runs"]["skipped_finished"], 4);
  EXPECT_EQ(ReadText(dir_ + "/runs.csv"), runs);
  // One more object: only its two runs are made, the old rows stay as they were.
  const CliResult more = RunCli(Args(objects + ",sphere:0.03") + " --no-plots");
  ASSERT_EQ(more.exit_code, 0) << more.err;
  EXPECT_EQ(json::parse(more.out)["runs"]["this_call"], 2);
  const std::string runs3 = ReadText(dir_ + "/runs.csv");
  EXPECT_EQ(runs3.substr(0, runs.size()), runs);
  EXPECT_EQ(Rows(runs3).size(), 7u);
  // Other settings on the same output are refused.
  const CliResult other = RunCli(Args(objects, 17) + " --no-plots");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("holds runs made with other settings"), std::string::npos) << other.err;
}

TEST_F(CompareActuationCli, DeterministicWhateverTheThreads) {
  const std::string objects = "cylinder:0.03x0.1";
  const CliResult a = RunCli(Args(objects) + " --no-plots --threads 1");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto ra = Rows(ReadText(dir_ + "/runs.csv"));
  std::filesystem::remove_all(dir_);
  const CliResult b = RunCli(Args(objects) + " --no-plots --threads 2");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto rb = Rows(ReadText(dir_ + "/runs.csv"));
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    for (std::size_t k = 0; k < 14; ++k) EXPECT_EQ(ra[i][k], rb[i][k]) << "row " << i << " column " << k;  // not the times
  }
}

TEST_F(CompareActuationCli, FailedCandidatesAreCountedWithReproducersAndExitThree) {
  // Fault injection (hidden --test-fail-contacts): candidates with 1 contact throw while scored.
  const CliResult r = RunCli(Args("cylinder:0.03x0.1") + " --no-plots --test-fail-contacts 1");
  ASSERT_EQ(r.exit_code, 3) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["result"], "completed with failures");
  ASSERT_FALSE(doc["failures"].empty());
  EXPECT_EQ(doc["numerical_failures"].get<std::size_t>(), doc["failures"].size());
  std::set<std::string> schemes;
  for (const json& f : doc["failures"]) {
    schemes.insert(f["scheme"].get<std::string>());
    EXPECT_EQ(f["object"], "cylinder:0.03x0.1");
    EXPECT_NE(f["error"].get<std::string>().find("injected failure"), std::string::npos) << f.dump();
  }
  ASSERT_TRUE(doc["failures"][0].contains("reproducer"));
  EXPECT_NE(doc["failures"][0]["reproducer"].get<std::string>().find("/failures/own_cylinder_0.03x0.1_failure_0_"),
            std::string::npos) << doc["failures"][0].dump();
  const CliResult s = RunCli("score " + Quote(doc["failures"][0]["reproducer"].get<std::string>()));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(json::parse(s.out)["contacts"].size(), 1u);
  // runs.csv counts them per run; a resumed call (nothing left to run) still reports exit 3.
  const auto rows = Rows(ReadText(dir_ + "/runs.csv"));
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(rows[0].back(), "numerical_failures");
  std::size_t counted = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) counted += std::stoul(rows[i].back());
  EXPECT_EQ(counted, doc["failures"].size());
  const CliResult again = RunCli(Args("cylinder:0.03x0.1") + " --no-plots --test-fail-contacts 1");
  EXPECT_EQ(again.exit_code, 3) << again.err;
  EXPECT_TRUE(json::parse(again.out)["failures"].empty());  // listed by the call that ran them
}

TEST_F(CompareActuationCli, BadInputIsExitTwo) {
  std::ofstream(schemes_) << "schemes:\n  - {name: x, kind: synergies, synergies: 2}\n";
  const CliResult r = RunCli(Args("box:0.05x0.05x0.05"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no synergy basis"), std::string::npos) << r.err;
  const CliResult o = RunCli(Args("box:0.05x0.05"));
  EXPECT_EQ(o.exit_code, 2);
}

}  // namespace
}  // namespace graspq::testing
