#pragma once
/// \file
/// Grasp wrench spaces GWS_S, GWS_F and GWS_U (the paper's eqs. (7), (9), (10)–(11)) as data that
/// the support functions (support.h) and the explicit method (explicit_epsilon.h) work on.
///
/// Contact j's wrench set W_j ⊂ R^6 is the image of its force set (friction cone sliced by the
/// force bound, plus the torsion interval of a soft finger) under w = [f; ((p_j − c) × f + τ_n n_j)
/// / ρ]. It always contains the origin. Then
///   GWS_S = conv(∪_j W_j),   GWS_F = ⊕_j W_j,   GWS_U = ⊕_a conv(∪_j A_aj·W_j)   (A_aj > 0).
/// All three are "sums over groups of the hull of the union of weighted contact sets": S has one
/// group with every contact at weight 1, F one group per contact, U one group per actuator (row of
/// A).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/grasp.h"
#include "graspq/quality/types.h"

namespace graspq::quality {

/// Which grasp wrench space.
enum class WrenchSpace {
  kS,  ///< Sum of contact forces bounded (one shared bound): conv of the union, eq. (7).
  kF,  ///< Every contact bounded on its own: Minkowski sum, eq. (9).
  kU,  ///< Every actuator bounded: Minkowski sum over actuators of the union of their contacts, eq.
       ///< (11).
};

/// "S" / "F" / "U".
const char* ToString(WrenchSpace space);
/// "Q_S" / "Q_F" / "Q_U".
const char* MeasureName(WrenchSpace space);

/// One contact's wrench set W_j, about the reference point c with torque radius ρ.
struct ContactWrenchSet {
  int contact_index = 0;  ///< Index in Grasp::contacts.
  /// Wrench of a world force f applied at the contact: [f; (p_j − c) × f / ρ] = force_map · f (6 ×
  /// 3).
  Eigen::Matrix<double, 6, 3> force_map = Eigen::Matrix<double, 6, 3>::Zero();
  /// Contact frame R_WC = [t1 t2 n] (ContactFrame in contact.h).
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  /// Wrench per N·m of torsion about n: [0; n / ρ]. Zero for a hard finger.
  Vector6d torsion_map = Vector6d::Zero();
  double friction = 0.0;            ///< μ.
  double torsional_friction = 0.0;  ///< γ [m] for a soft finger, 0 for a hard finger.
  double max_force = 0.0;           ///< f_max [N].
  ForceBound force_bound = ForceBound::kNormal;
  /// Linear cones only: the vertices of W_j other than the origin (6 × k). k = m edges for a hard
  /// finger, 2m for a soft finger (torsion ±γ f_n at each edge); μ = 0 collapses the edges into
  /// one. Edge j is f_max·β·(n + μ(cos θ_j t1 + sin θ_j t2)) with θ_j = 2πj/m and β = 1 for the
  /// normal bound, 1/√(1+μ²) for the magnitude bound. Empty when f_max = 0 or the cone is exact.
  Matrix6Xd vertices;
};

/// An actuator (GWS_U), the single shared bound (GWS_S) or one contact (GWS_F): the contacts it
/// reaches and the weights A_aj > 0 of their wrench sets.
struct ActuatorGroup {
  std::vector<int> contacts;    ///< Indices into WrenchSpaceModel::contacts.
  std::vector<double> weights;  ///< Same size as `contacts`, each > 0.
};

struct StaticsSpace;  // statics_force_set.h

/// Everything the support function and the explicit method need. Built by BuildWrenchSpace.
struct WrenchSpaceModel {
  WrenchSpace space = WrenchSpace::kF;
  WrenchConventions conventions;           ///< Resolved reference point, ρ, force bound, cone.
  std::vector<ContactWrenchSet> contacts;  ///< One per contact, in Grasp order.
  std::vector<ActuatorGroup> groups;       ///< S: 1, F: n_c, U: n_a.
  /// Σ over groups of the largest weighted ‖w‖ over the group's contact sets: an upper bound on ‖w‖
  /// over the GWS, used to scale numerical tolerances.
  double scale = 0.0;
  /// force_limits = statics: the space is this (contacts keep their maps and frames; `groups` is
  /// empty and the support is StaticsSupport). Null otherwise.
  std::shared_ptr<const StaticsSpace> statics;
};

/// Builds the model of GWS_space for `grasp`. Throws graspq::InputError like Grasp::Validate, and
/// if space == kU and the grasp has no actuation matrix (unless force_limits is statics, where the
/// statics define every space: statics_force_set.h).
WrenchSpaceModel BuildWrenchSpace(const Grasp& grasp, WrenchSpace space);

/// The wrench sets of `grasp`'s contacts under resolved conventions (used by BuildWrenchSpace).
std::vector<ContactWrenchSet> BuildContactWrenchSets(const Grasp& grasp,
                                                     const WrenchConventions& conventions);

/// Linear rank of the GWS (dimension of its span; the GWS contains the origin, so this is also its
/// affine dimension).
struct WrenchSpaceRank {
  int rank = 0;  ///< 0…6.
  /// σ_min / σ_max of the spanning set (0 when it is empty).
  double condition = 0.0;
  /// Unit direction of the smallest singular value: orthogonal to the span when rank < 6, so that
  /// h(u) = 0 certifies that the grasp is not force closure.
  Vector6d null_direction = Vector6d::Zero();
  /// Left singular vectors, columns ordered by decreasing singular value (6 × 6).
  Matrix6d principal_directions = Matrix6d::Identity();
};

/// The one relative degeneracy tolerance of Q_ε: a wrench set is `degenerate` when a direction is
/// missing from it at this level, relative to its own size. It is used by the rank test (σ_i ≤
/// kDegeneracyTolerance·σ_max counts as missing) and by ComputeEpsilon's initial polytope (a GWS
/// whose width h(u) + h(−u) along some direction u is ≤ kDegeneracyTolerance·scale is degenerate),
/// so that no wrench set passes one test and fails the other (docs/measures.md, "Q_ε").
inline constexpr double kDegeneracyTolerance = 1e-9;

/// Relative singular-value threshold below which a direction is counted as missing (rank < 6):
/// the shared kDegeneracyTolerance.
inline constexpr double kRankTolerance = kDegeneracyTolerance;

/// Rank of the GWS from the singular values of a spanning set (the cone vertices, or for an exact
/// cone the frame columns t1, t2 (if μ > 0), n and the torsion column (if γ > 0), of each contact
/// with f_max > 0 that some group reaches): rank counts σ_i > kRankTolerance·σ_max.
WrenchSpaceRank ComputeWrenchSpaceRank(const WrenchSpaceModel& model);

/// Number of points the explicit method enumerates: S: 1 + Σ_j k_j; F: Π_j (1 + k_j);
/// U: Π_a (1 + Σ_{j∈a} k_j), with k_j = vertex count of contact j. Saturates at INT64_MAX.
/// Throws InputError for an exact cone (no finite point set).
std::int64_t ExplicitPointCount(const WrenchSpaceModel& model);

/// All the points of the explicit method (6 × ExplicitPointCount): every combination of one vertex
/// (or the origin) per group, summed. Throws InputError for an exact cone, or naming the count and
/// the limit if the count exceeds `max_points` (so that memory is never exhausted).
Matrix6Xd ExplicitWrenchPoints(const WrenchSpaceModel& model, std::int64_t max_points);

}  // namespace graspq::quality
