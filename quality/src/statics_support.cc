#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/quality/statics_force_set.h"
#include "statics_lp.h"

namespace graspq::quality {
namespace internal {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool IsEquality(const LpConstraints& k, Eigen::Index r) { return k.lo[r] == k.hi[r]; }

// The cone of the set at λ = 0 (rows whose bound on a side is 0 keep that side; other bounds go to
// infinity), intersected with Σλ ≤ 1 so that every LP over it is bounded.
LpConstraints TangentCone(const LpConstraints& k) {
  LpConstraints cone;
  const Eigen::Index rows = k.A.rows();
  const Eigen::Index cols = k.A.cols();
  cone.A.resize(rows + 1, cols);
  cone.lo.resize(rows + 1);
  cone.hi.resize(rows + 1);
  cone.A.topRows(rows) = k.A;
  for (Eigen::Index r = 0; r < rows; ++r) {
    cone.lo[r] = k.lo[r] == 0.0 ? 0.0 : -kInf;
    cone.hi[r] = k.hi[r] == 0.0 ? 0.0 : kInf;
  }
  cone.A.row(rows).setOnes();
  cone.lo[rows] = -kInf;
  cone.hi[rows] = 1.0;
  return cone;
}

}  // namespace

StaticsLp::StaticsLp(LpConstraints constraints) : k_(std::move(constraints)), solver_(k_) {
  const Eigen::Index cols = k_.A.cols();
  const LpSolution s = solver_.Solve(Eigen::VectorXd::Ones(cols));
  if (s.status == LpStatus::kUnbounded) return;
  GRASPQ_DEMAND(s.status == LpStatus::kOptimal,
                "statics LP: max sum of coefficients failed on a feasible set (lambda = 0)");
  // At an optimum of max 1ᵀλ the reduced costs 1 − (Aᵀπ)_j are ≤ 0, so (Aᵀπ)_j ≥ 1 up to rounding.
  // Of the polished and GLPK's multipliers, keep the ones with the larger smallest activity.
  double best = -kInf;
  for (const Eigen::VectorXd* pi : {&s.polished_row_dual, &s.row_dual}) {
    if (pi->size() != k_.A.rows()) continue;
    Eigen::VectorXd y = *pi;
    ClampSigns(&y);
    const Eigen::VectorXd a = k_.A.transpose() * y;
    const double least = a.size() > 0 ? a.minCoeff() : kInf;
    if (least > best) {
      best = least;
      y0_ = y;
      a0_ = a;
    }
  }
  GRASPQ_DEMAND(best > 0.5, "statics LP: the boundedness certificate has a column activity ", best,
                " (expected >= 1)");
  bounded_ = true;
  coefficient_bound_ = DualBound(y0_, Eigen::VectorXd::Ones(cols));
}

void StaticsLp::ClampSigns(Eigen::VectorXd* pi) const {
  for (Eigen::Index r = 0; r < pi->size(); ++r) {
    double& p = (*pi)[r];
    if (!std::isfinite(p) || (p > 0.0 && !std::isfinite(k_.hi[r])) ||
        (p < 0.0 && !std::isfinite(k_.lo[r]))) {
      p = 0.0;
    }
  }
}

double StaticsLp::DualBound(Eigen::VectorXd pi, const Eigen::VectorXd& c) const {
  // Weak duality: for λ feasible, cᵀλ = (c − Aᵀπ)ᵀλ + πᵀ(Aλ) ≤ Σ_r max_{lo_r ≤ a ≤ hi_r} π_r a when
  // c − Aᵀπ ≤ 0 (λ ≥ 0). Rows whose sign points at an infinite bound are dropped (π_r = 0); columns
  // with a positive reduced cost are repaired by adding δ·y0 (Aᵀy0 > 0).
  ClampSigns(&pi);
  Eigen::VectorXd d = c - k_.A.transpose() * pi;
  const Eigen::Index cols = c.size();
  if (cols > 0 && d.maxCoeff() > 0.0) {
    double delta = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) delta = std::max(delta, d[j] / a0_[j]);
    delta = delta * (1.0 + 1e-9) + 1e-300;
    for (int attempt = 0; attempt < 8; ++attempt) {
      const Eigen::VectorXd trial = pi + delta * y0_;
      d = c - k_.A.transpose() * trial;
      if (d.maxCoeff() <= 0.0) {
        pi = trial;
        break;
      }
      delta *= 2.0;
      if (attempt == 7) return kInf;
    }
  }
  double bound = 0.0;
  double magnitude = 0.0;
  for (Eigen::Index r = 0; r < pi.size(); ++r) {
    const double term = pi[r] > 0.0 ? pi[r] * k_.hi[r] : (pi[r] < 0.0 ? pi[r] * k_.lo[r] : 0.0);
    bound += term;
    magnitude += std::abs(term);
  }
  // Rounding of the sums above and of d (whose true value may exceed the computed ≤ 0 by rounding,
  // times Σλ ≤ coefficient bound; before that bound is known, the term is dropped).
  const Eigen::VectorXd activity = k_.A.cwiseAbs().transpose() * pi.cwiseAbs() + c.cwiseAbs();
  const double rows_cols = static_cast<double>(pi.size() + cols + 2);
  const double d_error = activity.size() > 0 ? activity.maxCoeff() * coefficient_bound_ : 0.0;
  return bound + 4.0 * kEps * rows_cols * (magnitude + d_error);
}

