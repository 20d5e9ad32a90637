#include "graspq/objects/object_model.h"

#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <set>
#include <thread>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/primitives.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::DataObject;
using testing::ExpectInputError;

TEST(ObjectModel, BoxHasEverythingTheQualityMeasuresNeed) {
  const ObjectModel box = MakeBox({0.06, 0.04, 0.08});
  EXPECT_EQ(box.triangle_count(), 12u);
  EXPECT_NEAR(box.torque_radius(), 0.5 * std::sqrt(0.06 * 0.06 + 0.04 * 0.04 + 0.08 * 0.08), 1e-15);
  EXPECT_LT((box.bounding_box().min() - Eigen::Vector3d(-0.03, -0.02, -0.04)).norm(), 1e-15);
  EXPECT_NEAR(box.surface_area(), 2 * (0.06 * 0.04 + 0.06 * 0.08 + 0.04 * 0.08), 1e-15);
  ASSERT_TRUE(box.analytic_mass_properties().has_value());
  EXPECT_NEAR(box.mass_properties().mass, box.analytic_mass_properties()->mass, 1e-15);
  EXPECT_TRUE(box.Contains({0.0, 0.0, 0.0}));
  EXPECT_FALSE(box.Contains({0.031, 0.0, 0.0}));
  EXPECT_NEAR(box.SignedDistance({0.0, 0.0, 0.05}), 0.01, 1e-15);
}

TEST(ObjectModel, LoadObjectScalesAndNamesTheFile) {
  LoadOptions opt;
  opt.scale = 0.001;
  const ObjectModel box = LoadObject(DataObject("box_60x40x80mm_in_mm.stl"), opt);
  EXPECT_NEAR(box.mass_properties().volume, 0.06 * 0.04 * 0.08, 1e-12);
  EXPECT_EQ(box.name(), DataObject("box_60x40x80mm_in_mm.stl"));
  opt.scale = -1;
  ExpectInputError([&] { LoadObject(DataObject("box_60x40x80mm_in_mm.stl"), opt); }, {"scale -1"});
}

TEST(ObjectModel, OpenMeshIsRefusedNamingTheFileAndProblem) {
  const std::string path = testing::TempPath("open.obj");
  TriangleMesh open = BoxMesh({1, 1, 1});
  open.triangles.pop_back();
  WriteMesh(path, open);
  LoadOptions topology;  // kAuto fills the hole (repair_test.cc)
  topology.repair.mode = RepairMode::kTopology;
  ExpectInputError([&] { LoadObject(path, topology); }, {path, "open surface", "boundary edges"});
  const ObjectModel filled = LoadObject(path);
  EXPECT_EQ(filled.report().repair.surface, SurfaceSource::kRepaired);
  EXPECT_EQ(filled.report().repair.filled_holes, 1u);
  EXPECT_NEAR(filled.mass_properties().volume, 1.0, 1e-12);  // the missing triangle is put back
}

TEST(SampleSurface, DeterministicOnTheSurfaceAndAreaWeighted) {
  const ObjectModel box = MakeBox({1.0, 0.1, 0.1});  // long faces dominate the area
  const SurfaceSamples a = box.SampleSurface(20000, 42), b = box.SampleSurface(20000, 42);
  EXPECT_EQ(a.p_OS, b.p_OS);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_NE(box.SampleSurface(10, 43).p_OS, box.SampleSurface(10, 42).p_OS);
  ASSERT_EQ(a.p_OS.size(), 20000u);
  int on_ends = 0;
  for (std::size_t i = 0; i < a.p_OS.size(); ++i) {
    EXPECT_LT(box.ClosestPoint(a.p_OS[i]).distance, 1e-12);
    EXPECT_NEAR(a.n_O[i].norm(), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(a.n_O[i].dot(box.surface_bvh().FaceNormal(a.faces[i])), 1.0);
    on_ends += std::abs(a.n_O[i].x()) > 0.5 ? 1 : 0;
  }
  // End faces: 2·0.01 of the 0.42 m² total area.
  const double p = 0.02 / 0.42, n = 20000;
  EXPECT_NEAR(on_ends, p * n, 5 * std::sqrt(n * p * (1 - p)));
  // Uniform within a face: mean of x over the long faces is ~0 with sd 1/sqrt(12 n).
  double mean_x = 0;
  int long_faces = 0;
  for (std::size_t i = 0; i < a.p_OS.size(); ++i) {
    if (std::abs(a.n_O[i].x()) < 0.5) mean_x += a.p_OS[i].x(), ++long_faces;
  }
  EXPECT_NEAR(mean_x / long_faces, 0.0, 5.0 / std::sqrt(12.0 * long_faces));
  EXPECT_TRUE(box.SampleSurface(0, 1).p_OS.empty());
  EXPECT_THROW(box.SampleSurface(-1, 1), InputError);
}

TEST(CollisionGeometry, FclSeesTheObjectsAndIsSharedByCopies) {
  const ObjectModel sphere = MakeSphere(0.04);
  const ObjectModel copy = sphere;
  EXPECT_EQ(copy.collision_geometry().get(), sphere.collision_geometry().get());
  EXPECT_EQ(sphere.collision_geometry()->num_tris, static_cast<int>(sphere.triangle_count()));
  // FCL needs a non-const shared_ptr for CollisionObject; it only reads the geometry.
  auto geom = std::const_pointer_cast<CollisionMesh>(sphere.collision_geometry());
  fcl::CollisionObjectd a(geom, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.07, 0, 0);
  fcl::CollisionObjectd b(geom, X_WB);
  fcl::CollisionRequestd creq;
  fcl::CollisionResultd cres;
  fcl::collide(&a, &b, creq, cres);
  EXPECT_TRUE(cres.isCollision());  // 0.07 < 2·0.04
  X_WB.translation() = Eigen::Vector3d(0.1, 0, 0);
  b.setTransform(X_WB);
  b.computeAABB();
  cres.clear();
  fcl::collide(&a, &b, creq, cres);
  EXPECT_FALSE(cres.isCollision());
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;
  fcl::distance(&a, &b, dreq, dres);
  EXPECT_NEAR(dres.min_distance, 0.1 - 0.08, 1e-4);  // inscribed mesh: slightly more than 0.02
  EXPECT_GE(dres.min_distance, 0.02 - 1e-12);
}

TEST(ObjectModel, ConstQueriesFromManyThreads) {
  const ObjectModel mug = LoadObject(DataObject("mug.obj"));
  const SurfaceSamples s = mug.SampleSurface(400, 9);
  std::vector<int> faces(s.p_OS.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < s.p_OS.size(); i += 3) {
        // A point just outside along the normal has that face (or an equidistant one) closest.
        const SurfacePoint q = mug.ClosestPoint(s.p_OS[i] + 1e-4 * s.n_O[i]);
        faces[i] = q.distance < 1e-4 + 1e-9 ? 1 : 0;
      }
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < faces.size(); ++i) EXPECT_EQ(faces[i], 1) << i;
}

}  // namespace
}  // namespace graspq::objects
