// The clearance placement (planner/clearance.h) and the clearance sampler of PlanningContext: every proposal
// it emits has the open hand clear of the object and the table (checked with FCL collision tests, not the
// distances the placement used), the first touch of an analytic case, the exact half-space clearance against
// the probe points, determinism.
#include "graspq/planner/clearance.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/planner.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

using testing::BundledHand;

/// True if any link of the hand at link poses X_W intersects the object or an obstacle (FCL collide).
bool HandCollides(const CollisionScene& scene, const kinematics::LinkPoses& X_W) {
  for (int l = 0; l < scene.link_count(); ++l) {
    if (scene.HasGeometry(l) && scene.Collide(l, X_W[static_cast<std::size_t>(l)]).any()) return true;
  }
  return false;
}

TEST(HandClearance, EveryProposalOfTheClearanceSamplerIsClearOfTheObjectAndTheTable) {
  struct Case {
    const char* hand;
    objects::ObjectModel object;
  };
  const Case cases[] = {{"adaptive_gripper_3f", objects::MakeCylinder(0.03, 0.1)},
                        {"barrett_like", objects::MakeMug()},
                        {"anthropomorphic20", objects::MakeBox({0.06, 0.04, 0.08})}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.hand);
    const auto hand = BundledHand(c.hand);
    const PlanningScene scene = ObjectOnTable(c.object, 0.0);
    PlannerOptions o;
    ASSERT_EQ(o.placement, PlacementMode::kClearance);  // the default
    const PlanningContext ctx(hand, c.object, scene, o);
    int placed = 0;
    for (std::uint64_t i = 0; i < 48; ++i) {
      const GraspSample s = ctx.Sample(i);
      if (s.placement_failed) continue;
      ASSERT_TRUE(s.clear) << "candidate " << i;
      ++placed;
      const auto X = kinematics::ForwardKinematics(hand, s.X_WH, ctx.preshape().JointValues(s.activation));
      EXPECT_FALSE(HandCollides(ctx.collision(), X)) << "candidate " << i;
      // Near the object: within the largest margin (+ the advancement tolerance) of its first touch.
      EXPECT_LE(ctx.clearance().ObjectDistance(X), o.placement_options.margin_max + o.placement_options.tolerance + 1e-9)
          << "candidate " << i;
      EXPECT_GE(ctx.clearance().HalfspaceClearance(X, 0), o.placement_options.obstacle_clearance - 1e-9);
      // Same seed, same proposal.
      const GraspSample again = ctx.Sample(i);
      EXPECT_EQ(again.X_WH.matrix(), s.X_WH.matrix());
      EXPECT_EQ(again.activation, s.activation);
    }
    EXPECT_GE(placed, 40) << "most draws of a graspable object can be placed";
  }
}

TEST(HandClearance, FirstTouchOfAHandComingDownOnAWideBoxTop) {
  // A 40 x 40 x 10 cm box (no table), the gripper centred above it pointing down: the first touch is where
  // the hand's lowest point (largest extent along a = −z) reaches the top face z = 0.05, head-on.
  const auto hand = BundledHand("adaptive_gripper_3f");
  const auto box = objects::MakeBox({0.4, 0.4, 0.1});
  const CollisionScene scene(hand, box, Eigen::Isometry3d::Identity(), {});
  const HandClearance clearance(hand, box, scene);
  const ApproachFrame frame = HandApproachFrame(hand, nullptr, &scene);
  const Eigen::Vector3d a_W = -Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = Eigen::Quaterniond::FromTwoVectors(frame.a_H, a_W).toRotationMatrix();
  X_WH.translation() = Eigen::Vector3d(0, 0, 0.05) - X_WH.linear() * frame.p_HP;  // palm centre on the top face
  const auto X_H = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), hand.open_posture);
  const Eigen::Vector2d extent = clearance.AxialExtent(X_H, frame.a_H);
  PlacementOptions po;
  const double margin = 0.004;
  // The palm centre on the top face: the fingers are inside the box, the hand backs off by bisection.
  const Placement p = clearance.Place(X_WH, X_H, a_W, margin, 0.2, po);
  ASSERT_EQ(p.status, PlacementStatus::kPlaced);
  EXPECT_TRUE(p.converged);
  EXPECT_GT(p.iterations, 0);
  // Offsets are back-offs along −a from X_WH: the lowest point is at z = 0.05 − (extent_max − a·p_HP) + t.
  const double analytic = extent[1] - frame.a_H.dot(frame.p_HP);
  EXPECT_NEAR(p.touch_offset, analytic, po.tolerance + 1e-9);
  EXPECT_NEAR(p.offset, p.touch_offset + margin, 1e-12);
  const auto X = kinematics::ForwardKinematics(hand, p.X_WH, hand.open_posture);
  EXPECT_NEAR(clearance.ObjectDistance(X), margin, po.tolerance + 1e-6);
  EXPECT_FALSE(HandCollides(scene, X));
  // 1 mm further in than the touch, the hand intersects the box (head-on: the touch is tight).
  Eigen::Isometry3d X_in = X_WH;
  X_in.translation() -= (p.touch_offset - 0.001) * a_W;
  EXPECT_TRUE(HandCollides(scene, kinematics::ForwardKinematics(hand, X_in, hand.open_posture)));
  // From 10 cm above, the free hand comes in by conservative advancement to the same touch, head-on.
  Eigen::Isometry3d X_high = X_WH;
  X_high.translation() -= 0.1 * a_W;
  const Placement high = clearance.Place(X_high, X_H, a_W, margin, 0.2, po);
  ASSERT_EQ(high.status, PlacementStatus::kPlaced);
  EXPECT_NEAR(high.touch_offset, analytic - 0.1, po.tolerance + 1e-9);
  EXPECT_LE(high.iterations, 16);  // a few steps: the distance is (nearly) the gap
  // A line that passes beside the box misses it.
  Eigen::Isometry3d X_side = X_WH;
  X_side.translation() += Eigen::Vector3d(0.6, 0, 0);
  EXPECT_EQ(clearance.Place(X_side, X_H, a_W, margin, 0.2, po).status, PlacementStatus::kMissed);
}

