#include "graspq/objects/validation.h"

#include <gtest/gtest.h>

#include "graspq/objects/mass_properties.h"
#include "graspq/objects/primitives.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::ExpectInputError;

bool HasProblem(const MeshReport& r, const std::string& text) {
  for (const auto& p : r.problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  return false;
}

/// The box with every triangle carrying its own three vertices (like an STL file).
PolygonSoup Unshared(const TriangleMesh& mesh) {
  PolygonSoup s;
  for (const auto& t : mesh.triangles) {
    const int base = static_cast<int>(s.points.size());
    for (int k = 0; k < 3; ++k) s.points.push_back(mesh.vertices[t[k]]);
    s.polygons.push_back({base, base + 1, base + 2});
  }
  return s;
}

TEST(CheckAndRepairMesh, CleanBoxNeedsNothing) {
  const CheckedMesh c = CheckAndRepairMesh(BoxMesh({1, 2, 3}), {}, "box");
  EXPECT_TRUE(c.report.usable());
  EXPECT_TRUE(c.report.closed && c.report.manifold && c.report.oriented && c.report.outward);
  EXPECT_TRUE(c.report.self_intersection_checked);
  EXPECT_EQ(c.report.self_intersecting_pairs, 0u);
  EXPECT_TRUE(c.report.repairs.empty());
  EXPECT_EQ(c.report.triangles, 12u);
  EXPECT_EQ(c.report.components, 1u);
}

TEST(CheckAndRepairMesh, StitchesDuplicatedVertices) {
  const CheckedMesh c = CheckAndRepairMesh(Unshared(SphereMesh(1.0, 12)), {}, "soup");
  EXPECT_TRUE(c.report.usable());
  EXPECT_EQ(c.mesh.vertices.size(), SphereMesh(1.0, 12).vertices.size());
  EXPECT_GT(c.report.RepairCount("merged_duplicate_vertices"), 0u);
  // Without repair the unstitched soup is open.
  RepairOptions off;
  off.mode = RepairMode::kNone;
  const CheckedMesh raw = CheckAndRepairMesh(Unshared(SphereMesh(1.0, 12)), off, "soup");
  EXPECT_FALSE(raw.report.usable());
  EXPECT_TRUE(HasProblem(raw.report, "open surface"));
}

TEST(CheckAndRepairMesh, FixesFlippedFacesAndInwardShells) {
  TriangleMesh m = SphereMesh(1.0, 16);
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) std::swap(m.triangles[f][1], m.triangles[f][2]);
  CheckedMesh c = CheckAndRepairMesh(m, {}, "flipped");
  EXPECT_TRUE(c.report.usable());
  EXPECT_EQ(c.report.RepairCount("reoriented_faces"), (m.triangles.size() + 2) / 3);
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, SphereMeshVolume(1.0, 16), 1e-12);

  TriangleMesh inward = SphereMesh(1.0, 16);
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  c = CheckAndRepairMesh(inward, {}, "inward");
  EXPECT_EQ(c.report.RepairCount("reoriented_faces"), inward.triangles.size());
  EXPECT_TRUE(c.report.outward);

  RepairOptions off;
  off.mode = RepairMode::kNone;
  c = CheckAndRepairMesh(inward, off, "inward");
  EXPECT_TRUE(HasProblem(c.report, "inconsistently oriented or the surface faces inward (repair is off)"));
}

TEST(CheckAndRepairMesh, HollowSphereInnerShellFacesTheCavity) {
  // Two concentric spheres, both given outward: the inner one must be flipped (nesting depth 1).
  TriangleMesh outer = SphereMesh(1.0, 24), inner = SphereMesh(0.5, 24);
  TriangleMesh both = outer;
  const int off = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (auto t : inner.triangles) both.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  const CheckedMesh c = CheckAndRepairMesh(both, {}, "hollow");
  ASSERT_TRUE(c.report.usable());
  EXPECT_EQ(c.report.components, 2u);
  EXPECT_EQ(c.report.RepairCount("reoriented_faces"), inner.triangles.size());
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, SphereMeshVolume(1.0, 24) - SphereMeshVolume(0.5, 24), 1e-12);
}

