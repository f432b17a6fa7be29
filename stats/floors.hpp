#pragma once
// Design floors: the smallest p a test can ever report for a design, and the smallest design
// that can reach a significance level (docs/method.md §7, "known pitfall").
#include "stats/adjust.hpp"
#include "stats/common.hpp"
#include "stats/friedman.hpp"

namespace preylab::stats {

// Exact paired sign-flip test with N pairs (no zeros): 1/2^N one-sided, 2/2^N two-sided.
// With Monte Carlo of B resamples the floor is at least 1/(B + 1).
[[nodiscard]] double permutation_floor_p(int n_pairs, Alternative alternative);

// Friedman with n blocks x k treatments: chi-square method -> upper tail at the largest
// attainable statistic n (k - 1) (every block ranks alike); exact -> (k!)^-(n-1).
[[nodiscard]] double friedman_floor_p(int n_blocks, int k,
                                      FriedmanMethod method = FriedmanMethod::chi_square);

// The smallest adjusted p of m comparisons whose raw p-values all sit at `raw_floor` (the most
// favourable case): Holm and Bonferroni m * floor, Hochberg floor, Holm-Sidak 1 - (1 - f)^m.
[[nodiscard]] double adjusted_floor_p(double raw_floor, int m_comparisons, AdjustMethod method);

// Smallest N pairs whose exact permutation floor, adjusted over m comparisons, is <= alpha;
// -1 when none up to 64.
[[nodiscard]] int min_pairs_for_alpha(double alpha, int m_comparisons, Alternative alternative,
                                      AdjustMethod method = AdjustMethod::holm);

// Smallest n blocks for which friedman_floor_p(n, k, method) <= alpha; -1 when none up to 10^6.
[[nodiscard]] int min_blocks_for_alpha(double alpha, int k,
                                       FriedmanMethod method = FriedmanMethod::chi_square);

struct DesignFloor {
  int n_pairs = 0;
  int k = 0;
  int m_comparisons = 0;  // k (k - 1) / 2
  double alpha = 0.05;
  double friedman_floor = 0.0;  // chi-square method
  double friedman_exact_floor = 0.0;
  double permutation_floor = 0.0;           // raw, for `alternative`
  double permutation_adjusted_floor = 0.0;  // after `adjust` over m comparisons
  bool friedman_can_reach_alpha = false;
  bool pairwise_can_reach_alpha = false;
  int min_pairs_pairwise = 0;  // smallest N at which the adjusted pairwise floor <= alpha
  int min_blocks_friedman = 0;
};
// Everything above for one design: n blocks (= pairs per comparison), k treatments.
[[nodiscard]] DesignFloor design_floor(int n_pairs, int k, double alpha = 0.05,
                                       Alternative alternative = Alternative::greater,
                                       AdjustMethod adjust = AdjustMethod::holm);

}  // namespace preylab::stats
