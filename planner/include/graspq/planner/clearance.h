#pragma once
/// \file
/// Clearance of the open hand, and the clearance placement of a pre-grasp (issue 17: sampling that wastes
/// less). A sampled pre-grasp fixes a line: the wrist translates along the hand's approach axis a (world) at
/// a fixed orientation and pre-shape. `HandClearance::Place` brings the open hand in along that line from
/// behind the object (beyond the object's bounding box along a) by conservative advancement: every step is
/// the open hand's FCL distance to the object (a translation by δ moves every point by exactly δ, so a step
/// of the current distance cannot cross the surface), until the hand is within `tolerance` of the object
/// (the first touch); the pre-grasp is then backed off from the touch by the sampled margin. The whole path
/// from behind the object to the first touch is collision-free, so the pre-grasp is clear of the object by
/// construction. Half-space obstacles (a table) are exact: a hand's height above a plane changes linearly
/// along the line, and its lowest point is a support function of the link shapes; a pre-grasp that would
/// need more than `margin_max` of extra back-off to clear them, or cannot clear them by backing off, is
/// refused (the caller redraws). Box obstacles are checked with FCL at the result.
///
/// Frames: W world, H hand (wrist / URDF root), L link. Thread safety: immutable; const members may run
/// concurrently.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/collision.h"

namespace graspq::planner {

/// How the planner makes a sampled pre-grasp collision-free before closing.
enum class PlacementMode {
  /// The clearance placement (HandClearance::Place, the file comment): the open hand comes in along its
  /// approach axis to the first touch and backs off by a sampled margin; clear of the object and the
  /// obstacles by construction. The default since issue 17.
  kClearance,
  /// The sampler of sessions 1–3: the palm at a stand-off uniform in [0, reach] from the surface point, moved
  /// back in `retreat_step` steps while the hand intersects the object; pre-shapes in an obstacle are rejected.
  kRetreat,
};

/// "clearance" or "retreat".
const char* PlacementModeName(PlacementMode mode);
/// The mode named `name` ("clearance", "retreat"); throws InputError naming the value otherwise.
PlacementMode ParsePlacementMode(const std::string& name);

/// Options of the clearance placement.
struct PlacementOptions {
  double margin_min = 0.001;  ///< Smallest back-off of the pre-grasp from the touch [m], ≥ 0.
  double margin_max = 0.005;  ///< Largest back-off from the touch [m], ≥ margin_min (the retreat's step).
  double obstacle_clearance = 1e-3;  ///< Least height of the open hand above a half-space obstacle [m], ≥ 0.
  double tolerance = 5e-4;    ///< Conservative advancement stops within this distance of the object [m], > 0.
  int max_iterations = 32;    ///< Advancement steps before the current (clear) pose is taken as the touch, ≥ 1.
  int attempts = 8;           ///< Draws per candidate before it is given up (rejection no_clear_placement), ≥ 1.
  /// Largest back-off of a hand that intersects the object, and largest lift out of a half-space [m];
  /// < 0: the hand's reach (default, as the retreat).
  double max_backoff = -1.0;
  /// Throws InputError naming the field ("placement.<name>") if a value is out of range.
  void Validate() const;
};

/// Why a placement was refused.
enum class PlacementStatus {
  kPlaced,    ///< The pre-grasp is clear of the object and the obstacles.
  kMissed,    ///< The line does not bring the open hand to the object (it passes by).
  kObstacle,  ///< An obstacle cannot be cleared (e.g. the table in the way).
  kTooWide,   ///< The open hand still intersects the object after backing off by the largest back-off.
};

/// Result of HandClearance::Place.
struct Placement {
  PlacementStatus status = PlacementStatus::kMissed;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< The placed pre-grasp (kPlaced).
  /// Back-off of X_WH from the given pose along −a [m] (negative: moved forward along a).
  double offset = 0.0;
  double touch_offset = 0.0;  ///< Offset of the first touch (≤ offset) [m].
  int iterations = 0;         ///< Advancement steps taken.
  int distance_queries = 0;   ///< FCL link–object distance queries made.
  bool converged = true;      ///< False if max_iterations ended the advancement (the pose is still clear).
};

/// Clearance queries of a hand posture against one collision scene (the object and its obstacles).
class HandClearance {
 public:
  /// `scene` must be built for `hand` and `object`; both are referenced, not copied (they must outlive this).
  HandClearance(const kinematics::HandModel& hand, const objects::ObjectModel& object, const CollisionScene& scene);

  /// Distance [m] from the hand with link poses X_W (world, from ForwardKinematics) to the object: the
  /// minimum FCL distance over the links with geometry (0 when one intersects it). Links whose bounding
  /// spheres are farther than the best distance so far are skipped (their distance cannot be smaller).
  /// Adds the FCL queries made to *queries if given.
  double ObjectDistance(const kinematics::LinkPoses& X_W, int* queries = nullptr) const;

  /// Signed height [m] of the hand's lowest point above the boundary of half-space obstacle `obstacle`
  /// (negative: the geometry reaches into it), exact for boxes, spheres, cylinders and meshes.
  /// Precondition: `obstacle` is a half-space of the scene.
  double HalfspaceClearance(const kinematics::LinkPoses& X_W, int obstacle) const;

  /// Extent of the hand geometry along the unit direction a_H of the hand frame, for link poses X_H in H:
  /// (min, max) over the geometry of a_H·p [m].
  Eigen::Vector2d AxialExtent(const kinematics::LinkPoses& X_H, const Eigen::Vector3d& a_H) const;

  /// True if a link of the hand at link poses X_W intersects the object (FCL collision tests); adds the
  /// tests made to *queries if given.
  bool ObjectCollides(const kinematics::LinkPoses& X_W, int* queries = nullptr) const;

  /// Places the pre-grasp (file comment): the hand at X_WH0 · X_H (link poses X_H in H at the pre-shape)
  /// translates along the world approach axis a_W (unit, from the palm towards the object). First the
  /// half-spaces, exactly: the hand is lifted out of them by backing off, or refused (kObstacle). Then the
  /// object: a hand that intersects it backs off, by bisection with FCL collision tests, to within
  /// `tolerance` of the free pose nearest the object (kTooWide if `max_backoff` does not free it); a free
  /// hand comes in by conservative advancement to its first touch (kMissed if it passes the object). The
  /// pre-grasp is the touch backed off by `margin` (≥ 0) when that stays free. Outcomes are statuses.
  Placement Place(const Eigen::Isometry3d& X_WH0, const kinematics::LinkPoses& X_H, const Eigen::Vector3d& a_W,
                  double margin, double max_backoff, const PlacementOptions& options) const;

 private:
  const kinematics::HandModel* hand_;
  const CollisionScene* scene_;
  Eigen::AlignedBox3d object_box_W_;  // world AABB of the object's vertices
};

/// Support of a collision shape (in frame L) along the unit direction a_L: max over the shape of a_L·p_L [m].
/// `mesh_support` is the support of a mesh element (CollisionScene::MeshSupport), NaN if unknown (then the
/// shape's frame origin is used).
double ShapeSupport(const kinematics::CollisionShape& shape, const Eigen::Vector3d& a_L, double mesh_support);

}  // namespace graspq::planner
