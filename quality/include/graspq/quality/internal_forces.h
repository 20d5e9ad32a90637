#pragma once
/// \file
/// Controllable internal forces (Pozzi, Malvezzi, Prattichizzo, RA-L 2017, eq. (20); Prattichizzo,
/// Malvezzi, Gabiccini, Bicchi, IJRR 2012): the internal forces (G f = 0) that the hand can produce by
/// moving its joints or synergies,
///
///     E = N(G) ∩ (R(K J S) + R(K Gᵀ)),
///
/// computed as the range of (I − G_K^R G) K J S, where I − G_K^R G = I − K Gᵀ (G K Gᵀ)⁺ G is the
/// projector onto N(G) along R(K Gᵀ). A rank-revealing SVD with a scaled tolerance decides the dimension.
/// Force components are whatever coordinates G, K and J use (world, contact-major, for full contacts;
/// reduced coordinates for the PGR's contact-state combinations).

#include <Eigen/Core>

namespace graspq::quality {

/// Options of ComputeControllableInternalForces.
struct InternalForceOptions {
  /// A singular value σ of (I − G_K^R G) K J S counts iff σ > relative_tolerance · ‖I − G_K^R G‖₂ ·
  /// ‖K J S‖₂ (the largest magnitude a column could have). Same tolerance decides rank(G) relative to
  /// σ_max(G).
  double relative_tolerance = 1e-9;

  /// Throws InputError unless 0 < relative_tolerance < 1.
  void Validate() const;
};

/// The basis and the rank decisions behind it.
struct InternalForceBasis {
  Eigen::MatrixXd basis;            ///< m × d, orthonormal columns spanning E (m = force coordinates).
  int dimension = 0;                ///< d = dim E.
  int rank_grasp_matrix = 0;        ///< rank(G) with the same relative tolerance.
  Eigen::VectorXd singular_values;  ///< Of (I − G_K^R G) K J S, descending (nz entries, or m if fewer).
  double threshold = 0.0;           ///< Absolute cut applied to singular_values.
  /// Smallest kept / largest discarded singular value over the threshold scale (≥ 1 / ≤ 1); tells how
  /// clear-cut the rank decision was. 0 when there is nothing on that side.
  double smallest_kept_ratio = 0.0;
  double largest_dropped_ratio = 0.0;
};

/// Computes E for grasp matrix G (6 × m), stiffness K (m × m, SPD) and actuation map JS = J·S (m × nz;
/// J alone when fully actuated). Throws InputError on size mismatches, non-finite input or bad options.
/// When rank(G) < 6 the same definition is evaluated with the pseudo-inverse of G K Gᵀ.
InternalForceBasis ComputeControllableInternalForces(const Eigen::MatrixXd& G,
                                                     const Eigen::MatrixXd& K,
                                                     const Eigen::MatrixXd& JS,
                                                     const InternalForceOptions& options = {});

/// Orthogonal projector B Bᵀ onto the span of an orthonormal basis B (compare subspaces, not bases).
Eigen::MatrixXd Projector(const Eigen::MatrixXd& orthonormal_basis);

}  // namespace graspq::quality
