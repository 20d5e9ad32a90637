// Rank statistics of the validation study: hand-computed cases, ties included.
#include "graspq/experiments/rank_correlation.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::experiments {
namespace {

TEST(AverageRanks, TiesGetTheMeanOfTheirRanks) {
  EXPECT_EQ(AverageRanks({3, 1, 3}), (std::vector<double>{2.5, 1, 2.5}));
  EXPECT_EQ(AverageRanks({0, 0, 0, 0}), (std::vector<double>{2.5, 2.5, 2.5, 2.5}));
  EXPECT_EQ(AverageRanks({-1, 4, 2}), (std::vector<double>{1, 3, 2}));
  EXPECT_TRUE(AverageRanks({}).empty());
  EXPECT_THROW(AverageRanks({1, std::nan("")}), InputError);
}

TEST(SpearmanCorrelation, MonotoneIsPlusOrMinusOne) {
  EXPECT_DOUBLE_EQ(SpearmanCorrelation({1, 2, 3, 4}, {10, 20, 25, 100}), 1.0);
  EXPECT_DOUBLE_EQ(SpearmanCorrelation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
}

TEST(SpearmanCorrelation, HandComputedWithTies) {
  // ranks a = {1, 2.5, 2.5, 4}, b = {1, 2, 3, 4}: Σ dadb = 4.5, Σ da² = 4.5, Σ db² = 5 → √0.9.
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 2, 3}, {1, 2, 3, 4}), std::sqrt(0.9), 1e-15);
  // A binary outcome: a = {0.1, 0.4, 0.35, 0.8}, b = {0, 0, 1, 1}: ranks {1, 3, 2, 4} and
  // {1.5, 1.5, 3.5, 3.5}; Σ dadb = (−1.5)(−1) + (0.5)(−1) + (−0.5)(1) + (1.5)(1) = 2, Σ da² = 5, Σ
  // db² = 4 → 2/√20.
  EXPECT_NEAR(SpearmanCorrelation({0.1, 0.4, 0.35, 0.8}, {0, 0, 1, 1}), 2.0 / std::sqrt(20.0),
              1e-15);
}

TEST(SpearmanCorrelation, UndefinedIsNan) {
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1, 2, 3}, {5, 5, 5})));
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1}, {2})));
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({}, {})));
  EXPECT_THROW(SpearmanCorrelation({1, 2}, {1}), InputError);
  EXPECT_THROW(SpearmanCorrelation({1, std::nan("")}, {1, 2}), InputError);
}

TEST(TopKMean, TiesAtTheCutCountProRata) {
  const std::vector<double> score = {5, 3, 3, 3, 1}, outcome = {1, 0, 1, 1, 0};
  EXPECT_DOUBLE_EQ(TopKMean(score, outcome, 1), 1.0);
  EXPECT_DOUBLE_EQ(TopKMean(score, outcome, 2), (1.0 + 2.0 / 3.0) / 2.0);  // 1 place for 3 tied
  EXPECT_DOUBLE_EQ(TopKMean(score, outcome, 4), 3.0 / 4.0);                // all three tied fit
  EXPECT_DOUBLE_EQ(TopKMean(score, outcome, 10), 3.0 / 5.0);               // clamped to 5
}

TEST(TopKMean, DoesNotDependOnInputOrder) {
  EXPECT_DOUBLE_EQ(TopKMean({0, 0, 2}, {1, 0, 1}, 2), TopKMean({2, 0, 0}, {1, 0, 1}, 2));
  EXPECT_DOUBLE_EQ(TopKMean({0, 0, 2}, {1, 0, 1}, 2), 0.75);
}

TEST(TopKMean, BadInputThrows) {
  EXPECT_TRUE(std::isnan(TopKMean({}, {}, 3)));
  EXPECT_THROW(TopKMean({1}, {1}, 0), InputError);
  EXPECT_THROW(TopKMean({1, 2}, {1}, 1), InputError);
  EXPECT_THROW(TopKMean({std::nan("")}, {1}, 1), InputError);
}

}  // namespace
}  // namespace graspq::experiments
