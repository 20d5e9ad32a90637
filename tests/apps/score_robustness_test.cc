// The robustness fields of grasp files (apps/io/robustness_json.h) and `graspq score`'s PCR / PGR /
// internal_forces output, end to end.
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "graspq/common/error.h"
#include "graspq/quality/robustness.h"
#include "io/output.h"
#include "io/robustness_json.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

// Three fingertips at 120° on a 5 cm circle, a 3-joint-per-finger Jacobian (9 × 9, deterministic).
json TripodDoc() {
  json doc;
  doc["contacts"] = json::array();
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * M_PI * i / 3.0;
    doc["contacts"].push_back({{"position", {0.05 * std::cos(a), 0.05 * std::sin(a), 0.0}},
                               {"normal", {-std::cos(a), -std::sin(a), 0.0}},
                               {"friction", 0.5},
                               {"max_force", 10.0}});
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.03);
  json J = json::array();
  for (int r = 0; r < 9; ++r) {
    json row = json::array();
    for (int c = 0; c < 9; ++c) row.push_back(g(rng));
    J.push_back(row);
  }
  doc["hand_jacobian"] = J;
  doc["min_force"] = 1.0;
  return doc;
}

std::string WriteDoc(const json& doc, const std::string& name) {
  const std::string path = test_support::ScratchDir() + name;
  app::WriteFileAtomically(path, doc.dump());
  return path;
}

TEST(RobustnessJson, ParsesFieldsAndConvertsUnits) {
  json doc = TripodDoc();
  doc["contact_stiffness"] = {{"tangential", 2.0}, {"normal", 3.0}};  // N/mm
  doc["joint_stiffness"] = 5.0;                                        // N·mm/rad
  doc["external_wrench"] = {1, 2, 3, 10, 20, 30};                      // N, N·mm
  doc["synergies"] = json::array();
  for (int r = 0; r < 9; ++r) doc["synergies"].push_back({1.0 * r, 1.0});
  doc["activated_synergies"] = 1;
  doc["pcr_method"] = "bicchi_cost";
  doc["pgr_budget"] = {{"max_evaluations", 7}, {"time_limit_s", 2.5}};
  const app::RobustnessInput in = app::ParseRobustnessFields(doc, "g.json", 3, 1e-3);
  EXPECT_TRUE(in.has_hand_jacobian);
  EXPECT_NEAR(in.hand_jacobian(0, 0), doc["hand_jacobian"][0][0].get<double>() * 1e-3, 1e-15);
  EXPECT_DOUBLE_EQ(in.contact_stiffness.tangential, 2000.0);
  EXPECT_DOUBLE_EQ(in.contact_stiffness.normal, 3000.0);
  EXPECT_DOUBLE_EQ(in.joint_stiffness(4, 4), 5e-3);
  EXPECT_DOUBLE_EQ(in.external_wrench[2], 3.0);
  EXPECT_DOUBLE_EQ(in.external_wrench[5], 0.03);
  EXPECT_EQ(in.activated_synergies, 1);
  EXPECT_EQ(*in.pcr_method, quality::PcrMethod::kBicchiCost);
  EXPECT_EQ(*in.pgr_max_evaluations, 7);
  EXPECT_DOUBLE_EQ(*in.pgr_time_limit_s, 2.5);
}

