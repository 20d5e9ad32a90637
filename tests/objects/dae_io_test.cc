// COLLADA (.dae) through Assimp (objects/src/assimp_reader.cc): units, node transforms, up axis, errors.
#include <gtest/gtest.h>

#include <cmath>

#include "graspq/objects/mesh_io.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::AssimpModel;
using testing::ExpectInputError;
using testing::WriteTemp;

// One triangle (0,0,0) (100,0,0) (0,100,0) in file units, under a node translated by `translate`.
std::string TriangleDae(const std::string& unit_meter, const std::string& up_axis, const std::string& translate,
                        const std::string& primitive = "triangles") {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" + unit_meter + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="p"><float_array id="pa" count="9">0 0 0 100 0 0 0 100 0</float_array>
        <technique_common><accessor source="#pa" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <)" + primitive + R"( count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></)" + primitive + R"(>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="outer"><translate>)" + translate + R"(</translate>
      <node id="inner"><instance_geometry url="#g"/></node>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

void ExpectPoints(const PolygonSoup& soup, const std::vector<Eigen::Vector3d>& expected) {
  ASSERT_EQ(soup.points.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    // Assimp stores coordinates as float32: 1e-7 m at these magnitudes.
    EXPECT_LT((soup.points[i] - expected[i]).norm(), 1e-7) << i << ": " << soup.points[i].transpose();
  }
}

TEST(ReadDae, UnitMeterAndNodeTransformsAreApplied) {
  EXPECT_EQ(MeshFormatFromPath("a/b.DAE"), MeshFormat::kDae);
  const PolygonSoup mm = ReadPolygonSoup(WriteTemp("mm.dae", TriangleDae("0.001", "Z_UP", "10 20 30")));
  ASSERT_EQ(mm.polygons.size(), 1u);
  ExpectPoints(mm, {{0.01, 0.02, 0.03}, {0.11, 0.02, 0.03}, {0.01, 0.12, 0.03}});
  // The caller's scale multiplies on top of the file's unit.
  const PolygonSoup m = ReadPolygonSoup(WriteTemp("m.dae", TriangleDae("1", "Z_UP", "0 0 0")), 0.5);
  ExpectPoints(m, {{0, 0, 0}, {50, 0, 0}, {0, 50, 0}});
}

TEST(ReadDae, UpAxisIsIgnoredAsInRos) {
  // ROS meshes are Z-up whatever <up_axis> says (MoveIt's geometric_shapes ignores it too): a Y_UP file
  // gives the same coordinates as a Z_UP one, not a rotated copy.
  const PolygonSoup y = ReadPolygonSoup(WriteTemp("y.dae", TriangleDae("0.001", "Y_UP", "10 20 30")));
  ExpectPoints(y, {{0.01, 0.02, 0.03}, {0.11, 0.02, 0.03}, {0.01, 0.12, 0.03}});
}

TEST(ReadDae, ThirdPartyCubeInCentimetres) {
  // Assimp's own test model: a cube of ±50 units with <unit meter="0.01">, as quads.
  const PolygonSoup cube = ReadPolygonSoup(AssimpModel("Collada/cube_triangulate.dae"));
  EXPECT_EQ(cube.polygons.size(), 12u);
  for (const auto& p : cube.points) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(p[k]), 0.5, 1e-7) << p.transpose();
  }
}

TEST(ReadDae, BrokenFilesAreInputErrorsNamingTheFile) {
  const std::string garbage = WriteTemp("garbage.dae", "<COLLADA><library_geometries><geometry>");
  ExpectInputError([&] { ReadPolygonSoup(garbage); }, {garbage, "cannot be read as dae", "Assimp"});
  const std::string lines = WriteTemp("lines.dae", TriangleDae("1", "Z_UP", "0 0 0", "lines"));
  ExpectInputError([&] { ReadPolygonSoup(lines); }, {lines});
  const std::string empty = WriteTemp("empty.dae", "   \n");
  ExpectInputError([&] { ReadPolygonSoup(empty); }, {empty, "empty"});
  ExpectInputError([&] { ReadPolygonSoup("/nonexistent/x.dae"); }, {"/nonexistent/x.dae", "does not exist"});
  ExpectInputError([&] { WriteMesh(testing::TempPath("out.dae"), TriangleMesh{}); }, {"COLLADA is read only"});
}

}  // namespace
}  // namespace graspq::objects
