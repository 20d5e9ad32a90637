// Real meshes no one here made: CGAL's demo data (libcgal-demo) and assimp's test models.
#include <gtest/gtest.h>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/object_model.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::AssimpModel;
using testing::CgalMesh;
using testing::ExpectInputError;

TEST(CgalDemoData, ClosedMeshesLoadWithPlausibleMassProperties) {
  struct Case {
    const char* file;
    std::size_t triangles;
  };
  for (const Case& c : {Case{"bunny00.off", 75408}, Case{"elephant.off", 5558}, Case{"knot1.off", 6400},
                        Case{"blobby.off", 4050}, Case{"sphere.ply", 320}, Case{"sphere.stl", 320}}) {
    SCOPED_TRACE(c.file);
    LoadOptions opt;
    // The big bunny (75k triangles) skips the self-intersection test to keep the sanitizer run short;
    // CGAL reports none for it (checked in the Release benchmark run).
    opt.repair.check_self_intersections = std::string(c.file) != "bunny00.off";
    const ObjectModel o = LoadObject(CgalMesh(c.file), opt);
    EXPECT_EQ(o.triangle_count(), c.triangles);
    EXPECT_TRUE(o.report().outward);
    const MassProperties& m = o.mass_properties();
    const Eigen::Vector3d size = o.bounding_box().sizes();
    // Plausible: the volume is positive and below the bounding box's, the centre of mass inside the
    // box, the inertia positive definite with the triangle inequality on principal moments, and
    // ρ between half the smallest and the full box diagonal.
    EXPECT_GT(m.volume, 0.0);
    EXPECT_LT(m.volume, size.prod());
    EXPECT_TRUE(o.bounding_box().contains(m.p_OCm));
    EXPECT_GT(m.principal_moments.minCoeff(), 0.0);
    EXPECT_LE(m.principal_moments[2], m.principal_moments[0] + m.principal_moments[1] + 1e-12 * m.principal_moments[2]);
    EXPECT_GT(o.torque_radius(), 0.5 * size.minCoeff());
    EXPECT_LT(o.torque_radius(), size.norm());
  }
}

TEST(CgalDemoData, SameSphereInThreeFormatsGivesTheSameNumbers) {
  const ObjectModel off = LoadObject(CgalMesh("sphere.off"));
  const ObjectModel ply = LoadObject(CgalMesh("sphere.ply"));
  const ObjectModel stl = LoadObject(CgalMesh("sphere.stl"));
  EXPECT_NEAR(ply.mass_properties().volume, off.mass_properties().volume, 1e-9);
  EXPECT_NEAR(stl.mass_properties().volume, off.mass_properties().volume, 1e-6);  // STL stores floats
  EXPECT_NEAR(stl.torque_radius(), off.torque_radius(), 1e-6);
}

TEST(CgalDemoData, ShuffledOrientationsAreRepairedToTheCleanVolume) {
  for (const auto& [shuffled, clean] : {std::pair<std::string, std::string>{"blobby-shuffled.off", "blobby.off"},
                                        {"cube-shuffled.off", "cube.off"},
                                        {"tet-shuffled.off", "tetrahedron.off"}}) {
    const ObjectModel a = LoadObject(CgalMesh(shuffled));
    const ObjectModel b = LoadObject(CgalMesh(clean));
    EXPECT_GT(a.report().RepairCount("reoriented_faces"), 0u) << shuffled;
    EXPECT_NEAR(a.mass_properties().volume, b.mass_properties().volume, 1e-12) << shuffled;
    LoadOptions strict;
    strict.repair.mode = RepairMode::kNone;
    ExpectInputError([&] { LoadObject(CgalMesh(shuffled), strict); }, {shuffled, "repair is off"});
  }
}

