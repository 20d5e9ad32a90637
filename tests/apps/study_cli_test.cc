// `graspq study paper`: writes one CSV and one plot (PNG + SVG) per figure and a JSON summary whose
// observations match the CSVs; bad input is exit 2.
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

std::string Quote(const std::string& s) { return "'" + s + "'"; }
std::size_t Lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(StudyCli, WritesEveryFigureAndTheSummary) {
  const std::string dir = test_support::ScratchDir() + "study_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const CliResult r = RunCli("study paper --out " + Quote(dir) + " --mu-grid 0.5,1 --fmax-grid 20,40 --max-synergies 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["format"], "graspq.study.paper");
  std::ifstream in(dir + "/summary.json");
  EXPECT_EQ(json::parse(in), doc);
  EXPECT_EQ(Lines(dir + "/fig4.csv"), 1u + 2u);           // nz = 1, 2
  EXPECT_EQ(Lines(dir + "/fig5.csv"), 1u + 4u * 2u);      // 4 grasps x 2 nz
  EXPECT_EQ(Lines(dir + "/fig6.csv"), 1u + 4u * 5u);      // (2 mu + 2 f_max) x 5 grasps
  EXPECT_EQ(Lines(dir + "/fig7.csv"), 1u + 4u);
  for (int f = 4; f <= 7; ++f) {
    for (const char* ext : {"png", "svg"}) {
      const std::string p = dir + "/fig" + std::to_string(f) + "." + ext;
      ASSERT_TRUE(std::filesystem::exists(p)) << p << "\n" << doc["plots"].dump();
      EXPECT_GT(std::filesystem::file_size(p), 1000u) << p;
    }
  }
  EXPECT_TRUE(doc["plots"]["made"].get<bool>());
  // Every observation is reported with its numbers; the ones that hold on the full study (tests/experiments)
  // also hold on this reduced grid.
  std::map<std::string, bool> holds;
  for (const auto& o : doc["observations"]) {
    EXPECT_FALSE(o["statement"].get<std::string>().empty());
    EXPECT_TRUE(o.contains("numbers"));
    holds[o["id"]] = o["holds"];
  }
  EXPECT_EQ(holds.size(), 13u);
  for (const char* id : {"zero_with_two_contacts", "nondecreasing_in_friction", "nondecreasing_in_max_force", "pgr_ge_pcr",
                         "pgr_positive_where_pcr_zero", "underactuated_lower", "underactuated_same_trend"}) {
    EXPECT_TRUE(holds.at(id)) << id;
  }
}

TEST(StudyCli, SantelloSynergiesFromTheReferenceData) {
  const std::string dir = test_support::ScratchDir() + "study_santello_" + std::to_string(::getpid());
  const CliResult r = RunCli("study paper --out " + Quote(dir) + " --synergies " +
                             Quote(std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/precision5_ftip.json") +
                             " --mu-grid 0.8 --fmax-grid 30 --max-synergies 1 --fig7-synergies 1 --no-plots --format table");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("synergies: file"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pgr_positive_where_pcr_zero"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/fig4.png"));
}

TEST(StudyCli, AFailedComputationIsExitThreeWithAScoreableReproducer) {
  const std::string dir = test_support::ScratchDir() + "study_failures_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const CliResult r = RunCli("study paper --out " + Quote(dir) +
                             " --mu-grid 0.8 --fmax-grid 30 --max-synergies 1 --fig7-synergies 1 --no-plots"
                             " --test-fail-contacts 3");
  ASSERT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("completed with"), std::string::npos) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["result"], "completed with failures");
  ASSERT_FALSE(doc["failures"].empty());
  bool pgr = false;
  for (const auto& f : doc["failures"]) {
    EXPECT_EQ(f["status"], "numerical_failure");
    EXPECT_NE(f["error"].get<std::string>().find("injected failure"), std::string::npos) << f.dump();
    ASSERT_TRUE(f.contains("reproducer")) << f.dump();
    if (f["job"].get<std::string>().rfind("PGR", 0) != 0 || pgr) continue;
    pgr = true;  // the reproducer scores with the same measure and nothing injected: a normal result
    const CliResult s = RunCli("score " + Quote(f["reproducer"].get<std::string>()));
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const json score = json::parse(s.out);
    EXPECT_EQ(score["contacts"].size(), 3u);
    EXPECT_TRUE(score["measures"].contains("PGR")) << s.out;
  }
  EXPECT_TRUE(pgr);
  std::ifstream fig6(dir + "/fig6.csv");
  std::stringstream text;
  text << fig6.rdbuf();
  EXPECT_NE(text.str().find("numerical_failure"), std::string::npos) << text.str();
  // Without the injection the same study is exit 0.
  const CliResult ok = RunCli("study paper --out " + Quote(dir) +
                              " --mu-grid 0.8 --fmax-grid 30 --max-synergies 1 --fig7-synergies 1 --no-plots");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(json::parse(ok.out)["result"], "completed");
}

