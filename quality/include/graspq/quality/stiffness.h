#pragma once
/// \file
/// Contact stiffness, grasp (contact-equivalent) stiffness and the stiffness-weighted right inverse of
/// the grasp matrix (Pozzi, Malvezzi, Prattichizzo, RA-L 2017, Sec. IV; Prattichizzo et al. 2012).
/// All matrices act on stacked contact forces/displacements in world components, contact-major
/// (rows 3i … 3i+2 belong to contact i), SI units: N/m for contact stiffness, N·m/rad for joints.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/contact.h"

namespace graspq::quality {

/// The contact stiffness Ks, 3·nc × 3·nc [N/m]. Either per-contact values in the contact frame
/// (diag(k_t, k_t, k_n) in [t1 t2 n], rotated to world) or a full symmetric positive definite matrix in
/// world components.
struct ContactStiffness {
  double tangential = 1000.0;  ///< k_t [N/m] used when neither `per_contact` nor `full` is given.
  double normal = 1000.0;      ///< k_n [N/m] used when neither `per_contact` nor `full` is given.
  /// Optional (k_t, k_n) per contact [N/m]; size must equal the number of contacts.
  std::vector<Eigen::Vector2d> per_contact;
  /// Optional full 3·nc × 3·nc SPD matrix in world components; overrides the other fields.
  std::optional<Eigen::MatrixXd> full;

  /// Ks = (k_t, k_t, k_n) for every contact.
  static ContactStiffness Uniform(double tangential, double normal);
  /// Ks = the given world matrix (3·nc × 3·nc, SPD).
  static ContactStiffness Full(const Eigen::MatrixXd& matrix);
};

/// Builds Ks (3·nc × 3·nc, world components, N/m) for `contacts`: block i = R_i diag(k_t, k_t, k_n) R_iᵀ
/// with R_i = ContactFrame(contacts[i]), or the full matrix.
/// Throws InputError if a stiffness is not finite and > 0, `per_contact` has the wrong size, or the full
/// matrix has the wrong shape, is not symmetric or not positive definite.
Eigen::MatrixXd ContactStiffnessMatrix(const std::vector<Contact>& contacts,
                                       const ContactStiffness& stiffness);

/// Throws InputError naming `what` unless `m` is square, finite, symmetric (to 1e-9 relative) and
/// positive definite (Cholesky succeeds and the smallest eigenvalue exceeds 1e-12 · the largest).
void ValidateSpd(const Eigen::MatrixXd& m, const char* what);

/// Contact-level compliance C = Ks⁻¹ + J Kq⁻¹ Jᵀ [m/N], 3·nc × 3·nc. J is 3·nc × nq (world components,
/// m/rad), Kq nq × nq [N·m/rad]. The compliance is the natural object for contact-state reduction
/// (the PGR's sliding/detached contacts): the reduced stiffness is (Mᵀ C M)⁻¹.
/// Throws InputError on shape mismatches or non-SPD Ks/Kq.
Eigen::MatrixXd ComputeContactCompliance(const Eigen::MatrixXd& Ks, const Eigen::MatrixXd& J,
                                         const Eigen::MatrixXd& Kq);

/// Grasp stiffness K = (Ks⁻¹ + J Kq⁻¹ Jᵀ)⁻¹ [N/m], 3·nc × 3·nc (the "contact equivalent" stiffness of
/// SynGrasp's K_contact_eq). Same arguments and errors as ComputeContactCompliance.
Eigen::MatrixXd ComputeGraspStiffness(const Eigen::MatrixXd& Ks, const Eigen::MatrixXd& J,
                                      const Eigen::MatrixXd& Kq);

/// Stiffness-weighted right inverse G_K^R = K Gᵀ (G K Gᵀ)⁻¹ (3·nc × 6), so that G·G_K^R = I₆.
/// f = −G_K^R w is the contact force that the compliant grasp settles to under an external wrench w
/// (no internal forces). Returns std::nullopt if rank(G) < 6 (G K Gᵀ is singular to relative 1e-12).
/// Throws InputError if the sizes do not match.
std::optional<Eigen::MatrixXd> ComputeWeightedRightInverse(const Eigen::MatrixXd& G,
                                                           const Eigen::MatrixXd& K);

/// Largest singular value of a matrix (σ_max), e.g. of G_K^R in the PCR denominator.
double MaxSingularValue(const Eigen::MatrixXd& m);

}  // namespace graspq::quality
