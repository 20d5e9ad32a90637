// PCR / PGR tests. The exact PCR is checked against an independent solve of the same max-min problem
// with NLopt's SLSQP on a smooth epigraph formulation (NLopt is linked into this test only), against
// analytic optima, against its own dual certificate, and through invariances.
#include "graspq/quality/robustness.h"

#include <gtest/gtest.h>
#include <nlopt.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/stiffness.h"
#include "robustness_fixtures.h"

namespace graspq::quality {
namespace {

using testing::RandomGrasp;
using testing::RandomGraspSpec;

// ---- Independent reference ---------------------------------------------------------------------
struct Reference {
  Eigen::MatrixXd E;   // world basis
  Eigen::VectorXd f0;  // −G_K^R w
  double sigma = 0.0;  // σ_max(G_K^R)
  std::vector<Contact> contacts;
  double fmin = 0.0;
};

Reference BuildReference(const RobustnessModel& m) {
  Reference r;
  r.contacts = m.contacts;
  r.fmin = m.min_force;
  const Eigen::MatrixXd G = ComputeGraspMatrix(m.contacts, m.reference_point, m.torque_scale);
  const Eigen::MatrixXd K = ComputeGraspStiffness(
      ContactStiffnessMatrix(m.contacts, m.contact_stiffness), m.hand_jacobian, m.joint_stiffness);
  const Eigen::MatrixXd R = *ComputeWeightedRightInverse(G, K);
  Vector6d w = m.external_wrench;
  w.tail<3>() /= m.torque_scale;
  r.f0 = -R * w;
  r.sigma = MaxSingularValue(R);
  r.E = ComputeInternalForces(m).basis;
  return r;
}

// Margins recomputed from world forces, independently of the library's code.
std::vector<double> WorldMargins(const std::vector<Contact>& cs, double fmin,
                                 const Eigen::VectorXd& f) {
  std::vector<double> d;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Eigen::Vector3d fi = f.segment<3>(3 * i);
    const Eigen::Vector3d n = cs[i].n_WC.normalized();
    const double fn = n.dot(fi);
    const double ft = (fi - fn * n).norm();
    const double mu = cs[i].friction;
    d.push_back(fn - fmin);
    d.push_back((mu * fn - ft) / std::sqrt(1 + mu * mu));
    d.push_back(cs[i].max_force - fi.norm());
  }
  return d;
}

double MinOf(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

struct NloptData {
  const Reference* ref;
};

// Constraints ≤ 0 for x = (y, t): per contact 5: t − d_c; ‖f_t‖² − (μ f_n − s t)²; s t − μ f_n;
// ‖f‖² − (f_max − t)²; t − f_max.
void NloptConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                      void* data) {
  const Reference& ref = *static_cast<NloptData*>(data)->ref;
  const int d = static_cast<int>(n) - 1;
  const Eigen::Map<const Eigen::VectorXd> y(x, d);
  const double t = x[d];
  const Eigen::VectorXd f = ref.f0 + ref.E * y;
  const int nc = static_cast<int>(ref.contacts.size());
  if (grad) std::fill(grad, grad + m * n, 0.0);
  for (int i = 0; i < nc; ++i) {
    const Eigen::Vector3d fi = f.segment<3>(3 * i);
    const Eigen::MatrixXd Ei = ref.E.middleRows(3 * i, 3);
    const Eigen::Vector3d nn = ref.contacts[i].n_WC.normalized();
    const double mu = ref.contacts[i].friction;
    const double s = std::sqrt(1 + mu * mu);
    const double fmax = ref.contacts[i].max_force;
    const double fn = nn.dot(fi);
    const Eigen::Vector3d ftv = fi - fn * nn;
    const int k = 5 * i;
    result[k + 0] = t - (fn - ref.fmin);
    const double a = mu * fn - s * t;
    result[k + 1] = ftv.squaredNorm() - a * a;
    result[k + 2] = -a;
    const double b = fmax - t;
    result[k + 3] = fi.squaredNorm() - b * b;
    result[k + 4] = t - fmax;
    if (grad) {
      auto row = [&](int kk) { return Eigen::Map<Eigen::RowVectorXd>(grad + kk * n, n); };
      const Eigen::RowVectorXd dfn = nn.transpose() * Ei;
      row(k + 0).head(d) = -dfn;
      row(k + 0)[d] = 1.0;
      const Eigen::Matrix3d Pt = Eigen::Matrix3d::Identity() - nn * nn.transpose();
      row(k + 1).head(d) = 2.0 * ftv.transpose() * Pt * Ei - 2.0 * a * mu * dfn;
      row(k + 1)[d] = 2.0 * a * s;
      row(k + 2).head(d) = -mu * dfn;
      row(k + 2)[d] = s;
      row(k + 3).head(d) = 2.0 * fi.transpose() * Ei;
      row(k + 3)[d] = 2.0 * b;
      row(k + 4)[d] = 1.0;
    }
  }
}

double NloptObjective(unsigned n, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    grad[n - 1] = 1.0;
  }
  return x[n - 1];
}

// max t by SLSQP (no xtol_rel: NLopt 2.7.1's SLSQP stops early with it), from `start` (y) with
// t = min margin − 1. Returns the true min margin at the returned point.
double SlsqpMinMargin(const Reference& ref, const Eigen::VectorXd& start, Eigen::VectorXd* y_out) {
  const int d = static_cast<int>(ref.E.cols());
  const unsigned n = d + 1;
  std::vector<double> x(n, 0.0);
  for (int i = 0; i < d; ++i) x[i] = start[i];
  x[d] = MinOf(WorldMargins(ref.contacts, ref.fmin, ref.f0 + ref.E * start)) - 1.0;
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  NloptData data{&ref};
  const unsigned m = 5 * static_cast<unsigned>(ref.contacts.size());
  std::vector<double> tol(m, 1e-12);
  nlopt_add_inequality_mconstraint(opt, m, NloptConstraints, &data, tol.data());
  nlopt_set_max_objective(opt, NloptObjective, nullptr);
  nlopt_set_ftol_rel(opt, 1e-15);
  nlopt_set_maxeval(opt, 3000);
  double val = 0.0;
  nlopt_optimize(opt, x.data(), &val);
  nlopt_destroy(opt);
  *y_out = Eigen::Map<Eigen::VectorXd>(x.data(), d);
  return MinOf(WorldMargins(ref.contacts, ref.fmin, ref.f0 + ref.E * *y_out));
}

