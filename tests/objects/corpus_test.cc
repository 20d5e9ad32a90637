// The repair pipeline on real meshes no one here made: every object-like mesh of CGAL's demo data
// (Debian libcgal-demo) and of assimp's test models (assimp-testmodels) loads with --repair auto as a
// valid solid, whatever its defects; the listed defects are the ones found on main (issue 12). Broken
// files of the corpora still give clear errors. Under the sanitizer build (GRASPQ_CORPUS_SUBSET) only a
// few small meshes run (each defect class once).
#include <gtest/gtest.h>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/surface_bvh.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::AssimpModel;
using testing::CgalMesh;
using testing::ExpectInputError;

/// What kAuto must do with a mesh: keep it, repair it, or wrap it.
struct CorpusCase {
  std::string path;
  SurfaceSource surface;
  bool in_subset;  // run under the sanitizer build too
};

std::vector<CorpusCase> Corpus() {
  const SurfaceSource in = SurfaceSource::kInput, rep = SurfaceSource::kRepaired, wrap = SurfaceSource::kProxy;
  std::vector<CorpusCase> c = {
      // CGAL demo data: closed and valid
      {CgalMesh("elephant.off"), in, false}, {CgalMesh("knot1.off"), in, false}, {CgalMesh("blobby.off"), in, false},
      {CgalMesh("anchor.off"), in, false}, {CgalMesh("femur.off"), in, false}, {CgalMesh("handle.off"), in, false},
      {CgalMesh("sphere966.off"), in, false}, {CgalMesh("homer.off"), in, false}, {CgalMesh("cactus.off"), in, false},
      {CgalMesh("elk.off"), wrap, false}, {CgalMesh("pinion_small.off"), in, false}, {CgalMesh("spool.off"), in, false},
      {CgalMesh("octahedron.off"), in, true},
      // repaired: orientation, exact stitching, quads
      {CgalMesh("blobby-shuffled.off"), rep, false}, {CgalMesh("cube-shuffled.off"), rep, true},
      {CgalMesh("cube_quad.off"), rep, true}, {CgalMesh("torus_quad.off"), rep, true},
      // holes filled
      {CgalMesh("cube-ouvert.off"), rep, true}, {CgalMesh("pig.off"), wrap, false},
      {CgalMesh("mushroom.off"), rep, false},
      // self-intersections, non-manifold vertices touching, large holes: the proxy
      {CgalMesh("cow.off"), wrap, false}, {CgalMesh("camel.off"), wrap, false}, {CgalMesh("man.off"), wrap, false},
      {CgalMesh("bull.off"), wrap, false}, {CgalMesh("elephant-with-holes.off"), wrap, false},
      {CgalMesh("tetra_intersected_by_triangle.off"), wrap, true}, {CgalMesh("blobby_3cc.off"), wrap, false},
      // assimp test models
      {AssimpModel("OBJ/box.obj"), rep, true}, {AssimpModel("PLY/cube_binary.ply"), in, true},
      {AssimpModel("OFF/Wuson.off"), wrap, false}, {AssimpModel("OBJ/WusonOBJ.obj"), wrap, false},
      {AssimpModel("STL/Wuson.stl"), wrap, false}, {AssimpModel("STL/Spider_binary.stl"), wrap, false},
      {AssimpModel("STL/sphereWithHole.stl"), wrap, true}, {AssimpModel("STL/triangle.stl"), wrap, true},
      {AssimpModel("Collada/duck.dae"), wrap, false},
  };
  return c;
}

TEST(Corpus, EveryObjectLikeMeshLoadsAsAValidSolid) {
  for (const CorpusCase& c : Corpus()) {
#ifdef GRASPQ_CORPUS_SUBSET
    if (!c.in_subset) continue;
#endif
    SCOPED_TRACE(c.path);
    ObjectModel o = [&] {
      try {
        return LoadObject(c.path);
      } catch (const InputError& e) {
        ADD_FAILURE() << e.what();
        throw;
      }
    }();
    const MeshReport& r = o.report();
    EXPECT_TRUE(r.closed && r.manifold && r.outward);
    EXPECT_GT(o.mass_properties().volume, 0.0);
    EXPECT_EQ(SurfaceSourceName(r.repair.surface), std::string(SurfaceSourceName(c.surface)));
    if (r.repair.surface == SurfaceSource::kInput) {
      EXPECT_TRUE(r.repairs.empty());
      EXPECT_EQ(r.repair.volume, r.repair.input_volume);
    }
    if (r.repair.wrapped) {
      EXPECT_FALSE(r.repair.input_problems.empty());
      EXPECT_LE(r.repair.hausdorff_proxy_to_input, r.repair.alpha + r.repair.offset);
      EXPECT_GE(r.repair.hausdorff_proxy_to_input, 0.9 * r.repair.offset);
      EXPECT_EQ(r.self_intersecting_pairs, 0u);
    }
  }
}

TEST(Corpus, BrokenFilesStillGiveClearErrors) {
  for (const char* f : {"invalid/empty.obj", "invalid/empty.off", "invalid/empty.ply"}) {
    ExpectInputError([&] { LoadObject(AssimpModel(f)); }, {f, "empty"});
  }
  ExpectInputError([] { LoadObject(AssimpModel("invalid/malformed.obj")); }, {"malformed.obj"});
  ExpectInputError([] { LoadObject(AssimpModel("invalid/OutOfMemory.off")); }, {"OutOfMemory.off"});
  ExpectInputError([] { LoadObject(CgalMesh("b9.ply")); }, {"b9.ply", "empty mesh", "no faces"});
  // Points only, lines only: nothing to repair or wrap.
  ExpectInputError([] { LoadObject(AssimpModel("OBJ/testpoints.obj")); }, {"testpoints.obj"});
}

}  // namespace
}  // namespace graspq::objects
