// `graspq study validation`: a small run (the parallel jaw on two box/cylinder primitives, a few
// grasps, short simulations): one CSV row per simulated grasp with every measure, statistics that
// an independent recomputation from the CSV reproduces, determinism, failure rows, and bad input
// exiting 2 without output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "graspq/experiments/csv.h"
#include "scratch_dir.h"

namespace graspq::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kJaw = std::string(GRASPQ_DATA_DIR) + "/hands/parallel_jaw/parallel_jaw.urdf";
const std::vector<std::string> kMeasures = {"q_s",         "q_f", "q_u", "q_f_statics",
                                            "q_u_statics", "pcr", "pgr", "q_unit"};
#if defined(GRASPQ_TEST_SANITIZED)
const std::string kObjects = "box:0.04x0.06x0.09";  // ~10x slower: one object
#else
const std::string kObjects = "box:0.04x0.06x0.09,cylinder:0.03x0.1";
#endif
// Short simulated times and a test force of twice the weight: some grasps fail (the statistics are
// defined).
const std::string kRun = " --hand '" + kJaw + "' --objects " + kObjects +
                         " --grasps 4 --samples 300 --seed 3 --top-k 1,2,10 --k 2"
                         " --close-time 0.3 --settle-time 0.1 --test-time 0.3 --no-plots";

std::string Dir(const std::string& name) {
  const std::string dir = test_support::ScratchDir() + name;
  fs::remove_all(dir);
  return dir;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The CSV as rows of {column: text}.
std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  const auto rows = experiments::ParseCsv(Slurp(path), path);
  std::vector<std::map<std::string, std::string>> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::map<std::string, std::string> r;
    for (std::size_t c = 0; c < rows[0].size(); ++c)
      r[rows[0][c]] = c < rows[i].size() ? rows[i][c] : "";
    out.push_back(r);
  }
  return out;
}

// Spearman's ρ the slow obvious way: rank_i = 1 + #{v_j < v_i} + (#{v_j = v_i} − 1)/2.
double NaiveSpearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      double less = 0, equal = 0;
      for (double w : v) {
        less += w < v[i] ? 1 : 0;
        equal += w == v[i] ? 1 : 0;
      }
      r[i] = 1 + less + (equal - 1) / 2;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size()),
               mean = (n + 1) / 2;  // tie-averaged ranks keep the mean
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

// Top-k mean: every item weighted by the share of the k places it gets, its tie group sharing what
// is left.
double NaiveTopK(const std::vector<double>& q, const std::vector<double>& outcome, std::size_t k) {
  k = std::min(k, q.size());
  double sum = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    double greater = 0, equal = 0;
    for (double w : q) {
      greater += w > q[i] ? 1 : 0;
      equal += w == q[i] ? 1 : 0;
    }
    sum += outcome[i] * std::clamp((static_cast<double>(k) - greater) / equal, 0.0, 1.0);
  }
  return sum / static_cast<double>(k);
}

void ExpectNear(const json& value, double expected, const std::string& what) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(value.is_null()) << what << ": " << value;
  } else {
    ASSERT_TRUE(value.is_number()) << what << ": " << value;
    EXPECT_NEAR(value.get<double>(), expected, 1e-12) << what;
    EXPECT_GE(value.get<double>(), -1.0 - 1e-15) << what;
  }
}

