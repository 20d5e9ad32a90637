#include "graspq/planner/opposition.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "graspq/kinematics/forward_kinematics.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

struct OppositionCase {
  const char* hand;
  std::vector<const char*> side_a, side_b;  // finger base links on either side of the object
};

// The opposition axis found from the fingers' closing motions is the line between the finger bases of the
// two sides of each bundled hand (independently: the base links' positions at the open posture), and the
// open fingertips span about the distance between the bases along it.
TEST(HandOppositionAxis, IsTheLineBetweenOpposingFingerBases) {
  const std::vector<OppositionCase> cases = {
      {"adaptive_gripper_3f", {"finger_a_base"}, {"finger_b_base", "finger_c_base"}},
      {"barrett_like", {"finger_3_knuckle"}, {"finger_1_knuckle", "finger_2_knuckle"}},
      {"parallel_jaw", {"left_jaw"}, {"right_jaw"}},
  };
  for (const OppositionCase& c : cases) {
    SCOPED_TRACE(c.hand);
    const kinematics::HandModel hand = testing::BundledHand(c.hand);
    const Eigen::Vector3d a_H = hand.approach_H.normalized();
    const OppositionAxis axis = HandOppositionAxis(hand, a_H);
    ASSERT_TRUE(axis.valid);
    EXPECT_NEAR(axis.o_H.norm(), 1.0, 1e-12);
    EXPECT_NEAR(axis.o_H.dot(a_H), 0.0, 1e-12);
    const Eigen::VectorXd q = kinematics::ClampToLimits(hand, hand.open_posture);
    const kinematics::LinkPoses X = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q);
    auto mean = [&](const std::vector<const char*>& links) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (const char* l : links) m += X[static_cast<std::size_t>(hand.LinkIndex(l))].translation();
      return Eigen::Vector3d(m / static_cast<double>(links.size()));
    };
    Eigen::Vector3d between = mean(c.side_b) - mean(c.side_a);
    between -= between.dot(a_H) * a_H;
    EXPECT_GT(std::abs(axis.o_H.dot(between.normalized())), 0.99);
    // The fingertip points lie on the pads' inner side: the span is near the bases' distance.
    EXPECT_GT(axis.aperture, 0.8 * between.norm());
    EXPECT_DOUBLE_EQ(axis.aperture, FingertipSpan(hand, X, axis.o_H));
  }
}

TEST(HandOppositionAxis, AnthropomorphicHandOpposesThumbAndFingers) {
  const kinematics::HandModel hand = testing::BundledHand("anthropomorphic20");
  const OppositionAxis axis = HandOppositionAxis(hand, hand.approach_H.normalized());
  ASSERT_TRUE(axis.valid);
  EXPECT_GT(axis.aperture, 0.05);
  EXPECT_LT(axis.aperture, 0.4);
}

TEST(FingertipSpan, NeedsTwoFingertips) {
  const kinematics::HandModel hand = testing::BundledHand("adaptive_gripper_3f");
  const kinematics::LinkPoses X =
      kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), kinematics::ClampToLimits(hand, hand.open_posture));
  // Along the approach axis the open fingertips are level (the three fingers are alike).
  EXPECT_NEAR(FingertipSpan(hand, X, hand.approach_H.normalized()), 0.0, 1e-9);
  kinematics::HandModel one = hand;
  one.fingers.resize(1);
  EXPECT_EQ(FingertipSpan(one, X, Eigen::Vector3d::UnitY()), 0.0);
}

}  // namespace
}  // namespace graspq::planner
