#include "least_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/QR>

#include "graspq/common/error.h"

namespace graspq::planner::internal {

Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& E, const Eigen::VectorXd& f, bool* converged) {
  GRASPQ_THROW_UNLESS(E.rows() == f.size(), "NNLS: E has ", E.rows(), " rows, f has ", f.size());
  const Eigen::Index n = E.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 10 * std::numeric_limits<double>::epsilon() * std::max<double>(1.0, E.norm()) *
                     static_cast<double>(std::max(E.rows(), n));
  // Least squares on the passive columns; the others are zero.
  auto solve_passive = [&]() {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
    }
    Eigen::MatrixXd Ep(E.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) Ep.col(static_cast<Eigen::Index>(c)) = E.col(cols[c]);
    const Eigen::VectorXd zp = Ep.colPivHouseholderQr().solve(f);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (std::size_t c = 0; c < cols.size(); ++c) z[cols[c]] = zp[static_cast<Eigen::Index>(c)];
    return z;
  };
  const int max_outer = 3 * static_cast<int>(n) + 10;
  bool done = false;
  for (int outer = 0; outer < max_outer; ++outer) {
    const Eigen::VectorXd w = E.transpose() * (f - E * x);
    Eigen::Index t = -1;
    double best = tol;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!passive[static_cast<std::size_t>(j)] && w[j] > best) {
        best = w[j];
        t = j;
      }
    }
    if (t < 0) {  // Kuhn–Tucker conditions hold: w ≤ 0 on the zero set
      done = true;
      break;
    }
    passive[static_cast<std::size_t>(t)] = true;
    for (int inner = 0; inner <= n; ++inner) {
      const Eigen::VectorXd z = solve_passive();
      double alpha = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[static_cast<std::size_t>(j)] && z[j] <= tol) alpha = std::min(alpha, x[j] / (x[j] - z[j]));
      }
      if (!std::isfinite(alpha)) {
        x = z;
        break;
      }
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[static_cast<std::size_t>(j)] && x[j] <= tol) {
          passive[static_cast<std::size_t>(j)] = false;
          x[j] = 0;
        }
      }
    }
  }
  if (converged != nullptr) *converged = done;
  return x;
}

LeastDistanceResult LeastDistance(const Eigen::MatrixXd& G, const Eigen::VectorXd& h) {
  GRASPQ_THROW_UNLESS(G.rows() == h.size(), "LDP: G has ", G.rows(), " rows, h has ", h.size());
  LeastDistanceResult out;
  const Eigen::Index m = G.rows(), n = G.cols();
  if (m == 0) {
    out.feasible = out.converged = true;
    out.x = Eigen::VectorXd::Zero(n);
    return out;
  }
  // Lawson & Hanson (23.27)–(23.31): u = NNLS([Gᵀ; hᵀ], e_{n+1}); r = E u − f; x = −r_{1:n} / r_{n+1}.
  Eigen::MatrixXd E(n + 1, m);
  E.topRows(n) = G.transpose();
  E.row(n) = h.transpose();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n + 1);
  f[n] = 1;
  const Eigen::VectorXd u = NonNegativeLeastSquares(E, f, &out.converged);
  const Eigen::VectorXd res = E * u - f;
  // ‖res‖ = 0 ⇔ infeasible; otherwise res_{n+1} < 0 (ibid. (23.31)).
  if (!(res.norm() > 1e-12) || !(res[n] < -1e-12)) return out;
  out.feasible = true;
  out.x = -res.head(n) / res[n];
  out.multipliers = u / -res[n];  // x = Gᵀu / (1 − hᵀu), and 1 − hᵀu = −res_{n+1}
  return out;
}

LeastDistanceResult ProjectOntoPolyhedron(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                          const Eigen::VectorXd& r) {
  GRASPQ_THROW_UNLESS(A.cols() == r.size(), "projection: A has ", A.cols(), " columns, r has ", r.size());
  GRASPQ_THROW_UNLESS(A.rows() == b.size(), "projection: A has ", A.rows(), " rows, b has ", b.size());
  // Rows scaled to unit norm (the closing mixes metres and joint steps); a zero row is either void
  // (b ≤ 0) or unsatisfiable.
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    if (A.row(i).norm() > 0) {
      keep.push_back(i);
    } else if (b[i] > 0) {
      return LeastDistanceResult{};
    }
  }
  Eigen::MatrixXd G(static_cast<Eigen::Index>(keep.size()), A.cols());
  Eigen::VectorXd h(static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const double s = 1 / A.row(keep[k]).norm();
    G.row(static_cast<Eigen::Index>(k)) = s * A.row(keep[k]);
    h[static_cast<Eigen::Index>(k)] = s * (b[keep[k]] - A.row(keep[k]).dot(r));
  }
  LeastDistanceResult out = LeastDistance(G, h);
  if (!out.feasible) return out;
  out.x += r;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(A.rows());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    lambda[keep[k]] = out.multipliers[static_cast<Eigen::Index>(k)] / A.row(keep[k]).norm();
  }
  out.multipliers = lambda;
  return out;
}

}  // namespace graspq::planner::internal
