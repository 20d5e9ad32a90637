#pragma once
/// \file
/// ObjectModel: an immutable rigid object built once from a mesh file or a generator, holding
/// everything the planner and the quality measures ask about the object:
///  - the closed, outward-oriented triangle mesh in the object frame O, in metres;
///  - the validity report (what was found, what was repaired);
///  - mass properties (volume, centre of mass p_OCm, inertia I_Cm_O) and the torque radius ρ;
///  - the axis-aligned bounding box in O;
///  - surface queries (closest point with outward normal, signed distance, inside test, area-weighted
///    surface sampling) through graspq's own BVH;
///  - FCL collision geometry (BVHModel<OBBRSS>) shared read-only.
///
/// Frames: all inputs and outputs are in O. The planner places O in the world with X_WO and
/// transforms query points into O first (p_OQ = X_WO⁻¹ · p_WQ).
///
/// Thread safety: an ObjectModel is never modified after construction; every const member function
/// may be called concurrently from any number of threads. The FCL geometry is shared between copies
/// and must not be modified by users (it is handed out as shared_ptr<const ...>; pass it to
/// fcl::CollisionObject as required by FCL, which only reads it).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include "graspq/objects/mass_properties.h"
#include "graspq/objects/mesh.h"
#include "graspq/objects/surface_bvh.h"
#include "graspq/objects/validation.h"

namespace graspq::objects {

/// FCL collision geometry of an object: an OBBRSS bounding-volume hierarchy over its triangles,
/// vertices in O [m].
using CollisionMesh = fcl::BVHModel<fcl::OBBRSSd>;

/// How a mesh file becomes an ObjectModel.
struct LoadOptions {
  double scale = 1.0;        ///< file units -> metres (0.001 for a file in mm); > 0
  /// > 0: ignore `scale` and scale the file so that the longest edge of the bounding box of the
  /// points its faces use is `size` metres (the normalisation of grasp datasets). 0: use `scale`.
  double size = 0.0;
  MassSpec mass;             ///< density (default 1000 kg/m³) or total mass
  RepairOptions repair;      ///< RepairMode::kAuto by default (see validation.h)
  /// \throws InputError naming the bad field.
  void Validate() const;
};

/// Points sampled on the surface, with outward unit normals and the triangle each came from.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> p_OS;  ///< points on the surface, O [m]
  std::vector<Eigen::Vector3d> n_O;   ///< outward unit face normals (approach direction is -n_O)
  std::vector<int> faces;             ///< triangle index of each sample
};

/// Immutable rigid object (see the file comment).
class ObjectModel {
 public:
  /// Builds an object from a mesh: checks and repairs it (CheckAndRepairMesh), computes mass
  /// properties and ρ, builds the BVH and the FCL geometry eagerly.
  /// \param name recorded in results (file path or generator name).
  /// \throws InputError naming `name` and every problem if the mesh is unusable (open, non-manifold,
  ///         self-intersecting, zero volume, ...), or if `mass` is invalid.
  static ObjectModel FromMesh(const TriangleMesh& mesh, const std::string& name,
                              const MassSpec& mass = {}, const RepairOptions& repair = {});
  /// Same from a polygon soup (as read from a file).
  static ObjectModel FromSoup(const PolygonSoup& soup, const std::string& name,
                              const MassSpec& mass = {}, const RepairOptions& repair = {});

  /// Same from the result of CheckAndRepairMesh (e.g. with report fields a loader filled in).
  /// \throws InputError naming `name` and every problem if `checked.report` is not usable.
  static ObjectModel FromChecked(CheckedMesh checked, const std::string& name, const MassSpec& mass = {}) {
    return Build(std::move(checked), name, mass);
  }

  /// Name given at construction (file path or generator description).
  const std::string& name() const { return name_; }
  /// The repaired mesh in O [m]: closed, manifold, outward oriented.
  const TriangleMesh& mesh() const { return mesh_; }
  /// Number of triangles.
  std::size_t triangle_count() const { return mesh_.triangles.size(); }
  /// What was found and repaired (report().usable() is always true here).
  const MeshReport& report() const { return report_; }
  /// Mass properties of the mesh polyhedron with the requested density or mass.
  const MassProperties& mass_properties() const { return mass_; }
  /// Mass properties of the ideal shape, for generated primitives (sphere, cylinder, ...); empty for
  /// meshes from files. The mesh's own values (mass_properties()) converge to these as the
  /// resolution grows.
  const std::optional<MassProperties>& analytic_mass_properties() const { return analytic_; }
  /// Torque radius ρ [m]: largest distance from the centre of mass p_OCm to the surface.
  double torque_radius() const { return torque_radius_; }
  /// Axis-aligned bounding box of the mesh in O [m].
  const Eigen::AlignedBox3d& bounding_box() const { return box_; }
  /// Total surface area [m²].
  double surface_area() const { return area_; }

  /// Closest point on the surface to p_OQ, with the outward normal of its face, the unsigned and
  /// signed distance and the face index. Thread-safe.
  SurfacePoint ClosestPoint(const Eigen::Vector3d& p_OQ) const { return bvh_.ClosestPoint(p_OQ); }
  /// Signed distance from p_OQ to the surface [m]: negative inside, positive outside.
  double SignedDistance(const Eigen::Vector3d& p_OQ) const {
    return bvh_.ClosestPoint(p_OQ).signed_distance;
  }
  /// True if p_OQ is inside the solid or on its surface (signed distance <= 0).
  bool Contains(const Eigen::Vector3d& p_OQ) const { return SignedDistance(p_OQ) <= 0.0; }

  /// `n` points uniformly distributed over the surface area (triangle chosen with probability
  /// proportional to its area, then a uniform point in it), with outward normals. Deterministic
  /// for a given (n, seed) on every platform: own std::mt19937_64 and own integer-to-real mapping
  /// (no std distributions, whose output differs between standard libraries).
  /// \throws InputError if n < 0.
  SurfaceSamples SampleSurface(int n, std::uint64_t seed) const;

  /// FCL collision geometry (built once, shared read-only across threads and copies).
  const std::shared_ptr<const CollisionMesh>& collision_geometry() const { return fcl_; }

  /// The closest-point structure (for direct use and tests).
  const SurfaceBvh& surface_bvh() const { return bvh_; }

 private:
  friend class ObjectModelAccess;
  ObjectModel() = default;
  static ObjectModel Build(CheckedMesh checked, const std::string& name, const MassSpec& mass);

  std::string name_;
  TriangleMesh mesh_;
  MeshReport report_;
  MassProperties mass_;
  std::optional<MassProperties> analytic_;
  double torque_radius_ = 0.0;
  double area_ = 0.0;
  Eigen::AlignedBox3d box_;
  std::vector<double> cumulative_area_;  // prefix sums of triangle areas, for sampling
  SurfaceBvh bvh_;
  std::shared_ptr<const CollisionMesh> fcl_;
};

/// Loads a mesh file (OBJ, STL, OFF, PLY), scales it to metres (`scale`, or `size`), checks and
/// repairs it and builds the object. The name is the path; report().scale is the scale applied.
/// \throws InputError naming the file and the problem (missing file, unknown extension, empty mesh,
///         NaN coordinates, broken file, open or otherwise unusable mesh, bad options).
ObjectModel LoadObject(const std::string& path, const LoadOptions& options = {});

/// Builds an FCL OBBRSS BVH over a mesh (vertices in O). Exposed for tests and the benchmark.
/// \throws InputError if the mesh is empty.
std::shared_ptr<const CollisionMesh> BuildCollisionMesh(const TriangleMesh& mesh);

}  // namespace graspq::objects
