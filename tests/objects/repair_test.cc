// The repair pipeline's modes (RepairMode) on small constructed meshes, one per defect class: what was
// done, a bound on the volume change, and for the alpha-wrap proxy the bounds CGAL's method guarantees
// (the proxy encloses the input; one-sided Hausdorff distances at most alpha + offset), cross-checked
// with graspq's own closest-point code.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspq/objects/mass_properties.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/primitives.h"
#include "graspq/objects/surface_bvh.h"
#include "graspq/objects/validation.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::ExpectInputError;

RepairOptions Mode(RepairMode mode) {
  RepairOptions o;
  o.mode = mode;
  return o;
}

bool HasWarning(const MeshReport& r, const std::string& text) {
  for (const auto& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

TriangleMesh Concatenate(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh both = a;
  const int off = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) both.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  return both;
}

TriangleMesh Translated(TriangleMesh m, const Eigen::Vector3d& d) {
  for (auto& v : m.vertices) v += d;
  return m;
}

/// The sphere without the faces around its north pole: one hole of `segments` boundary edges.
TriangleMesh SphereWithPoleHole(double radius, int segments) {
  TriangleMesh m = SphereMesh(radius, segments);
  int pole = 0;
  for (int i = 0; i < static_cast<int>(m.vertices.size()); ++i) {
    if (m.vertices[i].z() > m.vertices[pole].z()) pole = i;
  }
  std::vector<Eigen::Vector3i> kept;
  for (const auto& t : m.triangles) {
    if (t[0] != pole && t[1] != pole && t[2] != pole) kept.push_back(t);
  }
  m.triangles = kept;
  return m;
}

/// Largest distance from the proxy's vertices to the input's triangles (graspq's BVH, unsigned).
double MaxVertexDistance(const TriangleMesh& from, const TriangleMesh& to) {
  const SurfaceBvh bvh(to);
  double d = 0;
  for (const auto& v : from.vertices) d = std::max(d, bvh.ClosestPointBruteForce(v).distance);
  return d;
}

/// The proxy guarantees of alpha wrapping (Portaneri et al. 2022): it encloses the input, and both
/// one-sided Hausdorff distances are at most alpha + offset; the reported proxy->input distance is at
/// least the largest vertex distance (vertices are part of CGAL's sample) and at least ~offset.
/// `internal_walls`: the input has faces inside the solid (overlapping shells), whose distance to the
/// proxy is not bounded by alpha + offset.
void ExpectProxyBounds(const TriangleMesh& input, const CheckedMesh& c, bool internal_walls = false) {
  const RepairReport& r = c.report.repair;
  ASSERT_TRUE(r.wrapped);
  EXPECT_EQ(r.surface, SurfaceSource::kProxy);
  EXPECT_TRUE(c.report.usable());
  EXPECT_TRUE(c.report.closed && c.report.manifold && c.report.outward);
  EXPECT_TRUE(c.report.self_intersection_checked);
  EXPECT_EQ(c.report.self_intersecting_pairs, 0u);
  EXPECT_EQ(r.proxy_triangles, c.mesh.triangles.size());
  EXPECT_GT(r.alpha, 0.0);
  EXPECT_GT(r.offset, 0.0);
  if (!internal_walls) {
    EXPECT_LE(r.hausdorff_input_to_proxy, r.alpha + r.offset);
  }
  EXPECT_GE(r.hausdorff_input_to_proxy, 0.9 * r.offset);
  EXPECT_LE(r.hausdorff_proxy_to_input, r.alpha + r.offset);
  EXPECT_GE(r.hausdorff_proxy_to_input, 0.9 * r.offset);
  EXPECT_GE(r.hausdorff_proxy_to_input, MaxVertexDistance(c.mesh, input) - 1e-12);
  // Every vertex of an input face is inside the proxy (signed distance < 0, graspq's own inside test).
  const SurfaceBvh proxy(c.mesh);
  for (const auto& t : input.triangles) {
    for (int k = 0; k < 3; ++k) EXPECT_LT(proxy.ClosestPoint(input.vertices[t[k]]).signed_distance, 0.0);
  }
}

TEST(Repair, ValidMeshIsNotChangedAtAll) {
  for (const TriangleMesh& m : {SphereMesh(0.04, 24), TorusMesh(0.05, 0.02, 16), BoxMesh({0.1, 0.02, 0.05})}) {
    const CheckedMesh c = CheckAndRepairMesh(m, {}, "valid");
    ASSERT_TRUE(c.report.usable());
    EXPECT_EQ(c.report.repair.surface, SurfaceSource::kInput);
    EXPECT_TRUE(c.report.repairs.empty());
    EXPECT_FALSE(c.report.repair.wrapped);
    ASSERT_EQ(c.mesh.vertices.size(), m.vertices.size());
    ASSERT_EQ(c.mesh.triangles.size(), m.triangles.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) EXPECT_EQ(c.mesh.vertices[i], m.vertices[i]);
    for (std::size_t i = 0; i < m.triangles.size(); ++i) EXPECT_EQ(c.mesh.triangles[i], m.triangles[i]);
    const MassProperties a = ComputeMassProperties(m), b = ComputeMassProperties(c.mesh);
    EXPECT_NEAR(a.volume, b.volume, 1e-12 * a.volume);
    EXPECT_LT((a.p_OCm - b.p_OCm).norm(), 1e-12);
    EXPECT_LT((a.I_Cm_O - b.I_Cm_O).norm(), 1e-12 * a.I_Cm_O.norm());
    EXPECT_EQ(c.report.repair.volume, c.report.repair.input_volume);
  }
}

TEST(Repair, NearDuplicateVerticesAreWelded) {
  // Every triangle with its own vertices, each moved by up to 1e-8 of the diagonal: the exact merge
  // stitches nothing, the weld (tolerance 1e-6 of the diagonal) stitches the sphere back.
  const TriangleMesh clean = SphereMesh(0.05, 16);
  TriangleMesh soup;
  std::mt19937_64 rng(7);
  const double diag = 0.1 * std::sqrt(3.0), jitter = 1e-8 * diag;
  auto u = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5; };
  for (const auto& t : clean.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(clean.vertices[t[k]] + jitter * Eigen::Vector3d(u(), u(), u()));
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  EXPECT_FALSE(CheckAndRepairMesh(soup, Mode(RepairMode::kTopology), "jittered").report.usable());
  const CheckedMesh c = CheckAndRepairMesh(soup, {}, "jittered");
  ASSERT_TRUE(c.report.usable()) << c.report.problems.size();
  EXPECT_EQ(c.report.repair.surface, SurfaceSource::kRepaired);
  EXPECT_FALSE(c.report.repair.wrapped);
  EXPECT_EQ(c.report.RepairCount("welded_near_duplicate_vertices"), soup.vertices.size() - clean.vertices.size());
  EXPECT_EQ(c.mesh.vertices.size(), clean.vertices.size());
  EXPECT_NEAR(c.report.repair.merge_distance, 1e-6 * diag, 1e-12 * diag);
  // Volume change bounded by area x jitter.
  const double v = SphereMeshVolume(0.05, 16);
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, v, 4 * M_PI * 0.05 * 0.05 * jitter);
}

