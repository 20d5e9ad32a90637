#include "graspq/quality/convex_hull.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

Eigen::MatrixXd CubeCorners(const Eigen::Vector3d& centre, double half) {
  Eigen::MatrixXd p(3, 8);
  for (int i = 0; i < 8; ++i) {
    p.col(i) = centre + half * Eigen::Vector3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  }
  return p;
}

TEST(ConvexHull, CubeAroundOriginHasOffsetHalfSide) {
  Eigen::MatrixXd p(3, 9);
  p.leftCols(8) = CubeCorners(Eigen::Vector3d::Zero(), 2.0);
  p.col(8).setZero();  // an interior point
  const HullSummary s = ComputeHull(p);
  EXPECT_EQ(s.dimension, 3);
  EXPECT_EQ(s.num_points, 9);
  EXPECT_EQ(s.num_vertices, 8);
  EXPECT_EQ(s.num_facets, 6);  // qhull merges the coplanar triangles of each face
  EXPECT_TRUE(s.origin_strictly_inside);
  EXPECT_NEAR(s.nearest_facet.offset, 2.0, 1e-14);
  EXPECT_NEAR(s.nearest_facet.normal.norm(), 1.0, 1e-14);
  EXPECT_EQ(HullVertexIndices(p), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(ConvexHull, OriginOutsideGivesSeparatingFacet) {
  const HullSummary s = ComputeHull(CubeCorners(Eigen::Vector3d(3, 0, 0), 1.0));
  EXPECT_FALSE(s.origin_strictly_inside);
  EXPECT_NEAR(s.nearest_facet.offset, -2.0, 1e-14);
  EXPECT_NEAR(s.nearest_facet.normal.x(), -1.0, 1e-14);
}

TEST(ConvexHull, IncrementalGrowthMatchesBatch) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::MatrixXd pts(6, 60);
  for (int i = 0; i < pts.size(); ++i) pts.data()[i] = g(rng);
  IncrementalHull hull(pts.leftCols(7 + 5));
  for (int i = 12; i < 60; ++i) hull.AddPoint(pts.col(i));
  const HullSummary inc = hull.Summary();
  const HullSummary batch = ComputeHull(pts);
  EXPECT_EQ(inc.num_vertices, batch.num_vertices);
  EXPECT_NEAR(inc.nearest_facet.offset, batch.nearest_facet.offset, 1e-12);
  EXPECT_EQ(hull.VertexIndices(), HullVertexIndices(pts));
  // A point inside is not added.
  EXPECT_FALSE(hull.AddPoint(Eigen::VectorXd::Zero(6)));
}

// The facets reported as new after each insertion, together with the initial ones, include every
// facet of the hull at every step (what the Q_ε loop's facet heap relies on).
TEST(ConvexHull, NewFacetsCoverEveryFacet) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  Eigen::MatrixXd pts(6, 80);
  for (int i = 0; i < pts.size(); ++i) pts.data()[i] = g(rng);
  IncrementalHull hull(pts.leftCols(12));
  std::vector<Eigen::VectorXd> seen;
  for (const Hyperplane& h : hull.TakeNewFacets()) seen.push_back(h.normal);
  EXPECT_EQ(static_cast<int>(seen.size()), hull.Summary().num_facets);
  for (int i = 12; i < 80; ++i) {
    const bool added = hull.AddPoint(pts.col(i));
    const std::vector<Hyperplane> fresh = hull.TakeNewFacets();
    if (!added) {
      EXPECT_TRUE(fresh.empty());
    }
    for (const Hyperplane& h : fresh) seen.push_back(h.normal);
    for (const Hyperplane& f : hull.Facets()) {
      bool found = false;
      for (const Eigen::VectorXd& n : seen) found = found || (n - f.normal).norm() < 1e-15;
      ASSERT_TRUE(found) << "facet missed after point " << i;
    }
  }
}

TEST(ConvexHull, FlatInputIsAnInternalErrorWithQhullsMessageAndTheInput) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(3, 5);
  p(0, 1) = 1;
  p(1, 2) = 1;
  p(0, 3) = 1;
  p(1, 3) = 1;
  p(0, 4) = 0.5;  // all in the plane z = 0
  try {
    ComputeHull(p);
    FAIL() << "expected InternalError";
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("qhull"), std::string::npos) << what;
    EXPECT_NE(what.find("5 points in 3-D"), std::string::npos) << what;
  }
}

TEST(ConvexHull, BadInputIsInputError) {
  EXPECT_THROW(ComputeHull(Eigen::MatrixXd::Zero(3, 3)), InputError);
  Eigen::MatrixXd p = CubeCorners(Eigen::Vector3d::Zero(), 1.0);
  p(0, 0) = std::nan("");
  EXPECT_THROW(ComputeHull(p), InputError);
  IncrementalHull hull(CubeCorners(Eigen::Vector3d::Zero(), 1.0));
  EXPECT_THROW(hull.AddPoint(Eigen::VectorXd::Zero(2)), InputError);
}

}  // namespace
}  // namespace graspq::quality