CertifiedSupport StaticsLp::Solve(const Eigen::VectorXd& c) {
  CertifiedSupport out;
  LpSolution s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = solver_.Solve(c);
  }
  const Eigen::Index cols = c.size();
  out.x = Eigen::VectorXd::Zero(cols);
  if (s.status != LpStatus::kOptimal) {  // a valid, looser bound from the certificate alone
    out.upper = DualBound(Eigen::VectorXd::Zero(k_.A.rows()), c);
    return out;
  }
  // Candidates: the basis recomputed in double (LpSolution::polished_x, accurate to rounding) and
  // GLPK's own values (accurate to its tolerances). The point kept is the better feasible one, the
  // bound the smaller certified one.
  out.upper = DualBound(s.row_dual, c);
  double best = -kInf;
  for (const Eigen::VectorXd* candidate : {&s.polished_x, &s.x}) {
    if (candidate->size() != cols) continue;
    const Eigen::VectorXd x = FeasiblePoint(*candidate);
    const double value = c.dot(x);
    if (value > best) {
      best = value;
      out.x = x;
    }
  }
  if (s.polished_row_dual.size() == k_.A.rows())
    out.upper = std::min(out.upper, DualBound(s.polished_row_dual, c));
  out.upper = std::max(out.upper, best);
  return out;
}

Eigen::VectorXd StaticsLp::FeasiblePoint(const Eigen::VectorXd& candidate) const {
  // Clip to λ ≥ 0, then scale towards 0 (feasible, since lo ≤ 0 ≤ hi) until every inequality row
  // holds up to the rounding of its activity (a few ulps of Σ|a_rj|·λ_j).
  const Eigen::VectorXd x = candidate.cwiseMax(0.0);
  const Eigen::VectorXd act = k_.A * x;
  const Eigen::VectorXd mag = k_.A.cwiseAbs() * x;
  const double ops = static_cast<double>(k_.A.cols() + 2);
  double scale = 1.0;
  for (Eigen::Index r = 0; r < act.size(); ++r) {
    if (IsEquality(k_, r)) continue;
    const double tol = 2.0 * ops * kEps * mag[r];
    if (act[r] > k_.hi[r] + tol) scale = std::min(scale, k_.hi[r] / (act[r] + tol));
    if (act[r] < k_.lo[r] - tol) scale = std::min(scale, k_.lo[r] / (act[r] - tol));
  }
  return scale * x;
}

bool StaticsLp::ColumnsBounded(const std::vector<int>& cols) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(k_.A.cols());
  for (int j : cols) c[j] = 1.0;
  std::lock_guard<std::mutex> lock(mutex_);
  return solver_.Solve(c).status != LpStatus::kUnbounded;
}