// The independent reference: SLSQP restarted from its own result until it stops improving, from
// several fixed starting points (never from the library's solution); the best point wins.
double NloptMinMargin(const Reference& ref, Eigen::VectorXd* y_out) {
  const int d = static_cast<int>(ref.E.cols());
  std::vector<Eigen::VectorXd> starts = {Eigen::VectorXd::Zero(d), Eigen::VectorXd::Constant(d, 5.0),
                                         Eigen::VectorXd::Constant(d, -5.0)};
  double best = -1e300;
  for (const Eigen::VectorXd& s0 : starts) {
    Eigen::VectorXd y = s0;
    double t = -1e300;
    for (int k = 0; k < 30; ++k) {
      Eigen::VectorXd y2;
      const double t2 = SlsqpMinMargin(ref, y, &y2);
      if (!(t2 > t + 1e-13)) break;
      t = t2;
      y = y2;
    }
    if (t > best) {
      best = t;
      *y_out = y;
    }
  }
  return best;
}

// ---- PCR -----------------------------------------------------------------------------------------
// KKT check with the margins' own gradients (independent of the solver): weights w ≥ 0, Σw = 1,
// w_k (d_k − t*) = 0 and Σ w_k ∇_y d_k(y*) = 0 prove that y* maximises min_k d_k (the d_k are concave:
// min_k d_k(y) ≤ Σ w_k d_k(y) ≤ Σ w_k (d_k(y*) + ∇d_kᵀ(y − y*)) = t*). Returns false if an active
// margin is not differentiable at y* (f_t = 0 or f = 0), where the check does not apply.
bool CheckKkt(const RobustnessModel& m, const Reference& ref, const PcrResult& r) {
  const int d = static_cast<int>(ref.E.cols());
  Eigen::VectorXd stat = Eigen::VectorXd::Zero(d);
  double wsum = 0.0, comp = 0.0, gmax = 0.0;
  for (const Margin& mg : r.margins) {
    const int i = mg.contact;
    const Eigen::MatrixXd Ei = ref.E.middleRows(3 * i, 3);
    const Eigen::Vector3d f = r.force_world.segment<3>(3 * i);
    const Eigen::Vector3d n = m.contacts[i].n_WC.normalized();
    const double mu = m.contacts[i].friction;
    Eigen::RowVectorXd g;
    if (mg.kind == MarginKind::kNormalForce) {
      g = n.transpose() * Ei;
    } else if (mg.kind == MarginKind::kFriction) {
      const Eigen::Vector3d ft = f - n.dot(f) * n;
      if (ft.norm() < 1e-7 && mg.weight > 1e-9) return false;
      g = (mu * n.transpose() * Ei - ft.normalized().transpose() * Ei) / std::sqrt(1 + mu * mu);
    } else {
      if (f.norm() < 1e-7 && mg.weight > 1e-9) return false;
      g = -f.normalized().transpose() * Ei;
    }
    EXPECT_GE(mg.weight, -1e-12);
    stat += mg.weight * g.transpose();
    wsum += mg.weight;
    comp += mg.weight * (mg.value - r.min_margin);
    gmax = std::max(gmax, g.norm());
  }
  EXPECT_NEAR(wsum, 1.0, 1e-6);
  EXPECT_LT(comp, 1e-7);
  EXPECT_LT(stat.norm(), 1e-6 * gmax);
  return true;
}

TEST(Pcr, ExactAgreesWithIndependentSolverOnRandomGrasps) {
  int compared = 0, kkt = 0, slsqp_stalls = 0;
  for (unsigned seed = 1; seed <= 150; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 3 + seed % 4;
    spec.nq = 6 + seed % 11;
    spec.nz = seed % 3 == 0 ? -1 : static_cast<int>(1 + seed % 6);
    spec.wrench = seed % 2 == 0;
    spec.full_stiffness = seed % 5 == 0;
    const RobustnessModel m = RandomGrasp(seed, spec);
    const PcrResult r = ComputePcr(m);
    ASSERT_TRUE(r.status == PcrStatus::kOptimal || r.status == PcrStatus::kNoFeasibleForce)
        << "seed " << seed << " " << PcrStatusName(r.status) << " gap " << r.gap << " dual "
        << r.dual_residual << " socp " << SocpStatusName(r.solver_status);
    const Reference ref = BuildReference(m);
    ASSERT_EQ(ref.E.cols(), r.internal_force_dimension) << "seed " << seed;
    // Primal check: the reported force is f0 + (a vector of E) and its margins give t*.
    const Eigen::VectorXd internal = r.force_world - ref.f0;
    EXPECT_LT((r.internal_force_world - internal).norm(), 1e-9 * (1 + internal.norm()));
    EXPECT_LT((internal - ref.E * (ref.E.transpose() * internal)).norm(), 1e-9 * (1 + internal.norm()))
        << "seed " << seed;
    const double tmin = MinOf(WorldMargins(m.contacts, m.min_force, r.force_world));
    EXPECT_NEAR(tmin, r.min_margin, 1e-9 * 30);
    EXPECT_NEAR(r.sigma_max_right_inverse, ref.sigma, 1e-9 * ref.sigma);
    if (ref.E.cols() == 0) continue;
    // The solver's dual certificate: bound within 1e-5 N of the primal value, residual small (the
    // barrier's Hessian is ill-conditioned at the last τ: the certificate is good to ~1e-6).
    // Status optimal / no_feasible_force promises a certified gap ≤ optimality_tolerance · F (F = the
    // force scale).
    const bool tight = std::abs(r.dual_bound - r.min_margin) < 1e-8 && r.dual_residual < 1e-10;
    double F = std::max(m.min_force, ref.f0.cwiseAbs().maxCoeff());
    for (const Contact& c : m.contacts) F = std::max(F, c.max_force);
    EXPECT_LE(r.gap, PcrOptions().optimality_tolerance * F) << "seed " << seed;
    EXPECT_LE(r.dual_residual, PcrOptions().optimality_tolerance) << "seed " << seed;
    const bool kkt_ok = CheckKkt(m, ref, r);
    if (kkt_ok) ++kkt;
    // Independent solver.
    Eigen::VectorXd y;
    const double t_ref = NloptMinMargin(ref, &y);
    // Ours is optimal: the independent point is never better (beyond rounding), and the certified
    // upper bound really bounds it.
    EXPECT_LE(t_ref, r.min_margin + 1e-8) << "seed " << seed;
    EXPECT_GE(r.dual_bound, t_ref - 1e-12 * std::max(1.0, std::abs(t_ref))) << "seed " << seed;
    EXPECT_NEAR(r.gap, r.dual_bound - r.min_margin, 1e-12 * std::max(1.0, std::abs(r.dual_bound)));
    EXPECT_EQ(r.primal_residual, 0.0) << "seed " << seed;
    const double scale = std::max(1.0, std::abs(r.min_margin));
    if (std::abs(t_ref - r.min_margin) > 1e-6 * scale) {
      // SLSQP occasionally stalls short of the optimum (by ~1e-6 relative); then ours must be the
      // better point and carry a KKT proof.
      EXPECT_TRUE((kkt_ok || tight) && r.min_margin > t_ref) << "seed " << seed;
      EXPECT_NEAR(t_ref, r.min_margin, 1e-4 * scale) << "seed " << seed;
      ++slsqp_stalls;
      continue;
    }
    if (r.status == PcrStatus::kOptimal) {
      EXPECT_NEAR(t_ref / ref.sigma, r.value, 1e-6 * r.value) << "seed " << seed;
      ++compared;
    } else {
      EXPECT_EQ(r.value, 0.0);
    }
  }
  EXPECT_GE(compared, 50);
  EXPECT_GE(kkt, 100);
  EXPECT_LE(slsqp_stalls, 5);
}

