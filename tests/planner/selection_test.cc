#include "graspq/planner/selection.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {

Eigen::Isometry3d Pose(double x, double angle_z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, 0, 0);
  X.linear() = Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

TEST(PoseDistance, AddsTranslationAndScaledRotationAngle) {
  EXPECT_NEAR(PoseDistance(Pose(0, 0), Pose(0.03, 0), 0.1), 0.03, 1e-15);
  EXPECT_NEAR(PoseDistance(Pose(0, 0), Pose(0, 0.5), 0.1), 0.05, 1e-12);
  EXPECT_NEAR(PoseDistance(Pose(0, 0.2), Pose(0.01, -0.3), 0.1), 0.01 + 0.05, 1e-12);
  EXPECT_NEAR(PoseDistance(Pose(0, 0), Pose(0, M_PI), 1.0), M_PI, 1e-9);
  // Tiny angles keep their precision (atan2 form).
  EXPECT_NEAR(PoseDistance(Pose(0, 0), Pose(0, 1e-9), 1.0), 1e-9, 1e-18);
  EXPECT_THROW(PoseDistance(Pose(0, 0), Pose(0, 0), -1.0), InputError);
}

TEST(RankByScore, DescendingWithTiesByIndexAndNonFiniteLast) {
  const std::vector<double> s{1.0, 3.0, std::numeric_limits<double>::quiet_NaN(), 3.0, 2.0};
  EXPECT_EQ(RankByScore(s), (std::vector<std::size_t>{1, 3, 4, 0, 2}));
}

TEST(SelectDistinctTopK, SkipsNearDuplicatesOfBetterItems) {
  // Items on a line; 0 and 1 are 1 cm apart, 3 is 1.5 cm from 2.
  const std::vector<double> x{0.0, 0.01, 0.10, 0.115, 0.30};
  const std::vector<double> scores{5, 4, 3, 2.5, 1};
  auto dist = [&](std::size_t a, std::size_t b) { return std::abs(x[a] - x[b]); };
  EXPECT_EQ(SelectDistinctTopK(scores, dist, 3, 0.02), (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(SelectDistinctTopK(scores, dist, 10, 0.0), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(SelectDistinctTopK(scores, dist, 1, 0.02), (std::vector<std::size_t>{0}));
  EXPECT_TRUE(SelectDistinctTopK(scores, dist, 0, 0.02).empty());
  EXPECT_THROW(SelectDistinctTopK(scores, dist, 2, -0.1), InputError);
}

}  // namespace
}  // namespace graspq::planner
