#include "graspq/quality/socp.h"

#include <cmath>
#include <algorithm>
#include <limits>

#include <Eigen/Cholesky>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

// Barrier of one cone at z = (u, v): ψ = −log(u² − ‖v‖²) (r > 0) or −log u (r = 0). Returns +inf
// outside the interior. `s` receives u² − ‖v‖² (or u).
double ConeSlackMeasure(const Eigen::Ref<const Eigen::VectorXd>& z, int dim) {
  const double u = z[0];
  if (!(u > 0.0)) return -1.0;
  if (dim == 1) return u;
  const double s = u * u - z.tail(dim - 1).squaredNorm();
  return s;
}

bool StrictlyInterior(const Eigen::VectorXd& z, const std::vector<int>& dims) {
  int off = 0;
  for (int d : dims) {
    if (!(ConeSlackMeasure(z.segment(off, d), d) > 0.0)) return false;
    off += d;
  }
  return true;
}

int BarrierParameter(const std::vector<int>& dims) {
  int theta = 0;
  for (int d : dims) theta += (d == 1) ? 1 : 2;
  return theta;
}

}  // namespace

void SocpProblem::Validate() const {
  const long n = c.size();
  GRASPQ_THROW_UNLESS(A.cols() == n, "SOCP: A has ", A.cols(), " columns but c has ", n, " entries");
  GRASPQ_THROW_UNLESS(A.rows() == b.size(), "SOCP: A has ", A.rows(), " rows but b has ", b.size(),
                      " entries");
  long rows = 0;
  for (std::size_t k = 0; k < cone_dims.size(); ++k) {
    GRASPQ_THROW_UNLESS(cone_dims[k] >= 1, "SOCP: cone ", k, " has dimension ", cone_dims[k]);
    rows += cone_dims[k];
  }
  GRASPQ_THROW_UNLESS(rows == A.rows(), "SOCP: cone dimensions add up to ", rows, " but A has ",
                      A.rows(), " rows");
  GRASPQ_THROW_UNLESS(c.allFinite() && A.allFinite() && b.allFinite(),
                      "SOCP: problem data is not finite");
}

void SocpOptions::Validate() const {
  GRASPQ_THROW_UNLESS(gap_tolerance > 0.0 && std::isfinite(gap_tolerance),
                      "SOCP: gap_tolerance must be > 0, got ", gap_tolerance);
  GRASPQ_THROW_UNLESS(initial_tau > 0.0 && std::isfinite(initial_tau),
                      "SOCP: initial_tau must be > 0, got ", initial_tau);
  GRASPQ_THROW_UNLESS(tau_growth > 1.0 && std::isfinite(tau_growth),
                      "SOCP: tau_growth must be > 1, got ", tau_growth);
  GRASPQ_THROW_UNLESS(centering_tolerance > 0.0, "SOCP: centering_tolerance must be > 0, got ",
                      centering_tolerance);
  GRASPQ_THROW_UNLESS(max_newton_steps >= 1, "SOCP: max_newton_steps must be >= 1, got ",
                      max_newton_steps);
}

const char* SocpStatusName(SocpStatus status) {
  switch (status) {
    case SocpStatus::kOptimal: return "optimal";
    case SocpStatus::kIterationLimit: return "iteration_limit";
    case SocpStatus::kNumericalIssue: return "numerical_issue";
    case SocpStatus::kStalled: return "stalled";
  }
  return "?";
}

double SocpMinSlack(const SocpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::VectorXd z = problem.A * x + problem.b;
  double slack = std::numeric_limits<double>::infinity();
  int off = 0;
  for (int d : problem.cone_dims) {
    const double u = z[off];
    const double nv = d > 1 ? z.segment(off + 1, d - 1).norm() : 0.0;
    slack = std::min(slack, u - nv);
    off += d;
  }
  return slack;
}

