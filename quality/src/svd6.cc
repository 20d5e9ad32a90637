// GCC 12 reports -Wmaybe-uninitialized false positives inside Eigen 3.4's JacobiSVD (in its QR
// preconditioner and SSE paths); they are confined to this translation unit.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "svd6.h"

#include <Eigen/SVD>

namespace graspq::quality::internal {

void LeftSingular6(const Eigen::MatrixXd& M, Vector6d* sigma, Matrix6d* U) {
  sigma->setZero();
  if (M.cols() == 0) {
    U->setIdentity();
    return;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU);
  const Eigen::VectorXd& s = svd.singularValues();
  for (Eigen::Index k = 0; k < s.size(); ++k) (*sigma)[k] = s[k];
  *U = svd.matrixU();
}

}  // namespace graspq::quality::internal