// Three contacts at 120° on a circle squeezing towards the centre: the optimum is the symmetric
// squeeze s with t* = max_s min(s − f_min, μ s/√(1+μ²), f_max − s).
std::vector<Contact> Tripod(double mu, double fmax) {
  std::vector<Contact> cs(3);
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * M_PI * i / 3.0;
    cs[i].p_WC = 0.05 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    cs[i].n_WC = -cs[i].p_WC.normalized();
    cs[i].friction = mu;
    cs[i].max_force = fmax;
  }
  return cs;
}

RobustnessModel TripodModel(double mu, double fmax, double fmin) {
  RobustnessModel m;
  m.contacts = Tripod(mu, fmax);
  m.reference_point.setZero();
  m.torque_scale = 0.05;
  std::mt19937 rng(3);
  m.hand_jacobian = testing::RandomMatrix(rng, 9, 12, 0.03);
  m.min_force = fmin;
  return m;
}

TEST(Pcr, TripodMatchesAnalyticOptimum) {
  const double mu = 0.5, fmax = 10.0, fmin = 1.0;
  const RobustnessModel m = TripodModel(mu, fmax, fmin);
  const PcrResult r = ComputePcr(m);
  ASSERT_EQ(r.status, PcrStatus::kOptimal);
  const double c = mu / std::sqrt(1 + mu * mu);
  const double t = c * fmax / (1 + c);  // friction margin = max-force margin
  EXPECT_NEAR(r.min_margin, t, 1e-8);
  EXPECT_EQ(r.internal_force_dimension, 3);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d f = r.force_world.segment<3>(3 * i);
    EXPECT_NEAR(f.dot(m.contacts[i].n_WC), fmax - t, 1e-6);
  }
  // Active: friction and max-force margins of all three contacts.
  EXPECT_EQ(r.active.size(), 6u);
  for (const Margin& a : r.active) EXPECT_NE(a.kind, MarginKind::kNormalForce);
  EXPECT_NEAR(r.value, t / r.sigma_max_right_inverse, 1e-9 * r.value);
}

TEST(Pcr, StatusesForInfeasibleRankDeficientAndUnbounded) {
  // f_min > f_max: no force can meet both margins.
  {
    const PcrResult r = ComputePcr(TripodModel(0.5, 1.0, 3.0));
    EXPECT_EQ(r.status, PcrStatus::kNoFeasibleForce);
    EXPECT_EQ(r.value, 0.0);
    EXPECT_NEAR(r.min_margin, -1.0, 1e-7);  // (f_max − f_min)/2
  }
  // No actuation (nz = 0) and no wrench: f = 0, so d_c = −f_min.
  {
    RobustnessModel m = TripodModel(0.5, 10.0, 1.0);
    m.synergies = Eigen::MatrixXd::Identity(12, 3);
    m.activated_synergies = 0;
    const PcrResult r = ComputePcr(m);
    EXPECT_EQ(r.status, PcrStatus::kNoFeasibleForce);
    EXPECT_EQ(r.internal_force_dimension, 0);
    EXPECT_NEAR(r.min_margin, -1.0, 1e-12);
  }
  // Two contacts: rank(G) = 5.
  {
    RobustnessModel m = TripodModel(0.5, 10.0, 1.0);
    m.contacts.pop_back();
    m.hand_jacobian = m.hand_jacobian.topRows(6).eval();
    const PcrResult r = ComputePcr(m);
    EXPECT_EQ(r.status, PcrStatus::kRankDeficient);
    EXPECT_EQ(r.rank_grasp_matrix, 5);
  }
  // Without d_max the squeeze can grow forever.
  {
    RobustnessModel m = TripodModel(0.5, 10.0, 1.0);
    m.limit_force_magnitude = false;
    const PcrResult r = ComputePcr(m);
    EXPECT_EQ(r.status, PcrStatus::kUnbounded);
    EXPECT_TRUE(std::isinf(r.value));
  }
}

