#include "graspq/quality/grasp_matrix.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

TEST(GraspMatrix, MapsForcesToWrenchAboutReferencePoint) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  std::vector<Contact> contacts(4);
  for (auto& c : contacts) c.p_WC = Eigen::Vector3d(g(rng), g(rng), g(rng));
  const Eigen::Vector3d ref(0.1, -0.2, 0.3);
  const double rho = 0.7;
  const Eigen::MatrixXd G = ComputeGraspMatrix(contacts, ref, rho);
  ASSERT_EQ(G.rows(), 6);
  ASSERT_EQ(G.cols(), 12);
  Eigen::VectorXd f(12);
  for (int i = 0; i < 12; ++i) f[i] = g(rng);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    force += f.segment<3>(3 * i);
    torque += (contacts[i].p_WC - ref).cross(f.segment<3>(3 * i));
  }
  const Eigen::VectorXd w = G * f;
  EXPECT_LT((w.head<3>() - force).norm(), 1e-12);
  EXPECT_LT((w.tail<3>() - torque / rho).norm(), 1e-12);
}

TEST(GraspMatrix, CentroidAndRadius) {
  std::vector<Contact> contacts(2);
  contacts[0].p_WC = Eigen::Vector3d(1, 0, 0);
  contacts[1].p_WC = Eigen::Vector3d(-1, 2, 0);
  EXPECT_LT((ContactCentroid(contacts) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_NEAR(MaxContactDistance(contacts, Eigen::Vector3d(0, 1, 0)), std::sqrt(2.0), 1e-15);
  EXPECT_THROW(ComputeGraspMatrix(contacts, Eigen::Vector3d::Zero(), 0.0), InputError);
}

}  // namespace
}  // namespace graspq::quality
