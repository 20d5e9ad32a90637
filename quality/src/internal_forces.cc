#include "graspq/quality/internal_forces.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/quality/stiffness.h"

namespace graspq::quality {

void InternalForceOptions::Validate() const {
  GRASPQ_THROW_UNLESS(relative_tolerance > 0.0 && relative_tolerance < 1.0,
                      "internal forces: relative_tolerance must be in (0, 1), got ",
                      relative_tolerance);
}

Eigen::MatrixXd Projector(const Eigen::MatrixXd& orthonormal_basis) {
  return orthonormal_basis * orthonormal_basis.transpose();
}

InternalForceBasis ComputeControllableInternalForces(const Eigen::MatrixXd& G,
                                                     const Eigen::MatrixXd& K,
                                                     const Eigen::MatrixXd& JS,
                                                     const InternalForceOptions& options) {
  options.Validate();
  const long m = G.cols();
  GRASPQ_THROW_UNLESS(G.rows() == 6, "internal forces: G must have 6 rows, got ", G.rows());
  GRASPQ_THROW_UNLESS(K.rows() == m && K.cols() == m, "internal forces: K must be ", m, " x ", m,
                      ", got ", K.rows(), " x ", K.cols());
  GRASPQ_THROW_UNLESS(JS.rows() == m, "internal forces: J·S must have ", m, " rows, got ",
                      JS.rows());
  GRASPQ_THROW_UNLESS(G.allFinite() && K.allFinite() && JS.allFinite(),
                      "internal forces: non-finite input");
  const double tol = options.relative_tolerance;

  InternalForceBasis out;
  // rank(G) from its singular values (an SVD of the 6 × m matrix: accurate to ~ε σ_max, unlike the
  // eigenvalues of G Gᵀ which only resolve σ down to √ε σ_max).
  {
    Eigen::JacobiSVD<Eigen::MatrixXd> gsvd(G);
    const Eigen::VectorXd& sv = gsvd.singularValues();
    out.rank_grasp_matrix = 0;
    for (int i = 0; i < sv.size(); ++i) out.rank_grasp_matrix += sv[i] > tol * sv[0] ? 1 : 0;
  }
  if (m == 0 || JS.cols() == 0) {
    out.basis = Eigen::MatrixXd::Zero(m, 0);
    out.singular_values = Eigen::VectorXd::Zero(0);
    return out;
  }

  // P = I − K Gᵀ (G K Gᵀ)⁺ G, with the pseudo-inverse from the 6 × 6 eigen-decomposition.
  const Eigen::MatrixXd KGt = K * G.transpose();
  const Eigen::Matrix<double, 6, 6> GKGt = G * KGt;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(GKGt);
  const Eigen::Matrix<double, 6, 1> lam = eig.eigenvalues();
  const double lmax = lam.cwiseAbs().maxCoeff();
  Eigen::Matrix<double, 6, 1> inv = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 6; ++i) {
    // GKGᵀ's eigenvalues scale like σ(G)²: use the squared tolerance.
    if (lmax > 0.0 && lam[i] > tol * tol * lmax) inv[i] = 1.0 / lam[i];
  }
  const Eigen::Matrix<double, 6, 6> pinv =
      eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  Eigen::MatrixXd P = -KGt * pinv * G;
  P.diagonal().array() += 1.0;

  const Eigen::MatrixXd KJS = K * JS;
  const Eigen::MatrixXd X = P * KJS;
  const double scale = MaxSingularValue(P) * MaxSingularValue(KJS);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinU);
  out.singular_values = svd.singularValues();
  out.threshold = tol * scale;
  int d = 0;
  for (int i = 0; i < out.singular_values.size(); ++i) {
    if (out.singular_values[i] > out.threshold) ++d;
  }
  out.dimension = d;
  out.basis = svd.matrixU().leftCols(d);
  if (out.threshold > 0.0) {
    if (d > 0) out.smallest_kept_ratio = out.singular_values[d - 1] / out.threshold;
    if (d < out.singular_values.size()) {
      out.largest_dropped_ratio = out.singular_values[d] / out.threshold;
    }
  }
  return out;
}

}  // namespace graspq::quality