TEST(StudyValidationCli, CsvHasEveryMeasureAndTheStatisticsFollowFromIt) {
  const std::string dir = Dir("validation");
  const CliResult r = RunCli("study validation --out '" + dir + "'" + kRun + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["format"], "graspq.study.validation");
  EXPECT_EQ(json::parse(Slurp(dir + "/summary.json")), doc);
  const auto rows = ReadCsv(dir + "/grasps.csv");
  int planned = 0;
  for (const json& o : doc["objects"]) planned += o["plan"]["grasps"].get<int>();
  ASSERT_EQ(static_cast<int>(rows.size()), planned);
  ASSERT_GT(planned, 2);
  EXPECT_EQ(doc["counts"]["grasps"], planned);
  EXPECT_EQ(doc["counts"]["usable"], planned);
  std::map<std::string, std::vector<std::size_t>> by_object;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    by_object[rows[i].at("object")].push_back(i);
    EXPECT_EQ(rows[i].at("simulated"), "1");
    EXPECT_EQ(rows[i].at("tests"), "6");
    EXPECT_EQ(rows[i].at("error"), "");
    for (const std::string& m : kMeasures) {
      ASSERT_TRUE(rows[i].count(m) && rows[i].count(m + "_status")) << m;
      EXPECT_TRUE(std::isfinite(std::stod(rows[i].at(m)))) << m;
    }
    EXPECT_GT(std::stod(rows[i].at("q_u")), 0.0);  // the planner's grasps are force closure
    EXPECT_EQ(std::stod(rows[i].at("held_fraction")), std::stod(rows[i].at("held")) / 6.0);
  }
  double successes = 0;
  for (const auto& row : rows) successes += row.at("success") == "1" ? 1 : 0;
  EXPECT_EQ(doc["counts"]["successes"].get<double>(), successes);
  const std::vector<int> ks = {1, 2, 10};
  ASSERT_EQ(doc["measures"].size(), kMeasures.size());
  for (std::size_t m = 0; m < kMeasures.size(); ++m) {
    const json& ms = doc["measures"][m];
    ASSERT_EQ(ms["measure"], kMeasures[m]);
    std::vector<double> q, held;
    for (const auto& row : rows) {
      q.push_back(std::stod(row.at(kMeasures[m])));
      held.push_back(std::stod(row.at("held_fraction")));
    }
    ExpectNear(ms["spearman"], NaiveSpearman(q, held), kMeasures[m]);
    for (std::size_t k = 0; k < ks.size(); ++k) {
      double sum = 0;
      for (const auto& [object, index] : by_object) {
        std::vector<double> qo, so;
        for (std::size_t i : index) {
          qo.push_back(q[i]);
          so.push_back(rows[i].at("success") == "1" ? 1.0 : 0.0);
        }
        sum += NaiveTopK(qo, so, static_cast<std::size_t>(ks[k]));
      }
      EXPECT_NEAR(ms["top_k"][k]["success_rate"].get<double>(), sum / by_object.size(), 1e-12)
          << kMeasures[m] << " k=" << ks[k];
    }
    for (const auto& [object, index] : by_object) {
      std::vector<double> qo, ho;
      for (std::size_t i : index) {
        qo.push_back(q[i]);
        ho.push_back(held[i]);
      }
      ExpectNear(ms["spearman_per_object"][object], NaiveSpearman(qo, ho),
                 kMeasures[m] + " " + object);
    }
  }
  // Top-k with k ≥ the grasps per object is every grasp: the base rate, the mean of the objects'
  // success rates.
  double base = 0;
  for (const auto& [object, index] : by_object) {
    double n = 0;
    for (std::size_t i : index) n += rows[i].at("success") == "1" ? 1 : 0;
    base += n / static_cast<double>(index.size());
  }
  base /= static_cast<double>(by_object.size());
  EXPECT_NEAR(doc["counts"]["object_success_rate"].get<double>(), base, 1e-12);
  const auto topk = ReadCsv(dir + "/topk.csv");
  ASSERT_EQ(topk.size(), 3u);
  EXPECT_EQ(topk[2].at("k"), "10");
  for (std::size_t m = 0; m < kMeasures.size(); ++m) {
    EXPECT_NEAR(std::stod(topk[2].at(kMeasures[m])), base, 1e-12) << kMeasures[m];
    EXPECT_NEAR(std::stod(topk[1].at(kMeasures[m])),
                doc["measures"][m]["top_k"][1]["success_rate"].get<double>(), 1e-12);
  }
  EXPECT_NEAR(std::stod(topk[0].at("all")), base, 1e-12);
}

