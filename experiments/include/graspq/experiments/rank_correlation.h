#pragma once
/// \file
/// Rank statistics of the validation study (docs/validation.md) and of the force-limit comparison
/// (bench/force_limits_effect.cc): tie-averaged ranks, Spearman's rank correlation, and the success
/// rate of the k best items by a score with ties at the cut shared pro rata.

#include <cstddef>
#include <vector>

namespace graspq::experiments {

/// 1-based ranks of `values` in increasing order; tied values get the mean of the ranks they span
/// (e.g. {3, 1, 3} → {2.5, 1, 2.5}). Values must not be NaN (InputError otherwise).
std::vector<double> AverageRanks(const std::vector<double>& values);

/// Spearman's ρ: Pearson's correlation of AverageRanks(a) and AverageRanks(b), in [−1, 1].
/// NaN when it is undefined: fewer than 2 items, or one of the two is constant (all ranks tied).
/// Throws InputError if the sizes differ or a value is NaN.
double SpearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b);

/// Mean of `outcome` over the k items with the highest `score`. Items tied with the k-th highest
/// score are taken pro rata: if t of them tie and m of the k places are left for them, they count
/// with weight m / t each (the expectation over a uniformly random order of the tied items, so that
/// the result does not depend on the input order). k larger than the number of items is clamped.
/// NaN for no items. Throws InputError if k < 1, the sizes differ or a score is NaN.
double TopKMean(const std::vector<double>& score, const std::vector<double>& outcome,
                std::size_t k);

}  // namespace graspq::experiments