// The unbounded PCR's direction is checked independently: its homogeneous margins (no f₀, f_min = 0)
// are all positive, so every margin grows without bound along it.
TEST(Pcr, UnboundedDirectionRaisesEveryMargin) {
  RobustnessModel m = TripodModel(0.5, 10.0, 1.0);
  m.limit_force_magnitude = false;
  const PcrResult r = ComputePcr(m);
  ASSERT_EQ(r.status, PcrStatus::kUnbounded);
  const std::vector<double> d = WorldMargins(m.contacts, 0.0, r.internal_force_world);
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    EXPECT_GT(d[3 * i], 0.0);      // normal force
    EXPECT_GT(d[3 * i + 1], 0.0);  // friction (d[3i+2] is the max-force margin, not used here)
  }
}

// max over s of a concave function g on ℝ by ternary search on a bracket grown until g falls
// below g(0) at both ends (the maximum then lies inside it).
template <typename Fn>
double MaximiseConcave1d(const Fn& g, double* s_best) {
  double lo = -1.0, hi = 1.0;
  const double g0 = g(0.0);
  while (g(lo) >= g0 && lo > -1e12) lo *= 2.0;
  while (g(hi) >= g0 && hi < 1e12) hi *= 2.0;
  for (int k = 0; k < 400; ++k) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    if (g(a) < g(b)) lo = a; else hi = b;
  }
  *s_best = 0.5 * (lo + hi);
  return g(*s_best);
}

// Without d_max, one internal-force direction (dim E = 1): the PCR is unbounded iff the homogeneous
// margins along +e or −e are all positive, otherwise it is the maximum of a concave function of one
// variable, found by brute-force ternary search. The recession test must prove the bounded cases
// bounded (no cap) and agree with the search; the certified bound must bound it.
TEST(Pcr, WithoutMaxForceAgreesWithOneDimensionalSearch) {
  int bounded = 0, unbounded = 0, optimal = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 3 + seed % 3;
    spec.nq = 6 + seed % 5;
    spec.nz = 1;
    spec.wrench = seed % 2 == 0;
    spec.min_force = seed % 3 == 0 ? 1.0 : 0.0;
    RobustnessModel m = RandomGrasp(seed, spec);
    m.limit_force_magnitude = false;
    const Reference ref = BuildReference(m);
    if (ref.E.cols() != 1) continue;
    const Eigen::VectorXd e = ref.E.col(0);
    // Normal-force and friction margins only (entries 3i, 3i+1 of WorldMargins).
    auto margins = [&](const Eigen::VectorXd& f, double fmin) {
      const std::vector<double> all = WorldMargins(m.contacts, fmin, f);
      double t = 1e300;
      for (std::size_t i = 0; i < m.contacts.size(); ++i) t = std::min({t, all[3 * i], all[3 * i + 1]});
      return t;
    };
    const double up = margins(e, 0.0), down = margins(-e, 0.0);
    const PcrResult r = ComputePcr(m);
    if (up > 1e-6 || down > 1e-6) {
      ++unbounded;
      EXPECT_EQ(r.status, PcrStatus::kUnbounded) << "seed " << seed;
      continue;
    }
    if (up > -1e-6 || down > -1e-6) continue;  // too close to call for this reference
    ++bounded;
    double s_best = 0.0;
    const double t_ref = MaximiseConcave1d(
        [&](double sv) { return margins(ref.f0 + sv * e, m.min_force); }, &s_best);
    ASSERT_TRUE(r.status == PcrStatus::kOptimal || r.status == PcrStatus::kNoFeasibleForce)
        << "seed " << seed << " " << PcrStatusName(r.status) << " gap " << r.gap << " dual "
        << r.dual_residual << " socp " << SocpStatusName(r.solver_status);
    if (r.status == PcrStatus::kOptimal) ++optimal;
    const double scale = std::max(1.0, std::abs(t_ref));
    EXPECT_NEAR(r.min_margin, t_ref, 1e-7 * scale) << "seed " << seed;
    EXPECT_GE(r.dual_bound, t_ref - 1e-9 * scale) << "seed " << seed;
    EXPECT_LE(r.gap, PcrOptions().optimality_tolerance * scale) << "seed " << seed;
  }
  // Random single directions rarely leave every contact pushed, so these bounded cases have t* ≤ 0
  // (compared all the same); BoundedWithoutMaxForceMatchesOneDimensionalSearch has t* > 0.
  EXPECT_GE(bounded, 20);
  RecordProperty("unbounded", unbounded);
  RecordProperty("optimal", optimal);
}

// Two opposed contacts squeezed by one synergy, a third contact outside it, no d_max: along the
// squeeze the third contact's margins stay constant and the others grow, so the recession optimum
// is exactly 0 and boundedness cannot be decided. The status says so (`capped`), and the value is
// a lower bound: here the supremum, the third contact's smaller margin at f₀, is reached.
// Contacts 1 and 2 opposed on the x axis, contact 3 on the y axis; joint i moves contact i along its
// normal; one synergy `synergy`; an external force presses the object onto contact 3; no d_max.
RobustnessModel OpposedPairModel(const Eigen::Vector3d& synergy) {
  RobustnessModel m;
  const Eigen::Vector3d p[3] = {{0.05, 0, 0}, {-0.05, 0, 0}, {0, 0.05, 0}};
  for (int i = 0; i < 3; ++i) {
    Contact c;
    c.p_WC = p[i];
    c.n_WC = -p[i].normalized();
    c.friction = 0.5;
    c.max_force = 10.0;
    m.contacts.push_back(c);
  }
  m.reference_point.setZero();
  m.torque_scale = 0.05;
  m.hand_jacobian = Eigen::MatrixXd::Zero(9, 3);  // joint i moves contact i along its normal
  for (int i = 0; i < 3; ++i) m.hand_jacobian.block<3, 1>(3 * i, i) = 0.01 * m.contacts[i].n_WC;
  m.joint_stiffness = Eigen::MatrixXd::Identity(3, 3);
  m.synergies = synergy;
  m.min_force = 0.1;
  m.external_wrench << 0.0, 5.0, 0.0, 0.0, 0.0, 0.0;  // presses the object onto contact 3
  m.limit_force_magnitude = false;
  return m;
}

