#pragma once
// Sim-vs-real validation (methodology.md §8, guide/validation.md items 1–7): for every setup with
// real runs, matched on instances with the sim runs, the thesis decisions in both sources side
// by side with design floors, matched-instance discrepancy with equivalence margins, effect
// sizes, rank agreement over cells, histogram distances permuting whole experiments, and the
// number of real runs that would confirm each sim decision. Verdicts in plain words.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/verdict.hpp"

namespace preylab::analysis {

struct ValidationOptions {
  AnalysisOptions analysis;
  int power_replicates = 200;  // pseudo-real experiments per candidate N
  int power_max_n = 64;        // largest N the power search tries
  double power_target = 0.8;
  int power_resamples = 1000;  // Monte Carlo draws per test inside the power search (N > 12)
  int bootstrap = 2000;        // bootstrap draws for effect-size intervals
  int histogram_permutations = 2000;
  std::map<Metric, double> margins;  // --margin METRIC=VALUE: equivalence margin to test
  HistogramOptions histogram;
};

// Items 1, 2 and 7: one row per scope (setup, or "all" = the real setups pooled), metric and pair.
struct DecisionRow {
  std::string setup;  // scope
  Metric metric = Metric::efficiency;
  core::StrategyId a;  // a < b alphabetically; decisions read "a > b", "a < b" or "n.s."
  core::StrategyId b;
  std::string sim_decision;
  std::string real_decision;
  double sim_p_adjusted = 1.0;
  double real_p_adjusted = 1.0;
  int sim_n = 0;
  int real_n = 0;
  double floor_p = 1.0;  // the real test's smallest attainable Holm-adjusted p
  bool real_can_reach_alpha = true;
  int n_for_alpha = 0;          // smallest N whose floor reaches alpha
  std::optional<int> n_needed;  // smallest N with >= 80 % power to confirm the sim decision
  std::optional<double> power_at_real_n;  // of the sim decision at the real N
  Verdict verdict = Verdict::not_invalidated;
  std::string verdict_text;  // "inconclusive at this N (need ≈ 7)"
  std::string reason;
};

// Item 3 (guide item 4): per setup, strategy and metric, d_i = real_i − mean(sim runs of instance
// i).
struct DiscrepancyRow {
  std::string setup;
  core::StrategyId strategy;
  Metric metric = Metric::efficiency;
  int n = 0;  // matched real runs
  std::vector<double> differences;
  double mean_difference = 0.0;
  std::optional<double> ci_low;  // 95 % exact sign-flip interval; empty when unbounded at this N
  std::optional<double> ci_high;
  std::optional<double> smallest_margin;  // tightest ±Δ both one-sided tests reject (TOST)
  std::optional<double> requested_margin;
  std::optional<bool> equivalent_at_margin;
  std::string note;
};

// Item 4 (guide item 3): effect sizes of a − b in both sources.
struct EffectRow {
  std::string setup;
  Metric metric = Metric::efficiency;
  core::StrategyId a;
  core::StrategyId b;
  double sim_rank_biserial = 0.0;
  double real_rank_biserial = 0.0;
  double sim_ci_low = 0.0, sim_ci_high = 0.0;        // bootstrap over sim blocks, sim N
  double predicted_low = 0.0, predicted_high = 0.0;  // bootstrap at the real N
  double sim_cliffs_delta = 0.0, real_cliffs_delta = 0.0;
  double sim_a12 = 0.0, real_a12 = 0.0;
  bool direction_agrees = false;
  bool compatible = false;  // real effect inside the interval predicted from sim
  int sim_n = 0, real_n = 0;
};

// Item 5: Kendall tau_b over strategy × setup cells (cell means of sim vs real).
struct RankRow {
  Metric metric = Metric::efficiency;
  int cells = 0;
  double tau_b = 0.0;
  double p_greater = 1.0;
  double p_two_sided = 1.0;
  bool exact = true;
  double pearson = 0.0;
  std::vector<std::string> cell_labels;  // "4x0.01/labella"
  std::vector<double> sim_means, real_means;
  std::string note;
};

// Item 6: histogram distances, p-values from permuting whole experiments.
struct HistogramDistanceRow {
  std::string setup;
  core::StrategyId strategy;
  int sim_runs = 0, real_runs = 0;
  int sim_robots = 0, real_robots = 0;
  double wasserstein1_s = 0.0;
  double ks = 0.0;
  double p_wasserstein = 1.0;
  double p_ks = 1.0;
  double p_wasserstein_adjusted = 1.0;  // Holm over the setup's strategies
  int permutations = 0;
  int effective_n = 0;  // experiments, not robots: min(sim runs, real runs)
};

struct ScopeVerdict {
  std::string scope;  // setup key, "all", or "overall"
  Verdict verdict = Verdict::not_invalidated;
  std::string verdict_text;
  std::vector<std::string> reasons;
};

struct ValidationResult {
  std::vector<core::Setup> real_setups;
  AnalysisResult sim;                             // analyze(sim)
  AnalysisResult real;                            // analyze(real)
  std::vector<FriedmanRow> sim_matched_friedman;  // sim pooled over the real setups (scope "all")
  std::vector<PairwiseRow> sim_matched_pairwise;
  std::vector<DecisionRow> decisions;
  std::vector<DiscrepancyRow> discrepancy;
  std::vector<EffectRow> effects;
  std::vector<RankRow> ranks;
  std::vector<HistogramDistanceRow> histogram_distances;
  std::vector<Histogram> histograms;   // sim and real per real setup and strategy, one shared axis
  std::vector<ScopeVerdict> verdicts;  // per scope, then "overall" last
  int unmatched_real_runs = 0;         // real runs whose instance has no sim run
};

[[nodiscard]] ValidationResult validate(const StudyData& data, const ValidationOptions& options);

// Smallest N whose exact one-tailed floor, Holm-adjusted over m tests, reaches alpha.
[[nodiscard]] int n_for_alpha(int comparisons, double alpha);

// Exact sign-flip inversion helpers (public for tests).
struct ShiftInterval {
  std::optional<double> low, high;  // empty = unbounded at this N
};
[[nodiscard]] ShiftInterval sign_flip_interval(const std::vector<double>& d, double alpha,
                                               int exact_max, int resamples, std::uint64_t seed);
[[nodiscard]] std::optional<double> smallest_equivalence_margin(const std::vector<double>& d,
                                                                double alpha, int exact_max,
                                                                int resamples, std::uint64_t seed);
[[nodiscard]] double tost_p(const std::vector<double>& d, double margin, int exact_max,
                            int resamples, std::uint64_t seed);

}  // namespace preylab::analysis