TEST(Repair, NonManifoldVertexIsSplit) {
  // Two boxes touching at one corner: the shared vertex has two fans.
  TriangleMesh a = BoxMesh({1, 1, 1});
  TriangleMesh b = Translated(BoxMesh({1, 1, 1}), {1, 1, 1});
  TriangleMesh both = Concatenate(a, b);
  // Make the touching corner one vertex: b's (-0.5,-0.5,-0.5)+1 == a's (0.5,0.5,0.5).
  int va = -1, vb = -1;
  for (int i = 0; i < 8; ++i) {
    if (a.vertices[i].isApproxToConstant(0.5)) va = i;
    if (b.vertices[i].isApproxToConstant(0.5)) vb = 8 + i;
  }
  ASSERT_GE(va, 0);
  ASSERT_GE(vb, 0);
  for (auto& t : both.triangles) {
    for (int k = 0; k < 3; ++k) t[k] = t[k] == vb ? va : t[k];
  }
  const CheckedMesh strict = CheckAndRepairMesh(both, Mode(RepairMode::kNone), "corner");
  EXPECT_EQ(strict.report.non_manifold_vertices, 1u);
  // After the split the boxes still touch at that point, which CGAL's test counts as an
  // intersection: allowed here to see the split itself (kAuto without allowing wraps, below).
  RepairOptions topo = Mode(RepairMode::kTopology);
  topo.allow_self_intersections = true;
  const CheckedMesh c = CheckAndRepairMesh(both, topo, "corner");
  ASSERT_TRUE(c.report.usable());
  EXPECT_EQ(c.report.RepairCount("split_non_manifold_vertices"), 1u);
  EXPECT_TRUE(c.report.manifold && c.report.closed && c.report.outward);
  EXPECT_EQ(c.report.components, 2u);
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, 2.0, 1e-12);
  const CheckedMesh w = CheckAndRepairMesh(both, {}, "corner");
  ExpectProxyBounds(both, w);
  EXPECT_NEAR(w.report.repair.volume, 2.0, 12 * (w.report.repair.alpha + w.report.repair.offset));
}

