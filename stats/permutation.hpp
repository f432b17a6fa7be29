#pragma once
// Random permutation test for paired replicates (docs/method.md §7): sign flips of the
// within-pair differences d_i = a_i - b_i, statistic S = sum of d_i. Zero differences are kept.
//
// Exact p-values are computed on the real-valued differences (no rounding to integers):
// plain enumeration of the 2^N sign vectors for small N, meet-in-the-middle (sorted half-sums
// and a two-pointer count) up to `max_exact_pairs`, seeded Monte Carlo beyond.
//
// "As extreme as observed": a flipped sum S* counts when S* >= S - tol (greater) or
// S* <= S + tol (less), tol = 1e-9 * sum |d_i| (kRelativeTieTolerance), so sums equal up to
// rounding count as ties. Two-sided p = min(1, 2 min(p_greater, p_less)).
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "stats/common.hpp"

namespace preylab::stats {

inline constexpr double kRelativeTieTolerance = 1e-9;  // relative to sum |d_i|

enum class PermutationMethod {
  automatic,          // enumeration (N <= 16), meet-in-the-middle (N <= max_exact_pairs), MC
  exact,              // enumeration or meet-in-the-middle; infeasible beyond max_exact_pairs
  exact_enumeration,  // 2^N sign vectors, one by one (reference implementation)
  exact_meet_in_middle,
  monte_carlo,
};

struct PermutationOptions {
  Alternative alternative = Alternative::greater;
  PermutationMethod method = PermutationMethod::automatic;
  int max_exact_pairs = 44;  // meet-in-the-middle memory ~ 3 * 8 * 2^(N/2) bytes (N = 44: 0.1 GB)
  std::uint64_t resamples = 100'000;  // B for Monte Carlo
  std::uint64_t seed = 20050101;      // Monte Carlo seed (xoshiro256**, see stats/rng.hpp)
  double ci_level = 0.99;             // Clopper-Pearson interval of the Monte Carlo p
  int threads = 1;                    // Monte Carlo worker threads; results do not depend on it
};

struct PermutationResult {
  Status status = Status::ok;
  std::string message;

  double statistic = 0.0;     // S = sum of d_i (a - b)
  double positive_sum = 0.0;  // T = sum of the positive d_i (what coin/H&W report)
  double p_value = 0.0;
  Alternative alternative = Alternative::greater;
  std::string method;               // "exact" or "monte-carlo"
  std::string algorithm;            // "enumeration", "meet-in-the-middle" or "monte-carlo"
  int n_pairs = 0;                  // N, zero differences included
  int n_zero = 0;                   // differences exactly 0
  std::uint64_t resamples = 0;      // B (0 for exact)
  std::uint64_t seed = 0;           // Monte Carlo seed (0 for exact)
  std::uint64_t count_extreme = 0;  // exact: sign vectors as extreme; MC: resamples b
  // Exact: ci_low = ci_high = p_value. Monte Carlo: Clopper-Pearson interval (ci_level) of the
  // tail probability b/B, doubled and capped at 1 for two-sided.
  double ci_low = 0.0;
  double ci_high = 0.0;
  // Smallest p this test can report on these data: for the exact test the p of the most extreme
  // sign vector (1/2^N without zeros or ties; doubled for two-sided); for Monte Carlo the larger
  // of that and 1/(B + 1).
  double floor_p = 0.0;
};

// d = a - b over the pairs; a and b must have the same length and finite values.
[[nodiscard]] PermutationResult paired_permutation_test(const Sample& a, const Sample& b,
                                                        const PermutationOptions& options = {});

// One-sample sign-flip test of the center of symmetry of d against `shift` (the test runs on
// d_i - shift). For TOST equivalence tests: run it twice, with shift = -margin and greater,
// and with shift = +margin and less.
[[nodiscard]] PermutationResult sign_flip_test(const Sample& differences, double shift = 0.0,
                                               const PermutationOptions& options = {});

// Allocation-free fast path for the many thousands of pseudo-experiments of a power search: the
// same method choice (options.method, max_exact_pairs) and the same counting code as
// sign_flip_test, so the p-value equals sign_flip_test(d, 0, options).p_value, but nothing is
// allocated once the workspace has grown to the largest N, exact counts always use meet in the
// middle, and only p is computed (no floor, no interval). Monte Carlo runs single-threaded here
// (options.threads is ignored; the caller parallelises over pseudo-experiments). NaN when d is
// empty or holds a non-finite value.
// stop_above: a caller that only needs to know whether p <= stop_above (a power search's
// decisions) lets Monte Carlo stop once the draws so far already put p above it; the value
// returned is then a lower bound of p that is > stop_above. p <= stop_above is returned exactly.
struct SignFlipWorkspace {
  std::vector<double> weights;
  std::vector<std::array<double, 256>> tables;
  std::vector<std::uint64_t> bits;
  std::vector<double> left, right, merged;
};
[[nodiscard]] double sign_flip_p_value(std::span<const double> differences,
                                       const PermutationOptions& options,
                                       SignFlipWorkspace& workspace,
                                       double stop_above = std::numeric_limits<double>::infinity());

}  // namespace preylab::stats
