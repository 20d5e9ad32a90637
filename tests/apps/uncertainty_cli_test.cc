// `graspq score` on a grasp file with contact uncertainty: every measure gains a certified worst case
// (and the ICR radius when asked), the file's length unit is honoured, and bad uncertainty fields exit 2
// naming the field.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq {
namespace {

using graspq::testing::RunCli;
using json = nlohmann::json;

/// Three contacts 120 degrees apart on a circle of radius 50 (length unit `unit`), inward normals.
json TriangleGrasp(const std::string& unit, double scale) {
  json contacts = json::array();
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * M_PI * k / 3.0;
    contacts.push_back({{"position", {scale * 0.05 * std::cos(t), scale * 0.05 * std::sin(t), 0.0}},
                        {"normal", {-std::cos(t), -std::sin(t), 0.0}},
                        {"friction", 0.8},
                        {"max_force", 10.0}});
  }
  return {{"length_unit", unit},
          {"contacts", contacts},
          {"reference_point", {0, 0, 0}},
          {"torque_radius", scale * 0.05},
          {"cone", {{"model", "linear"}, {"edges", 4}}},
          {"actuation", {{1, 1, 0}, {0, 0, 1}}}};
}

TEST(UncertaintyCli, EveryMeasureGetsACertifiedWorstCaseAndTheIcrRadius) {
  json g = TriangleGrasp("m", 1.0);
  g["uncertainty"] = {{"position", 0.001}, {"normal_angle", 0.02}, {"samples", 16}, {"icr", true}};
  g["contacts"][2]["uncertainty"] = {{"position", 0.002}};
  const auto r = RunCli("score -", g.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  for (const char* q : {"Q_S", "Q_U", "Q_F"}) {
    const json& m = doc["measures"][q];
    ASSERT_TRUE(m.contains("worst_case")) << q;
    const json& w = m["worst_case"];
    EXPECT_EQ(w["status"], "certified") << q;
    EXPECT_GT(w["lower"].get<double>(), 0.0) << q;
    EXPECT_LT(w["lower"].get<double>(), m["lower"].get<double>()) << q;
    EXPECT_NEAR(w["lower"].get<double>(), m["lower"].get<double>() - w["support_shift"].get<double>(),
                1e-9 * m["lower"].get<double>()) << q;
    EXPECT_LE(w["upper"].get<double>(), m["upper"].get<double>()) << q;
    EXPECT_EQ(w["samples"], 16);
    EXPECT_EQ(w["uncertainty"]["position_m"], json({0.001, 0.001, 0.002}));
    EXPECT_GT(w["icr_radius_m"].get<double>(), 0.0) << q;
  }
  // GWS_S ⊆ GWS_U ⊆ GWS_F and Δ_S ≤ Δ_U ≤ Δ_F: the worst cases keep no order in general, but the shifts do.
  EXPECT_LE(doc["measures"]["Q_S"]["worst_case"]["support_shift"].get<double>(),
            doc["measures"]["Q_F"]["worst_case"]["support_shift"].get<double>());
}

TEST(UncertaintyCli, LengthUnitOfTheFileAppliesToThePositionRadius) {
  json m = TriangleGrasp("m", 1.0);
  m["uncertainty"] = {{"position", 0.001}, {"samples", 0}};
  json mm = TriangleGrasp("mm", 1000.0);
  mm["uncertainty"] = {{"position", 1.0}, {"samples", 0}};
  const auto a = RunCli("score -", m.dump());
  const auto b = RunCli("score -", mm.dump());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json wa = json::parse(a.out)["measures"]["Q_F"]["worst_case"];
  const json wb = json::parse(b.out)["measures"]["Q_F"]["worst_case"];
  EXPECT_NEAR(wa["lower"].get<double>(), wb["lower"].get<double>(), 1e-9 * wa["lower"].get<double>());
  EXPECT_EQ(wb["uncertainty"]["position_m"][0], 0.001);
}

TEST(UncertaintyCli, ObjectPoseUncertaintyInTheFileLengthUnitWidensEveryContactsSet) {
  json mm = TriangleGrasp("mm", 1000.0);
  mm["uncertainty"] = {{"position", 1.0}, {"samples", 4}, {"object_pose", {{"translation", 1.0}, {"rotation", 0.01}}}};
  const auto r = RunCli("score -", mm.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json w = json::parse(r.out)["measures"]["Q_F"]["worst_case"];
  EXPECT_EQ(w["object_pose"]["translation_m"], 0.001);
  EXPECT_EQ(w["object_pose"]["rotation_rad"], 0.01);
  EXPECT_EQ(w["uncertainty"]["position_m"][0], 0.001);  // the contacts' own set
  // combined: r + τ + 2 sin(φ/2)·‖p − c‖ with ‖p − c‖ = 0.05 m, θ + φ.
  EXPECT_NEAR(w["combined_uncertainty"]["position_m"][0].get<double>(), 0.002 + 2 * std::sin(0.005) * 0.05, 1e-15);
  EXPECT_EQ(w["combined_uncertainty"]["normal_angle_rad"][0], 0.01);
  json plain = mm;
  plain["uncertainty"].erase("object_pose");
  const auto p = RunCli("score -", plain.dump());
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const json wp = json::parse(p.out)["measures"]["Q_F"]["worst_case"];
  EXPECT_FALSE(wp.contains("object_pose"));
  EXPECT_LT(w["lower"].get<double>(), wp["lower"].get<double>());
}

TEST(UncertaintyCli, BadUncertaintyIsExitTwoNamingTheField) {
  const auto run = [](const json& unc, int contact = -1) {
    json g = TriangleGrasp("m", 1.0);
    if (contact < 0) {
      g["uncertainty"] = unc;
    } else {
      g["contacts"][contact]["uncertainty"] = unc;
    }
    return RunCli("score -", g.dump());
  };
  const struct {
    json unc;
    int contact;
    const char* message;
  } cases[] = {
      {{{"position", -0.001}}, -1, "uncertainty.position: must be a number >= 0"},
      {{{"normal_angle", 1.6}}, -1, "uncertainty.normal_angle: must be in [0, pi/2)"},
      {{{"normal_angle", 0.1}, {"radius", 1}}, -1, "uncertainty.radius: unknown field"},
      {{{"samples", -3}}, -1, "uncertainty.samples"},
      {{{"icr", "yes"}}, -1, "uncertainty.icr: expected true or false"},
      {{{"position", "big"}}, 1, "contacts[1].uncertainty.position: expected a number"},
      {{{"samples", 3}}, 0, "contacts[0].uncertainty.samples: unknown field"},
      {{{"object_pose", {{"rotation", 1.6}}}}, -1, "uncertainty.object_pose.rotation: must be in [0, pi/2)"},
      {{{"object_pose", {{"translation", -1}}}}, -1, "uncertainty.object_pose.translation: must be a number >= 0"},
      {{{"object_pose", {{"shift", 1}}}}, -1, "uncertainty.object_pose.shift: unknown field"},
      {{{"object_pose", 0.1}}, -1, "uncertainty.object_pose: expected an object"},
      {{{"normal_angle", 0.9}, {"object_pose", {{"rotation", 0.7}}}}, -1,
       "uncertainty.normal_angle + object_pose.rotation must stay below pi/2"},
      {{{"object_pose", {{"rotation", 0.1}}}}, 0, "contacts[0].uncertainty.object_pose: unknown field"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.unc, c.contact);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.out;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(UncertaintyCli, RankSortsByTheWorstCaseAndEqualsScore) {
  // Two candidates: a wide grasp with a large uncertainty and a narrower one with none. By Q_F the first is
  // better (bigger), by the certified worst case the second.
  json wide = TriangleGrasp("m", 1.0);
  wide["uncertainty"] = {{"position", 0.004}, {"normal_angle", 0.05}, {"samples", 4}};
  json sure = TriangleGrasp("m", 1.0);
  for (auto& c : sure["contacts"]) c["max_force"] = 6.0;
  sure["uncertainty"] = {{"position", 0.0}, {"samples", 0}};
  const json candidates = {{"candidates", {{{"id", "wide"}, {"grasp", wide}}, {{"id", "sure"}, {"grasp", sure}}}}};
  const auto by_q = RunCli("rank - --measures Q_F --threads 1", candidates.dump());
  const auto by_worst = RunCli("rank - --measures Q_F --sort-by Q_F_worst --threads 1", candidates.dump());
  ASSERT_EQ(by_q.exit_code, 0) << by_q.err;
  ASSERT_EQ(by_worst.exit_code, 0) << by_worst.err;
  const json a = json::parse(by_q.out)["candidates"];
  const json b = json::parse(by_worst.out)["candidates"];
  EXPECT_EQ(a[0]["id"], "wide");
  EXPECT_EQ(b[0]["id"], "sure");
  EXPECT_GT(b[0]["measures"]["Q_F"]["worst_case"]["lower"].get<double>(),
            b[1]["measures"]["Q_F"]["worst_case"]["lower"].get<double>());
  // The rank record's worst case is `graspq score`'s.
  const auto s = RunCli("score -", wide.dump());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(json::parse(s.out)["measures"]["Q_F"]["worst_case"]["lower"], b[1]["measures"]["Q_F"]["worst_case"]["lower"]);
  const auto bad = RunCli("rank - --measures Q_F --sort-by PCR_worst", candidates.dump());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("the worst case exists for Q_S, Q_F and Q_U only"), std::string::npos) << bad.err;
}

TEST(UncertaintyCli, PlanRobustQuScoresTheCertifiedWorstCaseThatGraspqScoreReproduces) {
  const std::string hand = std::string("--hand '") + GRASPQ_DATA_DIR + "/hands/parallel_jaw/parallel_jaw.urdf'";
  // The retreat placement: the clearance placement's grasps of this box have jaw-pad contacts within 0.5 mm of
  // its edges, where the surface normal varies by 90 degrees over the uncertainty patch (vacuous by design).
  const std::string plan = "plan " + hand + " --object box:0.06x0.04x0.08 --samples 300 --grasps 2 --seed 1 --threads 1"
                           " --placement retreat";
  const auto r = RunCli(plan + " --objective robust_qu --uncertainty 0.0005");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["problem"]["objective"], "robust_qu");
  EXPECT_EQ(doc["conventions"]["uncertainty"]["position_m"], 0.0005);
  ASSERT_FALSE(doc["grasps"].empty());
  for (const json& g : doc["grasps"]) {
    const json& qu = g["measures"]["Q_U"];
    ASSERT_TRUE(qu.contains("worst_case"));
    const json& w = qu["worst_case"];
    EXPECT_EQ(w["status"], "certified");
    // The objective is the certified worst case, below the nominal Q_U.
    EXPECT_EQ(g["score"].get<double>(), w["lower"].get<double>());
    EXPECT_LT(w["lower"].get<double>(), qu["lower"].get<double>());
    EXPECT_GT(w["icr_radius_m"].get<double>(), 0.0005);
    for (const json& c : g["grasp"]["contacts"]) EXPECT_EQ(c["uncertainty"]["position"], 0.0005);
    // `graspq score` on the grasp document computes the same worst case.
    const auto s = RunCli("score -", g["grasp"].dump());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const json ws = json::parse(s.out)["measures"]["Q_U"]["worst_case"];
    EXPECT_EQ(ws["lower"], w["lower"]);
    EXPECT_EQ(ws["upper"], w["upper"]);
    EXPECT_EQ(ws["icr_radius_m"], w["icr_radius_m"]);
  }
  // A larger uncertainty can only lower the best worst case.
  const auto big = RunCli(plan + " --objective robust_qu --uncertainty 0.002");
  ASSERT_EQ(big.exit_code, 0) << big.err;
  const json bd = json::parse(big.out);
  if (!bd["grasps"].empty()) {
    EXPECT_LE(bd["grasps"][0]["score"].get<double>(), doc["grasps"][0]["score"].get<double>());
  }
  // An object-pose uncertainty widens every contact's set; graspq score reproduces it from the grasp document.
  const auto pose = RunCli(plan + " --objective robust_qu --uncertainty 0.0005 --object-translation-uncertainty 0.0001 "
                                  "--object-rotation-uncertainty 0.001");
  ASSERT_EQ(pose.exit_code, 0) << pose.err;
  const json pd = json::parse(pose.out);
  EXPECT_EQ(pd["conventions"]["uncertainty"]["object_pose"]["translation_m"], 0.0001);
  ASSERT_FALSE(pd["grasps"].empty());
  const json& pg = pd["grasps"][0];
  EXPECT_LT(pg["score"].get<double>(), doc["grasps"][0]["score"].get<double>());
  EXPECT_EQ(pg["grasp"]["uncertainty"]["object_pose"]["rotation"], 0.001);
  const auto ps = RunCli("score -", pg["grasp"].dump());
  ASSERT_EQ(ps.exit_code, 0) << ps.err;
  EXPECT_EQ(json::parse(ps.out)["measures"]["Q_U"]["worst_case"]["lower"], pg["measures"]["Q_U"]["worst_case"]["lower"]);
  // Under statics the parallel jaw's mimic coupling is a square transmission (T = [1] on its one joint):
  // covered by Lemma 8 (docs/measures.md, "Uncertainty under statics"). The certified worst case scales the
  // forces (force_scale < 1), is the objective, and `graspq score` reproduces it from the grasp document.
  const auto statics = RunCli(plan + " --objective robust_qu --force-limits statics --uncertainty 0.0005");
  ASSERT_EQ(statics.exit_code, 0) << statics.err;
  const json sd = json::parse(statics.out);
  ASSERT_FALSE(sd["grasps"].empty()) << sd["summary"].dump();
  const json& sg = sd["grasps"][0];
  const json& sw = sg["measures"]["Q_U"]["worst_case"];
  EXPECT_EQ(sw["status"], "certified");
  EXPECT_LT(sw["force_scale"].get<double>(), 1.0);
  EXPECT_GT(sw["force_scale"].get<double>(), 0.0);
  EXPECT_EQ(sg["score"].get<double>(), sw["lower"].get<double>());
  const auto ss = RunCli("score -", sg["grasp"].dump());
  ASSERT_EQ(ss.exit_code, 0) << ss.err;
  EXPECT_EQ(json::parse(ss.out)["measures"]["Q_U"]["worst_case"]["lower"], sw["lower"]);
}

TEST(UncertaintyCli, NoUncertaintyNoWorstCase) {
  const auto r = RunCli("score -", TriangleGrasp("m", 1.0).dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(json::parse(r.out)["measures"]["Q_F"].contains("worst_case"));
}

}  // namespace
}  // namespace graspq
