#include "graspq/objects/ray_exit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "graspq/common/error.h"
#include "graspq/objects/primitives.h"

namespace graspq::objects {
namespace {

/// Smallest t > t_min where the ray p + t·d crosses a triangle (Möller–Trumbore over every triangle).
double FirstCrossingBruteForce(const TriangleMesh& m, const Eigen::Vector3d& p, const Eigen::Vector3d& d, double t_min) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3d a = m.vertices[tri[0]], e1 = m.vertices[tri[1]] - a, e2 = m.vertices[tri[2]] - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-300) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > t_min) best = std::min(best, t);
  }
  return best;
}

TEST(TraceExit, BoxSectionsAreExact) {
  const ObjectModel box = MakeBox({0.04, 0.06, 0.1});
  const SurfaceBvh& bvh = box.surface_bvh();
  // Straight through along −x from the +x face: the width, leaving through the −x face.
  RayExit e = TraceExit(bvh, {0.02, 0.01, -0.03}, {-1, 0, 0}, 1.0, 1e-7);
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(e.t, 0.04, 1e-7);
  EXPECT_LT((e.n - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LE(e.steps, 40);
  // Tilted: the ray from the +z face leaves through the −y side face before it reaches the −z face.
  const Eigen::Vector3d d = Eigen::Vector3d(0, -1, -1).normalized();
  e = TraceExit(bvh, {0, 0.0, 0.05}, d, 1.0, 1e-7);
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(e.t, 0.03 * std::sqrt(2.0), 1e-6);
  EXPECT_LT((e.n - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  // Heading out of the solid, or not far enough: no exit.
  EXPECT_FALSE(TraceExit(bvh, {0.02, 0.01, -0.03}, {1, 0, 0}, 1.0, 1e-7).found);
  EXPECT_FALSE(TraceExit(bvh, {0.02, 0.01, -0.03}, {-1, 0, 0}, 0.03, 1e-7).found);
  EXPECT_THROW(TraceExit(bvh, {0, 0, 0}, {0, 0, 0}, 1.0, 1e-7), InputError);
  EXPECT_THROW(TraceExit(bvh, {0, 0, 0}, {1, 0, 0}, 1.0, 0.0), InputError);
}

TEST(TraceExit, SphereChordsMatchTheAnalyticLength) {
  const double r = 0.04;
  const ObjectModel sphere = MakeSphere(r);
  const SurfaceBvh& bvh = sphere.surface_bvh();
  for (double tilt : {0.0, 0.3, 0.7, 1.1}) {
    const Eigen::Vector3d p = bvh.ClosestPoint(Eigen::Vector3d(0.3, -0.2, 1.0).normalized() * r).p_OS;
    const Eigen::Vector3d n = p.normalized();
    const Eigen::Vector3d side = n.cross(Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d d = -std::cos(tilt) * n + std::sin(tilt) * side;
    const RayExit e = TraceExit(bvh, p, d, 1.0, 1e-7);
    ASSERT_TRUE(e.found) << tilt;
    // Chord 2r cos(tilt) of the exact sphere; the tessellation (MakeSphere's default) moves it by < 0.5 mm.
    EXPECT_NEAR(e.t, 2 * r * std::cos(tilt), 5e-4) << tilt;
    EXPECT_NEAR(e.p.norm(), r, 5e-4);
  }
}

// A non-convex solid (a torus): the first crossing of the ray, found by testing every triangle, is where the
// trace leaves; a ray that crosses the hole must not be reported at the far side of the ring.
TEST(TraceExit, TorusAgreesWithBruteForceRayCasting) {
  const ObjectModel torus = MakeTorus(0.05, 0.015);
  const SurfaceBvh& bvh = torus.surface_bvh();
  const TriangleMesh& m = torus.mesh();
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> pick(0, m.triangles.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  int found = 0, trials = 0;
  for (int i = 0; i < 300; ++i) {
    const auto& tri = m.triangles[pick(rng)];
    const double r1 = std::sqrt(u(rng)), r2 = u(rng);
    const Eigen::Vector3d a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    const Eigen::Vector3d p = (1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c;
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    // Inward, tilted by up to 1 rad.
    const Eigen::Vector3d w = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    Eigen::Vector3d d = -n + std::tan(u(rng)) * (w - w.dot(n) * n).normalized();
    d.normalize();
    const double exact = FirstCrossingBruteForce(m, p, d, 1e-9);
    ++trials;
    const RayExit e = TraceExit(bvh, p, d, 1.0, 1e-8);
    if (!e.found) continue;  // grazing exits may run out of steps; never a wrong exit
    ++found;
    EXPECT_NEAR(e.t, exact, 1e-6) << "trial " << i;
    EXPECT_GT(e.n.dot(d), 0.0);
  }
  EXPECT_GE(found, trials * 95 / 100);
}

}  // namespace
}  // namespace graspq::objects
