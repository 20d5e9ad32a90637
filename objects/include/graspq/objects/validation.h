#pragma once
/// \file
/// Validation and safe repair of triangle meshes (checks after CGAL Polygon Mesh Processing's
/// vocabulary: closed, 2-manifold, consistently and outward oriented, no degenerate or duplicate
/// faces, no self-intersections).
///
/// What is repaired (when RepairOptions::repair is true), each counted in MeshReport::repairs:
///  - "triangulated_polygons": polygons with more than 3 vertices are triangulated;
///  - "merged_duplicate_vertices": vertices at exactly the same position are merged (stitches STL
///    files and meshes whose seams were split);
///  - "removed_unreferenced_vertices";
///  - "removed_degenerate_faces": faces with a repeated vertex, and zero-area (collinear) faces which
///    CGAL's remove_degenerate_faces collapses without opening the surface;
///  - "removed_duplicate_faces": a face with the same vertex set as an earlier one (same orientation:
///    the copy is dropped; opposite orientation: both are dropped, they were an internal double wall);
///  - "reoriented_faces": faces flipped to agree with their neighbours, and whole components flipped
///    so that normals point out of the solid (inner shells of a hollow solid point into the cavity).
/// What is refused (listed in MeshReport::problems; an ObjectModel cannot be built from it):
/// open surfaces (boundary edges), non-manifold edges or vertices, non-orientable surfaces,
/// self-intersections (unless allowed), zero volume, and any defect at all when repair is off.

#include <cstddef>
#include <string>
#include <vector>

#include "graspq/objects/mesh.h"

namespace graspq::objects {

/// How much checking and repair CheckAndRepairMesh does.
struct RepairOptions {
  bool repair = true;                     ///< false: only report; any defect becomes a problem.
  bool check_self_intersections = true;   ///< Run CGAL's self-intersection test (O(n log n)).
  bool allow_self_intersections = false;  ///< true: self-intersections are a warning, not a problem.
  /// Every combination of the flags is valid today (allow_self_intersections without the check is
  /// simply unused); kept so that all option structs validate the same way. Never throws.
  void Validate() const;
};

/// One repair that was done, e.g. {"merged_duplicate_vertices", 12}.
struct MeshRepair {
  std::string kind;       ///< Stable machine name (see the file comment for the list).
  std::size_t count = 0;  ///< How many vertices/faces it touched.
};

/// What was found in a mesh, what was repaired, and what remains wrong.
struct MeshReport {
  std::string source;                     ///< File path or generator name.
  std::size_t input_vertices = 0;         ///< As read.
  std::size_t input_polygons = 0;         ///< As read (before triangulation).
  std::size_t vertices = 0;               ///< After repair.
  std::size_t triangles = 0;              ///< After repair.
  std::size_t components = 0;             ///< Connected components (shells) after repair.
  std::size_t boundary_edges = 0;         ///< After repair; 0 for a closed surface.
  std::size_t non_manifold_edges = 0;     ///< Edges with more than two faces, after repair.
  std::size_t non_manifold_vertices = 0;  ///< Vertices whose faces form more than one fan.
  std::size_t degenerate_faces = 0;       ///< Remaining zero-area faces after repair.
  bool closed = false;                    ///< No boundary edges.
  bool manifold = false;                  ///< No non-manifold edge or vertex.
  bool oriented = false;                  ///< Each interior edge used once in each direction.
  bool outward = false;                   ///< Closed, oriented and every shell encloses positive volume.
  bool self_intersection_checked = false;  ///< Whether the CGAL test ran.
  std::size_t self_intersecting_pairs = 0;  ///< Pairs of intersecting faces (counting stops at 1000).
  std::vector<MeshRepair> repairs;        ///< What was done, in order.
  std::vector<std::string> warnings;      ///< Accepted oddities (e.g. allowed self-intersections).
  std::vector<std::string> problems;      ///< Why the mesh cannot be used; empty means usable.

  /// True if nothing in `problems`.
  bool usable() const { return problems.empty(); }
  /// Total count of a repair kind (0 if not done).
  std::size_t RepairCount(const std::string& kind) const;
};

/// Result of CheckAndRepairMesh: the repaired triangle mesh and the report.
struct CheckedMesh {
  TriangleMesh mesh;
  MeshReport report;
};

/// Checks a polygon soup, repairs what is safe (see the file comment) and reports. Does not throw for
/// mesh defects (they go to report.problems).
/// \throws InputError naming `source` if an index is out of range, a polygon has fewer than 3
///         vertices, a coordinate is not finite, or the soup is empty.
CheckedMesh CheckAndRepairMesh(const PolygonSoup& soup, const RepairOptions& options,
                               const std::string& source);

/// Same, for a triangle mesh (e.g. from a generator).
CheckedMesh CheckAndRepairMesh(const TriangleMesh& mesh, const RepairOptions& options,
                               const std::string& source);

}  // namespace graspq::objects
