// experiments/top_k.h against a full sort (planner::RankByScore's order), with ties and NaN.
#include "graspq/experiments/top_k.h"

#include <gtest/gtest.h>

#include <random>

#include "graspq/planner/selection.h"

namespace graspq::experiments {
namespace {

TEST(TopK, EqualsTheFirstKOfAFullRankingWithTiesAndNaN) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 9);  // many ties
  for (std::size_t n : {1u, 5u, 50u, 400u}) {
    std::vector<double> scores(n);
    for (auto& s : scores) {
      const int v = value(rng);
      s = v == 0 ? std::nan("") : 0.25 * v;
    }
    const std::vector<std::size_t> want = planner::RankByScore(scores);
    for (std::size_t k : {1u, 3u, 10u, 1000u}) {
      TopK<std::size_t> top(k);
      for (std::size_t i = 0; i < n; ++i) top.Push(scores[i], i, i);
      const std::vector<std::size_t> got = top.TakeSorted();
      ASSERT_EQ(got.size(), std::min(k, n));
      for (std::size_t r = 0; r < got.size(); ++r) EXPECT_EQ(got[r], want[r]) << "n " << n << " k " << k << " r " << r;
    }
  }
}

TEST(TopK, PushOrderDoesNotMatter) {
  std::vector<double> scores = {3, 1, 3, std::nan(""), 2, 3, 0.5};
  TopK<std::size_t> a(3), b(3);
  for (std::size_t i = 0; i < scores.size(); ++i) a.Push(scores[i], i, i);
  for (std::size_t i = scores.size(); i-- > 0;) b.Push(scores[i], i, i);
  EXPECT_EQ(a.TakeSorted(), (std::vector<std::size_t>{0, 2, 5}));
  EXPECT_EQ(b.TakeSorted(), (std::vector<std::size_t>{0, 2, 5}));
  EXPECT_THROW(TopK<int>(0), InputError);
}

}  // namespace
}  // namespace graspq::experiments