void ExpectError(const json& doc, int nc, const std::string& fragment) {
  try {
    app::ParseRobustnessFields(doc, "g.json", nc);
    ADD_FAILURE() << "expected an error containing " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(RobustnessJson, BadInputsNameTheField) {
  json d = TripodDoc();
  d["hand_jacobian"].erase(d["hand_jacobian"].begin());
  ExpectError(d, 3, "g.json: hand_jacobian: expected 3·nc = 9 rows for 3 contacts, got 8 x 9");
  d = TripodDoc();
  d["hand_jacobian"][2] = {1, 2};
  ExpectError(d, 3, "g.json: hand_jacobian: row 2 has 2 entries, expected 9");
  d = TripodDoc();
  d["joint_stiffness"] = json::array();
  for (int r = 0; r < 9; ++r) d["joint_stiffness"].push_back(r == 3 ? -1.0 : 1.0);
  ExpectError(d, 3, "g.json: joint_stiffness: is not positive definite");
  d = TripodDoc();
  d["synergies"] = json::array();
  for (int r = 0; r < 9; ++r) d["synergies"].push_back({1.0, 2.0});
  d["activated_synergies"] = 3;
  ExpectError(d, 3, "g.json: activated_synergies: 3 is outside [0, 2]");
  d = TripodDoc();
  d["pcr_method"] = "fast";
  ExpectError(d, 3, "unknown PCR method 'fast'");
  d = TripodDoc();
  d["pgr_budget"] = {{"max_evals", 3}};
  ExpectError(d, 3, "g.json: pgr_budget: unknown key \"max_evals\"");
  d = TripodDoc();
  d["contact_stiffness"] = {{1.0, 2.0}};
  ExpectError(d, 3, "g.json: contact_stiffness: expected nc = 3 pairs");
}

TEST(RobustnessJson, ResultsSerialise) {
  json doc = TripodDoc();
  std::vector<quality::Contact> contacts(3);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      contacts[i].p_WC[k] = doc["contacts"][i]["position"][k].get<double>();
      contacts[i].n_WC[k] = doc["contacts"][i]["normal"][k].get<double>();
    }
    contacts[i].friction = 0.5;
    contacts[i].max_force = 10.0;
  }
  json measures = json::object();
  app::RobustnessCliOptions cli;
  const json forces = app::AddRobustnessMeasures(doc, "g.json", contacts, Eigen::Vector3d::Zero(),
                                                 0.05, 1.0, cli, &measures);
  ASSERT_TRUE(measures.contains("PCR"));
  ASSERT_TRUE(measures.contains("PGR"));
  EXPECT_EQ(measures["PCR"]["status"], "optimal");
  EXPECT_EQ(measures["PCR"]["method"], "exact");
  EXPECT_GT(measures["PCR"]["value"].get<double>(), 0.0);
  EXPECT_GE(measures["PGR"]["value"].get<double>(), measures["PCR"]["value"].get<double>());
  EXPECT_EQ(measures["PGR"]["combinations"]["total"], 27);
  EXPECT_EQ(forces["dimension"], 3);
  EXPECT_EQ(forces["basis_world"].size(), 9u);
  EXPECT_EQ(forces["basis_world"][0].size(), 3u);
  // Without a Jacobian nothing is added.
  json bare = doc;
  bare.erase("hand_jacobian");
  json m2 = json::object();
  EXPECT_TRUE(app::AddRobustnessMeasures(bare, "g.json", contacts, Eigen::Vector3d::Zero(), 0.05,
                                         1.0, cli, &m2)
                  .is_null());
  EXPECT_TRUE(m2.empty());
}

