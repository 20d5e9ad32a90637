// Tests of planner/approach.h: the stand-off pose, the tilted back-off fallback and the OMPL path.
#include "graspq/planner/approach.h"

#include <cmath>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/planner.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

using testing::BundledHand;

// The parallel jaw (palm box 6 x 16 x 4 cm behind z_H = 0, jaws up to z_H = 0.051, approach +z_H)
// and a 5 cm cube resting on the table z = 0 at the world origin.
struct JawScene {
  kinematics::HandModel hand = BundledHand("parallel_jaw");
  objects::ObjectModel box = objects::MakeBox(Eigen::Vector3d(0.05, 0.05, 0.05));
  PlanningScene scene = ObjectOnTable(box, 0.0);
  CollisionScene collision{hand, box, scene.X_WO, scene.obstacles};
  Eigen::VectorXd q_open = hand.open_posture;
  Eigen::Vector3d a_H = HandApproachFrame(hand).a_H;

  bool Free(const Eigen::Isometry3d& X_WH) const {
    const auto X = kinematics::ForwardKinematics(hand, X_WH, q_open);
    for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
      if (collision.HasGeometry(l) && collision.Collide(l, X[static_cast<std::size_t>(l)]).any()) return false;
    }
    return true;
  }
};

Eigen::Isometry3d Pose(const Eigen::AngleAxisd& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R.toRotationMatrix();
  X.translation() = p;
  return X;
}

void ExpectValidPath(const JawScene& s, const ApproachResult& r, const Eigen::Isometry3d& goal) {
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_TRUE(r.path.front().isApprox(r.X_WH_start, 1e-9));
  EXPECT_TRUE(r.path.back().isApprox(goal, 1e-9));
  for (const auto& X : r.path) EXPECT_TRUE(s.Free(X));
  EXPECT_GT(r.path_length, 0.0);
}

TEST(Approach, StraightBackOffFromAbove) {
  const JawScene s;
  // Jaws pointing down, 6 cm above the cube's top face.
  const Eigen::Isometry3d goal =
      Pose(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()), Eigen::Vector3d(0, 0, 0.05 + 0.06));
  ASSERT_TRUE(s.Free(goal));
  const ApproachResult r = CheckApproach(s.hand, s.collision, goal, s.q_open, s.a_H, 7);
  EXPECT_EQ(r.status, ApproachStatus::kSuccess) << ApproachStatusName(r.status);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.backoff_tilt_deg, 0.0);
  EXPECT_TRUE(r.backoff_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));  // straight up
  EXPECT_NEAR(r.X_WH_start.translation().z(), 0.11 + 0.10, 1e-12);
  ExpectValidPath(s, r, goal);
  // Same seed, same path.
  const ApproachResult again = CheckApproach(s.hand, s.collision, goal, s.q_open, s.a_H, 7);
  ASSERT_EQ(again.path.size(), r.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) EXPECT_TRUE(again.path[i].isApprox(r.path[i], 0.0));
}

TEST(Approach, BackOffIntoTheTableIsTiltedTowardUp) {
  const JawScene s;
  // Approaching 45° upward from the side (a_W = (cos 45°, 0, sin 45°)), wrist 6 cm above the table: the
  // straight 10 cm back-off puts the wrist 1.1 cm below the table; tilted by 30° (15° below horizontal)
  // the wrist is at 3.4 cm but the palm's lowest corner (4.95 cm below the wrist at 45°) dips under the
  // table; tilted by 60° (15° above horizontal) everything is clear.
  const Eigen::Isometry3d goal =
      Pose(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()), Eigen::Vector3d(-0.15, 0, 0.06));
  ASSERT_TRUE(s.Free(goal));
  const Eigen::Vector3d a_W = goal.linear() * s.a_H;
  ASSERT_TRUE(a_W.isApprox(Eigen::Vector3d(std::sqrt(0.5), 0, std::sqrt(0.5)), 1e-12));
  Eigen::Isometry3d straight = goal;
  straight.translation() -= 0.10 * a_W;
  EXPECT_FALSE(s.Free(straight));

  ApproachOptions no_tilt;
  no_tilt.tilt_backoff = false;
  EXPECT_EQ(CheckApproach(s.hand, s.collision, goal, s.q_open, s.a_H, 3, no_tilt).status,
            ApproachStatus::kStartInCollision);

  const ApproachResult r = CheckApproach(s.hand, s.collision, goal, s.q_open, s.a_H, 3);
  EXPECT_EQ(r.status, ApproachStatus::kSuccess) << ApproachStatusName(r.status);
  EXPECT_EQ(r.backoff_tilt_deg, 60.0);
  // 60° from the 45°-down back-off toward up: 15° above the horizontal, in the x-z plane, away from the cube.
  const double e = 15.0 * M_PI / 180.0;
  EXPECT_TRUE(r.backoff_W.isApprox(Eigen::Vector3d(-std::cos(e), 0, std::sin(e)), 1e-12)) << r.backoff_W.transpose();
  EXPECT_TRUE(r.X_WH_start.translation().isApprox(goal.translation() + 0.10 * r.backoff_W, 1e-12));
  ExpectValidPath(s, r, goal);
}

TEST(Approach, GoalInCollisionAndBadOptions) {
  const JawScene s;
  // Palm inside the cube.
  const Eigen::Isometry3d inside = Pose(Eigen::AngleAxisd(0, Eigen::Vector3d::UnitZ()), Eigen::Vector3d(0, 0, 0.03));
  EXPECT_EQ(CheckApproach(s.hand, s.collision, inside, s.q_open, s.a_H, 1).status, ApproachStatus::kGoalInCollision);
  ApproachOptions o;
  o.up_W = Eigen::Vector3d::Zero();
  try {
    CheckApproach(s.hand, s.collision, inside, s.q_open, s.a_H, 1, o);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("approach.up_W"), std::string::npos) << e.what();
  }
  o = ApproachOptions{};
  o.standoff = 0;
  EXPECT_THROW(CheckApproach(s.hand, s.collision, inside, s.q_open, s.a_H, 1, o), InputError);
  EXPECT_THROW(CheckApproach(s.hand, s.collision, inside, s.q_open, Eigen::Vector3d::Zero(), 1), InputError);
}

}  // namespace
}  // namespace graspq::planner
