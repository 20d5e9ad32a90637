#include "graspq/quality/contact.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

TEST(ContactFrame, IsRightHandedOrthonormalWithNormalLast) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int k = 0; k < 200; ++k) {
    Contact c;
    c.n_WC = Eigen::Vector3d(g(rng), g(rng), g(rng));
    const Eigen::Matrix3d R = ContactFrame(c);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.col(2) - c.n_WC.normalized()).norm(), 1e-12);
  }
}

TEST(ContactFrame, DefaultTangentMatchesGoldenRule) {
  // n = (0.27506, 0.92626, -0.25766): smallest |n_k| is z, so t1 = unit(n × e_z).
  const Eigen::Vector3d n(0.27506180885486198, 0.92625605365877639, -0.25766397569307364);
  const Eigen::Vector3d t1 = DefaultTangent(n);
  EXPECT_NEAR(t1.x(), 0.95862440328420917, 1e-12);
  EXPECT_NEAR(t1.y(), -0.28467394230591964, 1e-12);
  EXPECT_NEAR(t1.z(), 0.0, 1e-12);
}

TEST(ContactFrame, GivenTangentIsOrthogonalised) {
  Contact c;
  c.n_WC = Eigen::Vector3d::UnitZ();
  c.t1_WC = Eigen::Vector3d(1.0, 0.0, 0.5);
  const Eigen::Matrix3d R = ContactFrame(c);
  EXPECT_LT((R.col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((R.col(1) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(ContactValidate, NamesIndexAndField) {
  Contact c;
  c.friction = -0.1;
  try {
    c.Validate(3);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos) << e.what();
  }
  Contact z;
  z.n_WC.setZero();
  EXPECT_THROW(z.Validate(0), InputError);
  Contact nan;
  nan.p_WC.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nan.Validate(0), InputError);
  Contact par;
  par.t1_WC = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(par.Validate(0), InputError);
  EXPECT_THROW(ValidateContacts({}), InputError);
}

}  // namespace
}  // namespace graspq::quality
