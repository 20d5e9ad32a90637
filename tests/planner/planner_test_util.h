#pragma once
// Shared helpers of the planner tests: bundled hands, independent geometric checks of a grasp.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/collision.h"
#include "graspq/planner/planner.h"

namespace graspq::planner::testing {

inline kinematics::HandModel BundledHand(const std::string& name) {
  return kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/" + name + "/" + name + ".urdf");
}

/// Independent penetration check: the deepest point of the hand's probe points (sampled on every link's
/// collision surface) inside the object, using the object's own signed distance (not FCL), and the
/// deepest below the table plane z = table_height. Both ≥ 0 [m].
struct Penetration {
  double object = 0;
  double table = 0;
};
inline Penetration MeasurePenetration(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                      const CollisionScene& scene, const Eigen::Isometry3d& X_WH,
                                      const Eigen::VectorXd& q, double table_height) {
  Penetration p;
  const auto X = kinematics::ForwardKinematics(hand, X_WH, q);
  const Eigen::Isometry3d X_OW = scene.X_WO().inverse();
  for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
    for (const Eigen::Vector3d& p_L : scene.Probes(l)) {
      const Eigen::Vector3d p_W = X[static_cast<std::size_t>(l)] * p_L;
      p.object = std::max(p.object, -object.SignedDistance(X_OW * p_W));
      p.table = std::max(p.table, table_height - p_W.z());
    }
  }
  return p;
}

/// The bundled adaptive 3-finger gripper pointing down at an 8 cm sphere on a table (z = 0), palm 16 cm up.
struct GripperOverSphere {
  kinematics::HandModel hand = BundledHand("adaptive_gripper_3f");
  objects::ObjectModel sphere = objects::MakeSphere(0.04);
  PlanningScene scene = ObjectOnTable(sphere, 0.0);
  CollisionScene collision{hand, sphere, scene.X_WO, scene.obstacles};
  /// The wrist pose, offset by dy along world y.
  Eigen::Isometry3d TopDown(double dy = 0.0) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0, dy, 0.16);
    return X;
  }
};

/// A closing of GripperOverSphere: closed, touching with all three fingers, and within 0.1 mm of the
/// sphere's surface and not below the table (MeasurePenetration).
inline void ExpectThreeFingerWrapWithoutPenetration(const GripperOverSphere& f, const ClosingResult& r) {
  EXPECT_EQ(r.status, ClosingStatus::kClosed);
  std::set<int> fingers;
  for (const auto& c : r.contacts) fingers.insert(c.finger);
  EXPECT_EQ(fingers.size(), 3u);
  const auto pen = MeasurePenetration(f.hand, f.sphere, f.collision, r.X_WH, r.q, 0.0);
  EXPECT_LT(pen.object, 1e-4);
  EXPECT_LT(pen.table, 1e-9);
}

}  // namespace graspq::planner::testing
