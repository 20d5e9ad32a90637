#include "graspq/objects/mesh_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "graspq/objects/primitives.h"
#include "graspq/objects/validation.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::AssimpModel;
using testing::CgalMesh;
using testing::ExpectInputError;
using testing::TempPath;
using testing::WriteTemp;

TEST(MeshFormat, FromExtensionCaseInsensitive) {
  EXPECT_EQ(MeshFormatFromPath("a/b.OBJ"), MeshFormat::kObj);
  EXPECT_EQ(MeshFormatFromPath("x.stl"), MeshFormat::kStl);
  EXPECT_EQ(MeshFormatFromPath("x.Off"), MeshFormat::kOff);
  EXPECT_EQ(MeshFormatFromPath("x.ply"), MeshFormat::kPly);
  ExpectInputError([] { MeshFormatFromPath("model.3ds"); }, {"model.3ds", "unknown extension", "3ds"});
  ExpectInputError([] { MeshFormatFromPath("dir.v2/model"); }, {"unknown extension"});
}

// Every writer's output reads back to the same triangles (positions to the written precision).
class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, WriteThenReadGivesTheSameMesh) {
  const TriangleMesh torus = TorusMesh(0.04, 0.01, 12);
  const std::string path = TempPath("torus." + GetParam());
  WriteMesh(path, torus);
  const PolygonSoup soup = ReadPolygonSoup(path);
  ASSERT_EQ(soup.polygons.size(), torus.triangles.size());
  // STL stores positions per triangle; CGAL merges equal points, so the vertex count matches too.
  ASSERT_EQ(soup.points.size(), torus.vertices.size());
  const double tol = GetParam() == "stl" ? 1e-7 : 1e-9;  // float vs 9 significant digits
  for (std::size_t f = 0; f < torus.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = torus.vertices[torus.triangles[f][k]];
      const Eigen::Vector3d b = soup.points[soup.polygons[f][k]];
      EXPECT_LT((a - b).norm(), tol) << GetParam() << " face " << f;
    }
  }
}
INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTrip, ::testing::Values("obj", "off", "ply", "stl"));

TEST(ReadPolygonSoup, ScaleConvertsMillimetresToMetres) {
  const std::string path = TempPath("box_mm.stl");
  WriteMesh(path, BoxMesh({0.06, 0.04, 0.08}), 0.001);  // file in mm
  const PolygonSoup soup = ReadPolygonSoup(path, 0.001);
  Eigen::AlignedBox3d box;
  for (const auto& p : soup.points) box.extend(p);
  EXPECT_NEAR(box.sizes().x(), 0.06, 1e-9);
  EXPECT_NEAR(box.sizes().y(), 0.04, 1e-9);
  EXPECT_NEAR(box.sizes().z(), 0.08, 1e-9);
  ExpectInputError([&] { ReadPolygonSoup(path, 0.0); }, {path, "scale"});
  ExpectInputError([&] { ReadPolygonSoup(path, std::nan("")); }, {"scale"});
}

TEST(ReadPolygonSoup, AssimpModelsOfEveryFormat) {
  // box.obj has quads; cube.ply / cube_binary.ply are ASCII and binary PLY; the Spider STL exists
  // as ASCII and binary export of the same model.
  EXPECT_EQ(ReadPolygonSoup(AssimpModel("OBJ/box.obj")).polygons.size(), 6u);
  EXPECT_EQ(ReadPolygonSoup(AssimpModel("PLY/cube.ply")).polygons.size(), 6u);        // ASCII, quads
  EXPECT_EQ(ReadPolygonSoup(AssimpModel("PLY/cube_binary.ply")).polygons.size(), 12u);  // binary, triangles
  EXPECT_EQ(ReadPolygonSoup(AssimpModel("OFF/Cube.off")).polygons.size(), 6u);
  const PolygonSoup ascii = ReadPolygonSoup(AssimpModel("STL/Spider_ascii.stl"));
  const PolygonSoup binary = ReadPolygonSoup(AssimpModel("STL/Spider_binary.stl"));
  EXPECT_EQ(ascii.polygons.size(), binary.polygons.size());
  EXPECT_GT(ascii.polygons.size(), 1000u);
}