TEST(Repair, SmallHoleIsFilledLargeHoleIsWrapped) {
  const TriangleMesh open = SphereWithPoleHole(0.05, 24);
  const CheckedMesh refused = CheckAndRepairMesh(open, Mode(RepairMode::kTopology), "holed");
  EXPECT_FALSE(refused.report.usable());
  EXPECT_EQ(refused.report.boundary_edges, 24u);
  // No hole filling and the default alpha (d / 20 = 8.7 mm, below the hole's radius of 13 mm): the
  // wrap gets inside and is a thin shell around the sheet, which the report says.
  RepairOptions no_holes;
  no_holes.max_hole_edges = 0;
  const CheckedMesh shell = CheckAndRepairMesh(open, no_holes, "holed");
  ExpectProxyBounds(open, shell, /*internal_walls=*/true);  // the sheet inside is only partly reached
  EXPECT_TRUE(HasWarning(shell.report, "thin shell"));
  EXPECT_LT(shell.report.repair.volume, 0.5 * SphereMeshVolume(0.05, 24));

  const CheckedMesh c = CheckAndRepairMesh(open, {}, "holed");
  ASSERT_TRUE(c.report.usable());
  EXPECT_EQ(c.report.repair.surface, SurfaceSource::kRepaired);
  EXPECT_EQ(c.report.repair.filled_holes, 1u);
  EXPECT_EQ(c.report.RepairCount("filled_holes"), 1u);
  EXPECT_GE(c.report.RepairCount("filled_hole_faces"), 22u);  // at least a fan's worth (n - 2)
  EXPECT_TRUE(c.report.closed && c.report.outward);
  EXPECT_FALSE(c.report.repair.input_problems.empty());
  // The patch lies between the flat cap (volume of the sphere minus the pole cone) and the sphere:
  // its volume is within the spherical cap's of the full polyhedron's.
  const double full = SphereMeshVolume(0.05, 24);
  const double h = 0.05 * (1 - std::cos(2 * M_PI / 24));  // cap height above the hole's plane
  const double cap = M_PI * h * h * (3 * 0.05 - h) / 3;
  EXPECT_NEAR(ComputeMassProperties(c.mesh).volume, full, cap);

  // The same hole over the size limit: the proxy closes it (alpha larger than the hole).
  RepairOptions small = {};
  small.max_hole_edges = 8;
  small.wrap_alpha = 0.03;
  const CheckedMesh w = CheckAndRepairMesh(open, small, "holed");
  ExpectProxyBounds(open, w);
  EXPECT_TRUE(HasWarning(w.report, "using its alpha-wrap proxy"));
  EXPECT_NEAR(w.report.repair.volume, full, 4 * M_PI * 0.05 * 0.05 * (w.report.repair.alpha + w.report.repair.offset));
  EXPECT_GT(w.report.repair.volume, full - cap);
}

