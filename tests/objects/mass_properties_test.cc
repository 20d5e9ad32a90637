#include "graspq/objects/mass_properties.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "graspq/objects/primitives.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::ExpectInputError;

double RelErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(ComputeMassProperties, BoxIsExact) {
  const Eigen::Vector3d size(0.06, 0.04, 0.08);
  MassSpec spec;
  spec.density = 2700;
  const MassProperties m = ComputeMassProperties(BoxMesh(size), spec);
  const MassProperties a = BoxMassProperties(size, spec);
  EXPECT_LT(RelErr(m.volume, a.volume), 1e-14);
  EXPECT_LT(RelErr(m.mass, 2700 * 0.06 * 0.04 * 0.08), 1e-14);
  EXPECT_LT(m.p_OCm.norm(), 1e-16);
  EXPECT_LT((m.I_Cm_O - a.I_Cm_O).norm() / a.I_Cm_O.norm(), 1e-13);
  EXPECT_LT((m.principal_moments - a.principal_moments).norm() / a.principal_moments.norm(), 1e-13);
  EXPECT_NEAR(m.R_OP.determinant(), 1.0, 1e-12);
}

TEST(ComputeMassProperties, InvariantUnderRigidMotion) {
  // I' = R I Rᵀ about the moved centre of mass, which is X·c.
  const TriangleMesh box = BoxMesh({1, 2, 3});
  const MassProperties m0 = ComputeMassProperties(box);
  const Eigen::Isometry3d X = Eigen::Translation3d(10, -5, 2) *
                              Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  TriangleMesh moved = box;
  for (auto& v : moved.vertices) v = X * v;
  const MassProperties m1 = ComputeMassProperties(moved);
  EXPECT_LT(RelErr(m1.volume, m0.volume), 1e-12);
  EXPECT_LT((m1.p_OCm - X.translation()).norm(), 1e-12);
  const Eigen::Matrix3d R = X.linear();
  EXPECT_LT((m1.I_Cm_O - R * m0.I_Cm_O * R.transpose()).norm() / m0.I_Cm_O.norm(), 1e-12);
}

TEST(ComputeMassProperties, TessellatedSphereMatchesItsPolyhedronExactly) {
  for (int n : {6, 16, 48, 200}) {
    const double v = ComputeMassProperties(SphereMesh(0.04, n)).volume;
    EXPECT_LT(RelErr(v, SphereMeshVolume(0.04, n)), 1e-12) << n;
  }
  for (int n : {3, 16, 200}) {
    const double v = ComputeMassProperties(CylinderMesh(0.03, 0.1, n)).volume;
    EXPECT_LT(RelErr(v, CylinderMeshVolume(0.03, 0.1, n)), 1e-12) << n;
  }
}

TEST(ComputeMassProperties, ConvergesToTheAnalyticShapes) {
  // The inscribed-polygon error of the volume is O(1/n²): halving it when n doubles shows the mesh
  // integration is right; the finest meshes must be close.
  struct Case {
    const char* name;
    std::function<TriangleMesh(int)> mesh;
    MassProperties analytic;
  };
  const MassSpec spec;
  const std::vector<Case> cases = {
      {"sphere", [](int n) { return SphereMesh(0.04, n); }, SphereMassProperties(0.04, spec)},
      {"cylinder", [](int n) { return CylinderMesh(0.03, 0.1, n); }, CylinderMassProperties(0.03, 0.1, spec)},
      {"capsule", [](int n) { return CapsuleMesh(0.02, 0.08, n); }, CapsuleMassProperties(0.02, 0.08, spec)},
      {"torus", [](int n) { return TorusMesh(0.04, 0.012, n); }, TorusMassProperties(0.04, 0.012, spec)},
  };
  for (const auto& c : cases) {
    double prev = 1;
    for (int n : {32, 64, 128, 256}) {
      const MassProperties m = ComputeMassProperties(c.mesh(n), spec);
      const double e = RelErr(m.volume, c.analytic.volume);
      EXPECT_LT(m.volume, c.analytic.volume) << c.name << " inscribed mesh is smaller";
      EXPECT_LT(e, prev * 0.3) << c.name << " n=" << n;  // ~ /4 per doubling
      prev = e;
      if (n == 256) {
        EXPECT_LT(e, 1e-3) << c.name;
        EXPECT_LT(m.p_OCm.norm(), 1e-12) << c.name;
        EXPECT_LT((m.I_Cm_O - c.analytic.I_Cm_O).norm() / c.analytic.I_Cm_O.norm(), 2e-3) << c.name;
      }
    }
  }
}

