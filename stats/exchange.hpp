#pragma once
// Exchange tests for matched two-source designs (sim vs real on the same prey instances).
//
// A *unit* is one cell observed in both sources — one strategy on one instance: its runs in the
// first source (real) and in the second (sim). If the two sources are the same random process
// on that cell, the source labels of the unit's runs are exchangeable, so relabelling them at
// random within every unit (keeping each unit's counts) gives the exact null distribution of any
// statistic; with one run per source a relabelling is a sign flip of d = real − sim. Nothing is
// assumed about the shape of the distribution or the spread between cells (Kleijnen 1995's
// trace-driven validation, tested by permutation; Good 2005, Permutation Tests, §3).
//
// Written here because no Debian-packaged C++ library offers stratified permutation tests; it
// uses the one random generator of stats/ (stats/rng.hpp) so results are identical on every
// platform and do not depend on thread count.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "stats/common.hpp"

namespace preylab::stats {

struct ExchangeUnit {
  std::vector<double> first;   // e.g. real runs of the cell (>= 1, finite)
  std::vector<double> second;  // e.g. sim runs of the cell (>= 1, finite)
  int group = 0;               // e.g. strategy index; groups are 0 .. G-1
};

struct ExchangeOptions {
  std::uint64_t resamples = 20'000;  // Monte Carlo relabellings when enumeration is too large
  std::uint64_t seed = 20050101;
  double max_exact_patterns = 65'536;  // enumerate every relabelling up to this many
  // A unit with more relabellings than this (e.g. 3 real and 40 sim runs) is represented by this
  // many relabellings drawn from the seed (still an exact test of the drawn statistic family).
  int max_unit_relabellings = 4'096;
};

// The level discrepancy δ: the mean over units of mean(first) − mean(second). Its null
// distribution at a shift Δ (H0: first = second + Δ in distribution, a location shift) is kept as
// one set of relabellings, each a linear function of Δ, so p-values at every Δ, the interval by
// inversion and the equivalence tests all come from the same relabellings and are monotone in Δ.
class ExchangeLevelTest {
 public:
  ExchangeLevelTest(std::span<const ExchangeUnit> units, const ExchangeOptions& options = {});
  // One-sample sign-flip form: units with first = {d_i}, second = {0}.
  [[nodiscard]] static ExchangeLevelTest paired(std::span<const double> differences,
                                                const ExchangeOptions& options = {});

  [[nodiscard]] Status status() const { return status_; }  // invalid_input: no unit, NaN, ...
  [[nodiscard]] int units() const { return units_; }
  [[nodiscard]] double estimate() const { return estimate_; }  // δ̂, unit of the values
  [[nodiscard]] bool exact() const { return exact_; }
  [[nodiscard]] std::uint64_t relabellings() const;  // patterns enumerated or drawn

  // H0: δ = shift against δ > shift / δ < shift / δ ≠ shift (min(1, 2 min(one-sided))).
  [[nodiscard]] double p_greater(double shift = 0.0) const;
  [[nodiscard]] double p_less(double shift = 0.0) const;
  [[nodiscard]] double p_two_sided(double shift = 0.0) const;
  // Smallest two-sided p these units can ever give (1/2^(n−1) for n sign flips; MC: 2/(B+1)).
  [[nodiscard]] double floor_p_two_sided() const;

  // {Δ : p_two_sided(Δ) > 1 − level}; an end is ±infinity when the design cannot bound it.
  [[nodiscard]] std::pair<double, double> confidence_interval(double level = 0.95) const;
  // TOST (Lakens 2017): max(p_greater(−margin), p_less(+margin)); <= alpha shows |δ| < margin.
  [[nodiscard]] double tost_p(double margin) const;
  // The tightest margin whose TOST p is <= alpha; +infinity when no margin is supportable.
  [[nodiscard]] double smallest_equivalence_margin(double alpha) const;

 private:
  ExchangeLevelTest() = default;
  void build(std::span<const ExchangeUnit> units, const ExchangeOptions& options);
  [[nodiscard]] double tail(double shift, bool greater) const;

  Status status_ = Status::ok;
  int units_ = 0;
  double estimate_ = 0.0;
  bool exact_ = true;
  double observed_ = 0.0;          // L(0) = Σ_u d_u
  double tolerance_ = 0.0;         // ties up to rounding (kRelativeTieTolerance · Σ|d|)
  std::vector<double> intercept_;  // per relabelling b: L*_b(Δ) = intercept_b − Δ · slope_b
  std::vector<double> slope_;      // (the observed labelling has slope = number of units)
  // The relabellings grouped by equal slope, intercepts ascending within a group: at a given Δ
  // the computed L*_b(Δ) rises with the intercept inside a group (rounding is monotone), so a
  // tail count is a binary search per group instead of a pass over every relabelling — the
  // same count, comparison for comparison.
  struct SlopeGroup {
    double slope = 0.0;
    std::size_t begin = 0, end = 0;  // range in sorted_intercept_
  };
  std::vector<SlopeGroup> groups_;
  std::vector<double> sorted_intercept_;
};

// Omnibus group × source interaction (e.g. strategy × sim/real): do the discrepancies differ
// between groups? Q = Σ_g D_g² / V_g − (Σ_g D_g)² / Σ_g V_g, with D_g the sum of the group's
// unit discrepancies and V_g its relabelling variance (a permutation-invariant weight). Q is the
// part of the groups' chi-square that the common level does not explain (G − 1 degrees of
// freedom asymptotically); the p-value is its exact or Monte Carlo relabelling distribution.
// A level shift common to every group leaves Q near 0; a mislabelled or re-ranked group does not.
struct ExchangeInteractionResult {
  Status status = Status::ok;
  double statistic = 0.0;  // Q
  double p_value = 1.0;
  bool exact = true;
  std::uint64_t relabellings = 0;
  int units = 0;
  int groups = 0;  // groups with at least one unit of nonzero variance
};
[[nodiscard]] ExchangeInteractionResult exchange_interaction_test(
    std::span<const ExchangeUnit> units, const ExchangeOptions& options = {});

}  // namespace preylab::stats