// --reference syngrasp: the authors' set-up first, then graspq's, side by side; CSVs with a setup column and
// the statics column of Figs. 6 and 7.
TEST(StudyCli, ReferenceSyngraspShowsBothSetUpsSideBySide) {
  const std::string dir = test_support::ScratchDir() + "study_ref_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const CliResult r = RunCli("study paper --reference syngrasp --out " + Quote(dir) +
                             " --mu-grid 0.8 --fmax-grid 30 --max-synergies 2 --fig7-synergies 1 --no-plots --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["format"], "graspq.study.paper.comparison");
  EXPECT_EQ(doc["setups"], json({"syngrasp", "graspq"}));
  EXPECT_EQ(doc["observations"].size(), 13u);
  for (const auto& o : doc["observations"]) {
    EXPECT_TRUE(o["syngrasp"].contains("holds") && o["graspq"].contains("holds")) << o["id"];
  }
  EXPECT_EQ(doc["per_setup"]["syngrasp"]["conventions"]["precision_alpha"], 0.5);
  EXPECT_NE(doc["per_setup"]["syngrasp"]["conventions"]["synergies"]["source"].get<std::string>().find("Santello"),
            std::string::npos);
  EXPECT_EQ(Lines(dir + "/fig4.csv"), 1u + 2u * 2u);       // 2 set-ups x nz = 1, 2
  EXPECT_EQ(Lines(dir + "/fig6.csv"), 1u + 2u * 2u * 5u);  // 2 set-ups x (1 mu + 1 f_max) x 5 grasps
  std::ifstream fig6(dir + "/fig6.csv");
  std::string header, first;
  std::getline(fig6, header);
  std::getline(fig6, first);
  EXPECT_EQ(header.rfind("setup,sweep,", 0), 0u) << header;
  EXPECT_NE(header.find("q_f_statics"), std::string::npos) << header;
  EXPECT_EQ(first.rfind("syngrasp,", 0), 0u) << first;  // the paper's set-up first
  const json& f7 = doc["figures"]["fig7"][0];
  EXPECT_EQ(f7["syngrasp"]["q_f_statics"]["status"], "force_closure") << f7.dump();
  EXPECT_EQ(f7["graspq"]["q_f_statics"]["status"], "force_closure") << f7.dump();
  const CliResult bad = RunCli("study paper --reference toolbox --out " + Quote(dir));
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(StudyCli, BadInputIsExitTwo) {
  const std::string dir = test_support::ScratchDir() + "study_bad";
  const CliResult a = RunCli("study paper");
  EXPECT_EQ(a.exit_code, 2);
  const CliResult b = RunCli("study paper --out " + Quote(dir) + " --synergies /nonexistent/S.txt");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("/nonexistent/S.txt"), std::string::npos) << b.err;
  const CliResult c = RunCli("study paper --out " + Quote(dir) + " --power-contacts thumb:4");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("is not finger:link:alpha"), std::string::npos) << c.err;
  const CliResult d = RunCli("study paper --out " + Quote(dir) + " --pcr-method magic");
  EXPECT_EQ(d.exit_code, 2);
  const CliResult e = RunCli("study frobnicate --out " + Quote(dir));
  EXPECT_EQ(e.exit_code, 2);
}

}  // namespace
}  // namespace graspq::testing
