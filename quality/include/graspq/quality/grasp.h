#pragma once
/// \file
/// A grasp as a plain value (contacts, reference point, torque radius, force bound, friction-cone
/// model, optional actuation matrix), and the conventions every quality result records
/// (WrenchConventions). Definitions and citations: docs/measures.md; frames and symbols:
/// docs/notation.md.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/contact.h"
#include "graspq/quality/force_limits.h"

namespace graspq::quality {

/// What the force bound f_max of a contact limits.
enum class ForceBound {
  /// f_n ≤ f_max: the normal component (Ferrari–Canny 1992; the default). With a linear cone the
  /// edges have normal component f_max.
  kNormal,
  /// ‖f‖ ≤ f_max: the magnitude (the paper's eq. (3)). With a linear cone the edges have length
  /// f_max.
  kMagnitude,
};

/// Friction-cone model.
enum class ConeModel {
  /// Inscribed polygonal cone with `edges` edges n + μ(cos θ_j t1 + sin θ_j t2), θ_j = 2πj/m.
  kLinear,
  /// The circular cone itself, through its closed-form support function (no discretisation).
  kExact,
};

/// Friction-cone options.
struct ConeOptions {
  ConeModel model = ConeModel::kLinear;  ///< Linear (default) or exact.
  int edges = 8;                         ///< m, edges of a linear cone (≥ 3); ignored for kExact.
  /// Throws graspq::InputError naming "cone.edges" if a linear cone has fewer than 3 or more than
  /// 4096 edges.
  void Validate() const;
};

/// What the grasp knows about the object, when an object is known (the planner fills this in; a
/// grasp read from contacts alone has none). Sets the default reference point and torque radius.
struct ObjectSummary {
  Eigen::Vector3d p_WCm = Eigen::Vector3d::Zero();  ///< Centre of mass of the object, world [m].
  /// Largest distance from the centre of mass to the object surface [m] (> 0).
  double surface_radius = 0.0;
};

/// A grasp: everything the wrench-space measures need, as values (no back-pointers).
struct Grasp {
  std::vector<Contact> contacts;  ///< nc ≥ 1 contacts (world frame, SI units).
  /// Reference point c about which moments are taken, world [m]. Default (std::nullopt): the
  /// object's centre of mass if `object` is set, else the centroid of the contact points.
  std::optional<Eigen::Vector3d> reference_point;
  /// Torque radius ρ [m] (moments are divided by ρ so all wrench components are in N). Default
  /// (std::nullopt): object->surface_radius if an object is known and c is its centre of mass
  /// (no explicit reference point), else the largest distance from c to a contact point.
  std::optional<double> torque_radius;
  ForceBound force_bound = ForceBound::kNormal;  ///< What f_max bounds.
  ConeOptions cone;                              ///< Friction-cone model.
  /// Actuation matrix A, n_a × n_c, entries ≥ 0: actuator a delivers at most A_aj·f_max,j at
  /// contact j (0/1 entries: the paper's eqs. (10)–(11); other values: transmission ratios). A = I
  /// gives GWS_F, A = [1 … 1] gives GWS_S. Needed only for GWS_U.
  std::optional<Eigen::MatrixXd> actuation;
  std::optional<ObjectSummary> object;  ///< Set when an object is known.
  /// Where the force bounds come from: kGiven / kPaper use Contact::max_force (the label records
  /// which); kStatics uses `statics` (and then Contact::max_force is ignored; caps are in
  /// HandStatics::contact_caps). Default kGiven.
  ForceLimitModel force_limits = ForceLimitModel::kGiven;
  /// The hand's statics; set exactly when force_limits == kStatics (force_limits.h).
  std::optional<HandStatics> statics;

  /// Validates the contacts (Contact::Validate), the cone options, the reference point and torque
  /// radius (finite, ρ > 0), the object summary and the actuation matrix (shape n_a × n_c with n_a
  /// ≥ 1, finite non-negative entries, every contact reached by an actuator). Throws
  /// graspq::InputError naming the field ("actuation[1][2]", "contact 3: friction", ...) and the
  /// offending value.
  void Validate() const;
};

/// Where the reference point came from.
enum class ReferencePointSource {
  kGiven,               ///< Grasp::reference_point.
  kObjectCenterOfMass,  ///< Grasp::object->p_WCm.
  kContactCentroid,     ///< Centroid of the contact points.
};

/// Where the torque radius came from.
enum class TorqueRadiusSource {
  kGiven,               ///< Grasp::torque_radius.
  kObjectSurface,       ///< Grasp::object->surface_radius (c is the centre of mass).
  kMaxContactDistance,  ///< Largest distance from c to a contact point.
};

/// The conventions a wrench-space result was computed with. Every quality result carries one.
struct WrenchConventions {
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  ///< c, world [m].
  ReferencePointSource reference_point_source = ReferencePointSource::kContactCentroid;
  double torque_radius = 1.0;  ///< ρ [m]; the wrench is w = [f; (p − c) × f / ρ], in N.
  TorqueRadiusSource torque_radius_source = TorqueRadiusSource::kMaxContactDistance;
  ForceBound force_bound = ForceBound::kNormal;
  ConeOptions cone;
  ForceLimitModel force_limits = ForceLimitModel::kGiven;  ///< Grasp::force_limits.
};

/// Resolves the defaults of `grasp` into explicit conventions (see Grasp for the rules). Validates
/// the grasp first (throws like Grasp::Validate); throws InputError if the default torque radius
/// would be 0 (a single contact at the reference point).
WrenchConventions ResolveConventions(const Grasp& grasp);

/// "normal" / "magnitude".
const char* ToString(ForceBound bound);
/// "linear" / "exact".
const char* ToString(ConeModel model);
/// "given" / "object_center_of_mass" / "contact_centroid".
const char* ToString(ReferencePointSource source);
/// "given" / "object_surface" / "max_contact_distance".
const char* ToString(TorqueRadiusSource source);
/// "hard_finger" / "soft_finger".
const char* ToString(ContactModel model);

}  // namespace graspq::quality
