#pragma once
/// \file
/// Postural synergies (Santello et al. 1998): PCA of a posture set, user-supplied matrices, and the
/// activation q = q0 + S z.

#include <string>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics {

/// PCA of postures (nq × n_p, one posture per column, n_p ≥ 2): q0 = mean; S = eigenvectors of the
/// sample covariance C = (1/(n_p − 1)) Σ (q_i − q0)(q_i − q0)ᵀ, sorted by decreasing eigenvalue, unit
/// length, sign fixed so that the entry of largest magnitude is positive (the first such on ties);
/// explained_variance = the eigenvalues [rad²]. nz_max = number of columns kept (-1: min(nq, n_p − 1)).
/// Throws InputError on fewer than 2 postures, non-finite entries, or nz_max > nq.
SynergyBasis ComputePcaSynergies(const Eigen::MatrixXd& postures, int nz_max = -1,
                                 const std::string& name = "pca");

/// Fraction of the posture set's total variance explained by each column: explained_variance /
/// total_variance. Throws InputError if the basis has no variances (user matrices).
Eigen::VectorXd ExplainedVarianceRatio(const SynergyBasis& basis);

/// Columns 0..nz−1 of the named basis (nq × nz). Throws InputError if the name is unknown or
/// nz is outside 1..nz_max.
Eigen::MatrixXd SynergyMatrix(const HandModel& model, const std::string& basis_name, int nz);

/// q = q0 + S(:, 0:nz) z with nz = z.size(). Throws InputError if z is longer than the basis.
Eigen::VectorXd SynergyPosture(const SynergyBasis& basis, const Eigen::VectorXd& z);

/// The postures of the model as an nq × n_p matrix (one per column, HandModel::postures order).
Eigen::MatrixXd PostureMatrix(const HandModel& model);

/// Loads a matrix from a JSON or YAML file (by extension .json / .yaml / .yml): either the top-level
/// value or the field `key` (dotted path "a.b" for nested objects, a number selects a list element:
/// "per_nz.1.S") is a list of rows of numbers. A list
/// of numbers is read as a column. Throws InputError naming the file and field on missing keys, ragged
/// rows, non-numbers (JSON null = NaN is rejected).
Eigen::MatrixXd LoadMatrixFile(const std::string& path, const std::string& key = "");

/// A synergy basis from a user matrix file (e.g. the 20 × 15 Santello S_full of the SynGrasp reference
/// data: LoadSynergyFile(model, ".../precision5_ftip.json", "S_full", q0)). Throws InputError if the
/// matrix does not have nq rows or q0 not nq entries.
SynergyBasis LoadSynergyFile(const HandModel& model, const std::string& path, const std::string& key,
                             const Eigen::VectorXd& q0, const std::string& name = "user");

/// The YAML text of one `synergies:` list entry of the sidecar for `basis` (round-trips through
/// LoadHand to 17 significant digits); joint names are used for q0 keys.
std::string SynergyBasisYaml(const HandModel& model, const SynergyBasis& basis);

}  // namespace graspq::kinematics