TEST(CgalDemoData, QuadMeshesAreTriangulated) {
  const ObjectModel cube = LoadObject(CgalMesh("cube_quad.off"));
  EXPECT_EQ(cube.report().RepairCount("triangulated_polygons"), 6u);
  EXPECT_NEAR(cube.mass_properties().volume, 8.0, 1e-12);
  const ObjectModel torus = LoadObject(CgalMesh("torus_quad.off"));
  EXPECT_TRUE(torus.report().outward);
}

TEST(CgalDemoData, UnusableMeshesAreRefusedNamingTheProblemWithoutGeometricRepair) {
  // --repair none / topology keep today's strict refusals (kAuto repairs or wraps them: corpus test).
  LoadOptions none;
  none.repair.mode = RepairMode::kNone;
  LoadOptions topology;
  topology.repair.mode = RepairMode::kTopology;
  ExpectInputError([&] { LoadObject(CgalMesh("cube-ouvert.off"), topology); }, {"cube-ouvert.off", "open surface"});
  ExpectInputError([&] { LoadObject(CgalMesh("mushroom.off"), topology); }, {"mushroom.off", "open surface"});
  // kTopology splits the non-manifold vertices; the sheets still touch there (a self-intersection).
  ExpectInputError([&] { LoadObject(CgalMesh("elephant-with-holes.off"), topology); },
                   {"open surface: 1353 boundary edges", "self-intersecting"});
  ExpectInputError([&] { LoadObject(CgalMesh("cow.off"), topology); }, {"cow.off", "self-intersecting"});
  ExpectInputError([&] { LoadObject(CgalMesh("cow.off"), none); }, {"cow.off", "self-intersecting"});
  ExpectInputError([&] { LoadObject(CgalMesh("bull.off"), topology); }, {"bull.off", "self-intersecting: 3 pairs"});
  ExpectInputError([&] { LoadObject(CgalMesh("tetra_intersected_by_triangle.off"), topology); },
                   {"open surface", "self-intersecting"});
  ExpectInputError([&] { LoadObject(CgalMesh("b9.ply")); }, {"b9.ply", "empty mesh", "no faces"});
  LoadOptions allow;
  allow.repair.allow_self_intersections = true;
  const ObjectModel bull = LoadObject(CgalMesh("bull.off"), allow);
  EXPECT_EQ(bull.report().warnings.size(), 1u);
}

TEST(AssimpModels, ValidAndInvalidFiles) {
  const ObjectModel box = LoadObject(AssimpModel("OBJ/box.obj"));
  EXPECT_NEAR(box.mass_properties().volume, 1.0, 1e-12);
  const ObjectModel ply = LoadObject(AssimpModel("PLY/cube_binary.ply"));
  EXPECT_GT(ply.mass_properties().volume, 0.0);
  // A lone triangle and a sphere with a hole: open.
  LoadOptions topology;  // kAuto fills or wraps these (corpus test)
  topology.repair.mode = RepairMode::kTopology;
  ExpectInputError([&] { LoadObject(AssimpModel("STL/triangle.stl"), topology); }, {"triangle.stl", "open surface"});
  ExpectInputError([&] { LoadObject(AssimpModel("STL/sphereWithHole.stl"), topology); }, {"open surface"});
  // The invalid/ folder: empty files of every format we read, malformed indices, a lying header.
  for (const char* f : {"invalid/empty.obj", "invalid/empty.off", "invalid/empty.ply"}) {
    ExpectInputError([&] { LoadObject(AssimpModel(f)); }, {f, "empty"});
  }
  ExpectInputError([] { LoadObject(AssimpModel("invalid/malformed.obj")); }, {"malformed.obj"});
  ExpectInputError([] { LoadObject(AssimpModel("invalid/OutOfMemory.off")); }, {"OutOfMemory.off"});
  for (const char* f : {"invalid/empty.3ds", "invalid/empty.x", "invalid/emptyIrrMesh.xml"}) {
    ExpectInputError([&] { LoadObject(AssimpModel(f)); }, {f, "unknown extension"});
  }
}

}  // namespace
}  // namespace graspq::objects