TEST(HandClearance, HalfspaceClearanceIsTheExactLowestPointOfTheLinkShapes) {
  // Against the probe points on every collision surface (an independent sampling of the same geometry):
  // the exact lowest point is at or below every probe, and within the probe spacing of the lowest probe.
  for (const char* name : {"adaptive_gripper_3f", "barrett_like", "anthropomorphic20", "parallel_jaw"}) {
    SCOPED_TRACE(name);
    const auto hand = BundledHand(name);
    const auto sphere = objects::MakeSphere(0.04);
    const CollisionScene scene(hand, sphere, Eigen::Isometry3d::Identity(), {Obstacle::Table(-0.3)});
    const HandClearance clearance(hand, sphere, scene);
    for (int k = 0; k < 6; ++k) {
      Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
      X_WH.linear() = Eigen::AngleAxisd(0.7 * k, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
      const auto X = kinematics::ForwardKinematics(hand, X_WH, hand.open_posture);
      double lowest_probe = 1e9;
      for (int l = 0; l < scene.link_count(); ++l) {
        for (const auto& p_L : scene.Probes(l)) lowest_probe = std::min(lowest_probe, (X[static_cast<std::size_t>(l)] * p_L).z());
      }
      const double h = clearance.HalfspaceClearance(X, 0) - 0.3;  // height of the lowest point above z = 0
      EXPECT_LE(h, lowest_probe + 1e-9);
      EXPECT_GE(h, lowest_probe - 0.004);
    }
  }
}

TEST(HandClearance, AHandThatCannotClearTheTableIsRefusedNotPlacedInIt) {
  // The gripper approaching a cylinder's side from below the table top: backing off lowers it into the table.
  const auto hand = BundledHand("adaptive_gripper_3f");
  const auto cylinder = objects::MakeCylinder(0.03, 0.1);
  const PlanningScene scene = ObjectOnTable(cylinder, 0.0);
  const CollisionScene collision(hand, cylinder, scene.X_WO, scene.obstacles);
  const HandClearance clearance(hand, cylinder, collision);
  const ApproachFrame frame = HandApproachFrame(hand, nullptr, &collision);
  const Eigen::Vector3d a_W = Eigen::Vector3d(1, 0, 1).normalized();  // up and in, from below the table
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = Eigen::Quaterniond::FromTwoVectors(frame.a_H, a_W).toRotationMatrix();
  X_WH.translation() = Eigen::Vector3d(-0.03, 0, 0.005) - X_WH.linear() * frame.p_HP;
  const auto X_H = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), hand.open_posture);
  EXPECT_EQ(clearance.Place(X_WH, X_H, a_W, 0.002, 0.02, PlacementOptions{}).status, PlacementStatus::kObstacle);
}

TEST(HandClearance, RejectsInvalidOptionsWithTheFieldNamed) {
  PlacementOptions o;
  o.margin_min = 0.02;
  o.margin_max = 0.01;
  try {
    o.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("placement.margin_max"), std::string::npos) << e.what();
  }
  o = PlacementOptions{};
  o.attempts = 0;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(ParsePlacementMode("sideways"), InputError);
  EXPECT_EQ(ParsePlacementMode("retreat"), PlacementMode::kRetreat);
  EXPECT_STREQ(PlacementModeName(PlacementMode::kClearance), "clearance");
}

}  // namespace
}  // namespace graspq::planner
