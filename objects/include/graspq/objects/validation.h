#pragma once
/// \file
/// Validation and safe repair of triangle meshes (checks after CGAL Polygon Mesh Processing's
/// vocabulary: closed, 2-manifold, consistently and outward oriented, no degenerate or duplicate
/// faces, no self-intersections).
///
/// What is repaired (RepairMode kTopology and the first stage of kAuto), each counted in
/// MeshReport::repairs, in this order:
///  - "triangulated_polygons": polygons with more than 3 vertices are triangulated;
///  - "merged_duplicate_vertices": vertices at exactly the same position are merged (stitches STL
///    files and meshes whose seams were split);
///  - "removed_degenerate_faces": faces with a repeated vertex, and zero-area (collinear) faces which
///    CGAL's remove_degenerate_faces collapses without opening the surface;
///  - "removed_duplicate_faces": a face with the same vertex set as an earlier one (same orientation:
///    the copy is dropped; opposite orientation: both are dropped, they were an internal double wall);
///  - "removed_unreferenced_vertices";
///  - "split_non_manifold_vertices": a vertex where separate fans of faces touch becomes one vertex
///    per fan (same position);
///  - "reoriented_faces": faces flipped to agree with their neighbours, and whole components flipped
///    so that normals point out of the solid (inner shells of a hollow solid point into the cavity).
/// Second stage of kAuto, only when the first did not give a valid solid (a valid mesh is never
/// changed): "welded_near_duplicate_vertices" (closer than RepairOptions::merge_tolerance times the
/// bounding-box diagonal; the faces this collapses are dropped as above), "filled_holes" (CGAL PMP
/// triangulate_refine_and_fair_hole on every hole of at most max_hole_edges boundary edges;
/// "filled_hole_faces" counts the faces added). Last resort of kAuto, and all of kWrap: "alpha_wrap"
/// (the proxy replaces the input; see RepairReport for alpha, offset, size and Hausdorff distances).
/// What is refused (listed in MeshReport::problems; an ObjectModel cannot be built from it):
/// open surfaces (boundary edges), non-manifold edges or vertices, non-orientable surfaces,
/// self-intersections (unless allowed), zero volume, and any defect at all in kNone. kAuto and kWrap
/// refuse only what cannot be wrapped (nothing to wrap, budget exceeded).

#include <cstddef>
#include <string>
#include <vector>

#include "graspq/objects/mesh.h"

