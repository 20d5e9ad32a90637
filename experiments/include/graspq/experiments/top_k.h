#pragma once
/// \file
/// The K best of a stream of scored items in O(K) memory (`graspq rank --top K`), in the ranking order of
/// planner::RankByScore: decreasing score, ties by increasing input index, NaN (no score) last.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "graspq/common/error.h"

namespace graspq::experiments {

/// True if (score a, index ia) ranks before (score b, index ib): higher score first, NaN after every
/// number, equal scores (and two NaNs) by lower index.
inline bool RanksBefore(double a, std::size_t ia, double b, std::size_t ib) {
  const bool na = std::isnan(a), nb = std::isnan(b);
  if (na != nb) return nb;
  if (!na && a != b) return a > b;
  return ia < ib;
}

/// Keeps the `k` best items pushed so far (a bounded heap whose top is the worst kept item).
template <typename T>
class TopK {
 public:
  /// Throws InputError if k == 0.
  explicit TopK(std::size_t k) : k_(k) { GRASPQ_THROW_UNLESS(k >= 1, "top K: K must be >= 1"); }

  /// Offers an item with its score and (unique) input index.
  void Push(double score, std::size_t index, T item) {
    if (heap_.size() == k_) {
      const Entry& worst = heap_.front();
      if (!RanksBefore(score, index, worst.score, worst.index)) return;
      std::pop_heap(heap_.begin(), heap_.end(), Before);
      heap_.pop_back();
    }
    heap_.push_back(Entry{score, index, std::move(item)});
    std::push_heap(heap_.begin(), heap_.end(), Before);
  }

  std::size_t size() const { return heap_.size(); }

  /// The kept items, best first; empties the container.
  std::vector<T> TakeSorted() {
    std::sort(heap_.begin(), heap_.end(), Before);
    std::vector<T> out;
    out.reserve(heap_.size());
    for (Entry& e : heap_) out.push_back(std::move(e.item));
    heap_.clear();
    return out;
  }

 private:
  struct Entry {
    double score;
    std::size_t index;
    T item;
  };
  // Max-heap by "ranks before": the front is the worst kept entry.
  static bool Before(const Entry& a, const Entry& b) { return RanksBefore(a.score, a.index, b.score, b.index); }
  std::size_t k_;
  std::vector<Entry> heap_;
};

}  // namespace graspq::experiments
