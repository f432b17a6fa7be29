#pragma once
// The small statistical kernels the analysis and validation pipeline runs many thousands of
// times (power by resampling, permutation of whole experiments). They are written here, on
// plain std::vector, because the pipeline needs allocation-free inner loops, a deterministic
// random stream (std::mt19937_64 raw bits only; the standard distributions differ between
// libraries) and floors/intervals that stats/ does not provide. Reference values: tests/analysis.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace preylab::analysis::kernels {

// Deterministic random stream: std::mt19937_64 is specified bit-for-bit by the standard.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t bits() { return engine_(); }
  // Uniform index in [0, n): Lemire's multiply-shift on raw bits (n < 2^32).
  std::size_t index(std::size_t n);
  // Uniform double in [0, 1).
  double unit() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

// A seed for one named test, so each result depends only on (seed, label) and not on the order
// in which tests run (FNV-1a over the label, mixed with the user seed by splitmix64).
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t seed, const std::string& label);

struct FriedmanResult {
  double statistic =
      0.0;  // tie-corrected chi-square statistic (R's friedman.test); NaN when undefined
  int df = 0;
  double p_value = 0.0;  // chi-square upper tail; NaN when undefined
  int n_blocks = 0;
};
// rows = blocks, columns = treatments; rows with a non-finite value are dropped (R semantics).
[[nodiscard]] FriedmanResult friedman(const std::vector<std::vector<double>>& blocks);
// Exact smallest attainable Friedman p with k treatments and b blocks: (k!)^-(b-1).
[[nodiscard]] double friedman_exact_floor(int k, int b);

enum class Tail { greater, less };

struct SignFlipResult {
  double statistic = 0.0;  // Σ d_i
  double p_value = 1.0;
  bool exact = true;     // enumeration of all 2^n sign patterns, else Monte Carlo
  double floor_p = 1.0;  // smallest p this test could give at this n (2^-nonzero, or 1/(B+1))
  int n = 0;
};
// One-tailed paired permutation test on differences d (statistic: their sum). Exact when
// n <= exact_max, else Monte Carlo with `resamples` draws, p = (1 + #{T* >= T}) / (B + 1).
[[nodiscard]] SignFlipResult sign_flip_test(const std::vector<double>& d, Tail tail, int exact_max,
                                            int resamples, Random& random);

// Holm's step-down adjustment (R p.adjust "holm"), returned in input order.
[[nodiscard]] std::vector<double> holm(const std::vector<double>& p);

// Matched-pairs rank-biserial r = (T+ - T-)/(T+ + T-) over the Wilcoxon signed ranks of d;
// 0 when every difference is 0.
[[nodiscard]] double rank_biserial(const std::vector<double>& d);
// Cliff's delta = P(X > Y) - P(X < Y) between two independent samples.
[[nodiscard]] double cliffs_delta(const std::vector<double>& x, const std::vector<double>& y);

// Kendall tau_b (ties in both variables); NaN when one variable is constant.
[[nodiscard]] double kendall_tau_b(const std::vector<double>& x, const std::vector<double>& y);
struct RankAgreement {
  double tau_b = 0.0;
  double p_greater = 1.0;    // P(tau_b(perm) >= observed): sim ranks the cells like reality
  double p_two_sided = 1.0;  // P(|tau_b(perm)| >= |observed|)
  bool exact = true;         // all K! permutations (K <= 8), else Monte Carlo
  double pearson = 0.0;      // of the cell values, NaN when undefined
};
[[nodiscard]] RankAgreement rank_agreement(const std::vector<double>& x,
                                           const std::vector<double>& y, int resamples,
                                           Random& random);

// Wasserstein-1 distance (area between the empirical CDFs, in the samples' unit) and the
// Kolmogorov–Smirnov distance (sup |F - G|). Both samples must be non-empty.
[[nodiscard]] double wasserstein1(std::vector<double> x, std::vector<double> y);
[[nodiscard]] double ks_distance(std::vector<double> x, std::vector<double> y);

// Linear-interpolation quantile (R type 7) of a non-empty sample, q in [0, 1].
[[nodiscard]] double quantile(std::vector<double> values, double q);

}  // namespace preylab::analysis::kernels
