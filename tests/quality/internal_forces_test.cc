#include "graspq/quality/internal_forces.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <random>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/robustness.h"
#include "graspq/quality/stiffness.h"
#include "robustness_fixtures.h"

namespace graspq::quality {
namespace {

using testing::RandomGrasp;
using testing::RandomGraspSpec;
using testing::RandomMatrix;

int Rank(const Eigen::MatrixXd& m, double rel = 1e-9) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& s = svd.singularValues();
  int r = 0;
  for (int i = 0; i < s.size(); ++i) r += s[i] > rel * s[0] ? 1 : 0;
  return r;
}

struct Pieces {
  Eigen::MatrixXd G, K, JS;
};

Pieces Build(const RobustnessModel& m) {
  Pieces p;
  p.G = ComputeGraspMatrix(m.contacts, m.reference_point, m.torque_scale);
  p.K = ComputeGraspStiffness(ContactStiffnessMatrix(m.contacts, m.contact_stiffness),
                              m.hand_jacobian, m.joint_stiffness);
  p.JS = m.synergies.size() ? Eigen::MatrixXd(m.hand_jacobian *
                                              m.synergies.leftCols(m.ActiveSynergyCount()))
                            : m.hand_jacobian;
  return p;
}

TEST(InternalForces, DimensionAndInvariantsOnRandomGrasps) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 3 + seed % 4;
    spec.nq = 8 + seed % 9;
    spec.nz = static_cast<int>(seed % 7);
    const RobustnessModel m = RandomGrasp(seed, spec);
    const Pieces p = Build(m);
    const InternalForceBasis E = ComputeControllableInternalForces(p.G, p.K, p.JS);
    ASSERT_EQ(E.rank_grasp_matrix, 6);
    // dim E_s = rank([K J S, K Gᵀ]) − 6 when rank G = 6.
    Eigen::MatrixXd both(p.K.rows(), p.JS.cols() + 6);
    both << p.K * p.JS, p.K * p.G.transpose();
    EXPECT_EQ(E.dimension, Rank(both) - 6) << "seed " << seed;
    EXPECT_LE(E.dimension, std::min<int>(3 * spec.nc - 6, spec.nz));
    // G·E = 0, orthonormal basis.
    if (E.dimension > 0) {
      EXPECT_LT((p.G * E.basis).norm(), 1e-10 * p.G.norm());
      EXPECT_LT((E.basis.transpose() * E.basis -
                 Eigen::MatrixXd::Identity(E.dimension, E.dimension))
                    .norm(),
                1e-12);
      // Every basis vector lies in R(K J S) + R(K Gᵀ).
      const Eigen::MatrixXd Pboth = both * both.completeOrthogonalDecomposition().pseudoInverse();
      EXPECT_LT((Pboth * E.basis - E.basis).norm(), 1e-8);
    }
    // Re-parametrising S as S·T (T invertible) leaves E unchanged as a subspace.
    if (spec.nz > 0) {
      std::mt19937 rng(seed + 100);
      Eigen::MatrixXd T = RandomMatrix(rng, spec.nz, spec.nz, 1.0);
      T.diagonal().array() += 3.0;  // well conditioned
      const InternalForceBasis E2 = ComputeControllableInternalForces(p.G, p.K, p.JS * T);
      ASSERT_EQ(E2.dimension, E.dimension);
      EXPECT_LT((Projector(E2.basis) - Projector(E.basis)).norm(), 1e-9);
    }
  }
}

TEST(InternalForces, GrowsWithTheNumberOfSynergies) {
  RandomGraspSpec spec;
  spec.nc = 5;
  spec.nq = 12;
  spec.nz = 0;
  spec.nz_max = 12;
  RobustnessModel m = RandomGrasp(9, spec);
  Eigen::MatrixXd prev;
  for (int nz = 0; nz <= 12; ++nz) {
    m.activated_synergies = nz;
    const InternalForceBasis E = ComputeInternalForces(m);
    EXPECT_EQ(E.dimension, std::min(nz, 9));
    if (prev.cols() > 0) {
      // The previous subspace is contained in the new one.
      EXPECT_LT((Projector(E.basis) * prev - prev).norm(), 1e-9);
    }
    prev = E.basis;
  }
}

TEST(InternalForces, FullyActuatedHandControlsAllInternalForces) {
  RandomGraspSpec spec;
  spec.nc = 4;
  spec.nq = 20;
  const RobustnessModel m = RandomGrasp(3, spec);
  const InternalForceBasis E = ComputeInternalForces(m);
  EXPECT_EQ(E.dimension, 6);
  const Eigen::MatrixXd G = ComputeGraspMatrix(m.contacts, m.reference_point, m.torque_scale);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullV);
  const Eigen::MatrixXd N = svd.matrixV().rightCols(6);
  EXPECT_LT((Projector(E.basis) - Projector(N)).norm(), 1e-9);
  EXPECT_GT(E.smallest_kept_ratio, 1e3);
}

TEST(InternalForces, RankDecisionsAreExposed) {
  // Two identical synergy columns: rank 1, not 2.
  RandomGraspSpec spec;
  spec.nc = 4;
  spec.nq = 10;
  spec.nz = 2;
  RobustnessModel m = RandomGrasp(4, spec);
  m.synergies.col(1) = 2.0 * m.synergies.col(0);
  const InternalForceBasis E = ComputeInternalForces(m);
  EXPECT_EQ(E.dimension, 1);
  ASSERT_EQ(E.singular_values.size(), 2);
  EXPECT_LT(E.singular_values[1], E.threshold);
  EXPECT_LT(E.largest_dropped_ratio, 1e-3);
}

TEST(InternalForces, RejectsBadSizes) {
  EXPECT_THROW(ComputeControllableInternalForces(Eigen::MatrixXd::Zero(5, 9),
                                                 Eigen::MatrixXd::Identity(9, 9),
                                                 Eigen::MatrixXd::Zero(9, 2)),
               InputError);
  EXPECT_THROW(ComputeControllableInternalForces(Eigen::MatrixXd::Zero(6, 9),
                                                 Eigen::MatrixXd::Identity(9, 9),
                                                 Eigen::MatrixXd::Zero(8, 2)),
               InputError);
}

}  // namespace
}  // namespace graspq::quality
