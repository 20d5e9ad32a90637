#include "graspq/experiments/actuation_benchmark.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "scratch_dir.h"

#include "graspq/common/error.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/primitives.h"

namespace graspq::experiments {
namespace {

kinematics::HandModel Hand(const std::string& name) {
  return kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/" + name + "/" + name + ".urdf");
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = test_support::ScratchDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ActuationSchemesTest, BundledSchemeFilesLoad) {
  const auto anthro = LoadSchemes(std::string(GRASPQ_DATA_DIR) + "/schemes/anthropomorphic20.yaml", Hand("anthropomorphic20"));
  ASSERT_EQ(anthro.size(), 8u);  // syn1..syn6, full, tendons
  EXPECT_EQ(anthro[0].name, "syn1");
  EXPECT_EQ(anthro[5].name, "syn6");
  EXPECT_EQ(anthro[5].synergies, 6);
  EXPECT_EQ(anthro[6].kind, SchemeKind::kFullyActuated);
  EXPECT_EQ(anthro[7].kind, SchemeKind::kCustom);
  EXPECT_EQ(anthro[7].inputs.size(), 6u);
  const auto gripper =
      LoadSchemes(std::string(GRASPQ_DATA_DIR) + "/schemes/adaptive_gripper_3f.yaml", Hand("adaptive_gripper_3f"));
  ASSERT_EQ(gripper.size(), 3u);
  EXPECT_EQ(gripper[0].kind, SchemeKind::kActuators);
}

TEST(ActuationSchemesTest, SchemesBecomeTheHandsActuators) {
  const kinematics::HandModel hand = Hand("anthropomorphic20");
  const auto schemes = LoadSchemes(std::string(GRASPQ_DATA_DIR) + "/schemes/anthropomorphic20.yaml", hand);
  // Synergies: nz inputs whose ratios are the basis columns; synergy pre-shape.
  const SchemeHand syn3 = ApplyScheme(hand, schemes[2]);
  ASSERT_EQ(syn3.inputs, 3);
  EXPECT_EQ(syn3.preshape.mode, "pca");
  EXPECT_EQ(syn3.preshape.synergies, 3);
  EXPECT_LE((kinematics::ActuationSynergyMatrix(syn3.hand) - hand.Synergy("pca").S.leftCols(3)).norm(), 1e-15);
  // The closing direction of a synergy input is the sign of its projection on the hand's closing motion.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(hand.nq());
  for (const auto& a : hand.actuators) c += a.closing_sign * a.ratios;
  for (const auto& a : syn3.hand.actuators) {
    const double d = c.dot(a.ratios);
    EXPECT_EQ(a.closing_sign, d > 0 ? 1.0 : d < 0 ? -1.0 : 0.0) << a.name;
  }
  // Fully actuated: one unit input per joint.
  const SchemeHand full = ApplyScheme(hand, schemes[6]);
  EXPECT_EQ(full.inputs, 20);
  EXPECT_EQ(full.preshape.mode, "actuators");
  EXPECT_LE((kinematics::ActuationSynergyMatrix(full.hand) - Eigen::MatrixXd::Identity(20, 20)).norm(), 0.0);
  // Custom tendons: the index tendon drives the index flexion joints only, so the incidence has one row
  // per tendon and a fingertip contact on the index is reached by the index tendon alone.
  const SchemeHand tendons = ApplyScheme(hand, schemes[7]);
  ASSERT_EQ(tendons.inputs, 6);
  const int tip = hand.LinkIndex("index_link4");
  const Eigen::MatrixXd M = kinematics::ActuatorContactIncidence(
      tendons.hand, kinematics::ActuationSynergyMatrix(tendons.hand), {tip});
  ASSERT_EQ(M.rows(), 6);
  EXPECT_EQ(M.col(0).sum(), 1.0);
  EXPECT_EQ(M(2, 0), 1.0);  // inputs: thumb_opposition, thumb, index, ...
  EXPECT_EQ(kinematics::ActuationMatrix(tendons.hand, {tip}), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_EQ(tendons.hand.actuators[0].closing_sign, 1.0);  // -thumb_j1 projected on the closing motion (thumb_j1 closes with -1)
}

TEST(ActuationSchemesTest, MatrixSchemesAndErrors) {
  const kinematics::HandModel hand = Hand("barrett_like");  // nq = 7
  const std::string ok = WriteTemp("m.json", R"({"schemes": [{"name": "m", "kind": "custom", "input_names": ["a", "b"],
      "matrix": [[1,0],[0.3,0],[0,1],[0,0.3],[0,0],[0,0],[0,0]]}]})");
  const auto s = LoadSchemes(ok, hand);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_EQ(s[0].inputs.size(), 2u);
  EXPECT_EQ(s[0].inputs[1].name, "b");
  EXPECT_EQ(s[0].inputs[1].ratios[3], 0.3);
  EXPECT_EQ(ApplyScheme(hand, s[0]).inputs, 2);

