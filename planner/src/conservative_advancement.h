#pragma once
/// \file
/// Internal to the closing (closing.cc): the bookkeeping of conservative advancement. For every moving
/// link it keeps lower bounds on its distances to the object, to the obstacles and to its self-collision
/// partners at the current configuration, refreshes them with CollisionScene's lazy distance queries only
/// when they no longer certify the step wanted, and turns them into a certified collision-free step with
/// the displacement bounds of link_motion_bound.h (a link at distance ≥ g that moves at most D(s) over
/// the step s cannot touch while D(s) ≤ g; a pair of links moving D_a and D_b cannot while D_a + D_b ≤ g).
/// One object per CloseHand call; not shared between threads.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/collision.h"
#include "link_motion_bound.h"

namespace graspq::planner::internal {

class ConservativeAdvancement {
 public:
  /// `partners[l]`: the links l is tested against for self-collision; X_WH: the wrist pose at the start
  /// (wrist compliance may move the wrist by at most options.max_wrist_shift from it).
  ConservativeAdvancement(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                          const CollisionScene& scene,
                          const ClosingOptions& options, const std::vector<std::vector<int>>& partners,
                          const Eigen::Isometry3d& X_WH, ClosingStats* stats);

  /// The step wanted and what is certified for it.
  struct Plan {
    double target = 0;     ///< Longest step considered [fixed steps]: to the first joint limit, ≤ kMaxAdvance.
    double certified = 0;  ///< Every checked link is collision-free on [0, certified] (≤ target only if < target).
    /// As `certified` for the object, the obstacles and the wrist shift only (not the link pairs).
    double body = 0;
    std::vector<int> near; ///< Checked links whose bounds do not certify [0, min(1, target)].
    /// Link pairs (index, certified step) not certified up to the target. Self-collision is not what
    /// tunnelling is about (links are thick, a step moves them a few mm): pairs are tested at the end of
    /// every fixed step beyond their certified step, as the fixed-step closing does.
    struct PairStep {
      int pair = -1;
      double certified = 0;
    };
    std::vector<PairStep> pairs;
  };
  /// Longest step to plan: the bounds stay valid over any length, this only caps one step's length.
  static constexpr double kMaxAdvance = 64;

  /// Plans the step q → clamp(q + s·dq) (dq: one fixed step) from link poses X (world) with `checked` the
  /// links that move and `anchor` the wrist-compliance anchor (-1: none; the palm is the fixed reference).
  Plan PlanStep(const Eigen::VectorXd& q, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                const Eigen::VectorXd& dq, const kinematics::LinkPoses& X, const std::vector<int>& checked,
                int anchor);
  /// With poses X_end at the end s_end of the planned step, free of collision: true if the distance bounds
  /// there and at the start certify the whole step for the near links (no contact in between; with the
  /// wrist anchored, the wrist shift stays within range). The end bounds are kept for Advance.
  bool CertifyEnd(double s_end, const kinematics::LinkPoses& X_end);
  /// The planned step was taken up to s: the bounds are lowered by the displacement bounds (and raised to
  /// the end bounds of the last CertifyEnd when use_end_bounds, which must then be for s).
  void Advance(double s, bool use_end_bounds = false);
  /// The links of pair `pair` (index into the pairs of the plan).
  std::pair<int, int> PairLinks(int pair) const { return {pairs_[static_cast<std::size_t>(pair)].a, pairs_[static_cast<std::size_t>(pair)].b}; }

 private:
  struct Pair {
    int a = -1, b = -1;
    double g = 0;  // lower bound on the distance at the current configuration [m]
    bool exact = false;  // g is the narrow-phase distance at the current configuration
    MotionBound bound;   // relative displacement bound of the current plan
  };
  /// A distance bound and whether it is the narrow-phase distance at the current configuration (a
  /// query there would return it again).
  struct Bound {
    double g = 0;
    bool exact = false;
  };

  const kinematics::HandModel* hand_;
  const CollisionScene* scene_;
  const objects::ObjectModel* object_model_;
  const ClosingOptions* options_;
  Eigen::Isometry3d X_OW_;
  /// Lower bound on the distance of link l at X_WL to the object: cheap bounds only (bounding sphere vs
  /// the object's box, then the object's signed distance at the sphere centres) unless narrow phase.
  double ObjectBound(int l, const Eigen::Isometry3d& X_WL, double enough);
  ClosingStats* stats_;
  LinkMotionBounds motion_;
  Eigen::Vector3d w0_;
  std::vector<Bound> object_, obstacle_;          // per link [m]
  std::vector<Pair> pairs_;
  std::vector<std::vector<int>> link_pairs_;      // per link: indices into pairs_
  // Of the current plan:
  std::vector<MotionBound> bound_;                // per link
  MotionBound wrist_bound_;
  double g_wrist_ = 0;                            // remaining wrist shift [m] (anchored only)
  int anchor_ = -1;
  std::vector<int> near_;
  // End bounds of the last CertifyEnd.
  std::vector<Bound> end_object_, end_obstacle_;
};

}  // namespace graspq::planner::internal