TEST(Pcr, UndecidedRecessionIsCappedNotSilentlyBounded) {
  RobustnessModel m = OpposedPairModel(Eigen::Vector3d(1.0, 1.0, 0.0));
  const Reference ref = BuildReference(m);
  ASSERT_EQ(ref.E.cols(), 1);
  EXPECT_LT(ref.E.col(0).segment<3>(6).norm(), 1e-12);  // contact 3 is outside the squeeze
  const std::vector<double> d0 = WorldMargins(m.contacts, m.min_force, ref.f0);
  const double t_sup = std::min(d0[6], d0[7]);
  ASSERT_GT(t_sup, 0.0);
  const PcrResult r = ComputePcr(m);
  EXPECT_EQ(r.status, PcrStatus::kCapped) << PcrStatusName(r.status);
  EXPECT_TRUE(std::isinf(r.dual_bound));
  EXPECT_LE(r.min_margin, t_sup + 1e-9);
  EXPECT_NEAR(r.min_margin, t_sup, 1e-6);
  EXPECT_NEAR(r.value, r.min_margin / r.sigma_max_right_inverse, 1e-12 * r.value);
  // With d_max the same grasp is bounded and certified.
  m.limit_force_magnitude = true;
  const PcrResult rb = ComputePcr(m);
  EXPECT_EQ(rb.status, PcrStatus::kOptimal);
  EXPECT_LE(rb.gap, PcrOptions().optimality_tolerance * 10.0);
}

// The same pair driven by joint 1 alone: the internal force squeezes 1 and 2 and shears contact 3, so
// some margin falls along both ±e: bounded, which the recession test must certify (no cap, gap within
// tolerance), and t* (here < 0: the sideways load exceeds friction at 1 and 2) equals a brute-force
// 1-D search.
TEST(Pcr, BoundedWithoutMaxForceMatchesOneDimensionalSearch) {
  RobustnessModel m = OpposedPairModel(Eigen::Vector3d(1.0, 0.0, 0.0));
  m.min_force = 0.0;
  const Reference ref = BuildReference(m);
  ASSERT_EQ(ref.E.cols(), 1);
  const Eigen::VectorXd e = ref.E.col(0);
  auto margins = [&](const Eigen::VectorXd& f, double fmin) {
    const std::vector<double> all = WorldMargins(m.contacts, fmin, f);
    double t = 1e300;
    for (std::size_t i = 0; i < m.contacts.size(); ++i) t = std::min({t, all[3 * i], all[3 * i + 1]});
    return t;
  };
  ASSERT_LT(margins(e, 0.0), -1e-3);
  ASSERT_LT(margins(-e, 0.0), -1e-3);
  double s_best = 0.0;
  const double t_ref =
      MaximiseConcave1d([&](double sv) { return margins(ref.f0 + sv * e, m.min_force); }, &s_best);
  const PcrResult r = ComputePcr(m);
  ASSERT_EQ(r.status, t_ref > 0.0 ? PcrStatus::kOptimal : PcrStatus::kNoFeasibleForce)
      << PcrStatusName(r.status) << " gap " << r.gap << " t_ref " << t_ref;
  EXPECT_LE(r.gap, PcrOptions().optimality_tolerance * 10.0);
  EXPECT_NEAR(r.min_margin, t_ref, 1e-7 * std::max(1.0, t_ref));
  EXPECT_GE(r.dual_bound, t_ref - 1e-9);
}

// A solve stopped early is not called optimal; its value is a lower bound and its certified bound
// an upper bound of the analytic optimum.
TEST(Pcr, EarlyStopIsSolverFailureWithValidBounds) {
  const double mu = 0.5, fmax = 10.0, fmin = 1.0;
  const RobustnessModel m = TripodModel(mu, fmax, fmin);
  const double c = mu / std::sqrt(1 + mu * mu);
  const double t = c * fmax / (1 + c);
  PcrOptions o;
  o.socp.max_newton_steps = 4;
  const PcrResult r = ComputePcr(m, o);
  EXPECT_EQ(r.status, PcrStatus::kSolverFailure);
  EXPECT_EQ(r.solver_status, SocpStatus::kIterationLimit);
  EXPECT_LE(r.min_margin, t + 1e-12);
  EXPECT_GE(r.dual_bound, t - 1e-12);
  EXPECT_GT(r.gap, o.optimality_tolerance * fmax);
  EXPECT_NEAR(r.value, std::max(0.0, r.min_margin) / r.sigma_max_right_inverse, 1e-12);
  // The full solve: certified within the tolerance, bounds on both sides of the analytic optimum.
  const PcrResult full = ComputePcr(m);
  ASSERT_EQ(full.status, PcrStatus::kOptimal);
  EXPECT_LE(full.min_margin, t + 1e-12);
  EXPECT_GE(full.dual_bound, t - 1e-12);
  EXPECT_LE(full.gap, o.optimality_tolerance * fmax);
}

