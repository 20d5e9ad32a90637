#include "graspq/quality/socp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

// Checks the dual certificate of a result: ζ in the dual cones, c + Aᵀζ ≈ 0, and ζᵀb ≈ cᵀx.
void ExpectCertificate(const SocpProblem& p, const SocpResult& r, double tol) {
  int off = 0;
  for (int d : p.cone_dims) {
    const double z0 = r.dual[off];
    const double zn = d > 1 ? r.dual.segment(off + 1, d - 1).norm() : 0.0;
    EXPECT_GE(z0, zn - 1e-12);
    off += d;
  }
  const Eigen::VectorXd res = p.c + p.A.transpose() * r.dual;
  EXPECT_LT(res.cwiseAbs().maxCoeff(), tol);
  EXPECT_NEAR(r.dual_value, r.value, tol);
  EXPECT_GT(SocpMinSlack(p, r.x), 0.0);
}

TEST(Socp, MaximiseLinearOverBall) {
  // max x0 + 2 x1 s.t. ‖x‖ ≤ 1: optimum √5 at x = (1, 2)/√5.
  SocpProblem p;
  p.c = Eigen::Vector2d(1.0, 2.0);
  p.A = Eigen::MatrixXd::Zero(3, 2);
  p.A.bottomRows(2).setIdentity();
  p.b = Eigen::Vector3d(1.0, 0.0, 0.0);
  p.cone_dims = {3};
  const SocpResult r = SolveSocp(p, Eigen::Vector2d::Zero());
  ASSERT_EQ(r.status, SocpStatus::kOptimal);
  EXPECT_NEAR(r.value, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(r.x[0], 1.0 / std::sqrt(5.0), 1e-6);
  ExpectCertificate(p, r, 1e-8);
}

TEST(Socp, LinearProgramWithKnownVertex) {
  // max x + y s.t. x ≤ 2, y ≤ 3, x + 2y ≤ 6, x ≥ 0, y ≥ 0: optimum at (2, 2) → 4.
  SocpProblem p;
  p.c = Eigen::Vector2d(1.0, 1.0);
  p.A.resize(5, 2);
  p.A << -1, 0, 0, -1, -1, -2, 1, 0, 0, 1;
  p.b.resize(5);
  p.b << 2, 3, 6, 0, 0;
  p.cone_dims = {1, 1, 1, 1, 1};
  const SocpResult r = SolveSocp(p, Eigen::Vector2d(0.5, 0.5));
  ASSERT_EQ(r.status, SocpStatus::kOptimal);
  EXPECT_NEAR(r.value, 4.0, 1e-9);
  EXPECT_NEAR(r.x[0], 2.0, 1e-6);
  EXPECT_NEAR(r.x[1], 2.0, 1e-6);
  ExpectCertificate(p, r, 1e-8);
}

TEST(Socp, MaxMinOfConcaveMarginsMatchesAnalyticSolution) {
  // max t s.t. t ≤ 1 − ‖x − a‖, t ≤ 1 − ‖x + a‖ (two balls of radius 1 at ±a): t* = 1 − ‖a‖ at x = 0.
  const Eigen::Vector3d a(0.3, -0.2, 0.1);
  SocpProblem p;
  p.c = Eigen::Vector4d(0, 0, 0, 1);
  p.A = Eigen::MatrixXd::Zero(8, 4);
  p.b = Eigen::VectorXd::Zero(8);
  for (int k = 0; k < 2; ++k) {
    const int r0 = 4 * k;
    p.A(r0, 3) = -1.0;
    p.b[r0] = 1.0;
    p.A.block(r0 + 1, 0, 3, 3).setIdentity();
    p.b.segment<3>(r0 + 1) = (k == 0 ? -a : a);
  }
  p.cone_dims = {4, 4};
  const SocpResult r = SolveSocp(p, Eigen::Vector4d(0.5, 0.5, 0.5, -5.0));
  ASSERT_EQ(r.status, SocpStatus::kOptimal);
  EXPECT_NEAR(r.value, 1.0 - a.norm(), 1e-9);
  EXPECT_LT(r.x.head<3>().norm(), 1e-6);
  ExpectCertificate(p, r, 1e-8);
}

TEST(Socp, RandomFeasibleProblemsHaveTightCertificates) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 5;
    SocpProblem p;
    p.c.resize(n);
    for (int i = 0; i < n; ++i) p.c[i] = g(rng);
    // A ball keeps it bounded; a few random cones around a known interior point x = 0.
    std::vector<int> dims = {1 + n};
    const int extra = 3 + trial % 4;
    for (int k = 0; k < extra; ++k) dims.push_back(1 + (k % 3));
    int rows = 0;
    for (int d : dims) rows += d;
    p.A = Eigen::MatrixXd::Zero(rows, n);
    p.b = Eigen::VectorXd::Zero(rows);
    p.b[0] = 2.0;
    p.A.block(1, 0, n, n).setIdentity();
    int off = 1 + n;
    for (std::size_t k = 1; k < dims.size(); ++k) {
      const int d = dims[k];
      for (int i = 0; i < d; ++i)
        for (int j = 0; j < n; ++j) p.A(off + i, j) = g(rng);
      p.b[off] = 1.0 + std::abs(g(rng));
      for (int i = 1; i < d; ++i) p.b[off + i] = 0.2 * g(rng);
      off += d;
    }
    p.cone_dims = dims;
    ASSERT_GT(SocpMinSlack(p, Eigen::VectorXd::Zero(n)), 0.0);
    const SocpResult r = SolveSocp(p, Eigen::VectorXd::Zero(n));
    ASSERT_EQ(r.status, SocpStatus::kOptimal) << "trial " << trial;
    ExpectCertificate(p, r, 1e-7);
  }
}

