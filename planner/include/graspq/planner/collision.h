#pragma once
/// \file
/// The collision scene of a planning problem: the hand's link collision geometry (URDF <collision>
/// primitives and meshes turned into FCL shapes), the object's FCL OBBRSS BVH placed at X_WO, and the
/// obstacles (half-spaces such as a table, boxes). FCL types stay in the .cc file.
///
/// Frames: W world, O object, L link, G collision shape (X_LG from the URDF). All queries take the
/// link pose X_WL in world. Thread safety: immutable after construction; every const member function
/// may run concurrently (FCL geometry is only read).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"

namespace graspq::planner {

/// An obstacle in world. Not part of the grasp: links that touch it stop but make no grasp contact.
struct Obstacle {
  /// Obstacle geometry.
  enum class Type {
    kHalfspace,  ///< The solid { p : n·p ≤ offset } (a table top at height h: n = +z, offset = h).
    kBox,        ///< A box of edge lengths `size` at pose X_WB (centred on its frame).
  };
  Type type = Type::kHalfspace;
  std::string name = "table";                           ///< Label used in outputs.
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< kHalfspace: unit normal pointing out of the solid.
  double offset = 0.0;                                  ///< kHalfspace: n·p ≤ offset is inside [m].
  Eigen::Vector3d size = Eigen::Vector3d::Zero();       ///< kBox: full edge lengths [m] (> 0).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< kBox: pose of the box centre frame.

  /// A table top: the half-space z ≤ height.
  static Obstacle Table(double height, const std::string& name = "table");
  /// Throws InputError naming "obstacle <index>" and the field if a value is invalid.
  void Validate(int index) const;
};

/// What a link collides with.
struct LinkCollision {
  bool object = false;  ///< The link's geometry intersects the object.
  int obstacle = -1;    ///< Index of the first obstacle it intersects, -1 if none.
  /// True if it intersects anything.
  bool any() const { return object || obstacle >= 0; }
};

/// Separation between a link and the object.
struct LinkObjectProximity {
  double distance = 0.0;  ///< Minimum distance [m]; 0 if the geometries intersect.
  Eigen::Vector3d p_W_link = Eigen::Vector3d::Zero();    ///< Nearest point on the link geometry, world.
  Eigen::Vector3d p_W_object = Eigen::Vector3d::Zero();  ///< Nearest point on the object, world.
};

/// Counts of the narrow-phase FCL calls a query made (for benchmarks and tests; pass nullptr to skip).
struct FclQueryCounts {
  long long collide = 0;   ///< fcl::collide calls.
  long long distance = 0;  ///< fcl::distance calls.
  FclQueryCounts& operator+=(const FclQueryCounts& o) {
    collide += o.collide;
    distance += o.distance;
    return *this;
  }
};

/// A bounding sphere of one collision element of a link, in the link frame L.
struct ShapeSphere {
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  ///< Centre in L [m].
  double radius = 0.0;                            ///< Radius [m].
};

/// Collision scene (see the file comment).
class CollisionScene {
 public:
  /// Builds FCL shapes for every link collision element (box, cylinder, sphere, mesh — meshes are
  /// read with graspq::objects' reader and scaled by mesh_scale) and the probe points of each link
  /// (points on its collision surfaces at spacing ≈ `probe_spacing` [m], used to find contact patches).
  /// Throws InputError for a bad obstacle, an unreadable link mesh, or probe_spacing ≤ 0.
  CollisionScene(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                 const Eigen::Isometry3d& X_WO, const std::vector<Obstacle>& obstacles,
                 double probe_spacing = 0.003);
  ~CollisionScene();
  CollisionScene(CollisionScene&&) noexcept;
  CollisionScene& operator=(CollisionScene&&) noexcept;

  /// Number of links (as in the hand).
  int link_count() const;
  /// True if link `link` has collision geometry.
  bool HasGeometry(int link) const;
  /// What link `link` at pose X_WL intersects (object first, then obstacles in order).
  LinkCollision Collide(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts = nullptr) const;
  /// True if link `link` at X_WL intersects the object.
  bool CollidesWithObject(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts = nullptr) const;
  /// Index of the first obstacle link `link` at X_WL intersects, -1 if none.
  int CollidingObstacle(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts = nullptr) const;
  /// True if the geometries of links a (at X_Wa) and b (at X_Wb) intersect (false if either has none).
  bool LinksCollide(int a, const Eigen::Isometry3d& X_Wa, int b, const Eigen::Isometry3d& X_Wb,
                    FclQueryCounts* counts = nullptr) const;
  /// Distance from link `link` at X_WL to the object with the nearest points (FCL distance over the
  /// link's shapes; 0 and unspecified points when intersecting). Precondition: HasGeometry(link).
  LinkObjectProximity ObjectProximity(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts = nullptr) const;

  /// Lazy distance queries for conservative advancement. Each returns a lower bound L [m] on the distance
  /// between link `link` at X_WL and the named geometry, with L ≥ 0, such that either L ≥ `enough` or L is
  /// the narrow-phase distance (0 when the geometries intersect). The cheap bound of a shape (its
  /// bounding sphere against the object's bounding box, the half-space's plane or the box obstacle; two
  /// bounding spheres for link pairs) is used when it is at least `enough`; otherwise FCL's distance,
  /// less `kDistanceSlack` for the GJK tolerance, is computed (half-spaces: exact, from the shape's
  /// support function). `enough` = +inf always gives the narrow-phase distance. With narrow_phase = false
  /// only the cheap bounds are used (half-spaces stay exact): then L is just a lower bound.
  /// Object (the object's BVH at X_WO).
  double ObjectDistanceBound(int link, const Eigen::Isometry3d& X_WL, double enough,
                             FclQueryCounts* counts = nullptr, bool narrow_phase = true) const;
  /// Nearest obstacle (+inf without obstacles).
  double ObstacleDistanceBound(int link, const Eigen::Isometry3d& X_WL, double enough,
                               FclQueryCounts* counts = nullptr, bool narrow_phase = true) const;
  /// Links a (at X_Wa) and b (at X_Wb) (+inf if either has no geometry).
  double LinksDistanceBound(int a, const Eigen::Isometry3d& X_Wa, int b, const Eigen::Isometry3d& X_Wb,
                            double enough, FclQueryCounts* counts = nullptr, bool narrow_phase = true) const;
  /// Margin subtracted from FCL's distances so that they are lower bounds (GJK tolerance) [m].
  static constexpr double kDistanceSlack = 1e-5;
  /// Bounding spheres of link `link`'s collision elements, in its frame (empty without geometry).
  const std::vector<ShapeSphere>& Spheres(int link) const;
  /// Broad phase: false if link `link` at X_WL is certainly farther than `distance` [m] from the object
  /// (bounding spheres of its shapes vs the object's bounding box); true means "maybe".
  bool MaybeWithin(int link, const Eigen::Isometry3d& X_WL, double distance) const;
  /// Support of mesh collision element `shape` (index into the link's collisions) of link `link` along
  /// the unit direction a_L of the link frame: max over its (scaled) vertices of a_L·p_L [m]. NaN if the
  /// element is not a mesh. Precondition: valid indices.
  double MeshSupport(int link, int shape, const Eigen::Vector3d& a_L) const;
  /// Probe points of link `link` in its own frame L [m] (empty without geometry).
  const std::vector<Eigen::Vector3d>& Probes(int link) const;
  /// The object pose given at construction.
  const Eigen::Isometry3d& X_WO() const;
  /// The obstacles given at construction.
  const std::vector<Obstacle>& obstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspq::planner