  const std::string p1 = WriteTemp("e1.yaml", "schemes:\n  - {name: x, kind: magic}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p1, hand); }).find("schemes[0].kind: 'magic' is not synergies"), std::string::npos);
  const std::string p2 = WriteTemp("e2.yaml", "schemes:\n  - {name: x, kind: actuators}\n  - {name: x, kind: fully_actuated}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p2, hand); }).find("duplicate scheme name 'x'"), std::string::npos);
  const std::string p3 = WriteTemp("e3.yaml", "schemes:\n  - {name: x, kind: custom, inputs: [{ratios: {nope: 1}}]}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p3, hand); }).find("nope"), std::string::npos);
  const std::string p4 = WriteTemp("e4.yaml", "schemes:\n  - {name: x, kind: synergies, synergies: 1}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p4, hand); }).find("has no synergy basis"), std::string::npos);
  const std::string p5 = WriteTemp("e5.yaml", "schemes:\n  - {name: x, kind: custom, matrix: [[1]]}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p5, hand); }).find("expected nq = 7 rows"), std::string::npos);
  const std::string p6 = WriteTemp("e6.yaml", "schemes:\n  - {name: x, kind: actuators, synergies: 2}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p6, hand); }).find("unknown key 'synergies'"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadSchemes("/nonexistent/s.yaml", hand); }).find("cannot be read"), std::string::npos);
  const kinematics::HandModel anthro = Hand("anthropomorphic20");
  const std::string p7 = WriteTemp("e7.yaml", "schemes:\n  - {name: s, kind: synergies, synergies: [0, 2]}\n");
  EXPECT_NE(ErrorOf([&] { LoadSchemes(p7, anthro); }).find("nz = 0 is outside 1..15"), std::string::npos);
}

TEST(ActuationBenchmarkTest, QuartilesByLinearInterpolation) {
  const Quartiles q = ComputeQuartiles({4, 1, 3, 2, std::nan("")});
  EXPECT_EQ(q.n, 4);
  EXPECT_EQ(q.min, 1);
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
  EXPECT_EQ(q.max, 4);
  EXPECT_TRUE(std::isnan(ComputeQuartiles({}).median));
  EXPECT_EQ(ComputeQuartiles({7}).q1, 7);
}

TEST(ActuationBenchmarkTest, RunsCsvRoundTripAndSummary) {
  RunRecord a;
  a.scheme = "syn1";
  a.object = "box:0.05x0.05x0.05";
  a.seed = 3;
  a.inputs = 1;
  a.status = "success";
  a.grasps = 2;
  a.best_q_u = 0.1 + 0.2;
  a.best_pgr = std::nan("");
  a.samples = 10;
  a.accepted = 3;
  a.force_closure_rate = 0.3;
  a.stop_reason = "sample_budget";
  RunRecord b = a;
  b.object = "sphere";
  b.best_q_u = 1.0;
  const std::string text = RunsCsvHeader() + RunCsvLine(a) + RunCsvLine(b);
  const auto runs = ParseRunsCsv(text, "runs.csv");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].best_q_u, a.best_q_u);
  EXPECT_TRUE(std::isnan(runs[0].best_pgr));
  EXPECT_EQ(runs[1].object, "sphere");
  EXPECT_EQ(RunCsvLine(runs[0]), RunCsvLine(a));
  const auto summary = SummarizeRuns(runs, {"syn1", "other"});
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].runs, 2);
  EXPECT_DOUBLE_EQ(summary[0].best_q_u.median, (a.best_q_u + 1.0) / 2);
  EXPECT_EQ(summary[0].best_pgr.n, 0);
  EXPECT_EQ(summary[1].runs, 0);
  EXPECT_NE(SummaryCsv(summary).find("best_q_u_median"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseRunsCsv("a,b\n", "runs.csv"); }).find("runs.csv: line 1 is not the runs.csv header"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseRunsCsv(RunsCsvHeader() + "x,y\n", "runs.csv"); }).find("line 2: 2 fields"), std::string::npos);
  // numerical_failures round-trips; a runs.csv written before the column existed reads as 0 failures.
  RunRecord c = a;
  c.numerical_failures = 3;
  EXPECT_EQ(ParseRunsCsv(RunsCsvHeader() + RunCsvLine(c), "runs.csv").at(0).numerical_failures, 3u);
  auto drop_last_field = [](const std::string& line) { return line.substr(0, line.rfind(',')) + "\n"; };
  const auto old_runs = ParseRunsCsv(drop_last_field(RunsCsvHeader()) + drop_last_field(RunCsvLine(c)), "runs.csv");
  EXPECT_EQ(old_runs.at(0).numerical_failures, 0u);
  EXPECT_EQ(old_runs.at(0).best_q_u, a.best_q_u);
}

