#pragma once
// Friedman two-way analysis of variance by ranks, as GNU R's friedman.test (docs/method.md §7),
// plus Kendall's W, the Iman-Davenport F and an exact conditional p-value.
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "stats/common.hpp"

namespace preylab::stats {

enum class FriedmanMethod {
  chi_square,  // asymptotic chi-square(k - 1) upper tail, as R
  exact,       // exact conditional distribution of the statistic given each block's ties
};

struct FriedmanOptions {
  FriedmanMethod method = FriedmanMethod::chi_square;
  // The exact method walks every reachable (sorted) rank-sum vector; beyond this many states it
  // reports Status::infeasible instead of switching method behind the caller's back.
  long max_exact_states = 4'000'000;
};

struct FriedmanResult {
  Status status = Status::ok;
  std::string message;  // why status != ok, or notes (e.g. dropped blocks)

  double statistic = 0.0;     // X^2 with R's tie correction; NaN when undefined
  double df = 0.0;            // k - 1
  double p_value = 0.0;       // of `method`; NaN when undefined
  std::string method;         // "chi-square" or "exact"
  double p_chi_square = 0.0;  // the asymptotic p, always filled (equals p_value for chi-square)

  int n_blocks = 0;                    // complete blocks used
  int n_dropped = 0;                   // blocks with a missing cell, dropped as R does
  int k = 0;                           // treatments
  bool ties_corrected = false;         // a within-block tie was present and corrected for
  double tie_term = 0.0;               // sum over blocks and tie groups of (t^3 - t)
  double statistic_uncorrected = 0.0;  // X^2 without tie correction (what some tools print)

  Eigen::VectorXd rank_sums;  // per treatment, midranks within blocks
  double kendall_w = 0.0;     // X^2 / (n (k - 1)), tie-corrected, in [0, 1]

  // Iman-Davenport F = (n - 1) X^2 / (n (k - 1) - X^2) from the *uncorrected* X^2 (Iman &
  // Davenport 1980; Demšar 2006; García & Herrera 2008), df (k - 1, (n - 1)(k - 1)).
  double iman_davenport_f = 0.0;
  double iman_davenport_df1 = 0.0;
  double iman_davenport_df2 = 0.0;
  double iman_davenport_p = 0.0;
};

// `blocks`: n x k, NaN = missing. Blocks with any missing cell are dropped (counted).
[[nodiscard]] FriedmanResult friedman_test(const BlockMatrix& blocks,
                                           const FriedmanOptions& options = {});

// Midranks (1-based, ties averaged) of one row. Exposed for reuse by validation.
[[nodiscard]] Eigen::VectorXd midranks(const Eigen::VectorXd& values);

// Allocation-free fast path (the code friedman_test itself computes its statistic with): the
// tie-corrected X^2 of R's friedman.test and its chi-square(k - 1) upper tail, on complete
// blocks given row-major (values.size() / k blocks of k values, all finite). Statistic and p
// are NaN when k < 2, fewer than 2 blocks, or every block fully tied. The workspace holds the
// rank sums afterwards.
struct FriedmanWorkspace {
  std::vector<double> rank_sums, ranks, sorted;
  std::vector<std::size_t> order;
};
struct FriedmanStatistic {
  double statistic = std::numeric_limits<double>::quiet_NaN();
  double p_value = std::numeric_limits<double>::quiet_NaN();
  double statistic_uncorrected = std::numeric_limits<double>::quiet_NaN();
  double tie_term = 0.0;
};
[[nodiscard]] FriedmanStatistic friedman_statistic(std::span<const double> values, int k,
                                                   FriedmanWorkspace& workspace);

}  // namespace preylab::stats
