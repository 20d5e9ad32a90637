#pragma once
/// \file
/// The pre-shape part of the search space: an activation vector z (size nz) mapped to joint values q.
///  - Synergy pre-shape (hands with a synergy basis): q = clamp(q0 + S(:, 0:nz) z), z_i within
///    ±`synergy_sigmas` standard deviations of the basis' posture set (explained_variance), or
///    ±`synergy_range` when the basis carries no variances.
///  - Actuator pre-shape (otherwise): q = clamp(q_open + Σ_a closing_sign_a · ratios_a · u_a) with
///    u_a ∈ [0, actuator_fraction · u_close_a], where u_close_a is the actuator input that brings its
///    first driven joint from the open posture to its closing limit. Actuators with closing_sign 0
///    (spread, scissor) range over all inputs that keep their joints within limits.
/// clamp() is the projection onto the joint limits.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"

namespace graspq::planner {

/// How the pre-shape is parametrised.
enum class PreshapeKind { kSynergy, kActuator };

/// Options of the pre-shape parametrisation.
struct PreshapeOptions {
  /// "auto" (synergy basis if the hand has one, else actuators), "actuators", or the name of a synergy
  /// basis of the hand.
  std::string mode = "auto";
  /// nz for a synergy pre-shape (1 ≤ nz ≤ basis columns); 0 = automatic: min(2, basis columns), so every
  /// hand plans with the defaults, whatever the size of its basis.
  int synergies = 0;
  double synergy_sigmas = 1.5;   ///< Half-range of z_i in standard deviations of the posture set (> 0).
  double synergy_range = 0.5;    ///< Half-range of z_i when the basis has no variances (> 0).
  double actuator_fraction = 0.5;  ///< Upper bound of u_a as a fraction of u_close_a, in (0, 1].
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// Activation → joint values (see the file comment). Immutable; const members are thread-safe.
class PreshapeModel {
 public:
  /// Throws InputError if the options are invalid, the named basis does not exist (message lists the
  /// available ones), or nz exceeds the basis columns.
  PreshapeModel(const kinematics::HandModel& hand, const PreshapeOptions& options);

  /// kSynergy or kActuator.
  PreshapeKind kind() const { return kind_; }
  /// "synergy" or "actuator".
  std::string kind_name() const;
  /// Basis name for kSynergy, "" otherwise.
  const std::string& basis() const { return basis_; }
  /// nz.
  int dimension() const { return static_cast<int>(lower_.size()); }
  /// Lower bounds of z.
  const Eigen::VectorXd& lower() const { return lower_; }
  /// Upper bounds of z.
  const Eigen::VectorXd& upper() const { return upper_; }
  /// The activation of the open hand (the point of the box closest to the open posture: 0 for
  /// actuators, 0 clamped into the box for synergies).
  const Eigen::VectorXd& open_activation() const { return open_; }
  /// The nq × nz matrix M with q = base + M z before clamping (S(:, 0:nz) or the signed actuator ratios).
  const Eigen::MatrixXd& matrix() const { return matrix_; }
  /// The nq base posture (q0 of the basis, or the open posture).
  const Eigen::VectorXd& base() const { return base_; }
  /// Joint values q (nq) for activation z, clamped into the joint limits. Throws InputError if
  /// z.size() != nz or z is not finite.
  Eigen::VectorXd JointValues(const Eigen::VectorXd& z) const;
  /// Labels of the activation coordinates ("pca[0]", ... or the actuator names).
  const std::vector<std::string>& labels() const { return labels_; }

 private:
  PreshapeKind kind_ = PreshapeKind::kActuator;
  std::string basis_;
  Eigen::VectorXd base_, lower_, upper_, open_, q_lower_, q_upper_;
  Eigen::MatrixXd matrix_;
  std::vector<std::string> labels_;
};

}  // namespace graspq::planner