TEST(Repair, SelfIntersectingShellsAreWrappedAroundTheUnion) {
  const TriangleMesh both = Concatenate(BoxMesh({1, 1, 1}), Translated(BoxMesh({1, 1, 1}), {0.5, 0.3, 0.2}));
  RepairOptions o;
  o.wrap_alpha = 0.05;
  const CheckedMesh c = CheckAndRepairMesh(both, o, "overlap");
  ExpectProxyBounds(both, c, /*internal_walls=*/true);
  // The deepest input point inside the union is a corner of one box in the other: (0, -0.2, -0.3)
  // from b's side ... at most the half-width 0.5 from the outside, plus the offset.
  EXPECT_LE(c.report.repair.hausdorff_input_to_proxy, 0.5 + c.report.repair.offset + 1e-9);
  EXPECT_EQ(c.report.components, 1u);
  // The proxy encloses the union (volume 2 - 0.5·0.7·0.8) and stays within alpha + offset of it.
  const double uni = 2.0 - 0.5 * 0.7 * 0.8;
  const double area = 12.0 - 2 * (0.5 * 0.7 + 0.7 * 0.8 + 0.5 * 0.8);
  EXPECT_GE(c.report.repair.volume, uni);
  EXPECT_LE(c.report.repair.volume, uni + area * (c.report.repair.alpha + c.report.repair.offset));
  EXPECT_NEAR(c.report.repair.alpha, 0.05, 0.0);
  EXPECT_NEAR(c.report.repair.offset, 0.05 / 30, 1e-15);
  const ObjectModel obj = ObjectModel::FromMesh(both, "overlap", {}, o);
  EXPECT_EQ(obj.report().repair.surface, SurfaceSource::kProxy);
  EXPECT_NEAR(obj.mass_properties().volume, c.report.repair.volume, 1e-12);
}