// Rotating and translating everything (contacts, Jacobian rows, stiffness, wrench, reference point)
// and permuting contacts leaves the PCR unchanged; scaling all forces scales it.
TEST(Pcr, InvariantUnderRigidMotionPermutationAndScalesWithForces) {
  int feasible = 0;
  for (unsigned seed = 200; seed < 230; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 4 + seed % 2;
    spec.nq = 10;
    spec.nz = 4;
    spec.wrench = true;
    spec.full_stiffness = seed % 2 == 0;
    const RobustnessModel m = RandomGrasp(seed, spec);
    const PcrResult r = ComputePcr(m);
    if (r.status != PcrStatus::kOptimal) continue;
    ++feasible;
    const int nc = static_cast<int>(m.contacts.size());

    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
    const Eigen::Vector3d p(0.3, -0.1, 0.2);
    RobustnessModel mr = m;
    Eigen::MatrixXd Rb = Eigen::MatrixXd::Zero(3 * nc, 3 * nc);
    for (int i = 0; i < nc; ++i) {
      Rb.block<3, 3>(3 * i, 3 * i) = R;
      mr.contacts[i].p_WC = R * m.contacts[i].p_WC + p;
      mr.contacts[i].n_WC = R * m.contacts[i].n_WC;
    }
    mr.reference_point = R * m.reference_point + p;
    mr.hand_jacobian = Rb * m.hand_jacobian;
    mr.contact_stiffness =
        ContactStiffness::Full(Rb * ContactStiffnessMatrix(m.contacts, m.contact_stiffness) *
                               Rb.transpose());
    mr.external_wrench.head<3>() = R * m.external_wrench.head<3>();
    mr.external_wrench.tail<3>() = R * m.external_wrench.tail<3>();
    const PcrResult rr = ComputePcr(mr);
    EXPECT_NEAR(rr.value, r.value, 1e-7 * r.value) << seed;

    // Reverse the contact order.
    RobustnessModel mp = m;
    Eigen::MatrixXd Pm = Eigen::MatrixXd::Zero(3 * nc, 3 * nc);
    for (int i = 0; i < nc; ++i) {
      mp.contacts[i] = m.contacts[nc - 1 - i];
      Pm.block<3, 3>(3 * i, 3 * (nc - 1 - i)).setIdentity();
    }
    mp.hand_jacobian = Pm * m.hand_jacobian;
    mp.contact_stiffness = ContactStiffness::Full(
        Pm * ContactStiffnessMatrix(m.contacts, m.contact_stiffness) * Pm.transpose());
    EXPECT_NEAR(ComputePcr(mp).value, r.value, 1e-7 * r.value) << seed;

    // Scale f_max, f_min and w by 3.
    RobustnessModel ms = m;
    for (auto& c : ms.contacts) c.max_force *= 3.0;
    ms.min_force *= 3.0;
    ms.external_wrench *= 3.0;
    EXPECT_NEAR(ComputePcr(ms).value, 3.0 * r.value, 3e-7 * r.value) << seed;
  }
  EXPECT_GE(feasible, 8);
}

// Recomputes Bicchi's V/nc from world forces (independent of the library).
double BicchiCostFromForces(const RobustnessModel& m, const Eigen::VectorXd& f, double k) {
  auto v = [k](double s) {
    if (s < -k) return 1.0 / (2 * s * s);
    return 1.5 / std::pow(k, 4) * s * s + 4.0 / std::pow(k, 3) * s + 3.0 / (k * k);
  };
  double V = 0.0;
  const int nc = static_cast<int>(m.contacts.size());
  for (int i = 0; i < nc; ++i) {
    const Eigen::Vector3d fi = f.segment<3>(3 * i);
    const Eigen::Vector3d n = m.contacts[i].n_WC.normalized();
    const double mu = m.contacts[i].friction;
    V += v(m.min_force - fi.dot(n));
    V += v(fi.norm() - m.contacts[i].max_force);
    V += v(fi.norm() / std::sqrt(1 + mu * mu) - fi.dot(n));
  }
  return V / nc;
}

