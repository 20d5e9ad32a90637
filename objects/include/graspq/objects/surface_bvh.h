#pragma once
/// \file
/// graspq's own axis-aligned bounding-volume hierarchy over a triangle mesh, for closest-point and
/// signed-distance queries. Built once; every query is const and thread-safe (no mutable state).
///
/// Signed distance uses angle-weighted pseudo-normals (Bærentzen & Aanæs, "Signed distance
/// computation using the angle weighted pseudonormal", IEEE TVCG 11(3), 2005): the sign is exact for
/// a closed, oriented 2-manifold, including points whose closest feature is an edge or a vertex.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/objects/mesh.h"

namespace graspq::objects {

/// Which part of a triangle the closest point lies on.
enum class SurfaceFeature { kFace, kEdge, kVertex };

/// Answer of a closest-point query, in the object frame O.
struct SurfacePoint {
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();  ///< closest point on the surface [m]
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();  ///< outward unit normal of `face` (contact normal is -n_O)
  double distance = 0.0;          ///< |p - p_OS| [m], >= 0
  double signed_distance = 0.0;   ///< distance, negative inside the solid [m]
  int face = -1;                  ///< triangle index in the mesh
  SurfaceFeature feature = SurfaceFeature::kFace;  ///< face interior, an edge or a vertex of `face`
};

/// Bounding-volume hierarchy with pseudo-normals over a closed oriented triangle mesh.
class SurfaceBvh {
 public:
  SurfaceBvh() = default;
  /// Builds the tree (median split, <= 4 triangles a leaf) and the pseudo-normals. O(n log n).
  /// The mesh is copied. Precondition (not checked here): closed, manifold, oriented — true for an
  /// ObjectModel's mesh. Zero-area faces get a zero normal and never decide a sign.
  /// \throws InputError if the mesh has no triangles or an index is out of range.
  explicit SurfaceBvh(const TriangleMesh& mesh);

  /// Closest point on the surface to p_OQ (any point in O). Thread-safe.
  SurfacePoint ClosestPoint(const Eigen::Vector3d& p_OQ) const;

  /// Same by brute force over all triangles (for tests and cross-checks). O(n).
  SurfacePoint ClosestPointBruteForce(const Eigen::Vector3d& p_OQ) const;

  /// Unit outward normal of triangle `face` (zero for a zero-area triangle).
  const Eigen::Vector3d& FaceNormal(int face) const { return face_normals_[face]; }

  /// Number of tree nodes (for tests and benchmarks).
  std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children, -1 for a leaf
    int begin = 0, end = 0;     // range in order_ for a leaf
  };
  int Build(int begin, int end, std::vector<Eigen::AlignedBox3d>& boxes,
            std::vector<Eigen::Vector3d>& centroids);
  void Finish(const Eigen::Vector3d& p, int face, const Eigen::Vector3d& closest, int region,
              SurfacePoint* out) const;
  double TriangleDistance(const Eigen::Vector3d& p, int face, Eigen::Vector3d* closest,
                          int* region) const;

  TriangleMesh mesh_;
  std::vector<Node> nodes_;
  std::vector<int> order_;                          // triangle indices, leaf ranges
  std::vector<Eigen::Vector3d> face_normals_;       // unit, outward
  std::vector<Eigen::Vector3d> vertex_pseudo_;      // angle-weighted, per vertex
  std::vector<Eigen::Matrix3d> edge_pseudo_;        // per face: column k = edge (k, k+1) pseudo-normal
};

}  // namespace graspq::objects
