#pragma once
// Agreement between two samples or two orderings (used by sim-vs-real validation).
#include <cstdint>
#include <span>
#include <string>

#include "stats/common.hpp"

namespace preylab::stats {

// Kendall's tau-b between x and y (same length K), with an exact permutation p over all K!
// orderings of y against x (K <= max_exact_items), counting |S*| >= |S| for two-sided
// and S* >= S for greater, S = concordant - discordant pairs (an exact integer).
struct KendallOptions {
  Alternative alternative = Alternative::two_sided;
  int max_exact_items = 10;  // 10! = 3.6 million orderings
  // Beyond max_exact_items: Monte Carlo over `resamples` random orderings (xoshiro256**,
  // stats/rng.hpp), p = (1 + #as extreme) / (B + 1); 0 = report Status::infeasible instead.
  std::uint64_t resamples = 0;
  std::uint64_t seed = 20050101;
};
struct KendallResult {
  Status status = Status::ok;
  std::string message;
  double tau_b = 0.0;  // NaN when x or y is constant
  double p_value = 0.0;
  std::string method;  // "exact-permutation" or "monte-carlo-permutation"
  int n_items = 0;
  long long orderings = 0;  // K! (exact) or B (Monte Carlo)
};
[[nodiscard]] KendallResult kendall_tau_b(const Sample& x, const Sample& y,
                                          const KendallOptions& options = {});

// Pearson's product-moment correlation of x and y (same length); NaN when either is constant or
// shorter than 2.
[[nodiscard]] double pearson_correlation(std::span<const double> x, std::span<const double> y);

// Wasserstein-1 (earth mover's) distance between the empirical distributions, in the units of
// the data: integral of |F_x - F_y|.
[[nodiscard]] double wasserstein1_distance(const Sample& x, const Sample& y);

// Two-sample Kolmogorov-Smirnov distance sup |F_x - F_y|, in [0, 1].
[[nodiscard]] double ks_distance(const Sample& x, const Sample& y);

// Both distances for many splits of the same groups of values (e.g. the runs of a permutation
// test that moves whole experiments) into x and y: the pooled values are sorted once, so a split
// costs one pass over them instead of two sorts per distance. Equal bit for bit to
// wasserstein1_distance and ks_distance of the split (the same walk over the same values).
class SplitDistances {
 public:
  explicit SplitDistances(std::span<const std::span<const double>> groups);  // NaN left out
  struct Distances {
    double wasserstein1 = 0.0;
    double ks = 0.0;
  };
  // in_y[g]: group g goes to y, otherwise to x. NaN distances when x or y holds no value.
  [[nodiscard]] Distances operator()(std::span<const std::uint8_t> in_y);

 private:
  std::vector<double> distinct_;             // ascending distinct pooled values
  std::vector<std::uint32_t> pooled_count_;  // of each distinct value, over every group
  std::vector<std::uint32_t> group_begin_;   // group g: value_index_[begin[g] .. begin[g + 1])
  std::vector<std::uint32_t> value_index_;   // index into distinct_ of each value of each group
  std::vector<std::uint32_t> y_count_;       // workspace
};

}  // namespace preylab::stats