TEST(CheckAndRepairMesh, OpenMeshIsRefusedWithTheNumberOfBoundaryEdges) {
  TriangleMesh m = BoxMesh({1, 1, 1});
  m.triangles.pop_back();
  RepairOptions topology;  // kAuto would fill the hole (repair_test.cc)
  topology.mode = RepairMode::kTopology;
  const CheckedMesh c = CheckAndRepairMesh(m, topology, "open box");
  EXPECT_FALSE(c.report.usable());
  EXPECT_FALSE(c.report.closed);
  EXPECT_EQ(c.report.boundary_edges, 3u);
  EXPECT_TRUE(HasProblem(c.report, "open surface: 3 boundary edges"));
}

TEST(CheckAndRepairMesh, DegenerateAndDuplicateFaces) {
  TriangleMesh m = BoxMesh({1, 1, 1});
  m.triangles.push_back({0, 0, 1});          // repeated vertex
  m.triangles.push_back(m.triangles[0]);      // exact duplicate
  const CheckedMesh c = CheckAndRepairMesh(m, {}, "dups");
  EXPECT_TRUE(c.report.usable());
  EXPECT_EQ(c.report.RepairCount("removed_degenerate_faces"), 1u);
  EXPECT_EQ(c.report.RepairCount("removed_duplicate_faces"), 1u);
  EXPECT_EQ(c.report.triangles, 12u);
  RepairOptions off;
  off.mode = RepairMode::kNone;
  const CheckedMesh raw = CheckAndRepairMesh(m, off, "dups");
  EXPECT_TRUE(HasProblem(raw.report, "1 faces with a repeated vertex"));
  EXPECT_TRUE(HasProblem(raw.report, "1 duplicate faces"));
}

TEST(CheckAndRepairMesh, ZeroAreaFaceIsCollapsedByCgal) {
  // A tetrahedron whose edge 0-1 is split by a vertex 4 on it, with the split edge shared by a flat
  // (zero-area) triangle (0, 4, 1) and the two faces that use 0-4 and 4-1 on one side.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0, 0}};
  // Faces of the outward tetrahedron (0,2,1), (0,1,3), (0,3,2), (1,2,3) with edge 0-1 split:
  // (0,2,1) -> (0,2,4), (4,2,1); (0,1,3) stays whole on the other side, plus the sliver (0,4,1).
  m.triangles = {{0, 2, 4}, {4, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  // Edge 0-1 now only has face (0,1,3); faces (0,2,4),(4,2,1) use 0-4, 4-1. Close with the sliver.
  m.triangles.push_back({0, 4, 1});
  const CheckedMesh c = CheckAndRepairMesh(m, {}, "sliver");
  EXPECT_TRUE(c.report.usable()) << (c.report.problems.empty() ? "" : c.report.problems[0]);
  EXPECT_EQ(c.report.degenerate_faces, 0u);
  EXPECT_GE(c.report.RepairCount("removed_degenerate_faces"), 1u);
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, 1.0 / 6.0, 1e-12);
}

TEST(CheckAndRepairMesh, NonManifoldEdgeIsRefused) {
  // Three triangles on one edge (a "book" with three pages) closed into two tetrahedra sharing a face
  // would be manifold; instead glue two closed tetrahedra along an edge.
  TriangleMesh a = BoxMesh({1, 1, 1});
  TriangleMesh b = BoxMesh({1, 1, 1});
  // Shift b so that it shares exactly one edge with a (the edge x = 0.5, y = 0.5, z in [-0.5, 0.5]).
  for (auto& v : b.vertices) v += Eigen::Vector3d(1, 1, 0);
  TriangleMesh both = a;
  const int off = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) both.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  // Share the two end vertices of the edge (kNone does not merge duplicates itself).
  for (auto& t : both.triangles) {
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < off; ++i) {
        if (t[k] >= off && both.vertices[t[k]] == both.vertices[i]) t[k] = i;
      }
    }
  }
  RepairOptions strict;
  strict.mode = RepairMode::kNone;
  const CheckedMesh c = CheckAndRepairMesh(both, strict, "two boxes on an edge");
  EXPECT_FALSE(c.report.usable());
  EXPECT_FALSE(c.report.manifold);
  EXPECT_TRUE(HasProblem(c.report, "not 2-manifold"));
  // kTopology splits the edge's two end vertices (two fans each): two closed boxes that still touch
  // along the edge, which the self-intersection test refuses (kAuto would wrap, repair_test.cc).
  RepairOptions topology;
  topology.mode = RepairMode::kTopology;
  const CheckedMesh t = CheckAndRepairMesh(both, topology, "two boxes on an edge");
  EXPECT_EQ(t.report.RepairCount("split_non_manifold_vertices"), 2u);
  EXPECT_TRUE(t.report.manifold && t.report.closed);
  EXPECT_TRUE(HasProblem(t.report, "self-intersecting"));
}

