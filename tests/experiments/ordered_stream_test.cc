// experiments/ordered_stream.h: results in input order for any thread count and window, bounded number of
// items in flight, exceptions rethrown at the failing item's turn.
#include "graspq/experiments/ordered_stream.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <stdexcept>

namespace graspq::experiments {
namespace {

/// Work whose duration varies with the item (so that completion order differs from input order).
int SlowSquare(int x) {
  std::this_thread::sleep_for(std::chrono::microseconds((x * 7919) % 13 * 50));
  return x * x;
}

TEST(OrderedStream, EmitsInInputOrderForEveryThreadCountAndWindow) {
  const int n = 300;
  for (int threads : {1, 2, 3, 8}) {
    for (std::size_t window : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{0}}) {
      int i = 0;
      std::vector<int> out;
      OrderedStreamOptions o;
      o.threads = threads;
      o.window = window;
      StreamInOrder<int, int>([&]() -> std::optional<int> { return i < n ? std::optional<int>(i++) : std::nullopt; },
                              [](int& x) { return SlowSquare(x); }, [&](int&& y) { out.push_back(y); }, o);
      ASSERT_EQ(out.size(), static_cast<std::size_t>(n)) << threads << " " << window;
      for (int k = 0; k < n; ++k) ASSERT_EQ(out[static_cast<std::size_t>(k)], k * k) << threads << " " << window;
    }
  }
}

TEST(OrderedStream, NeverHasMoreThanTheWindowInFlight) {
  std::atomic<int> alive{0};
  int max_alive = 0;
  int i = 0;
  OrderedStreamOptions o;
  o.threads = 4;
  o.window = 5;
  // Items are alive from being pulled until emitted.
  StreamInOrder<int, int>(
      [&]() -> std::optional<int> {
        if (i >= 200) return std::nullopt;
        max_alive = std::max(max_alive, ++alive);
        return i++;
      },
      [](int& x) { return SlowSquare(x); }, [&](int&&) { --alive; }, o);
  EXPECT_LE(max_alive, 5);
  EXPECT_GE(max_alive, 2);  // it did run items concurrently
  EXPECT_EQ(alive.load(), 0);
}

TEST(OrderedStream, TheEarliestFailingItemDecidesAndEverythingBeforeItIsEmitted) {
  for (int threads : {1, 2, 4}) {
    int i = 0;
    std::vector<int> out;
    OrderedStreamOptions o;
    o.threads = threads;
    try {
      StreamInOrder<int, int>([&]() -> std::optional<int> { return i < 100 ? std::optional<int>(i++) : std::nullopt; },
                              [](int& x) {
                                if (x == 37 || x == 41) throw std::runtime_error("item " + std::to_string(x));
                                return SlowSquare(x);
                              },
                              [&](int&& y) { out.push_back(y); }, o);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "item 37");
    }
    ASSERT_EQ(out.size(), 37u) << threads;
    EXPECT_EQ(out.back(), 36 * 36);
  }
}

TEST(OrderedStream, AnExceptionFromEmitStopsTheWorkers) {
  int i = 0;
  OrderedStreamOptions o;
  o.threads = 3;
  auto run = [&]() {
    StreamInOrder<int, int>([&]() -> std::optional<int> { return i < 1000 ? std::optional<int>(i++) : std::nullopt; },
                            [](int& x) { return x; },
                            [&](int&& y) {
                              if (y == 10) throw std::logic_error("emit");
                            },
                            o);
  };
  EXPECT_THROW(run(), std::logic_error);
  EXPECT_LT(i, 1000);  // stopped early
}

TEST(OrderedStream, EmptyInputAndBadOptions) {
  int calls = 0;
  OrderedStreamOptions o;
  o.threads = 2;
  StreamInOrder<int, int>([]() -> std::optional<int> { return std::nullopt; }, [](int& x) { return x; },
                          [&](int&&) { ++calls; }, o);
  EXPECT_EQ(calls, 0);
  o.threads = 0;
  auto bad = [&]() {
    StreamInOrder<int, int>([]() -> std::optional<int> { return std::nullopt; }, [](int& x) { return x; },
                            [](int&&) {}, o);
  };
  EXPECT_THROW(bad(), InputError);
}

}  // namespace
}  // namespace graspq::experiments