TEST(Socp, RejectsInfeasibleStartAndBadSizes) {
  SocpProblem p;
  p.c = Eigen::VectorXd::Ones(1);
  p.A = Eigen::MatrixXd::Ones(1, 1);
  p.b = Eigen::VectorXd::Zero(1);
  p.cone_dims = {1};
  EXPECT_THROW(SolveSocp(p, -Eigen::VectorXd::Ones(1)), InputError);
  p.cone_dims = {2};
  EXPECT_THROW(SolveSocp(p, Eigen::VectorXd::Ones(1)), InputError);
  SocpOptions o;
  o.tau_growth = 1.0;
  p.cone_dims = {1};
  EXPECT_THROW(SolveSocp(p, Eigen::VectorXd::Ones(1), o), InputError);
}

TEST(Socp, IterationBudgetIsReported) {
  SocpProblem p;
  p.c = Eigen::Vector2d(1.0, 2.0);
  p.A = Eigen::MatrixXd::Zero(3, 2);
  p.A.bottomRows(2).setIdentity();
  p.b = Eigen::Vector3d(1.0, 0.0, 0.0);
  p.cone_dims = {3};
  SocpOptions o;
  o.max_newton_steps = 2;
  const SocpResult r = SolveSocp(p, Eigen::Vector2d::Zero(), o);
  EXPECT_EQ(r.status, SocpStatus::kIterationLimit);
  EXPECT_GT(SocpMinSlack(p, r.x), 0.0);
}

TEST(Socp, ABadlyScaledProblemEndsInAStalledLineSearchAndItsCertificateStillHolds) {
  // Found by a seeded search over badly scaled random problems (seed 2610 of 20000; about 1 in 400
  // stalls): max c·x over x ∈ [−B, B] and one 3-D cone whose rows are ~1e4–1e6 times larger than
  // the optimum. At the last centring the rounding of F = −τ c·x + ψ hides every decrease while
  // λ² ∈ [1e-5, 1e-4): the line search stalls, the point is taken as centred and the status says
  // so (kStalled, not kOptimal). If the solver learns to avoid this stall, find another case.
  SocpProblem p;
  const double B = 1992.2350147235545;
  p.c = Eigen::VectorXd::Constant(1, 0.85955202967715061);
  p.A = Eigen::MatrixXd(5, 1);
  p.A << -1.0, 1.0, 57834.593018260552, 46098.036464893717, 58268.631712084403;
  p.b = Eigen::VectorXd(5);
  p.b << B, B, 922978.8477368569, 67706.237564574447, -47702.848154528605;
  p.cone_dims = {1, 1, 3};
  const SocpResult r = SolveSocp(p, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(r.status, SocpStatus::kStalled) << SocpStatusName(r.status);
  EXPECT_GE(r.stalled_line_searches, 1);
  // The exact optimum, independently: c > 0 and the box is slack, so x* is the larger root of
  // (a x + b0)² = (v1 x + w1)² + (v2 x + w2)² (the cone's boundary), in long double.
  const long double a = p.A(2, 0), b0 = p.b[2], v1 = p.A(3, 0), w1 = p.b[3], v2 = p.A(4, 0),
                    w2 = p.b[4];
  const long double qa = a * a - v1 * v1 - v2 * v2, qb = 2 * (a * b0 - v1 * w1 - v2 * w2),
                    qc = b0 * b0 - w1 * w1 - w2 * w2;
  const long double disc = std::sqrt(qb * qb - 4 * qa * qc);
  const double x_star = static_cast<double>(std::max((-qb + disc) / (2 * qa), (-qb - disc) / (2 * qa)));
  ASSERT_LT(std::abs(x_star), B);
  const double optimum = p.c[0] * x_star;
  // The stalled point is feasible and near-optimal, and the certificate still bounds the optimum:
  // for feasible x, c·x ≤ ζᵀb + ‖c + Aᵀζ‖∞·‖x‖₁ with ‖x‖₁ ≤ B.
  EXPECT_GT(SocpMinSlack(p, r.x), 0.0);
  EXPECT_LE(r.value, optimum + 1e-12 * std::abs(optimum));
  EXPECT_NEAR(r.value, optimum, 1e-9 * std::abs(optimum));
  EXPECT_GE(r.dual_value + r.dual_residual * B, optimum - 1e-12 * std::abs(optimum));
  ExpectCertificate(p, r, 1e-9 * std::abs(optimum));
}

}  // namespace
}  // namespace graspq::quality