TEST(ReadPolygonSoup, MissingFileNamesThePath) {
  ExpectInputError([] { ReadPolygonSoup("/nonexistent/dir/mesh.obj"); },
                   {"/nonexistent/dir/mesh.obj", "does not exist"});
  ExpectInputError([] { ReadPolygonSoup("/tmp"); }, {"unknown extension"});
}

TEST(ReadPolygonSoup, AssimpInvalidFolderIsRefusedCleanly) {
  for (const char* name : {"empty.obj", "empty.off", "empty.ply"}) {
    const std::string path = AssimpModel(std::string("invalid/") + name);
    ExpectInputError([&] { ReadPolygonSoup(path); }, {path, "empty"});
  }
  ExpectInputError([] { ReadPolygonSoup(AssimpModel("invalid/malformed.obj")); },
                   {"malformed.obj", "cannot be read as obj"});
  // Declares 353535235358 vertices: refused before anything is allocated.
  ExpectInputError([] { ReadPolygonSoup(AssimpModel("invalid/OutOfMemory.off")); },
                   {"OutOfMemory.off", "353535235358", "truncated or corrupt"});
  ExpectInputError([] { ReadPolygonSoup(AssimpModel("OFF/invalid.off")); }, {"invalid.off"});
  // Points only / a lone triangle: no closed surface, but reading works or says "empty".
  ExpectInputError([] { ReadPolygonSoup(AssimpModel("PLY/points.ply")); }, {"points.ply", "empty mesh"});
}

TEST(ReadPolygonSoup, NanCoordinatesAreRefused) {
  const std::string obj = WriteTemp("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n");
  EXPECT_THROW(ReadPolygonSoup(obj), InputError);
  const std::string off = WriteTemp("nan.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n");
  EXPECT_THROW(ReadPolygonSoup(off), InputError);
  const std::string stl = WriteTemp("nan.stl",
                                    "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                    "vertex 0 nan 0\nendloop\nendfacet\nendsolid x\n");
  ExpectInputError([&] { ReadPolygonSoup(stl); }, {stl, "non-finite"});
  // Binary STL with a NaN coordinate.
  std::string bin(84 + 50, '\0');
  bin[80] = 1;
  const float nan = std::nanf("");
  std::memcpy(&bin[84 + 12 + 4], &nan, 4);
  const std::string bstl = WriteTemp("nan_bin.stl", bin);
  ExpectInputError([&] { ReadPolygonSoup(bstl); }, {bstl, "non-finite"});
  // A huge coordinate that overflows when scaled.
  const std::string big = WriteTemp("big.obj", "v 1e308 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ExpectInputError([&] { ReadPolygonSoup(big, 1000.0); }, {"overflows"});
}

TEST(ReadPolygonSoup, TruncatedBinaryStlIsRefused) {
  const std::string path = TempPath("t.stl");
  WriteMesh(path, BoxMesh({1, 1, 1}));
  std::string bytes = testing::ReadAll(path);
  bytes.resize(bytes.size() - 7);
  const std::string cut = WriteTemp("cut.stl", bytes);
  ExpectInputError([&] { ReadPolygonSoup(cut); }, {cut, "truncated"});
}

TEST(ReadPolygonSoup, CorruptPlyListLengthIsRefused) {
  const std::string ply = WriteTemp("bad.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n");
  ExpectInputError([&] { ReadPolygonSoup(ply); }, {ply, "element 'face' 0", "list length '200'"});
}

TEST(ReadPolygonSoup, OffFaceIndexOutOfRange) {
  const std::string off = WriteTemp("idx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  ExpectInputError([&] { ReadPolygonSoup(off); }, {off, "vertex index '7'"});
}

TEST(WriteMesh, UnknownExtensionAndUnwritablePath) {
  ExpectInputError([] { WriteMesh(TempPath("x.dae"), BoxMesh({1, 1, 1})); }, {"x.dae", "COLLADA is read only"});
  ExpectInputError([] { WriteMesh("/nonexistent/dir/x.obj", BoxMesh({1, 1, 1})); }, {"/nonexistent/dir/x.obj"});
}

}  // namespace
}  // namespace graspq::objects
