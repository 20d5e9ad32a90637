// The closing's least-distance solver (planner/src/least_distance.h) against brute force: the projection
// of r onto {d : A d ≥ b} is the nearest of the projections onto the affine hulls of the polyhedron's
// faces (every subset of constraints taken as equalities) that satisfy all constraints.
#include "least_distance.h"

#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace graspq::planner::internal {
namespace {

/// Brute force over all 2^m active sets; returns false if no candidate is feasible.
bool BruteForceProjection(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& r,
                          Eigen::VectorXd* best) {
  const int m = static_cast<int>(A.rows());
  double best_dist = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> rows;
    for (int i = 0; i < m; ++i) {
      if (mask & (1 << i)) rows.push_back(i);
    }
    Eigen::VectorXd d = r;
    if (!rows.empty()) {
      Eigen::MatrixXd As(static_cast<Eigen::Index>(rows.size()), A.cols());
      Eigen::VectorXd bs(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t k = 0; k < rows.size(); ++k) {
        As.row(static_cast<Eigen::Index>(k)) = A.row(rows[k]);
        bs[static_cast<Eigen::Index>(k)] = b[rows[k]];
      }
      // Projection onto {d : As d = bs}: d = r + Asᵀ μ, As Asᵀ μ = bs − As r (least squares if singular).
      const Eigen::VectorXd mu = (As * As.transpose()).completeOrthogonalDecomposition().solve(bs - As * r);
      d = r + As.transpose() * mu;
      if ((As * d - bs).norm() > 1e-9) continue;  // the face's hull is empty
    }
    if (((A * d - b).array() < -1e-9).any()) continue;
    const double dist = (d - r).norm();
    if (dist < best_dist) {
      best_dist = dist;
      *best = d;
    }
  }
  return std::isfinite(best_dist);
}

TEST(LeastDistance, SeededRandomProjectionsMatchBruteForce) {
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0, 1);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 4, m = 1 + (trial / 4) % 6;
    Eigen::MatrixXd A(m, n);
    Eigen::VectorXd b(m), r(n);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = N(rng);
      b[i] = N(rng);
    }
    for (int j = 0; j < n; ++j) r[j] = 2 * N(rng);
    if (trial % 5 == 0) A.row(0) *= 1e-3, b[0] *= 1e-3;  // badly scaled rows (metres vs steps)
    if (trial % 3 == 0 && m >= 2) A.row(1) = -A.row(0), b[1] = -b[0];  // an equality as two rows
    Eigen::VectorXd ref;
    const bool ref_feasible = BruteForceProjection(A, b, r, &ref);
    const LeastDistanceResult got = ProjectOntoPolyhedron(A, b, r);
    ASSERT_EQ(got.feasible, ref_feasible) << "trial " << trial;
    if (!ref_feasible) {
      ++infeasible;
      continue;
    }
    ++feasible;
    EXPECT_TRUE(got.converged);
    EXPECT_LT((got.x - ref).norm(), 1e-7 * (1 + ref.norm())) << "trial " << trial;
    EXPECT_GE((A * got.x - b).minCoeff(), -1e-9) << "trial " << trial;
    // KKT: d − r = Aᵀλ, λ ≥ 0, λ_i (A d − b)_i = 0.
    ASSERT_EQ(got.multipliers.size(), m);
    EXPECT_GE(got.multipliers.minCoeff(), 0.0);
    EXPECT_LT((got.x - r - A.transpose() * got.multipliers).norm(), 1e-7 * (1 + r.norm())) << "trial " << trial;
    const Eigen::VectorXd slack = A * got.x - b;
    for (int i = 0; i < m; ++i) {
      EXPECT_TRUE(slack[i] < 1e-7 * (1 + r.norm()) || got.multipliers[i] < 1e-7 * (1 + got.multipliers.norm()))
          << "trial " << trial << " row " << i << ": slack " << slack[i] << ", multiplier " << got.multipliers[i];
    }
  }
  EXPECT_GT(feasible, 150);
  EXPECT_GT(infeasible, 5);  // the family does exercise the infeasibility test
}

TEST(LeastDistance, HandWorkedCases) {
  // r already feasible: unchanged.
  Eigen::MatrixXd A(1, 2);
  A << 1, 1;
  LeastDistanceResult y = ProjectOntoPolyhedron(A, Eigen::VectorXd::Constant(1, 0.0), Eigen::Vector2d(1, 0));
  ASSERT_TRUE(y.feasible);
  EXPECT_LT((y.x - Eigen::Vector2d(1, 0)).norm(), 1e-12);
  // The pull (1, 0.5) against the constraint −d1 + d2 ≥ 0: projected onto the line d1 = d2.
  A << -1, 1;
  y = ProjectOntoPolyhedron(A, Eigen::VectorXd::Constant(1, 0.0), Eigen::Vector2d(1, 0.5));
  ASSERT_TRUE(y.feasible);
  EXPECT_LT((y.x - Eigen::Vector2d(0.75, 0.75)).norm(), 1e-12);
  // Two opposed constraints d1 ≥ 1 and −d1 ≥ 0: infeasible.
  Eigen::MatrixXd B(2, 1);
  B << 1, -1;
  EXPECT_FALSE(ProjectOntoPolyhedron(B, Eigen::Vector2d(1, 0), Eigen::VectorXd::Zero(1)).feasible);
  // A zero row with b > 0 is unsatisfiable; with b ≤ 0 it is void.
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(1, 2);
  EXPECT_FALSE(ProjectOntoPolyhedron(Z, Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector2d(1, 1)).feasible);
  EXPECT_TRUE(ProjectOntoPolyhedron(Z, Eigen::VectorXd::Constant(1, -1.0), Eigen::Vector2d(1, 1)).feasible);
}

TEST(LeastDistance, NnlsMatchesTheUnconstrainedSolutionWhenItIsNonNegative) {
  Eigen::MatrixXd E(3, 2);
  E << 1, 0, 0, 2, 1, 1;
  const Eigen::Vector2d x_true(0.5, 1.5);
  bool converged = false;
  const Eigen::VectorXd x = NonNegativeLeastSquares(E, E * x_true, &converged);
  EXPECT_TRUE(converged);
  EXPECT_LT((x - x_true).norm(), 1e-12);
  // With a negative unconstrained optimum the component is clamped at 0 and the other re-fitted.
  const Eigen::VectorXd y = NonNegativeLeastSquares(E, E * Eigen::Vector2d(-1, 1), &converged);
  EXPECT_TRUE(converged);
  EXPECT_EQ(y[0], 0.0);
  EXPECT_NEAR(y[1], (E.col(1).dot(E * Eigen::Vector2d(-1, 1))) / E.col(1).squaredNorm(), 1e-12);
}

}  // namespace
}  // namespace graspq::planner::internal
