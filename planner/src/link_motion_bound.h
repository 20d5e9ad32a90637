#pragma once
/// \file
/// Internal to the closing (closing.cc): bounds on how far a link's collision geometry can move along a
/// straight joint path, for conservative advancement (docs/planner.md, "Closing model").
///
/// Along q(σ) = q + σ·dq, σ ≥ 0 (dq: one closing step, no joint limit crossed), every point p of link m's
/// bounding spheres moves, relative to a reference link r, by at most D(s) = a·s + c·s²/2 over [0, s]
/// (relative to r: r fixed in world, as the palm or the wrist-compliance anchor are, or r another link for
/// the distance between two links):
///  - a: the exact speed bound at σ = 0. The joints on the tree path r → m give m a twist (v, ω) relative
///    to r (θ̇_j = multiplier_j·dq[q_index_j], negated for joints passed upwards from r), and a point within
///    a sphere (c, radius) moves at most at |v(c)| + |ω|·radius;
///  - c: a bound on how fast that speed can change along the path: the axis of joint j turns with the
///    joints before it, and p − o_j changes at most with the joints from j on, with configuration-
///    independent lever bounds R_i ≥ |p − o_i| (the joint offsets |t_PJ| and prismatic travel along the
///    path from i to m, plus the extent of m's spheres about its frame origin).
/// Then |ṗ(σ)| ≤ a + c·σ and D(s) = ∫|ṗ| follows.

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/planner/collision.h"

namespace graspq::planner::internal {

/// D(s) = a·s + c·s²/2 [m] for s ≥ 0 closing steps.
struct MotionBound {
  double a = 0.0;  ///< First-order term [m per step].
  double c = 0.0;  ///< Second-order term [m per step²].
  double operator()(double s) const { return a * s + 0.5 * c * s * s; }
  /// The largest s with D(s) ≤ g (g ≥ 0 a distance lower bound): +inf if the link does not move.
  double SafeStep(double g) const;
  MotionBound operator+(const MotionBound& o) const { return {a + o.a, c + o.c}; }
  bool moving() const { return a > 0 || c > 0; }
};

/// Precomputed chain data of a hand (immutable; Bound is const and thread-safe).
class LinkMotionBounds {
 public:
  LinkMotionBounds(const kinematics::HandModel& hand, const CollisionScene& scene);
  /// Bound for the geometry of link `link` relative to link `ref`, at world poses X (every link) for the
  /// step dq (nq). With origin_only, the bound is for the link frame's origin (the wrist position).
  MotionBound Bound(int ref, int link, const kinematics::LinkPoses& X, const Eigen::VectorXd& dq,
                    bool origin_only = false) const;

 private:
  const kinematics::HandModel* hand_;
  const CollisionScene* scene_;
  std::vector<double> offset_;  // per joint: |t_PJ| + prismatic travel [m]
  std::vector<double> extent_;  // per link: max over spheres of |c_L| + radius [m]
};

}  // namespace graspq::planner::internal