TEST(CheckAndRepairMesh, SelfIntersectionRefusedUnlessAllowed) {
  TriangleMesh a = BoxMesh({1, 1, 1});
  TriangleMesh b = BoxMesh({1, 1, 1});
  for (auto& v : b.vertices) v += Eigen::Vector3d(0.5, 0.3, 0.2);
  TriangleMesh both = a;
  const int off = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) both.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  RepairOptions topology;  // kAuto would wrap it (repair_test.cc)
  topology.mode = RepairMode::kTopology;
  CheckedMesh c = CheckAndRepairMesh(both, topology, "overlap");
  EXPECT_FALSE(c.report.usable());
  EXPECT_GT(c.report.self_intersecting_pairs, 0u);
  EXPECT_TRUE(HasProblem(c.report, "self-intersecting"));
  RepairOptions allow;
  allow.allow_self_intersections = true;
  c = CheckAndRepairMesh(both, allow, "overlap");
  EXPECT_TRUE(c.report.usable());
  ASSERT_EQ(c.report.warnings.size(), 1u);
  EXPECT_NE(c.report.warnings[0].find("self-intersecting"), std::string::npos);
  RepairOptions skip;
  skip.check_self_intersections = false;
  c = CheckAndRepairMesh(both, skip, "overlap");
  EXPECT_TRUE(c.report.usable());
  EXPECT_FALSE(c.report.self_intersection_checked);
}

TEST(CheckAndRepairMesh, PolygonsAreTriangulated) {
  PolygonSoup s;
  // A non-convex planar L-shaped hexagon, extruded into a prism: two hexagon caps + 6 quads.
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (double z : {0.0, 1.0}) {
    for (const auto& p : l) s.points.emplace_back(p.x(), p.y(), z);
  }
  s.polygons.push_back({5, 4, 3, 2, 1, 0});
  s.polygons.push_back({6, 7, 8, 9, 10, 11});
  for (int i = 0; i < 6; ++i) s.polygons.push_back({i, (i + 1) % 6, 6 + (i + 1) % 6, 6 + i});
  const CheckedMesh c = CheckAndRepairMesh(s, {}, "L prism");
  ASSERT_TRUE(c.report.usable()) << c.report.problems[0];
  EXPECT_EQ(c.report.RepairCount("triangulated_polygons"), 8u);
  EXPECT_EQ(c.report.triangles, 2u * 4 + 6u * 2);
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, 3.0, 1e-12);  // L area 3, height 1
}

TEST(CheckAndRepairMesh, BadIndicesAndEmptyInputThrow) {
  PolygonSoup s;
  ExpectInputError([&] { CheckAndRepairMesh(s, {}, "nothing"); }, {"nothing", "empty"});
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.polygons = {{0, 1, 3}};
  ExpectInputError([&] { CheckAndRepairMesh(s, {}, "idx"); }, {"idx", "face 0", "vertex 3"});
  s.polygons = {{0, 1}};
  ExpectInputError([&] { CheckAndRepairMesh(s, {}, "two"); }, {"face 0", "2 vertices"});
  s.polygons = {{0, 0, 0}};
  ExpectInputError([&] { CheckAndRepairMesh(s, {}, "degenerate"); }, {"no usable face"});
}

}  // namespace
}  // namespace graspq::objects