TEST(ComputeMassProperties, MassOverridesDensity) {
  MassSpec spec;
  spec.mass = 0.3;
  const MassProperties m = ComputeMassProperties(BoxMesh({0.1, 0.1, 0.1}), spec);
  EXPECT_DOUBLE_EQ(m.mass, 0.3);
  EXPECT_NEAR(m.density, 300.0, 1e-9);
  EXPECT_NEAR(m.I_Cm_O(0, 0), 0.3 * (0.01 + 0.01) / 12, 1e-15);
}

TEST(ComputeMassProperties, HollowAndInwardMeshes) {
  TriangleMesh inward = BoxMesh({1, 1, 1});
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  ExpectInputError([&] { ComputeMassProperties(inward); }, {"not positive"});
  TriangleMesh flipped = BoxMesh({1, 1, 1});
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  ExpectInputError([&] { ComputeMassProperties(flipped); }, {"used twice"});
  TriangleMesh open = BoxMesh({1, 1, 1});
  open.triangles.resize(6);
  ExpectInputError([&] { ComputeMassProperties(open); }, {"no opposite edge", "open"});
  MassSpec bad;
  bad.density = -1;
  ExpectInputError([&] { ComputeMassProperties(BoxMesh({1, 1, 1}), bad); }, {"density -1"});
  bad.density = 1;
  bad.mass = std::nan("");
  ExpectInputError([&] { ComputeMassProperties(BoxMesh({1, 1, 1}), bad); }, {"mass"});
}

TEST(MassProperties, ParallelAxisTheorem) {
  const MassProperties m = ComputeMassProperties(BoxMesh({1, 2, 3}));
  const Eigen::Vector3d q(0.5, 0, 0);
  // About the face centre x = 0.5: Iyy and Izz grow by m·0.25, Ixx unchanged.
  const Eigen::Matrix3d I = m.InertiaAbout(q);
  EXPECT_NEAR(I(0, 0), m.I_Cm_O(0, 0), 1e-12);
  EXPECT_NEAR(I(1, 1), m.I_Cm_O(1, 1) + m.mass * 0.25, 1e-9);
  EXPECT_NEAR(I(2, 2), m.I_Cm_O(2, 2) + m.mass * 0.25, 1e-9);
  // Cross-check against the mesh integrated about a shifted origin: the box moved by -q has its
  // centre of mass at -q, and the second moment about the origin must agree.
  TriangleMesh moved = BoxMesh({1, 2, 3});
  for (auto& v : moved.vertices) v -= q;
  const MassProperties mm = ComputeMassProperties(moved);
  EXPECT_LT((mm.InertiaAbout(Eigen::Vector3d::Zero()) - I).norm(), 1e-9);
}

TEST(TorqueRadius, FarthestVertexFromTheCentreOfMass) {
  EXPECT_NEAR(TorqueRadius(BoxMesh({1, 2, 2}), Eigen::Vector3d::Zero()), 1.5, 1e-15);
  EXPECT_NEAR(TorqueRadius(SphereMesh(0.04, 32), Eigen::Vector3d::Zero()), 0.04, 1e-15);
  EXPECT_NEAR(TorqueRadius(BoxMesh({2, 2, 2}), Eigen::Vector3d(1, 1, 1)), std::sqrt(12.0), 1e-15);
}

}  // namespace
}  // namespace graspq::objects