TEST(ActuationBenchmarkTest, OneRunIsDeterministicAndSummarised) {
  const kinematics::HandModel hand = Hand("adaptive_gripper_3f");
  ActuationScheme own;
  own.name = "own";
  own.kind = SchemeKind::kActuators;
  const SchemeHand sh = ApplyScheme(hand, own);
  const objects::ObjectModel box = LoadObjectSpec("box:0.05x0.05x0.05");
  BenchmarkOptions o;
  o.samples = 24;
  o.grasps = 2;
  o.table = false;
  o.threads = 1;
  const RunRecord r1 = RunBenchmark(sh, "own", box, "box", o);
  o.threads = 2;
  const RunRecord r2 = RunBenchmark(sh, "own", box, "box", o);
  EXPECT_EQ(r1.samples, 24u);
  EXPECT_EQ(r1.stop_reason, "sample_budget");
  EXPECT_EQ(r1.inputs, 4);
  EXPECT_EQ(r1.best_q_u, r2.best_q_u);
  EXPECT_EQ(r1.accepted, r2.accepted);
  EXPECT_EQ(r1.best_pgr, r2.best_pgr);
  EXPECT_DOUBLE_EQ(r1.force_closure_rate, static_cast<double>(r1.accepted) / 24.0);
  EXPECT_GE(r1.best_q_f, 0.0);
  EXPECT_LE(r1.force_closure_grasps, r1.grasps);
}

TEST(ActuationBenchmarkTest, AFailingCandidateIsCountedAndReturnedAndTheRunGoesOn) {
  const kinematics::HandModel hand = Hand("adaptive_gripper_3f");
  ActuationScheme own;
  own.name = "own";
  own.kind = SchemeKind::kActuators;
  const SchemeHand sh = ApplyScheme(hand, own);
  const objects::ObjectModel box = LoadObjectSpec("box:0.05x0.05x0.05");
  BenchmarkOptions o;
  o.samples = 24;
  o.grasps = 2;
  o.table = false;
  o.threads = 1;
  o.robustness = false;
  o.before_objective = [](const planner::GraspModel& m) {
    if (m.grasp.contacts.size() % 2 == 1) throw InternalError("injected failure");
  };
  std::vector<planner::CandidateFailure> failures;
  const RunRecord r = RunBenchmark(sh, "own", box, "box", o, &failures);
  EXPECT_EQ(r.samples, 24u);
  ASSERT_GT(r.numerical_failures, 0u);
  ASSERT_EQ(failures.size(), r.numerical_failures);
  for (const auto& f : failures) {
    EXPECT_EQ(f.message, "injected failure");
    ASSERT_TRUE(f.model.has_value());
    EXPECT_EQ(f.model->grasp.contacts.size() % 2, 1u);
  }
}

TEST(ObjectSpecTest, GeneratedObjectsListsAndErrors) {
  EXPECT_TRUE(IsGeneratedObjectSpec("sphere:0.04"));
  EXPECT_TRUE(IsGeneratedObjectSpec("mug"));
  EXPECT_FALSE(IsGeneratedObjectSpec("part.obj"));
  EXPECT_NEAR(LoadObjectSpec("sphere:0.04").torque_radius(), 0.04, 1e-3);
  EXPECT_EQ(ExpandObjectList("box:0.1x0.1x0.1,sphere:0.02"), (std::vector<std::string>{"box:0.1x0.1x0.1", "sphere:0.02"}));
  EXPECT_EQ(ObjectLabel("/a/b/mug_handle.obj"), "mug_handle");
  EXPECT_NE(ErrorOf([] { LoadObjectSpec("box:0.1x0.1", 1.0, "--objects"); }).find("box needs 3 size(s)"), std::string::npos);
  EXPECT_NE(ErrorOf([] { LoadObjectSpec("sphere:-1", 1.0, "--objects"); }).find("'-1' is not a positive size"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { LoadObjectSpec("nothing.obj", 1.0, "--objects"); }).find("neither a mesh file"), std::string::npos);
  const std::string empty_dir = test_support::ScratchDir() + "/no_meshes";
  std::filesystem::create_directories(empty_dir);
  EXPECT_NE(ErrorOf([&] { ExpandObjectList(empty_dir); }).find("holds no mesh file"), std::string::npos);
  const auto bundled = ExpandObjectList(std::string(GRASPQ_DATA_DIR) + "/objects");
  EXPECT_FALSE(bundled.empty());
  EXPECT_TRUE(std::is_sorted(bundled.begin(), bundled.end()));
}

}  // namespace
}  // namespace graspq::experiments
