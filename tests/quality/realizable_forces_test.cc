#include "graspq/quality/realizable_forces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

// A planar two-link finger in the x-y plane (joints about z at the origin and at (l1, 0, 0)), nq =
// 2, with a contact on each link; the Jacobian of a point p on link k: column i = z × (p − o_i) for
// i ≤ k.
Eigen::MatrixXd PlanarJacobian(const Eigen::Vector3d& p, int link, double l1) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 2);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  J.col(0) = z.cross(p);
  if (link == 1) J.col(1) = z.cross(p - Eigen::Vector3d(l1, 0, 0));
  return J;
}

TEST(RealizableForces, SingleContactScalesUntilTheFirstJointLimit) {
  // Contact at (0.03, 0) on link 0 pushing along +y: τ0 = 0.03 per newton.
  Contact c;
  c.p_WC = Eigen::Vector3d(0.03, 0, 0);
  c.n_WC = Eigen::Vector3d::UnitY();
  c.finger = "index";
  const Eigen::VectorXd limits = Eigen::Vector2d(0.6, 0.1);
  const RealizableForces r =
      ComputeRealizableForces({c}, {PlanarJacobian(c.p_WC, 0, 0.05)}, limits);
  EXPECT_NEAR(r.max_normal_force[0], 0.6 / 0.03, 1e-12);
  EXPECT_EQ(r.limiting_joint[0], 0);
}

TEST(RealizableForces, ContactsOfOneFingerAreScaledTogether) {
  const double l1 = 0.05;
  Contact prox, dist, thumb;
  prox.p_WC = Eigen::Vector3d(0.02, 0, 0);
  prox.n_WC = Eigen::Vector3d::UnitY();
  prox.finger = "index";
  dist.p_WC = Eigen::Vector3d(0.08, 0, 0);
  dist.n_WC = Eigen::Vector3d::UnitY();
  dist.finger = "index";
  thumb.p_WC = Eigen::Vector3d(0.05, 0.04, 0);
  thumb.n_WC = -Eigen::Vector3d::UnitY();  // unlabelled: its own group
  const std::vector<Contact> contacts{prox, dist, thumb};
  const std::vector<Eigen::MatrixXd> J{PlanarJacobian(prox.p_WC, 0, l1),
                                       PlanarJacobian(dist.p_WC, 1, l1),
                                       Eigen::MatrixXd::Zero(3, 2)};
  const Eigen::VectorXd limits = Eigen::Vector2d(1.0, 0.6);
  const RealizableForces r = ComputeRealizableForces(contacts, J, limits);
  // Unit normal forces on both index contacts: τ0 = 0.02 + 0.08 = 0.10, τ1 = 0.03; s = min(1/0.1,
  // 0.6/0.03).
  EXPECT_NEAR(r.max_normal_force[0], 10.0, 1e-12);
  EXPECT_NEAR(r.max_normal_force[1], 10.0, 1e-12);
  EXPECT_EQ(r.limiting_joint[0], 0);
  EXPECT_EQ(r.finger_of_contact[0], r.finger_of_contact[1]);
  // The palm-like contact (zero Jacobian) is not limited by any joint.
  EXPECT_TRUE(std::isinf(r.max_normal_force[2]));
  EXPECT_EQ(r.limiting_joint[2], -1);
  std::vector<Contact> copy = contacts;
  try {
    ApplyRealizableForces(r, &copy);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 2"), std::string::npos) << e.what();
  }
  copy.pop_back();
  RealizableForces two = r;
  two.max_normal_force.conservativeResize(2);
  ApplyRealizableForces(two, &copy);
  EXPECT_NEAR(copy[1].max_force, 10.0, 1e-12);

  // The exact per-finger set: the scaled normal forces lie on its boundary, 1% more is outside.
  const std::vector<FingerForceSet> sets = ComputeFingerForceSets(contacts, J, limits);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].finger, "index");
  EXPECT_EQ(sets[0].contacts, (std::vector<int>{0, 1}));
  Eigen::VectorXd f(6);
  f << 10.0 * prox.n_WC, 10.0 * dist.n_WC;
  EXPECT_TRUE(sets[0].Contains(f, 1e-12));
  EXPECT_FALSE(sets[0].Contains(1.01 * f));
  // Pushing only with the proximal contact the finger can do more.
  Eigen::VectorXd only_prox(6);
  only_prox << 40.0 * prox.n_WC, Eigen::Vector3d::Zero();
  EXPECT_TRUE(sets[0].Contains(only_prox, 1e-12));
}

TEST(RealizableForces, BadInputNamesTheField) {
  Contact c;
  c.p_WC = Eigen::Vector3d(0.03, 0, 0);
  const Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 2);
  auto expect = [](auto&& f, const char* frag) {
    try {
      f();
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
    }
  };
  expect([&] { ComputeRealizableForces({c}, {J}, Eigen::Vector2d(1.0, -1.0)); },
         "joint_torque_limits[1]");
  expect(
      [&] { ComputeRealizableForces({c}, {Eigen::MatrixXd::Zero(3, 3)}, Eigen::Vector2d(1, 1)); },
      "contact 0: jacobian must be 3 x 2");
  expect(
      [&] {
        ComputeRealizableForces({c, c}, {J}, Eigen::Vector2d(1, 1));
      },
      "1 Jacobians for 2 contacts");
  Eigen::MatrixXd bad = J;
  bad(0, 0) = std::numeric_limits<double>::infinity();
  expect([&] { ComputeRealizableForces({c}, {bad}, Eigen::Vector2d(1, 1)); }, "non-finite");
  // +inf is an unlimited joint, not an error.
  EXPECT_NO_THROW(ComputeRealizableForces(
      {c}, {J}, Eigen::Vector2d(1.0, std::numeric_limits<double>::infinity())));
}

}  // namespace
}  // namespace graspq::quality
