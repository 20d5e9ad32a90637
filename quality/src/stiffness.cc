#include "graspq/quality/stiffness.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "graspq/common/error.h"

namespace graspq::quality {

ContactStiffness ContactStiffness::Uniform(double tangential, double normal) {
  ContactStiffness s;
  s.tangential = tangential;
  s.normal = normal;
  return s;
}

ContactStiffness ContactStiffness::Full(const Eigen::MatrixXd& matrix) {
  ContactStiffness s;
  s.full = matrix;
  return s;
}

void ValidateSpd(const Eigen::MatrixXd& m, const char* what) {
  GRASPQ_THROW_UNLESS(m.rows() == m.cols(), what, ": must be square, got ", m.rows(), " x ",
                      m.cols());
  GRASPQ_THROW_UNLESS(m.rows() > 0, what, ": is empty");
  GRASPQ_THROW_UNLESS(m.allFinite(), what, ": has non-finite entries");
  const double scale = m.cwiseAbs().maxCoeff();
  const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
  GRASPQ_THROW_UNLESS(asym <= 1e-9 * scale, what, ": is not symmetric (max |M - Mᵀ| = ", asym, ")");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (m + m.transpose()),
                                                     Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff();
  const double hi = eig.eigenvalues().maxCoeff();
  GRASPQ_THROW_UNLESS(hi > 0.0 && lo > 1e-12 * hi, what,
                      ": is not positive definite (eigenvalues from ", lo, " to ", hi, ")");
}

Eigen::MatrixXd ContactStiffnessMatrix(const std::vector<Contact>& contacts,
                                       const ContactStiffness& stiffness) {
  const int nc = static_cast<int>(contacts.size());
  if (stiffness.full) {
    const Eigen::MatrixXd& m = *stiffness.full;
    GRASPQ_THROW_UNLESS(m.rows() == 3 * nc && m.cols() == 3 * nc,
                        "contact_stiffness: expected a ", 3 * nc, " x ", 3 * nc, " matrix for ", nc,
                        " contacts, got ", m.rows(), " x ", m.cols());
    ValidateSpd(m, "contact_stiffness");
    return 0.5 * (m + m.transpose());
  }
  GRASPQ_THROW_UNLESS(stiffness.per_contact.empty() ||
                          static_cast<int>(stiffness.per_contact.size()) == nc,
                      "contact_stiffness: ", stiffness.per_contact.size(),
                      " per-contact entries for ", nc, " contacts");
  Eigen::MatrixXd Ks = Eigen::MatrixXd::Zero(3 * nc, 3 * nc);
  for (int i = 0; i < nc; ++i) {
    const Eigen::Vector2d k = stiffness.per_contact.empty()
                                  ? Eigen::Vector2d(stiffness.tangential, stiffness.normal)
                                  : stiffness.per_contact[i];
    GRASPQ_THROW_UNLESS(std::isfinite(k[0]) && k[0] > 0.0 && std::isfinite(k[1]) && k[1] > 0.0,
                        "contact_stiffness: contact ", i,
                        ": stiffnesses must be finite and > 0, got k_t = ", k[0], ", k_n = ", k[1]);
    const Eigen::Matrix3d R = ContactFrame(contacts[i]);
    const Eigen::Vector3d d(k[0], k[0], k[1]);
    Ks.block<3, 3>(3 * i, 3 * i) = R * d.asDiagonal() * R.transpose();
  }
  return Ks;
}

Eigen::MatrixXd ComputeContactCompliance(const Eigen::MatrixXd& Ks, const Eigen::MatrixXd& J,
                                         const Eigen::MatrixXd& Kq) {
  GRASPQ_THROW_UNLESS(J.rows() == Ks.rows(), "hand_jacobian: has ", J.rows(),
                      " rows but the contact stiffness is ", Ks.rows(), " x ", Ks.cols(),
                      " (expected 3·nc rows)");
  GRASPQ_THROW_UNLESS(Kq.rows() == J.cols() && Kq.cols() == J.cols(), "joint_stiffness: expected ",
                      J.cols(), " x ", J.cols(), " for a Jacobian with ", J.cols(),
                      " columns, got ", Kq.rows(), " x ", Kq.cols());
  GRASPQ_THROW_UNLESS(J.allFinite(), "hand_jacobian: has non-finite entries");
  ValidateSpd(Ks, "contact_stiffness");
  ValidateSpd(Kq, "joint_stiffness");
  const Eigen::LLT<Eigen::MatrixXd> ks(Ks);
  const Eigen::LLT<Eigen::MatrixXd> kq(Kq);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(Ks.rows(), Ks.rows());
  Eigen::MatrixXd C = ks.solve(I) + J * kq.solve(J.transpose());
  return 0.5 * (C + C.transpose());
}

Eigen::MatrixXd ComputeGraspStiffness(const Eigen::MatrixXd& Ks, const Eigen::MatrixXd& J,
                                      const Eigen::MatrixXd& Kq) {
  const Eigen::MatrixXd C = ComputeContactCompliance(Ks, J, Kq);
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  Eigen::MatrixXd K = llt.solve(Eigen::MatrixXd::Identity(C.rows(), C.cols()));
  return 0.5 * (K + K.transpose());
}

std::optional<Eigen::MatrixXd> ComputeWeightedRightInverse(const Eigen::MatrixXd& G,
                                                           const Eigen::MatrixXd& K) {
  GRASPQ_THROW_UNLESS(G.rows() == 6, "grasp matrix: expected 6 rows, got ", G.rows());
  GRASPQ_THROW_UNLESS(K.rows() == G.cols() && K.cols() == G.cols(), "stiffness: expected ",
                      G.cols(), " x ", G.cols(), ", got ", K.rows(), " x ", K.cols());
  const Eigen::MatrixXd KGt = K * G.transpose();
  const Eigen::MatrixXd GKGt = G * KGt;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(GKGt, Eigen::EigenvaluesOnly);
  const double hi = eig.eigenvalues().maxCoeff();
  if (!(hi > 0.0) || !(eig.eigenvalues().minCoeff() > 1e-12 * hi)) return std::nullopt;
  const Eigen::LLT<Eigen::MatrixXd> llt(GKGt);
  return Eigen::MatrixXd(llt.solve(KGt.transpose()).transpose());
}

double MaxSingularValue(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  if (m.cols() <= m.rows()) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m.transpose() * m, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m * m.transpose(), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

}  // namespace graspq::quality
