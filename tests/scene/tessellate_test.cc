// Tessellated primitives against analytic volumes and areas; outward orientation.
#include "graspq/scene/tessellate.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

namespace graspq::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Signed volume (divergence theorem): positive iff the closed mesh is outward oriented.
double Volume(const Mesh& m) {
  double v = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

/// Every triangle's geometric normal agrees with its vertex normals (dot > 0).
void ExpectNormalsAgree(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3f a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                          c = m.positions[m.indices[t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-12f) continue;
    for (int k = 0; k < 3; ++k) EXPECT_GT(n.dot(m.normals[m.indices[t + static_cast<std::size_t>(k)]]), 0) << t;
  }
}

TEST(Tessellate, BoxHasTheExactVolumeAndOutwardNormals) {
  const Mesh m = BoxMesh({0.1, 0.2, 0.3});
  EXPECT_EQ(m.indices.size(), 36u);
  EXPECT_NEAR(Volume(m), 0.006, 1e-9);
  ExpectNormalsAgree(m);
}

TEST(Tessellate, CylinderVolumeIsThatOfTheInscribedPrism) {
  const int n = 24;
  const Mesh m = CylinderMesh(0.02, 0.1, n);
  const double prism = 0.5 * n * 0.02 * 0.02 * std::sin(2 * kPi / n) * 0.1;
  EXPECT_NEAR(Volume(m), prism, 1e-9);
  ExpectNormalsAgree(m);
}

TEST(Tessellate, SphereConvergesToTheBallVolume) {
  const Mesh coarse = SphereMesh(0.05, 16), fine = SphereMesh(0.05, 64);
  const double ball = 4.0 / 3 * kPi * std::pow(0.05, 3);
  EXPECT_GT(Volume(coarse), 0.9 * ball);
  EXPECT_LT(Volume(coarse), ball);
  EXPECT_LT(std::abs(Volume(fine) - ball), std::abs(Volume(coarse) - ball));
  EXPECT_NEAR(Volume(fine), ball, 0.005 * ball);
  ExpectNormalsAgree(fine);
}

TEST(Tessellate, ConeHasApexAtOriginAndPyramidVolume) {
  const int n = 24;
  const Mesh m = ConeMesh(0.01, 0.03, n);
  const double pyramid = 0.5 * n * 0.01 * 0.01 * std::sin(2 * kPi / n) * 0.03 / 3;
  EXPECT_NEAR(Volume(m), pyramid, 1e-10);
  float zmin = 1, zmax = -1;
  for (const auto& p : m.positions) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  EXPECT_FLOAT_EQ(zmin, 0.0f);
  EXPECT_FLOAT_EQ(zmax, 0.03f);
  ExpectNormalsAgree(m);
}

TEST(Tessellate, CollisionShapeAppliesItsPoseInTheLinkFrame) {
  kinematics::CollisionShape s;
  s.type = kinematics::ShapeType::kBox;
  s.box_size = {0.02, 0.02, 0.02};
  s.X_LG.translation() = Eigen::Vector3d(0.1, 0, 0);
  s.X_LG.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Mesh m = CollisionShapeMesh(s);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : m.positions) centre += p.cast<double>();
  centre /= static_cast<double>(m.positions.size());
  EXPECT_LT((centre - Eigen::Vector3d(0.1, 0, 0)).norm(), 1e-7);
  EXPECT_NEAR(Volume(m), 8e-6, 1e-10);  // a rotation keeps the orientation (float vertices)
}

TEST(Tessellate, MeshShapeIsReadScaledAndFanTriangulated) {
  const std::string path = ::testing::TempDir() + "graspq_scene_quad_" + std::to_string(::getpid()) + ".obj";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    // A unit cube with quad faces (outward, counter-clockwise).
    std::fputs("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
               "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n", f);
    std::fclose(f);
  }
  kinematics::CollisionShape s;
  s.type = kinematics::ShapeType::kMesh;
  s.mesh_file = path;
  s.mesh_scale = {0.01, 0.02, 0.03};
  const Mesh m = CollisionShapeMesh(s);
  EXPECT_EQ(m.indices.size(), 36u);
  EXPECT_NEAR(Volume(m), 0.01 * 0.02 * 0.03, 1e-12);
  std::remove(path.c_str());
  s.mesh_file = path;  // now missing
  EXPECT_THROW(CollisionShapeMesh(s), std::exception);
}

TEST(Tessellate, PolylineIsLineSegments) {
  const Mesh m = PolylineMesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(m.topology, Topology::kLines);
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 1, 2}));
}

}  // namespace
}  // namespace graspq::scene