// Everything but wall-clock times: the CSV without its *_seconds columns, the JSON without
// timings_s and the output paths.
std::string DeterministicCsv(const std::string& path) {
  auto rows = experiments::ParseCsv(Slurp(path), path);
  std::string out;
  for (auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (rows[0][c].find("_seconds") == std::string::npos) out += row[c] + ",";
    }
    out += "\n";
  }
  return out;
}

json DeterministicJson(const std::string& path) {
  json j = json::parse(Slurp(path));
  j.erase("timings_s");
  j.erase("files");
  j.erase("plots");
  return j;
}

TEST(StudyValidationCli, DeterministicGivenTheSeed) {
  const std::string a = Dir("validation_a"), b = Dir("validation_b");
  ASSERT_EQ(RunCli("study validation --out '" + a + "'" + kRun + " --threads 2").exit_code, 0);
  ASSERT_EQ(RunCli("study validation --out '" + b + "'" + kRun + " --threads 1").exit_code, 0);
  EXPECT_EQ(DeterministicCsv(a + "/grasps.csv"), DeterministicCsv(b + "/grasps.csv"));
  EXPECT_EQ(Slurp(a + "/topk.csv"), Slurp(b + "/topk.csv"));
  EXPECT_EQ(DeterministicJson(a + "/summary.json"), DeterministicJson(b + "/summary.json"));
}

TEST(StudyValidationCli, AFailedGraspIsARowAndTheRunGoesOn) {
  const std::string dir = Dir("validation_fail");
  const CliResult r =
      RunCli("study validation --out '" + dir + "'" + kRun + " --test-fail-grasp 1 --obstacles-in-tests --passive-posture");
  ASSERT_EQ(r.exit_code, 3) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["simulation"]["obstacles_in_tests"], true);  // the protocol options are recorded
  EXPECT_EQ(doc["simulation"]["posture_actuators"], "passive");
  const auto rows = ReadCsv(dir + "/grasps.csv");
  int failed = 0;
  for (const auto& row : rows) {
    if (row.at("grasp") != "1") continue;
    ++failed;
    EXPECT_EQ(row.at("simulated"), "0");
    EXPECT_NE(row.at("error").find("injected simulation failure"), std::string::npos)
        << row.at("error");
  }
  EXPECT_EQ(failed, static_cast<int>(doc["objects"].size()));
  EXPECT_EQ(doc["counts"]["failures"], failed);
  EXPECT_EQ(doc["counts"]["usable"].get<int>(), static_cast<int>(rows.size()) - failed);
  EXPECT_EQ(doc["failures"].size(), static_cast<std::size_t>(failed));
  EXPECT_NE(r.err.find("failed"), std::string::npos);
}

TEST(StudyValidationCli, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = Dir("validation_bad");
  const std::string base =
      "study validation --out '" + dir + "' --hand '" + kJaw + "' --objects box:0.05x0.05x0.05";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" --grasps 0", "--grasps"},
      {" --samples 0", "--samples"},
      {" --top-k 1,0", "--top-k"},
      {" --pgr-budget -1", "--pgr-budget"},
      {" --friction -1", "friction"},
      {" --test-time 0", "test_time"},
      {" --tests +x,sideways", "sideways"},
      {" --start sideways", "--start"},
      {" --objects /no/such/mesh.obj", "--objects"},
      {" --objects box:0x1x1", "box"},
      {" --hand /no/such/hand.urdf", "--hand"},
      {" --no-such-option", "--no-such-option"},
  };
  for (const auto& [args, named] : cases) {
    const CliResult r = RunCli(base + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir)) << args;
  }
  EXPECT_EQ(RunCli("study validation --hand '" + kJaw + "'").exit_code, 2);  // --out is required
}

}  // namespace
}  // namespace graspq::testing
