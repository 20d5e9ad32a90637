#include "graspq/quality/stiffness.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"
#include "robustness_fixtures.h"

namespace graspq::quality {
namespace {

using testing::RandomMatrix;
using testing::RandomSpd;

std::vector<Contact> SomeContacts(int nc, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Contact> cs(nc);
  for (auto& c : cs) {
    c.p_WC = Eigen::Vector3d(g(rng), g(rng), g(rng));
    c.n_WC = -c.p_WC.normalized();
  }
  return cs;
}

TEST(Stiffness, ContactFrameModelIsRotatedDiagonal) {
  const auto cs = SomeContacts(3, 1);
  ContactStiffness ks = ContactStiffness::Uniform(200.0, 900.0);
  const Eigen::MatrixXd K = ContactStiffnessMatrix(cs, ks);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d n = cs[i].n_WC.normalized();
    EXPECT_NEAR(n.dot(K.block<3, 3>(3 * i, 3 * i) * n), 900.0, 1e-9);
    const Eigen::Vector3d t = ContactFrame(cs[i]).col(0);
    EXPECT_NEAR(t.dot(K.block<3, 3>(3 * i, 3 * i) * t), 200.0, 1e-9);
  }
  EXPECT_LT((K.block<3, 3>(0, 3)).norm(), 1e-15);
}

TEST(Stiffness, GraspStiffnessIsSeriesConnection) {
  std::mt19937 rng(2);
  const int nc = 3, nq = 7;
  const Eigen::MatrixXd Ks = RandomSpd(rng, 3 * nc, 100.0, 1000.0);
  const Eigen::MatrixXd Kq = RandomSpd(rng, nq, 0.5, 3.0);
  const Eigen::MatrixXd J = RandomMatrix(rng, 3 * nc, nq, 0.05);
  const Eigen::MatrixXd K = ComputeGraspStiffness(Ks, J, Kq);
  const Eigen::MatrixXd expect = (Ks.inverse() + J * Kq.inverse() * J.transpose()).inverse();
  EXPECT_LT((K - expect).norm() / expect.norm(), 1e-12);
  // Rigid joints (huge Kq) leave Ks; a zero Jacobian leaves Ks too.
  const Eigen::MatrixXd K0 = ComputeGraspStiffness(Ks, Eigen::MatrixXd::Zero(3 * nc, nq), Kq);
  EXPECT_LT((K0 - Ks).norm() / Ks.norm(), 1e-12);
}

TEST(Stiffness, WeightedRightInverseIsARightInverse) {
  std::mt19937 rng(3);
  const auto cs = SomeContacts(4, 3);
  const Eigen::MatrixXd G = ComputeGraspMatrix(cs, ContactCentroid(cs));
  const Eigen::MatrixXd K = RandomSpd(rng, 12, 1.0, 10.0);
  const auto R = ComputeWeightedRightInverse(G, K);
  ASSERT_TRUE(R.has_value());
  EXPECT_LT((G * *R - Eigen::MatrixXd::Identity(6, 6)).norm(), 1e-10);
  // K = I gives the pseudo-inverse.
  const auto P = ComputeWeightedRightInverse(G, Eigen::MatrixXd::Identity(12, 12));
  Eigen::MatrixXd pinv = G.transpose() * (G * G.transpose()).inverse();
  EXPECT_LT((*P - pinv).norm(), 1e-10);
  // σ_max of any right inverse ≥ σ_max of the pseudo-inverse = 1/σ_min(G) (used by the PGR bounds).
  EXPECT_GE(MaxSingularValue(*R), MaxSingularValue(pinv) * (1 - 1e-12));
  // Two contacts: rank 5, no right inverse.
  const std::vector<Contact> two(cs.begin(), cs.begin() + 2);
  EXPECT_FALSE(ComputeWeightedRightInverse(ComputeGraspMatrix(two, ContactCentroid(two)),
                                           Eigen::MatrixXd::Identity(6, 6))
                   .has_value());
}

TEST(Stiffness, RejectsBadInput) {
  const auto cs = SomeContacts(2, 4);
  EXPECT_THROW(ContactStiffnessMatrix(cs, ContactStiffness::Uniform(-1.0, 1.0)), InputError);
  EXPECT_THROW(ContactStiffnessMatrix(cs, ContactStiffness::Full(Eigen::MatrixXd::Identity(5, 5))),
               InputError);
  Eigen::MatrixXd notspd = Eigen::MatrixXd::Identity(6, 6);
  notspd(2, 2) = -1.0;
  try {
    ContactStiffnessMatrix(cs, ContactStiffness::Full(notspd));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact_stiffness: is not positive definite"),
              std::string::npos)
        << e.what();
  }
  Eigen::MatrixXd asym = Eigen::MatrixXd::Identity(6, 6);
  asym(0, 1) = 0.5;
  EXPECT_THROW(ValidateSpd(asym, "x"), InputError);
  // J of the wrong shape.
  try {
    ComputeGraspStiffness(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Zero(5, 3),
                          Eigen::MatrixXd::Identity(3, 3));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hand_jacobian"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ComputeGraspStiffness(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Zero(6, 3),
                                     Eigen::MatrixXd::Identity(4, 4)),
               InputError);
}

}  // namespace
}  // namespace graspq::quality