TEST(ScoreRobustness, CliAddsPcrPgrAndInternalForces) {
  const std::string path = WriteDoc(TripodDoc(), "tripod_robustness.json");
  const CliResult r = RunCli("score '" + path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  const json& m = out["measures"];
  ASSERT_TRUE(m.contains("PCR")) << r.out;
  EXPECT_EQ(m["PCR"]["method"], "exact");
  EXPECT_EQ(m["PCR"]["status"], "optimal");
  EXPECT_TRUE(m["PGR"].contains("best_combination"));
  EXPECT_EQ(m["PGR"]["combinations"]["total"], 27);
  EXPECT_EQ(out["internal_forces"]["dimension"], 3);
  // The analytic tripod optimum: t* = c f_max / (1 + c), c = μ/√(1+μ²).
  const double c = 0.5 / std::sqrt(1.25);
  EXPECT_NEAR(m["PCR"]["min_margin_N"].get<double>(), c * 10.0 / (1.0 + c), 1e-7);
  // The certificate behind "optimal": the dual bound is above the analytic optimum, the gap within
  // the recorded tolerance times the force scale (f_max = 10 N).
  const json& cert = m["PCR"]["certificate"];
  EXPECT_GE(cert["dual_bound_N"].get<double>(), c * 10.0 / (1.0 + c) - 1e-12);
  EXPECT_LE(cert["gap_N"].get<double>(), cert["optimality_tolerance"].get<double>() * 10.0);
  EXPECT_EQ(cert["solver_status"], "optimal");
  EXPECT_EQ(cert["primal_residual_N"].get<double>(), 0.0);

  const CliResult b = RunCli("score --pcr-method bicchi_cost '" + path + "'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json ob = json::parse(b.out);
  EXPECT_EQ(ob["measures"]["PCR"]["method"], "bicchi_cost");
  EXPECT_EQ(ob["measures"]["PGR"]["method"], "bicchi_cost");
  EXPECT_GT(ob["measures"]["PCR"]["value"].get<double>(), 0.0);

  // Budget: one evaluation (the all-sticking combination); the counts stay consistent.
  const CliResult c1 = RunCli("score --pgr-max-evaluations 1 '" + path + "'");
  ASSERT_EQ(c1.exit_code, 0) << c1.err;
  const json o1 = json::parse(c1.out);
  const json& pg = o1["measures"]["PGR"];
  const json& n = pg["combinations"];
  EXPECT_EQ(n["evaluated"], 1);
  EXPECT_EQ(n["evaluated"].get<int>() + n["pruned_rank"].get<int>() + n["pruned_bound"].get<int>() +
                n["unexplored"].get<int>(),
            27);
  EXPECT_EQ(pg["status"] == "evaluation_budget", n["unexplored"].get<int>() > 0);
  EXPECT_EQ(pg["budget"]["max_evaluations"], 1);
}

// `--pgr-method syngrasp` / "pgr_method": the SynGrasp reproduction end to end, on the toolbox's own
// 5-fingertip grasp (GRASPQ_GOLDEN_DIR/syngrasp/precision5_ftip.json, mm units as in the file) with 4 Santello
// synergies: the value and best combination of BruteForcePGR (35.5037, [1 1 2 1 3]).
TEST(ScoreRobustness, PgrMethodSyngraspReproducesTheToolbox) {
  std::ifstream in(std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/precision5_ftip.json");
  ASSERT_TRUE(in.good());
  const json g = json::parse(in);
  json doc;
  doc["length_unit"] = "mm";
  doc["contacts"] = json::array();
  for (int i = 0; i < 5; ++i) {
    doc["contacts"].push_back({{"position", g["contact_points"][i]},
                               {"normal", g["contact_normals"][i]},
                               {"friction", 0.8},
                               {"max_force", 30.0}});
  }
  doc["hand_jacobian"] = g["J"];
  doc["synergies"] = g["S_full"];
  doc["activated_synergies"] = 4;
  doc["joint_stiffness"] = 1.0;    // N·mm/rad
  doc["contact_stiffness"] = 1.0;  // N/mm
  doc["min_force"] = 1.0;
  const std::string path = WriteDoc(doc, "precision5_syngrasp.json");
  const CliResult r = RunCli("score --pgr-method syngrasp '" + path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json pgr = json::parse(r.out)["measures"]["PGR"];
  const double expect = g["PGR_bruteforce"]["PGR"][3].get<double>();
  EXPECT_EQ(pgr["pgr_method"], "syngrasp");
  EXPECT_EQ(pgr["method"], "bicchi_cost");
  EXPECT_EQ(pgr["status"], "optimal");
  EXPECT_NEAR(pgr["value"].get<double>(), expect, 2e-3 * expect);
  EXPECT_GE(pgr["value"].get<double>(), expect);
  EXPECT_EQ(pgr["best_combination"],
            json({"sticking", "sticking", "sliding", "sticking", "detached"}));
  EXPECT_EQ(pgr["combinations"]["total"], 243);
  // The same from the file's field; the default stays graspq's definition.
  doc["pgr_method"] = "syngrasp";
  const CliResult f = RunCli("score '" + WriteDoc(doc, "precision5_syngrasp_field.json") + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(json::parse(f.out)["measures"]["PGR"]["value"], pgr["value"]);
  doc.erase("pgr_method");
  const CliResult dd = RunCli("score '" + WriteDoc(doc, "precision5_default.json") + "'");
  ASSERT_EQ(dd.exit_code, 0) << dd.err;
  EXPECT_EQ(json::parse(dd.out)["measures"]["PGR"]["pgr_method"], "graspq");
  // A bad name in the file is an input error naming the field.
  doc["pgr_method"] = "toolbox";
  const CliResult b = RunCli("score '" + WriteDoc(doc, "precision5_bad.json") + "'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("pgr_method: unknown PGR method 'toolbox'"), std::string::npos) << b.err;
  EXPECT_TRUE(b.out.empty());
}

TEST(ScoreRobustness, CliRejectsBadRobustnessInput) {
  json d = TripodDoc();
  d["hand_jacobian"].erase(d["hand_jacobian"].begin());
  CliResult r = RunCli("score '" + WriteDoc(d, "bad_j.json") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("hand_jacobian"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  d = TripodDoc();
  d["contact_stiffness"] = json::array();
  for (int i = 0; i < 9; ++i) {
    json row = json::array();
    for (int k = 0; k < 9; ++k) row.push_back(i == k ? (i == 4 ? -5.0 : 1.0) : 0.0);
    d["contact_stiffness"].push_back(row);
  }
  r = RunCli("score '" + WriteDoc(d, "bad_ks.json") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("contact_stiffness"), std::string::npos) << r.err;
  r = RunCli("score --pcr-method fast '" + WriteDoc(TripodDoc(), "ok.json") + "'");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace graspq::testing
