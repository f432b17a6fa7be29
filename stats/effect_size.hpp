#pragma once
// Effect sizes for paired and two-sample comparisons (used by validation).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stats/common.hpp"

namespace preylab::stats {

// Matched-pairs rank-biserial correlation r = (R+ - R-) / (R+ + R-) of the midranks of |d|,
// zero differences dropped (Kerby 2014). In [-1, 1]; NaN when every d is 0.
[[nodiscard]] double rank_biserial_paired(const Sample& differences);

// Allocation-free form of rank_biserial_paired (the same code): NaN differences are skipped,
// zero differences dropped; NaN when no nonzero difference is left.
struct RankWorkspace {
  std::vector<double> magnitudes, ranks;
  std::vector<int> signs;
  std::vector<std::size_t> order;
};
[[nodiscard]] double rank_biserial_paired(std::span<const double> differences,
                                          RankWorkspace& workspace);

// Rank-biserial correlations of many resamples drawn from one set of magnitudes |d| (bootstraps):
// the tie groups of the magnitudes are found once, so a resample given as per-group counts of
// positive and negative draws costs O(groups) instead of a sort. Equal to rank_biserial_paired of
// the resample bit for bit: the midrank sums are multiples of 1/2, exact in double in any order.
class RankBiserialResampler {
 public:
  explicit RankBiserialResampler(std::span<const double> magnitudes);  // each >= 0 or NaN
  // Tie group of magnitude i (groups ascend with the magnitude); -1 for 0 or NaN, which a
  // resample leaves out as rank_biserial_paired leaves out d = 0.
  [[nodiscard]] int group_of(std::size_t i) const { return group_of_[i]; }
  [[nodiscard]] std::size_t groups() const { return groups_; }
  // positive[g], negative[g]: draws of group g with sign + / −. NaN when there are none.
  [[nodiscard]] double operator()(std::span<const std::uint32_t> positive,
                                  std::span<const std::uint32_t> negative) const;

 private:
  std::vector<int> group_of_;
  std::size_t groups_ = 0;
};

// Cliff's delta = P(X > Y) - P(X < Y) and Vargha-Delaney A12 = P(X > Y) + P(X = Y) / 2 for
// two independent samples, O((n + m) log(n + m)).
struct DominanceResult {
  double cliffs_delta = 0.0;  // in [-1, 1]
  double a12 = 0.0;           // in [0, 1]; = (delta + 1) / 2
  std::int64_t greater = 0;   // pairs with x > y
  std::int64_t less = 0;      // pairs with x < y
  std::int64_t ties = 0;
};
[[nodiscard]] DominanceResult cliffs_delta(const Sample& x, const Sample& y);

struct MedianDifferenceOptions {
  double confidence = 0.95;
  int max_exact_pairs = 24;  // up to here: exact sign-flip inversion; beyond: bootstrap
  std::uint64_t bootstrap_resamples = 20'000;
  std::uint64_t seed = 20050101;
};

struct MedianDifferenceResult {
  Status status = Status::ok;
  std::string message;
  double median = 0.0;  // median of d (mean of the two middle values for even N)
  // Exact: {shift : two-sided sign-flip p of (d - shift) > 1 - confidence}, the center of
  // symmetry of d (= its median under symmetry); +-infinity when 1/2^N > (1 - confidence)/2,
  // i.e. the design cannot bound it. Bootstrap: percentile interval of the median.
  double ci_low = 0.0;
  double ci_high = 0.0;
  double confidence = 0.95;
  std::string method;  // "sign-flip-inversion" or "bootstrap-percentile"
  int n_pairs = 0;
};
[[nodiscard]] MedianDifferenceResult median_difference(const Sample& differences,
                                                       const MedianDifferenceOptions& options = {});

}  // namespace preylab::stats
