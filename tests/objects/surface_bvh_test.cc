#include "graspq/objects/surface_bvh.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/primitives.h"
#include "graspq/objects/validation.h"
#include "test_util.h"

namespace graspq::objects {
namespace {

Eigen::Vector3d RandomPoint(std::mt19937& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return {u(rng), u(rng), u(rng)};
}

TEST(SurfaceBvh, BoxClosestPointsAndNormalsAreExact) {
  const SurfaceBvh bvh(BoxMesh({2, 4, 6}));  // half extents 1, 2, 3
  // Outside a face.
  SurfacePoint s = bvh.ClosestPoint({1.5, 0.3, -0.4});
  EXPECT_LT((s.p_OS - Eigen::Vector3d(1, 0.3, -0.4)).norm(), 1e-15);
  EXPECT_LT((s.n_O - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_NEAR(s.distance, 0.5, 1e-15);
  EXPECT_NEAR(s.signed_distance, 0.5, 1e-15);
  // Outside an edge and a corner: the distance is to the edge/corner and the sign is positive.
  s = bvh.ClosestPoint({2, 3, 0});
  EXPECT_LT((s.p_OS - Eigen::Vector3d(1, 2, 0)).norm(), 1e-15);
  EXPECT_NEAR(s.signed_distance, std::sqrt(2.0), 1e-15);
  EXPECT_NE(s.feature, SurfaceFeature::kFace);
  s = bvh.ClosestPoint({2, 3, 4});
  EXPECT_LT((s.p_OS - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  EXPECT_EQ(s.feature, SurfaceFeature::kVertex);
  EXPECT_NEAR(s.signed_distance, std::sqrt(3.0), 1e-15);
  // Inside: nearest face z = -3 at distance 0.5, negative sign.
  s = bvh.ClosestPoint({0.1, -0.2, -2.5});
  EXPECT_NEAR(s.signed_distance, -0.5, 1e-15);
  EXPECT_LT((s.n_O + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  // On the surface.
  EXPECT_NEAR(bvh.ClosestPoint({1, 0, 0}).distance, 0.0, 1e-15);
}

TEST(SurfaceBvh, BoxSignedDistanceMatchesTheAnalyticFormula) {
  const Eigen::Vector3d h(1, 2, 3);
  const SurfaceBvh bvh(BoxMesh(2 * h));
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = RandomPoint(rng, 4.5);
    const Eigen::Vector3d q = p.cwiseAbs() - h;
    const double exact = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    const SurfacePoint s = bvh.ClosestPoint(p);
    EXPECT_NEAR(s.signed_distance, exact, 1e-12) << p.transpose() << " face " << s.face;
  }
}

TEST(SurfaceBvh, SphereAgainstAnalyticAnswers) {
  const double r = 0.04;
  const int n = 96;
  const SurfaceBvh bvh(SphereMesh(r, n));
  // Inscribed mesh: distance to the ideal sphere differs by at most the sagitta r(1 - cos(π/n)).
  const double sagitta = r * (1 - std::cos(M_PI / (n / 2))) * 2;
  std::mt19937 rng(11);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = RandomPoint(rng, 0.1);
    if (p.norm() < 1e-3) continue;
    const SurfacePoint s = bvh.ClosestPoint(p);
    EXPECT_NEAR(s.signed_distance, p.norm() - r, sagitta) << p.transpose();
    EXPECT_LT((s.p_OS - r * p.normalized()).norm(), 4 * sagitta + 2 * r * M_PI / n) << p.transpose();
    EXPECT_GT(s.n_O.dot(p.normalized()), std::cos(6 * M_PI / n)) << "normal not radial at " << p.transpose();
    EXPECT_NEAR(s.n_O.norm(), 1.0, 1e-12);
  }
}

TEST(SurfaceBvh, TreeEqualsBruteForceOnARealMesh) {
  const PolygonSoup soup = ReadPolygonSoup(testing::CgalMesh("elephant.off"));
  const CheckedMesh c = CheckAndRepairMesh(soup, {}, "elephant");
  ASSERT_TRUE(c.report.usable());
  const SurfaceBvh bvh(c.mesh);
  Eigen::AlignedBox3d box;
  for (const auto& v : c.mesh.vertices) box.extend(v);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p = box.min() + (box.sizes().array() * (1.4 * t.array() - 0.2)).matrix();
    const SurfacePoint a = bvh.ClosestPoint(p), b = bvh.ClosestPointBruteForce(p);
    EXPECT_DOUBLE_EQ(a.distance, b.distance);
    EXPECT_EQ(a.signed_distance < 0, b.signed_distance < 0);
    inside += a.signed_distance < 0 ? 1 : 0;
  }
  EXPECT_GT(inside, 5);  // the test must see both signs
  EXPECT_LT(inside, 295);
}

TEST(SurfaceBvh, SignAgreesWithWindingNumberNearSharpFeatures) {
  // Points very close to the edges and vertices of a torus and a box, where a face-normal sign test
  // fails; the pseudo-normal sign must match the winding-number truth.
  const TriangleMesh torus = TorusMesh(0.04, 0.012, 12);
  const SurfaceBvh bvh(torus);
  auto winding = [&](const Eigen::Vector3d& p) {
    double sum = 0;
    for (const auto& t : torus.triangles) {
      const Eigen::Vector3d a = torus.vertices[t[0]] - p, b = torus.vertices[t[1]] - p, c = torus.vertices[t[2]] - p;
      sum += 2 * std::atan2(a.dot(b.cross(c)), a.norm() * b.norm() * c.norm() + a.dot(b) * c.norm() +
                                                   b.dot(c) * a.norm() + c.dot(a) * b.norm());
    }
    return sum / (4 * M_PI);
  };
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1e-4);
  for (const auto& v : torus.vertices) {
    const Eigen::Vector3d p = v + Eigen::Vector3d(g(rng), g(rng), g(rng));
    EXPECT_EQ(bvh.ClosestPoint(p).signed_distance < 0, winding(p) > 0.5) << p.transpose();
  }
}

TEST(SurfaceBvh, ConcurrentQueriesMatchSequentialOnes) {
  const SurfaceBvh bvh(TorusMesh(0.04, 0.012, 64));
  std::vector<Eigen::Vector3d> points;
  std::mt19937 rng(1);
  for (int i = 0; i < 2000; ++i) points.push_back(RandomPoint(rng, 0.06));
  std::vector<double> expected;
  for (const auto& p : points) expected.push_back(bvh.ClosestPoint(p).signed_distance);
  std::vector<double> got(points.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < points.size(); i += 4) got[i] = bvh.ClosestPoint(points[i]).signed_distance;
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(got, expected);
}

TEST(SurfaceBvh, BadInput) {
  EXPECT_THROW(SurfaceBvh(TriangleMesh{}), InputError);
  TriangleMesh bad = BoxMesh({1, 1, 1});
  bad.triangles[3][1] = 99;
  testing::ExpectInputError([&] { SurfaceBvh b(bad); }, {"triangle 3", "99"});
  const SurfaceBvh bvh(BoxMesh({1, 1, 1}));
  testing::ExpectInputError([&] { bvh.ClosestPoint(Eigen::Vector3d(std::nan(""), 0, 0)); }, {"not finite"});
}

}  // namespace
}  // namespace graspq::objects