TEST(Repair, TriangleSoupBecomesOneSolid) {
  // Disconnected triangles with gaps (each shrunk towards its centroid by 1%): not a surface at all.
  const TriangleMesh clean = SphereMesh(0.05, 12);
  TriangleMesh soup;
  for (const auto& t : clean.triangles) {
    const Eigen::Vector3d c = (clean.vertices[t[0]] + clean.vertices[t[1]] + clean.vertices[t[2]]) / 3;
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(c + 0.99 * (clean.vertices[t[k]] - c));
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  const CheckedMesh c = CheckAndRepairMesh(soup, {}, "soup");
  ExpectProxyBounds(soup, c);
  EXPECT_EQ(c.report.components, 1u);
  EXPECT_GT(c.report.repair.volume, 0.9 * SphereMeshVolume(0.05, 12));
}

TEST(Repair, WrapModeAlwaysWrapsNoneAndTopologyNever) {
  const TriangleMesh m = SphereMesh(0.05, 16);
  const CheckedMesh w = CheckAndRepairMesh(m, Mode(RepairMode::kWrap), "sphere");
  ExpectProxyBounds(m, w);
  EXPECT_EQ(w.report.repair.mode, RepairMode::kWrap);
  const TriangleMesh overlap = Concatenate(BoxMesh({1, 1, 1}), Translated(BoxMesh({1, 1, 1}), {0.5, 0.3, 0.2}));
  for (RepairMode mode : {RepairMode::kNone, RepairMode::kTopology}) {
    const CheckedMesh c = CheckAndRepairMesh(overlap, Mode(mode), "overlap");
    EXPECT_FALSE(c.report.usable());
    EXPECT_FALSE(c.report.repair.wrapped);
  }
}

TEST(Repair, WrapBudgetsGiveClearErrors) {
  const TriangleMesh m = Concatenate(BoxMesh({1, 1, 1}), Translated(BoxMesh({1, 1, 1}), {0.5, 0.3, 0.2}));
  RepairOptions o;
  o.max_wrap_seconds = 1e-9;
  ExpectInputError([&] { CheckAndRepairMesh(m, o, "overlap.off"); }, {"overlap.off", "exceeded its time budget"});
  o = {};
  o.max_wrap_vertices = 20;
  ExpectInputError([&] { CheckAndRepairMesh(m, o, "overlap.off"); }, {"overlap.off", "size budget of 20"});
  o = {};
  o.wrap_alpha = 1e-4;
  ExpectInputError([&] { CheckAndRepairMesh(m, o, "overlap.off"); },
                   {"overlap.off", "alpha = 0.0001 m", "exceeds the size budget", "--object-scale"});
}

TEST(Repair, UnrepairableInputNamesTheReason) {
  TriangleMesh flat;  // every face collinear: nothing to repair or wrap
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  flat.triangles = {{0, 1, 2}, {1, 2, 3}, {0, 2, 3}};
  ExpectInputError([&] { CheckAndRepairMesh(flat, {}, "flat.obj"); }, {"flat.obj", "degenerate"});
  ExpectInputError([&] { CheckAndRepairMesh(flat, Mode(RepairMode::kWrap), "flat.obj"); }, {"flat.obj", "degenerate"});
  TriangleMesh nan = BoxMesh({1, 1, 1});
  nan.vertices[3].y() = std::nan("");
  ExpectInputError([&] { CheckAndRepairMesh(nan, {}, "nan.stl"); }, {"nan.stl", "non-finite"});
  ExpectInputError([&] { ObjectModel::FromMesh(TriangleMesh{}, "empty.ply"); }, {"empty.ply", "empty"});
}

TEST(Repair, OptionsAndModeNames) {
  for (RepairMode m : {RepairMode::kAuto, RepairMode::kTopology, RepairMode::kWrap, RepairMode::kNone}) {
    EXPECT_EQ(ParseRepairMode(RepairModeName(m)), m);
  }
  ExpectInputError([] { ParseRepairMode("fix", "--repair"); }, {"--repair", "'fix'", "auto, topology, wrap, none"});
  RepairOptions o;
  o.merge_tolerance = 0.5;
  ExpectInputError([&] { o.Validate(); }, {"merge_tolerance 0.5"});
  o = {};
  o.wrap_alpha = 0.01;
  o.wrap_offset = 0.02;
  ExpectInputError([&] { o.Validate(); }, {"wrap_offset 0.02", "smaller than wrap_alpha"});
  o = {};
  o.max_wrap_seconds = 0;
  ExpectInputError([&] { o.Validate(); }, {"max_wrap_seconds"});
  o = {};
  o.hand_fingertip_width = -1;
  ExpectInputError([&] { o.Validate(); }, {"hand_fingertip_width -1"});
}

TEST(Repair, FingertipWidthSetsAlpha) {
  const TriangleMesh m = SphereMesh(0.05, 16);
  RepairOptions o = Mode(RepairMode::kWrap);
  o.hand_fingertip_width = 0.01;  // alpha = min(d/20 = 0.0087, 0.005)
  EXPECT_NEAR(CheckAndRepairMesh(m, o, "s").report.repair.alpha, 0.005, 1e-15);
  o.hand_fingertip_width = 0.5;  // the bounding box limits it
  const double d = (Eigen::Vector3d::Constant(0.1)).norm();
  EXPECT_NEAR(CheckAndRepairMesh(m, o, "s").report.repair.alpha, d / 20, 1e-3 * d / 20);
}

}  // namespace
}  // namespace graspq::objects
