#pragma once
/// \file
/// A contact between a hand and an object, as plain values (no back-pointers to a hand or an object).
/// Frames and units: see docs/notation.md. All vectors are in world (W) components, SI units.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace graspq::quality {

/// Contact model.
enum class ContactModel {
  kHardFinger,  ///< Point contact with friction: 3 force components, ‖f_t‖ ≤ μ f_n.
  kSoftFinger,  ///< Adds a torsional moment about the normal: |τ_n| ≤ γ f_n (γ = torsional_friction).
};

/// One contact. The force is the one the hand exerts on the object.
struct Contact {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< Contact point in world [m].
  Eigen::Vector3d n_WC = Eigen::Vector3d::UnitZ(); ///< Inward unit normal (into the object), world.
  /// Optional first tangent t1 (world). If absent, DefaultTangent(n_WC) is used. t2 = n × t1.
  std::optional<Eigen::Vector3d> t1_WC;
  double friction = 0.5;            ///< Coulomb friction coefficient μ ≥ 0.
  double max_force = 1.0;           ///< Force bound f_max ≥ 0 [N] (on f_n or ‖f‖, see ForceBound).
  double torsional_friction = 0.0;  ///< γ ≥ 0 [m]; used only by kSoftFinger.
  ContactModel model = ContactModel::kHardFinger;
  std::string finger;  ///< Label carried to outputs (e.g. "index").
  std::string link;    ///< Label carried to outputs (e.g. "index_distal").

  /// Throws graspq::InputError naming "contact <index>" and the field if a value is invalid
  /// (non-finite, zero-length normal, negative μ, f_max or γ, tangent not orthogonal to n).
  void Validate(int index) const;
};

/// The default first tangent for an inward normal n (unit): t1 = unit(n × a) where a is the world axis
/// with the smallest |n_k| (the first on ties). Same rule as the SynGrasp reference data README.
Eigen::Vector3d DefaultTangent(const Eigen::Vector3d& n);

/// The contact frame R_WC = [t1 t2 n] (columns, world components); n normalised, t1 orthogonalised
/// against n (Gram–Schmidt) if given, t2 = n × t1. Right-handed and orthonormal.
Eigen::Matrix3d ContactFrame(const Contact& contact);

/// Validates every contact (see Contact::Validate) and throws if the list is empty.
void ValidateContacts(const std::vector<Contact>& contacts);

}  // namespace graspq::quality