SocpResult SolveSocp(const SocpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x0,
                     const SocpOptions& options) {
  problem.Validate();
  options.Validate();
  const int n = static_cast<int>(problem.c.size());
  const int rows = static_cast<int>(problem.A.rows());
  GRASPQ_THROW_UNLESS(x0.size() == n, "SOCP: x0 has ", x0.size(), " entries, expected ", n);
  const std::vector<int>& dims = problem.cone_dims;
  const Eigen::MatrixXd& A = problem.A;

  SocpResult result;
  result.x = x0;
  Eigen::VectorXd z = A * result.x + problem.b;
  GRASPQ_THROW_UNLESS(StrictlyInterior(z, dims), "SOCP: the starting point is not strictly feasible");

  const double theta = BarrierParameter(dims);
  double tau = options.initial_tau;
  Eigen::VectorXd gz(rows);        // barrier gradient w.r.t. z
  Eigen::MatrixXd WA(rows, n);     // Hessian blocks times A
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd grad(n), dx(n), dz(rows), znew(rows);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);

  int max_dim = 1;
  for (int d : dims) max_dim = std::max(max_dim, d);
  Eigen::VectorXd qz_buf(max_dim);
  Eigen::RowVectorXd qzA(n);
  auto barrier_derivatives = [&](const Eigen::VectorXd& zz) {
    int off = 0;
    for (int d : dims) {
      if (d == 1) {
        const double u = zz[off];
        gz[off] = -1.0 / u;
        WA.row(off) = A.row(off) / (u * u);
      } else {
        const double u = zz[off];
        const auto v = zz.segment(off + 1, d - 1);
        const double s = u * u - v.squaredNorm();
        gz[off] = -2.0 * u / s;
        gz.segment(off + 1, d - 1) = 2.0 * v / s;
        // H_z = −2Q/s + 4 (Qz)(Qz)ᵀ/s², Q = diag(1, −I).
        auto qz = qz_buf.head(d);
        qz[0] = u;
        qz.tail(d - 1) = -v;
        const auto Ab = A.middleRows(off, d);
        qzA.noalias() = qz.transpose() * Ab;
        WA.middleRows(off, d).noalias() = (4.0 / (s * s)) * qz * qzA;
        WA.row(off) -= (2.0 / s) * Ab.row(0);
        WA.middleRows(off + 1, d - 1) += (2.0 / s) * Ab.middleRows(1, d - 1);
      }
      off += d;
    }
  };

  // Exact change of Σψ between z and znew (sum of log ratios: no cancellation at large τ).
  auto barrier_change = [&](const Eigen::VectorXd& za, const Eigen::VectorXd& zb) {
    double change = 0.0;
    int off = 0;
    for (int d : dims) {
      change -= std::log(ConeSlackMeasure(zb.segment(off, d), d) /
                         ConeSlackMeasure(za.segment(off, d), d));
      off += d;
    }
    return change;
  };

  // Newton system at the current z and tau: fills grad, H (factored in ldlt) and dx.
  auto newton_direction = [&]() -> bool {
    barrier_derivatives(z);
    grad = -tau * problem.c + A.transpose() * gz;
    H.noalias() = A.transpose() * WA;
    ldlt.compute(H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) {
      const double ridge = 1e-14 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
      H.diagonal().array() += ridge;
      ldlt.compute(H);
      if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return false;
    }
    dx = -ldlt.solve(grad);
    return dx.allFinite();
  };

  int steps = 0;
  bool converged = false;
  bool trouble = false;
  bool stalled_last = false;  // the final centring ended in a stalled line search
  const double loose = 1e-3;  // λ²/2 ending an intermediate centring (long-step path following)
  while (steps < options.max_newton_steps) {
    const bool last = theta / tau <= options.gap_tolerance;
    const double tol = last ? options.centering_tolerance : loose;
    bool centred = false;
    double prev_lambda2 = std::numeric_limits<double>::infinity();
    while (steps < options.max_newton_steps) {
      if (!newton_direction()) {
        trouble = true;
        break;
      }
      const double lambda2 = std::max(0.0, -grad.dot(dx));
      ++steps;
      dz.noalias() = A * dx;
      if (lambda2 / 2.0 <= tol) {
        centred = true;
        znew = z + dz;
        if (StrictlyInterior(znew, dims)) {
          result.x += dx;
          z = znew;
        }
        break;
      }
      // Inside the quadratic-convergence region take the full step; if it no longer halves λ², the
      // rounding floor is reached and the point is as centred as double precision allows.
      if (lambda2 < 1e-5) {
        if (lambda2 >= 0.5 * prev_lambda2) {
          centred = true;
          break;
        }
        prev_lambda2 = lambda2;
        znew = z + dz;
        if (StrictlyInterior(znew, dims)) {
          result.x += dx;
          z = znew;
          continue;
        }
      }
      prev_lambda2 = lambda2;
      // Backtracking line search on F = −τ cᵀx + Σψ, kept strictly interior.
      double alpha = 1.0;
      int backtracks = 0;
      bool accepted = false;
      for (; backtracks < 60; ++backtracks, alpha *= 0.5) {
        znew = z + alpha * dz;
        if (!StrictlyInterior(znew, dims)) continue;
        const double dF = -tau * alpha * problem.c.dot(dx) + barrier_change(z, znew);
        if (dF <= -0.25 * alpha * lambda2) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        // No measurable decrease: rounding dominates, the point is taken as centred, but the stall is
        // recorded (the final gap is then unproven: status kStalled).
        if (lambda2 < 1e-4) {
          centred = true;
          ++result.stalled_line_searches;
          stalled_last = last;
          break;
        }
        trouble = true;
        break;
      }
      result.x += alpha * dx;
      z = znew;
    }
    if (trouble || !centred) break;
    ++result.centering_steps;
    if (last) {
      converged = true;
      break;
    }
    // Predictor along the central path: dx/dτ = H⁻¹ c, then increase τ.
    const double tau_next = tau * options.tau_growth;
    if (newton_direction()) {
      const Eigen::VectorXd tangent = ldlt.solve(problem.c);
      if (tangent.allFinite()) {
        const Eigen::VectorXd dzt = A * tangent;
        // x(τ) ≈ x* + a/τ on the central path: x(τ') − x(τ) ≈ (dx/dτ) τ (τ' − τ)/τ'.
        double step = tau * (tau_next - tau) / tau_next;
        for (int k = 0; k < 30; ++k, step *= 0.5) {
          znew = z + step * dzt;
          if (StrictlyInterior(znew, dims)) {
            result.x += step * tangent;
            z = znew;
            break;
          }
        }
      }
    }
    tau = tau_next;
  }

  // Dual certificate. With the Newton step dx at the final point, ζ = −(∇ψ(z) + ∇²ψ(z) A dx)/τ makes
  // c + Aᵀζ = −(∇F + H dx)/τ vanish to rounding; fall back to −∇ψ(z)/τ if it leaves the dual cone.
  barrier_derivatives(z);
  result.dual = -gz / tau;
  {
    grad = -tau * problem.c + A.transpose() * gz;
    H.noalias() = A.transpose() * WA;
    ldlt.compute(H);
    if (ldlt.info() == Eigen::Success) {
      dx = -ldlt.solve(grad);
      Eigen::VectorXd zeta = -(gz + WA * dx) / tau;
      if (zeta.allFinite()) {
        // Project each block on its (self-dual) cone: a perturbation of the order of the rounding
        // noise in the inactive cones, so the residual stays at rounding level.
        int off = 0;
        for (int d : dims) {
          double& z0 = zeta[off];
          if (d == 1) {
            z0 = std::max(0.0, z0);
          } else {
            auto zv = zeta.segment(off + 1, d - 1);
            const double nv = zv.norm();
            if (nv <= z0) {
            } else if (nv <= -z0) {
              z0 = 0.0;
              zv.setZero();
            } else {
              const double a = 0.5 * (z0 + nv);
              zv *= a / nv;
              z0 = a;
            }
          }
          off += d;
        }
        result.dual = zeta;
      }
      // The step itself is tiny; take it when it stays interior.
      znew = z + A * dx;
      if (dx.allFinite() && StrictlyInterior(znew, dims)) {
        result.x += dx;
        z = znew;
      }
    }
  }
  result.dual_value = result.dual.dot(problem.b);
  result.dual_residual = (problem.c + A.transpose() * result.dual).cwiseAbs().maxCoeff();
  result.value = problem.c.dot(result.x);
  result.gap = theta / tau;
  result.newton_steps = steps;
  result.status = converged ? (stalled_last ? SocpStatus::kStalled : SocpStatus::kOptimal)
                            : (trouble ? SocpStatus::kNumericalIssue : SocpStatus::kIterationLimit);
  return result;
}

}  // namespace graspq::quality
