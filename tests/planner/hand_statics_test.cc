// Tests of planner/hand_statics.h: joint stops, synergy effort limits, and the statics built from a
// hand's actuators, its stops and its synergies.
#include "graspq/planner/hand_statics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/kinematics/hand_model.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Eigen::MatrixXd> NoContacts() { return {}; }

Eigen::Index ColumnRank(const Eigen::MatrixXd& M) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  Eigen::Index r = 0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) r += svd.singularValues()[i] > 1e-10 * svd.singularValues()[0];
  return r;
}

TEST(HandStatics, JointsAtStopsFindsBothLimits) {
  const kinematics::HandModel hand = testing::BundledHand("adaptive_gripper_3f");
  const Eigen::VectorXd lower = kinematics::LowerLimits(hand), upper = kinematics::UpperLimits(hand);
  Eigen::VectorXd q = 0.5 * (lower + upper);
  q[2] = upper[2];
  q[4] = lower[4] + 1e-9;
  const std::vector<JointStop> stops = JointsAtStops(hand, q);
  ASSERT_EQ(stops.size(), 2u);
  EXPECT_EQ(stops[0].joint, 2);
  EXPECT_EQ(stops[0].side, 1);
  EXPECT_EQ(stops[1].joint, 4);
  EXPECT_EQ(stops[1].side, -1);
  EXPECT_THROW(JointsAtStops(hand, Eigen::VectorXd::Zero(3)), InputError);
}

TEST(HandStatics, SynergyEffortLimitsAreTheFirstJointToSaturate) {
  Eigen::MatrixXd S(3, 2);
  S << 0.5, 0.0,
       -0.25, 1.0,
       0.0, 0.0;
  const Eigen::VectorXd limits(Eigen::Vector3d(1.0, 2.0, 0.1));
  const Eigen::VectorXd e = SynergyEffortLimits(S, limits);
  EXPECT_DOUBLE_EQ(e[0], 2.0);  // min(1/0.5, 2/0.25)
  EXPECT_DOUBLE_EQ(e[1], 2.0);  // 2/1
  EXPECT_TRUE(std::isinf(SynergyEffortLimits(Eigen::MatrixXd::Zero(3, 1), Eigen::Vector3d(kInf, 1, 1))[0]));
  EXPECT_THROW(SynergyEffortLimits(S, Eigen::VectorXd::Ones(2)), InputError);
}

TEST(HandStatics, StopsOfAnAdaptiveFingerAreOneSidedAndKeepFullRank) {
  const kinematics::HandModel hand = testing::BundledHand("adaptive_gripper_3f");
  const int nq = hand.nq();
  HandStaticsOptions o;
  for (int k = 0; k < nq; ++k) o.stops.push_back({k, k == 3 ? -1 : 1});  // every joint at a stop
  const HandStaticsModel m = BuildHandStatics(hand, NoContacts(), kinematics::EffortLimits(hand),
                                              Eigen::VectorXd(), o);
  EXPECT_EQ(m.transmission, "actuators");
  EXPECT_EQ(m.stops_used + m.stops_dropped, nq);
  // Per adaptive finger of 3 joints: the tendon and 2 stops span its joints; the third stop and the
  // scissor's (driven alone) are in that span.
  EXPECT_EQ(m.stops_used, 6);
  const quality::HandStatics& s = m.statics;
  Eigen::MatrixXd M(nq, s.transmission.cols() + s.structure.cols());
  M << s.transmission, s.structure;
  EXPECT_EQ(ColumnRank(M), M.cols());
  ASSERT_EQ(s.structure_lower.size(), s.structure.cols());
  int one_sided = 0;
  for (Eigen::Index b = 0; b < s.structure.cols(); ++b) {
    const bool upper_stop = s.structure_upper[b] == 0.0 && std::isinf(s.structure_lower[b]);
    const bool lower_stop = s.structure_lower[b] == 0.0 && std::isinf(s.structure_upper[b]);
    one_sided += upper_stop || lower_stop ? 1 : 0;
  }
  EXPECT_EQ(one_sided, 6);
  o.stops = {{nq, 1}};
  EXPECT_THROW(BuildHandStatics(hand, NoContacts(), kinematics::EffortLimits(hand), Eigen::VectorXd(), o), InputError);
}

TEST(HandStatics, SynergiesReplaceTheActuators) {
  const kinematics::HandModel hand = testing::BundledHand("anthropomorphic20");
  const int nq = hand.nq();
  const Eigen::VectorXd limits = kinematics::EffortLimits(hand);
  HandStaticsOptions o;
  o.synergies = hand.synergies.front().S.leftCols(3);
  const HandStaticsModel m = BuildHandStatics(hand, NoContacts(), limits, Eigen::VectorXd(), o);
  EXPECT_EQ(m.transmission, "synergies");
  ASSERT_EQ(m.effort_source.size(), 3u);
  EXPECT_EQ(m.effort_source[0], "joint_limits");
  EXPECT_TRUE(m.statics.transmission.isApprox(o.synergies));
  EXPECT_TRUE(m.statics.effort_upper.isApprox(SynergyEffortLimits(o.synergies, limits)));
  EXPECT_EQ(m.statics.structure.cols(), 0);
  // S = I: every joint its own input, limited by its own joint limit (the fully actuated hand).
  o.synergies = Eigen::MatrixXd::Identity(nq, nq);
  o.stops = {{0, 1}};
  const HandStaticsModel full = BuildHandStatics(hand, NoContacts(), limits, Eigen::VectorXd(), o);
  EXPECT_TRUE(full.statics.effort_upper.isApprox(limits));
  EXPECT_EQ(full.stops_dropped, 1);  // a stop adds nothing to a fully actuated hand
  o.synergies = Eigen::MatrixXd::Zero(nq + 1, 2);
  EXPECT_THROW(BuildHandStatics(hand, NoContacts(), limits, Eigen::VectorXd(), o), InputError);
}

}  // namespace
}  // namespace graspq::planner
