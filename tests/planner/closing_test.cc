#include "graspq/planner/closing.h"

#include <set>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/planner.h"
#include "graspq/quality/epsilon.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

using testing::BundledHand;
using testing::MeasurePenetration;

/// Parallel jaw above a 6 × 4 × 8 cm box resting on a table at z = 0, jaws along world y (the 4 cm side).
struct JawOnBox {
  kinematics::HandModel hand = BundledHand("parallel_jaw");
  objects::ObjectModel box = objects::MakeBox({0.06, 0.04, 0.08});
  PlanningScene scene = ObjectOnTable(box, 0.0);
  CollisionScene collision{hand, box, scene.X_WO, scene.obstacles};
  Eigen::Isometry3d TopDown(double y_offset) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // approach −z
    X.translation() = Eigen::Vector3d(0, y_offset, 0.09);  // palm 1 cm above the top face
    return X;
  }
};

TEST(CloseHand, ParallelJawSqueezesABoxWithFourPadCornersPerJaw) {
  JawOnBox f;
  const ClosingResult r = CloseHand(f.hand, f.box, f.collision, f.TopDown(0.0), Eigen::VectorXd::Zero(1));
  EXPECT_EQ(r.status, ClosingStatus::kClosed);
  // Opening 0.09 − 2q closes on the 4 cm side: q ≈ 0.025 m.
  EXPECT_NEAR(r.q[0], 0.025, 2e-4);
  ASSERT_EQ(r.contacts.size(), 8u);
  std::map<int, int> per_link;
  const Eigen::Isometry3d X_OW = f.scene.X_WO.inverse();
  for (const HandContact& c : r.contacts) {
    ++per_link[c.link];
    EXPECT_LT(std::abs(f.box.SignedDistance(X_OW * c.p_W)), 1e-9);  // on the surface
    EXPECT_NEAR(std::abs(c.n_W.y()), 1.0, 1e-12);                   // a ±y face
    EXPECT_LT(c.n_W.y() * c.p_W.y(), 0.0);                          // inward normal
    EXPECT_LE(c.gap, ClosingOptions{}.contact_tolerance);
  }
  EXPECT_EQ(per_link.size(), 2u);
  for (const auto& [link, n] : per_link) EXPECT_EQ(n, 4) << f.hand.links[link].name;
  // The four points of a jaw span its pad overlap: 2 cm (pad width) × 4.1 cm (box top to jaw tip).
  Eigen::AlignedBox3d span;
  for (const HandContact& c : r.contacts) {
    if (c.link == r.contacts.front().link) span.extend(c.p_W);
  }
  EXPECT_NEAR(span.sizes().x(), 0.02, 1e-3);
  EXPECT_NEAR(span.sizes().z(), 0.041, 2e-3);
  const auto pen = MeasurePenetration(f.hand, f.box, f.collision, r.X_WH, r.q, 0.0);
  EXPECT_LT(pen.object, 1e-4);
  EXPECT_LT(pen.table, 1e-9);
}

TEST(CloseHand, WristComplianceCentresRigidJawsOnAnOffCentreObject) {
  JawOnBox f;
  ClosingOptions rigid;
  rigid.wrist_compliance = false;
  const ClosingResult stuck = CloseHand(f.hand, f.box, f.collision, f.TopDown(0.006), Eigen::VectorXd::Zero(1), rigid);
  std::set<int> stuck_links;
  for (const auto& c : stuck.contacts) stuck_links.insert(c.link);
  EXPECT_EQ(stuck_links.size(), 1u);  // the mimic jaws stop when the first one touches
  EXPECT_EQ(stuck.X_WH.matrix(), f.TopDown(0.006).matrix());

  const ClosingResult centred = CloseHand(f.hand, f.box, f.collision, f.TopDown(0.006), Eigen::VectorXd::Zero(1));
  std::set<int> links;
  for (const auto& c : centred.contacts) links.insert(c.link);
  EXPECT_EQ(links.size(), 2u);
  EXPECT_GE(centred.anchor_link, 0);
  EXPECT_NEAR(centred.X_WH.translation().y(), 0.0, 3e-4);  // the wrist slid onto the box's centre line
  EXPECT_NEAR(centred.X_WH.translation().z(), 0.09, 1e-12);
  EXPECT_NEAR(centred.q[0], 0.025, 3e-4);
}

TEST(CloseHand, RejectsAPreShapeThatPenetratesTheObjectOrTheTable) {
  JawOnBox f;
  Eigen::Isometry3d low = f.TopDown(0.0);
  low.translation().z() = 0.07;  // palm inside the box
  EXPECT_EQ(CloseHand(f.hand, f.box, f.collision, low, Eigen::VectorXd::Zero(1)).status,
            ClosingStatus::kPreshapeHitsObject);
  Eigen::Isometry3d beside = f.TopDown(0.0);
  beside.translation() = Eigen::Vector3d(0.2, 0, 0.03);  // jaws reach below the table top
  EXPECT_EQ(CloseHand(f.hand, f.box, f.collision, beside, Eigen::VectorXd::Zero(1)).status,
            ClosingStatus::kPreshapeHitsObstacle);
  EXPECT_THROW(CloseHand(f.hand, f.box, f.collision, f.TopDown(0), Eigen::VectorXd::Zero(2)), InputError);
  ClosingOptions bad;
  bad.step = 0;
  EXPECT_THROW(bad.Validate(), InputError);
}

TEST(CloseHand, AdaptiveThreeFingerGripperWrapsASphereWithoutPenetrating) {
  const testing::GripperOverSphere f;
  const auto& [hand, sphere, scene, collision] = f;
  const ClosingResult r = CloseHand(hand, sphere, collision, f.TopDown(), hand.open_posture);
  testing::ExpectThreeFingerWrapWithoutPenetration(f, r);
  // Every contact lies on the surface with an inward, nearly radial normal.
  const Eigen::Vector3d center = scene.X_WO.translation();
  for (const auto& c : r.contacts) {
    EXPECT_NEAR((c.p_W - center).norm(), 0.04, 2e-4);
    EXPECT_GT(c.n_W.dot((center - c.p_W).normalized()), 0.99);
  }
}

}  // namespace
}  // namespace graspq::planner
