#pragma once
/// \file
/// The wrench spaces of force_limits = statics (docs/measures.md, "Force limits from the hand's
/// statics"). Contacts are grouped by the joints they share (through the Jacobians and the columns
/// of T and N, force_limits.h); each group's force set is a polytope in the cone-edge coefficients
/// λ ≥ 0 (f_i = Σ_k λ_ik e_ik), and its wrench set is its image under the grasp map. Then
///   U = ⊕_g W_g            (the hand's statics: joints, actuators, structure, caps),
///   F = ⊕_g W_g^joints     (every joint independently driven: joint limits and caps only),
///   S = conv ∪_i W_i^alone (one contact loaded at a time under the hand's statics),
/// so that S ⊆ U ⊆ F, and splitting a contact into coincident copies changes none of them.
/// Supports are small LPs (GLPK, behind src/lp.h), one per group and query, certified:
///  - the support point is the vertex of the LP's optimal basis recomputed in double, clipped to
///    λ ≥ 0 and scaled into every inequality (equality rows, from adaptive transmissions, hold up
///    to rounding of that basis solve);
///  - the value is a dual bound Σ_r π_r·bound_r for multipliers π repaired to be dual feasible with a
///    per-group certificate of boundedness, so it is never below the true support.
/// Linear cones and hard-finger contacts only.

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/contact.h"
#include "graspq/quality/force_limits.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/types.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::quality {

namespace internal {
class StaticsLp;
}

/// One LP block: the force set of a group (or of one contact alone, for S).
struct StaticsBlock {
  std::vector<int> contacts;  ///< Contacts whose edge coefficients are the LP's columns.
  Matrix6Xd generators;       ///< 6 × n wrench per unit coefficient (column order = LP columns).
  /// Certified upper bound on Σ λ over the block (largest sum of normal forces, or of magnitudes).
  double coefficient_bound = 0.0;
  bool bounded = true;                     ///< False if some coefficient is unbounded.
  std::shared_ptr<internal::StaticsLp> lp; ///< The LP with its mutex (thread-safe queries).
};

/// A statics wrench space. Queries are thread-safe (each block's LP is guarded by a mutex);
/// counters are atomic.
struct StaticsSpace {
  bool minkowski_sum = true;            ///< F, U: sum over blocks; S: maximum over blocks.
  std::vector<StaticsBlock> blocks;
  std::vector<int> group_of_contact;    ///< Group index of each contact.
  int num_groups = 0;
  std::vector<ContactForceStatus> contact_status;  ///< One per contact.
  /// Spanning set of the space (6 × k): the wrench images of a basis of each block's feasible cone.
  Matrix6Xd span;
  double scale = 0.0;                   ///< Upper bound on ‖w‖ over the space [N].
  mutable std::atomic<long> lp_solves{0};
  mutable std::atomic<long> queries{0};
};

/// Builds the statics space of `space` for contacts with wrench sets `sets` (BuildContactWrenchSets,
/// linear cone, f_max ignored) and the hand's statics. Throws InputError for invalid statics
/// (HandStatics::Validate), an exact cone, a soft-finger contact, or a rank-deficient [T N].
std::shared_ptr<const StaticsSpace> BuildStaticsSpace(const std::vector<Contact>& contacts,
                                                      const std::vector<ContactWrenchSet>& sets,
                                                      const WrenchConventions& conventions,
                                                      const HandStatics& statics,
                                                      WrenchSpace space);

/// Certified support: returns a value ≥ max_{w ∈ space} u·w, and (if `point` is not null) a point
/// of the space whose u·point is that value up to the LP tolerance. Precondition: every block
/// bounded.
double StaticsSupport(const StaticsSpace& space, const Vector6d& u, Vector6d* point = nullptr);

}  // namespace graspq::quality
