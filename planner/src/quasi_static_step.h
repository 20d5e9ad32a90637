#pragma once
/// \file
/// One step of the quasi-static adaptive closing (AdaptiveClosing::kQuasiStatic, closing.cc;
/// docs/planner.md "Quasi-static adaptive closing"): the tendon pull projected onto the motions the
/// touching links allow, solved as a least-distance problem (least_distance.h).

#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/collision.h"

namespace graspq::planner::internal {

/// What a projected step found.
enum class SlideOutcome {
  kStep,     ///< *dq holds the projected step.
  kSettled,  ///< The projected step is negligible and nothing else moves: static equilibrium.
  kBlocked,  ///< No admissible step: the sliding links must be blocked.
};

/// The state a step is projected from.
struct SlideState {
  const kinematics::HandModel& hand;
  const objects::ObjectModel& object;
  const CollisionScene& scene;
  const ClosingOptions& options;
  const kinematics::LinkPoses& Xw;        ///< Link poses in world at q.
  const Eigen::VectorXd& q;               ///< nq joint values.
  const Eigen::VectorXd& lower;           ///< nq joint limits.
  const Eigen::VectorXd& upper;
  const Eigen::VectorXd& unit_step;       ///< nq largest increment per step (the step unit).
  double hover;                           ///< Gap the touching links are kept at [m].
};

/// kQuasiStatic step: replaces the free adaptive coordinates' part of *dq (the full pull, scaled) by
/// the motion of a quasi-static gradient flow, in step units y = d / unit_step: the projection of the
/// pull onto the motions the touching links allow (the other coordinates fixed at their *dq):
///  - a sticking link: its point at the contact neither approaches the object nor moves tangentially;
///  - a slipping link (Coulomb: the sticking force would leave the friction cone, |f_t| > μ f_n, with
///    f the projection's multipliers; every link with friction 0): only n_lᵀ J_l d ≥ hover − gap_l;
///  - joints within their limits.
/// `free_k` (nq flags) marks the free adaptive coordinates; the links of *sliding that moved away from the
/// object are removed from it. Counts FCL calls and time into *stats.
SlideOutcome ProjectSlidingStep(const SlideState& state, const std::vector<bool>& free_k, std::vector<int>* sliding,
                                Eigen::VectorXd* dq, ClosingStats* stats);

}  // namespace graspq::planner::internal