TEST(Pcr, BicchiCostIsMinimised) {
  PcrOptions opt;
  opt.method = PcrMethod::kBicchiCost;
  int checked = 0;
  for (unsigned seed = 300; seed < 330; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 3 + seed % 3;
    spec.nq = 12;
    spec.nz = seed % 2 ? -1 : 6;
    const RobustnessModel m = RandomGrasp(seed, spec);
    const PcrResult r = ComputePcr(m, opt);
    if (r.status != PcrStatus::kOptimal) {
      EXPECT_EQ(r.status, PcrStatus::kNoFeasibleForce)
          << "seed " << seed << " " << PcrStatusName(r.status) << " gap " << r.gap << " primal "
          << r.primal_residual << " dual " << r.dual_residual << " socp "
          << SocpStatusName(r.solver_status) << " t " << r.min_margin;
      EXPECT_EQ(r.value, 0.0);
      continue;
    }
    const double V = BicchiCostFromForces(m, r.force_world, opt.bicchi_k);
    EXPECT_NEAR(V, r.bicchi_cost, 1e-10 * V);
    EXPECT_NEAR(r.value, 1.0 / V, 1e-9 / V);
    // No coordinate perturbation decreases the cost.
    const Eigen::MatrixXd E = ComputeInternalForces(m).basis;
    for (int j = 0; j < E.cols(); ++j) {
      for (double h : {1e-4, -1e-4}) {
        const double Vp = BicchiCostFromForces(m, r.force_world + h * E.col(j), opt.bicchi_k);
        EXPECT_GE(Vp, V * (1 - 1e-12)) << seed;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(Pcr, RejectsBadInput) {
  RobustnessModel m = TripodModel(0.5, 10.0, 1.0);
  RobustnessModel bad = m;
  bad.hand_jacobian = Eigen::MatrixXd::Zero(8, 12);
  try {
    ComputePcr(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hand_jacobian: expected 3·nc = 9 rows"),
              std::string::npos)
        << e.what();
  }
  bad = m;
  bad.joint_stiffness = -Eigen::MatrixXd::Identity(12, 12);
  EXPECT_THROW(ComputePcr(bad), InputError);
  bad = m;
  bad.synergies = Eigen::MatrixXd::Identity(12, 3);
  bad.activated_synergies = 4;
  try {
    ComputePcr(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("activated_synergies: 4 is outside [0, 3]"),
              std::string::npos)
        << e.what();
  }
  bad = m;
  bad.min_force = -1;
  EXPECT_THROW(ComputePcr(bad), InputError);
  EXPECT_THROW(ParsePcrMethod("fast"), InputError);
  EXPECT_THROW(ComputeCombinationPcr(m, {ContactState::kSticking}), InputError);
  // The certification options, each named in its message.
  const std::vector<std::pair<std::function<void(PcrOptions*)>, std::string>> bad_options = {
      {[](PcrOptions* o) { o->optimality_tolerance = 0.0; }, "optimality_tolerance"},
      {[](PcrOptions* o) { o->optimality_tolerance = 1.0; }, "optimality_tolerance"},
      {[](PcrOptions* o) { o->recession_tolerance = -1e-9; }, "recession_tolerance"},
      {[](PcrOptions* o) { o->capped_radius = 0.0; }, "capped_radius"},
      {[](PcrOptions* o) { o->capped_radius = std::numeric_limits<double>::infinity(); },
       "capped_radius"},
  };
  for (const auto& [edit, field] : bad_options) {
    PcrOptions o;
    edit(&o);
    try {
      ComputePcr(m, o);
      ADD_FAILURE() << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

// ---- PGR -----------------------------------------------------------------------------------------
TEST(Pgr, PrunedSearchEqualsExhaustiveOnRandomGrasps) {
  int nontrivial = 0, improved = 0;
  std::int64_t skipped = 0, total = 0;
  for (unsigned seed = 1; seed <= 56; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 3 + seed % 4;  // 3..6
    spec.nq = 6 + seed % 7;
    spec.nz = seed % 4 == 0 ? -1 : static_cast<int>(1 + seed % 5);
    spec.wrench = seed % 3 == 0;
    spec.full_stiffness = seed % 7 == 0;
    const RobustnessModel m = RandomGrasp(1000 + seed, spec);
    PgrOptions ex;
    ex.prune = false;
    const PgrResult a = ComputePgr(m, ex);
    PgrOptions pr;
    const PgrResult b = ComputePgr(m, pr);
    ASSERT_EQ(a.status, PgrStatus::kOptimal);
    ASSERT_EQ(b.status, PgrStatus::kOptimal);
    EXPECT_EQ(a.evaluated, a.total);
    EXPECT_EQ(b.evaluated + b.pruned_rank + b.pruned_bound, b.total);
    EXPECT_NEAR(b.value, a.value, 1e-7 * std::max(1e-9, a.value)) << "seed " << seed;
    if (a.best_index != b.best_index) {
      // Only a numerical tie may pick another combination.
      const PcrResult other = ComputeCombinationPcr(m, b.best_combination);
      EXPECT_NEAR(other.value, a.value, 1e-7 * a.value) << "seed " << seed;
    }
    const PcrResult pcr = ComputePcr(m);
    EXPECT_GE(a.value, pcr.value * (1 - 1e-9));
    if (a.best_index == 0) {
      EXPECT_NEAR(a.value, pcr.value, 1e-9 * pcr.value);
    }
    if (a.value > 0) ++nontrivial;
    if (a.value > pcr.value * (1 + 1e-6)) ++improved;
    skipped += b.pruned_rank + b.pruned_bound;
    total += b.total;
  }
  EXPECT_GE(nontrivial, 40);
  EXPECT_GE(improved, 5);   // PGR is not just PCR on these grasps
  EXPECT_GT(skipped, total / 10);
}

TEST(Pgr, BicchiPrunedEqualsExhaustive) {
  PgrOptions ex, pr;
  ex.pcr.method = pr.pcr.method = PcrMethod::kBicchiCost;
  ex.prune = false;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 3 + seed % 3;
    spec.nq = 9;
    spec.nz = 3;
    const RobustnessModel m = RandomGrasp(2000 + seed, spec);
    const PgrResult a = ComputePgr(m, ex);
    const PgrResult b = ComputePgr(m, pr);
    EXPECT_NEAR(b.value, a.value, 1e-7 * std::max(1e-9, a.value)) << seed;
    EXPECT_GE(a.value, ComputePcr(m, ex.pcr).value * (1 - 1e-9));
  }
}

// PCR and PGR are non-decreasing in nz: E(nz) ⊆ E(nz+1) (the first nz columns of S span a subspace
// of the first nz+1) while K, G_K^R and every margin are independent of nz, so each combination's
// max-min is taken over a larger set. Same for Bicchi's cost (a min over a larger set).
TEST(Pgr, NonDecreasingInSynergies) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 4;
    spec.nq = 12;
    spec.nz = 1;
    spec.nz_max = 6;
    RobustnessModel m = RandomGrasp(3000 + seed, spec);
    for (PcrMethod method : {PcrMethod::kExact, PcrMethod::kBicchiCost}) {
      double last_pcr = 0.0, last_pgr = 0.0;
      for (int nz = 1; nz <= 6; ++nz) {
        m.activated_synergies = nz;
        PgrOptions o;
        o.pcr.method = method;
        const double pcr = ComputePcr(m, o.pcr).value;
        const PgrResult pgr = ComputePgr(m, o);
        EXPECT_GE(pcr, last_pcr * (1 - 1e-7)) << seed << " nz " << nz;
        EXPECT_GE(pgr.value, last_pgr * (1 - 1e-7)) << seed << " nz " << nz;
        EXPECT_GE(pgr.value, pcr * (1 - 1e-9));
        last_pcr = pcr;
        last_pgr = pgr.value;
      }
    }
  }
}

TEST(Pgr, ResultIndependentOfThreadsAndBudgetIsHonest) {
  RandomGraspSpec spec;
  spec.nc = 6;
  spec.nq = 10;
  spec.nz = 5;
  const RobustnessModel m = RandomGrasp(4242, spec);
  PgrOptions one;
  PgrOptions two;
  two.threads = 2;
  const PgrResult a = ComputePgr(m, one);
  const PgrResult b = ComputePgr(m, two);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.best_index, b.best_index);
  EXPECT_EQ(a.evaluated, b.evaluated);
  EXPECT_EQ(a.pruned_bound, b.pruned_bound);
  EXPECT_EQ(a.pruned_rank, b.pruned_rank);
  EXPECT_EQ(a.total, 729);

  PgrOptions budget;
  budget.max_evaluations = 5;
  const PgrResult c = ComputePgr(m, budget);
  EXPECT_EQ(c.status, PgrStatus::kEvaluationBudget);
  EXPECT_EQ(c.evaluated, 5);
  EXPECT_GT(c.unexplored, 0);
  EXPECT_EQ(c.evaluated + c.pruned_rank + c.pruned_bound + c.unexplored, c.total);
  EXPECT_LE(c.value, a.value);
  EXPECT_GE(c.upper_bound, a.value * (1 - 1e-9));
  // The reported best is a real evaluation of the reported combination.
  EXPECT_NEAR(ComputeCombinationPcr(m, c.best_combination).value, c.value, 1e-7 * (1 + c.value));
}

TEST(Pgr, StateGroupsEqualBruteForceOverTheGroupCombinations) {
  // Contacts with the same pgr_groups label share one state: PGR = max over the 3^groups expanded
  // combinations of their PCR (brute force with ComputeCombinationPcr), ≤ the ungrouped PGR.
  int nontrivial = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    RandomGraspSpec spec;
    spec.nc = 5 + seed % 2;  // 5..6 contacts in 3 groups
    spec.nq = 8;
    spec.nz = seed % 3 == 0 ? -1 : 3;
    RobustnessModel m = RandomGrasp(7000 + seed, spec);
    m.pgr_groups.clear();
    for (int i = 0; i < spec.nc; ++i) m.pgr_groups.push_back(10 * (i % 3));  // labels need not be 0..g-1
    const PgrResult grouped = ComputePgr(m);
    ASSERT_EQ(grouped.status, PgrStatus::kOptimal);
    EXPECT_EQ(grouped.total, 27);
    EXPECT_EQ(grouped.evaluated + grouped.pruned_rank + grouped.pruned_bound, grouped.total);
    double brute = 0.0;
    for (std::int64_t idx = 0; idx < 27; ++idx) {
      const std::vector<ContactState> g = CombinationFromIndex(idx, 3);
      std::vector<ContactState> st;
      for (int i = 0; i < spec.nc; ++i) st.push_back(g[static_cast<std::size_t>(i % 3)]);
      brute = std::max(brute, ComputeCombinationPcr(m, st).value);
    }
    EXPECT_NEAR(grouped.value, brute, 1e-7 * std::max(1e-9, brute)) << "seed " << seed;
    ASSERT_EQ(grouped.best_combination.size(), static_cast<std::size_t>(spec.nc));
    for (int i = 3; i < spec.nc; ++i) EXPECT_EQ(grouped.best_combination[i], grouped.best_combination[i - 3]);
    RobustnessModel ungrouped = m;
    ungrouped.pgr_groups.clear();
    EXPECT_LE(grouped.value, ComputePgr(ungrouped).value * (1 + 1e-9));
    nontrivial += grouped.value > 0;
  }
  EXPECT_GE(nontrivial, 6);
}

TEST(Pgr, ManyContactsInFewGroupsAndTheTimeBudget) {
  // 40 contacts (was refused above 30) in 8 groups: 3^8 combinations.
  RandomGraspSpec spec;
  spec.nc = 40;
  spec.nq = 12;
  spec.nz = 4;
  RobustnessModel m = RandomGrasp(99, spec);
  for (int i = 0; i < spec.nc; ++i) m.pgr_groups.push_back(i / 5);
  PgrOptions o;
  o.max_evaluations = 50;
  const PgrResult r = ComputePgr(m, o);
  EXPECT_EQ(r.total, 6561);
  EXPECT_LE(r.evaluated, 50);
  EXPECT_EQ(r.evaluated + r.pruned_rank + r.pruned_bound + r.unexplored, r.total);
  EXPECT_EQ(r.best_combination.size(), 40u);
  EXPECT_NEAR(ComputeCombinationPcr(m, r.best_combination).value, r.value, 1e-7 * (1 + r.value));
  // Without groups 40 contacts exceed kMaxPgrGroups: a clear InputError, not an overflow.
  RobustnessModel ungrouped = m;
  ungrouped.pgr_groups.clear();
  try {
    ComputePgr(ungrouped, o);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 39 contact-state groups, got 40"), std::string::npos) << e.what();
  }
  RobustnessModel bad = m;
  bad.pgr_groups.pop_back();
  EXPECT_THROW(ComputePgr(bad), InputError);
  // A time budget far below the search's cost stops with the best so far (a status, not an error).
  PgrOptions t;
  t.time_limit_seconds = 1e-6;
  const PgrResult q = ComputePgr(m, t);
  EXPECT_EQ(q.status, PgrStatus::kTimeLimit);
  EXPECT_GT(q.unexplored, 0);
  EXPECT_GE(q.value, 0.0);
}

TEST(Pgr, ThreeContactsCannotDetach) {
  RobustnessModel m = TripodModel(0.5, 10.0, 1.0);
  const PgrResult r = ComputePgr(m);
  // Any detachment leaves two contacts: rank 5. Only the 2³ stick/slide combinations remain.
  EXPECT_EQ(r.pruned_rank + r.pruned_bound + r.evaluated, 27);
  EXPECT_GE(r.pruned_rank, 27 - 8);
  for (ContactState s : r.best_combination) EXPECT_NE(s, ContactState::kDetached);
  EXPECT_EQ(CombinationFromIndex(CombinationIndex(r.best_combination), 3), r.best_combination);
}

TEST(Pgr, SlidingContactUsesNormalForceOnly) {
  // Sliding contacts transmit only f_n n: the world force is parallel to the normal and its margins
  // are the normal-force and max-force ones.
  RandomGraspSpec spec;
  spec.nc = 5;
  spec.nq = 15;
  const RobustnessModel m = RandomGrasp(77, spec);
  std::vector<ContactState> st(5, ContactState::kSticking);
  st[1] = ContactState::kSliding;
  st[3] = ContactState::kDetached;
  const PcrResult r = ComputeCombinationPcr(m, st);
  ASSERT_NE(r.status, PcrStatus::kRankDeficient);
  const Eigen::Vector3d f1 = r.force_world.segment<3>(3);
  EXPECT_LT(f1.cross(m.contacts[1].n_WC).norm(), 1e-9 * (1 + f1.norm()));
  EXPECT_LT(r.force_world.segment<3>(9).norm(), 1e-15);
  int sliding_margins = 0;
  for (const Margin& mg : r.margins) {
    EXPECT_NE(mg.contact, 3);
    if (mg.contact == 1) {
      ++sliding_margins;
      EXPECT_NE(mg.kind, MarginKind::kFriction);
    }
  }
  EXPECT_EQ(sliding_margins, 2);
  // Force balance with the external wrench holds for the reduced contact set.
  const Eigen::MatrixXd G = ComputeGraspMatrix(m.contacts, m.reference_point, m.torque_scale);
  Vector6d w = m.external_wrench;
  w.tail<3>() /= m.torque_scale;
  EXPECT_LT((G * r.force_world + w).norm(), 1e-9);
}

}  // namespace
}  // namespace graspq::quality