Eigen::MatrixXd StaticsLp::SpanBasis() {
  const Eigen::Index rows = k_.A.rows();
  const Eigen::Index cols = k_.A.cols();
  bool zero_sided = false;
  for (Eigen::Index r = 0; r < rows; ++r) zero_sided |= (k_.lo[r] == 0.0 || k_.hi[r] == 0.0);
  if (!zero_sided) return Eigen::MatrixXd::Identity(cols, cols);  // every λ_j alone is feasible
  LpSolver cone(TangentCone(k_));
  const double tol = 1e-9;
  std::vector<int> support;
  for (Eigen::Index j = 0; j < cols; ++j) {
    const LpSolution s = cone.Solve(Eigen::VectorXd::Unit(cols, j));
    if (s.status == LpStatus::kOptimal && s.objective > tol) support.push_back(static_cast<int>(j));
  }
  // Rows that are zero on the whole cone (explicit equalities, and one-sided rows that cannot move).
  std::vector<Eigen::Index> zero_rows;
  for (Eigen::Index r = 0; r < rows; ++r) {
    if (IsEquality(k_, r)) {
      zero_rows.push_back(r);
    } else if (k_.lo[r] == 0.0 || k_.hi[r] == 0.0) {
      const double sign = k_.lo[r] == 0.0 ? 1.0 : -1.0;
      const LpSolution s = cone.Solve(sign * k_.A.row(r).transpose());
      const double scale = k_.A.row(r).cwiseAbs().maxCoeff();
      if (s.status == LpStatus::kOptimal && s.objective <= tol * scale) zero_rows.push_back(r);
    }
  }
  const auto ns = static_cast<Eigen::Index>(support.size());
  if (ns == 0) return Eigen::MatrixXd::Zero(cols, 0);
  Eigen::MatrixXd E(static_cast<Eigen::Index>(zero_rows.size()), ns);
  for (std::size_t i = 0; i < zero_rows.size(); ++i) {
    for (Eigen::Index j = 0; j < ns; ++j) E(static_cast<Eigen::Index>(i), j) = k_.A(zero_rows[i], support[j]);
  }
  Eigen::MatrixXd kernel;
  if (E.rows() == 0) {
    kernel = Eigen::MatrixXd::Identity(ns, ns);
  } else {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    const double smax = sv.size() > 0 ? sv[0] : 0.0;
    Eigen::Index rank = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-10 * smax ? 1 : 0;
    kernel = svd.matrixV().rightCols(ns - rank);
  }
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(cols, kernel.cols());
  for (Eigen::Index j = 0; j < ns; ++j) basis.row(support[j]) = kernel.row(j);
  return basis;
}

}  // namespace internal

double StaticsSupport(const StaticsSpace& space, const Vector6d& u, Vector6d* point) {
  ++space.queries;
  double total = 0.0;
  Vector6d sum = Vector6d::Zero();
  double best = 0.0;
  Vector6d best_point = Vector6d::Zero();
  for (const StaticsBlock& block : space.blocks) {
    GRASPQ_DEMAND(block.bounded, "statics support queried on an unbounded block");
    const Eigen::VectorXd c = block.generators.transpose() * u;
    if (c.size() == 0 || c.maxCoeff() <= 0.0) continue;  // λ = 0 is optimal: h = 0, point 0
    const internal::CertifiedSupport s = block.lp->Solve(c);
    ++space.lp_solves;
    const double h = std::max(0.0, s.upper);
    if (space.minkowski_sum) {
      total += h;
      if (point != nullptr) sum += block.generators * s.x;
    } else if (h > best) {
      best = h;
      if (point != nullptr) best_point = block.generators * s.x;
    }
  }
  if (!space.minkowski_sum) {
    total = best;
    sum = best_point;
  }
  if (point != nullptr) *point = sum;
  return total;
}

}  // namespace graspq::quality
