#pragma once
/// \file
/// Approach check: can the hand, held in its pre-shape, move from a stand-off pose (the pre-grasp pose
/// backed off along the approach axis) to the pre-grasp pose without touching the object or the
/// obstacles? When the straight back-off collides (typically: a grasp from below the object's equator
/// backs off into the table), the back-off direction is tilted toward the world's up direction, by
/// 30°, 60° and 90° from −approach, and the first collision-free stand-off pose is used. Planned with OMPL's RRTConnect in SE(3) (the joint values fixed at the pre-shape), with a
/// seeded sampler and a linear nearest-neighbour structure so that the outcome is a function of the seed.
///
/// Note: OMPL's console output is switched off (ompl::msg::noOutputHandler, process-wide, once), since
/// graspq's libraries never print.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/planner/collision.h"

namespace graspq::planner {

/// Options of CheckApproach.
struct ApproachOptions {
  bool enabled = true;          ///< Run the check for the returned grasps.
  double standoff = 0.10;       ///< Back-off distance of the start pose along −approach [m], > 0.
  double margin = 0.10;         ///< Position bounds: the box around start and goal grown by this [m], > 0.
  int max_iterations = 3000;    ///< RRTConnect iterations (termination, deterministic), ≥ 1.
  double time_limit = 2.0;      ///< Safety cap on planning time [s], > 0 (a run cut by it is reported).
  double resolution = 0.005;    ///< Motion-validation resolution as a fraction of the space extent, (0, 1).
  /// World up direction (unit after normalisation, non-zero) toward which a colliding back-off is tilted.
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  bool tilt_backoff = true;     ///< Try the tilted back-offs; false: only the straight one.
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// Outcome of CheckApproach.
enum class ApproachStatus {
  kNotChecked,       ///< Disabled.
  kSuccess,          ///< A collision-free path was found.
  kStartInCollision, ///< Every stand-off pose tried collides (e.g. with the table).
  kGoalInCollision,  ///< The pre-grasp pose collides (should not happen for planner output).
  kNoPath,           ///< No path within the iteration budget.
  kTimeLimit,        ///< The time cap ended the search first (not reproducible).
};

/// "not_checked", "success", "start_in_collision", "goal_in_collision", "no_path", "time_limit".
const char* ApproachStatusName(ApproachStatus status);

/// Result of CheckApproach.
struct ApproachResult {
  ApproachStatus status = ApproachStatus::kNotChecked;
  bool success = false;
  Eigen::Isometry3d X_WH_start = Eigen::Isometry3d::Identity();  ///< The stand-off wrist pose (last tried).
  Eigen::Vector3d backoff_W = Eigen::Vector3d::Zero();  ///< Unit back-off direction of X_WH_start (world).
  double backoff_tilt_deg = 0.0;  ///< Its angle from −approach toward up: 0 (straight), 30, 60 or 90.
  std::vector<Eigen::Isometry3d> path;  ///< Wrist poses from start to pre-grasp (empty on failure).
  double path_length = 0.0;             ///< OMPL path length (position + angle distance).
  int iterations = 0;                   ///< RRTConnect iterations used.
  double seconds = 0.0;                 ///< Wall time.
};

/// Checks the approach of the hand in pre-shape `q_preshape` to the wrist pose `X_WH_pregrasp`, along
/// the hand's approach axis `a_H` (unit, hand frame). `seed` seeds the sampler.
ApproachResult CheckApproach(const kinematics::HandModel& hand, const CollisionScene& scene,
                             const Eigen::Isometry3d& X_WH_pregrasp, const Eigen::VectorXd& q_preshape,
                             const Eigen::Vector3d& a_H, std::uint32_t seed, const ApproachOptions& options = {});

}  // namespace graspq::planner
