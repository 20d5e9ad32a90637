#include "graspq/planner/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {

TEST(DeriveSeed, IsAPureFunctionThatSeparatesIndicesAndStreams) {
  EXPECT_EQ(DeriveSeed(7, 3), DeriveSeed(7, 3));
  EXPECT_EQ(DeriveSeed(7, 3, 1), DeriveSeed(7, 3, 1));
  EXPECT_NE(DeriveSeed(7, 3), DeriveSeed(7, 4));
  EXPECT_NE(DeriveSeed(7, 3), DeriveSeed(8, 3));
  EXPECT_NE(DeriveSeed(7, 3, 0), DeriveSeed(7, 3, 1));
  // No collisions among the first few thousand candidates of a run.
  std::vector<std::uint32_t> seeds;
  for (std::uint64_t i = 0; i < 4000; ++i) seeds.push_back(DeriveSeed(1, i));
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end());
}

TEST(ResolveThreads, ZeroMeansAllCoresAndNegativeIsAnError) {
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_THROW(ResolveThreads(-1), InputError);
}

TEST(ParallelFor, RunsEveryIndexExactlyOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 5}) {
    std::vector<int> hits(257, 0);
    std::atomic<int> max_worker{0};
    ParallelFor(hits.size(), threads, [&](std::size_t i, int worker) {
      ++hits[i];
      int m = max_worker.load();
      while (worker > m && !max_worker.compare_exchange_weak(m, worker)) {
      }
    });
    for (int h : hits) EXPECT_EQ(h, 1);
    EXPECT_LT(max_worker.load(), threads);
  }
  ParallelFor(0, 4, [](std::size_t, int) { FAIL() << "no index to run"; });
}

TEST(ParallelFor, RethrowsTheExceptionOfTheLowestFailingIndex) {
  for (int threads : {1, 3}) {
    try {
      ParallelFor(100, threads, [](std::size_t i, int) {
        if (i == 40 || i == 41 || i == 90) throw std::runtime_error("index " + std::to_string(i));
      });
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      // Indices are handed out in increasing order; 40 always starts before 41 and 90 and fails.
      EXPECT_STREQ(e.what(), "index 40");
    }
  }
}

}  // namespace
}  // namespace graspq::planner