namespace graspq::objects {

/// What CheckAndRepairMesh may do to a mesh that is not a valid solid.
enum class RepairMode {
  /// Default. A mesh that is already a valid solid after the exact, combinatorial steps of kTopology is
  /// used as it is (not changed at all). Otherwise the geometric steps follow: vertices closer than
  /// merge_tolerance (relative to the bounding-box diagonal) are welded, non-manifold vertices split,
  /// holes of at most max_hole_edges boundary edges filled (CGAL PMP triangulate, refine, fair). If the
  /// result is still not a valid solid (self-intersections, large holes, non-manifold edges,
  /// overlapping shells, triangle soups) a watertight proxy is built by 3D alpha wrapping.
  kAuto,
  /// Only steps that move no vertex: merge vertices at exactly the same position, split non-manifold
  /// vertices, drop faces with a repeated vertex or zero area and duplicate faces, orient. Anything
  /// else is refused.
  kTopology,
  /// Always use the alpha-wrap proxy of the input (even for a valid mesh).
  kWrap,
  /// Strict: only check; any defect at all is a problem (the mesh is refused).
  kNone,
};

/// "auto", "topology", "wrap", "none".
const char* RepairModeName(RepairMode mode);
/// Inverse of RepairModeName. \throws InputError naming `what` and the value if it is none of them.
RepairMode ParseRepairMode(const std::string& name, const std::string& what = "repair mode");

/// How much checking and repair CheckAndRepairMesh does.
struct RepairOptions {
  RepairMode mode = RepairMode::kAuto;    ///< See RepairMode.
  bool check_self_intersections = true;   ///< Run CGAL's self-intersection test (O(n log n)).
  /// true: self-intersections are a warning, not a problem (and kAuto does not wrap for them).
  bool allow_self_intersections = false;
  /// kAuto: vertices closer than merge_tolerance · (bounding-box diagonal) are welded. In [0, 1e-2].
  double merge_tolerance = 1e-6;
  /// kAuto: holes with at most this many boundary edges are filled (triangulated, refined, faired);
  /// larger ones lead to the proxy. >= 0 (0: fill none).
  int max_hole_edges = 200;
  /// Alpha-wrap parameters [m]: alpha is the radius of the ball that cannot pass through the proxy
  /// (features and gaps narrower than ~alpha are closed over), offset the distance of the proxy from
  /// the input. 0 = from the input's bounding-box diagonal d and the hand: alpha = d / 20 (CGAL's
  /// recommended relative value), or min(d / 20, hand_fingertip_width / 2) when the hand is known: a
  /// gap or a feature narrower than a fingertip can neither be entered nor pinched, so closing it
  /// over changes no grasp the hand can make. See docs/objects.md.
  double wrap_alpha = 0.0;
  double wrap_offset = 0.0;  ///< [m], 0 = alpha / 30; must be < alpha.
  /// Width of the hand's fingertip [m] (0: unknown); sets alpha when wrap_alpha is 0 (see above).
  double hand_fingertip_width = 0.0;
  /// Budget of the wrap: wall-clock seconds and Delaunay vertices. Exceeding either throws
  /// InputError naming the input, the budget and what to change. Also refused before any work: a
  /// ratio d / alpha above max_wrap_ratio (the proxy would have ~(d/alpha)² triangles).
  double max_wrap_seconds = 60.0;
  int max_wrap_vertices = 2000000;
  double max_wrap_ratio = 2000.0;
  /// \throws InputError naming the bad field (tolerance out of range, negative sizes, offset >= alpha,
  ///         non-positive budgets).
  void Validate() const;
};

/// Which surface an ObjectModel uses (for collision, contacts, normals and mass properties).
enum class SurfaceSource {
  kInput,     ///< the input mesh, unchanged (up to the order of vertices and faces)
  kRepaired,  ///< the input after repair (welded, split, faces dropped/reoriented, holes filled)
  kProxy,     ///< the alpha-wrap proxy: watertight, manifold, offset outside the input
};

/// "input", "repaired", "alpha_wrap_proxy".
const char* SurfaceSourceName(SurfaceSource source);

/// What the repair pipeline decided, beyond the list of steps (MeshReport::repairs).
struct RepairReport {
  RepairMode mode = RepairMode::kAuto;           ///< The mode asked for.
  SurfaceSource surface = SurfaceSource::kInput;  ///< The surface used.
  std::size_t filled_holes = 0;                  ///< Holes closed by hole filling.
  std::size_t unfaired_holes = 0;                ///< Of those, holes whose fairing failed (triangulated, refined only).
  double merge_distance = 0.0;                   ///< Weld tolerance used [m] (0 if no weld ran).
  std::vector<std::string> input_problems;       ///< Why the input itself was not a valid solid (kAuto/kWrap).
  bool wrapped = false;                          ///< A proxy was built.
  double alpha = 0.0;                            ///< Alpha used [m] (wrapped only).
  double offset = 0.0;                           ///< Offset used [m] (wrapped only).
  double wrap_seconds = 0.0;                     ///< Time spent wrapping [s] (not part of any result).
  std::size_t proxy_triangles = 0;               ///< Triangles of the proxy.
  /// One-sided Hausdorff distances [m] (CGAL PMP sampling, approximate_Hausdorff_distance's method):
  /// from the input's surface to the proxy, and from the proxy to the input's surface.
  double hausdorff_input_to_proxy = 0.0;
  double hausdorff_proxy_to_input = 0.0;
  /// Volume of the input as given (signed, divergence theorem; meaningless unless closed) and of the
  /// surface used [m³]: how much the repair changed it.
  double input_volume = 0.0;
  double volume = 0.0;
};

/// One repair that was done, e.g. {"merged_duplicate_vertices", 12}.
struct MeshRepair {
  std::string kind;       ///< Stable machine name (see the file comment for the list).
  std::size_t count = 0;  ///< How many vertices/faces it touched.
};

/// What was found in a mesh, what was repaired, and what remains wrong.
struct MeshReport {
  std::string source;                     ///< File path or generator name.
  double scale = 1.0;                     ///< File units -> metres applied when loading (LoadObject).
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
  RepairReport repair;                    ///< Mode, surface used, holes, proxy and its distances.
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
