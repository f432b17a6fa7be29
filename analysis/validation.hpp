#pragma once
// Sim-vs-real validation (docs/method.md §8, docs/validation.md): for every setup with real runs,
// matched on instances with the sim runs, one function per question —
//   design floors, decisions and power (items 1, 2, 7), matched-instance discrepancy (item 3),
//   effect sizes (item 4), rank agreement over cells (item 5), histogram distances (item 6) —
// and the verdict rule over their evidence. Every statistic runs through stats/.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/anytime_validation.hpp"
#include "analysis/histogram.hpp"
#include "analysis/sim_real_checks.hpp"
#include "analysis/verdict.hpp"

namespace preylab::analysis {

// Called as work finishes (done of total units), from any worker thread but never concurrently.
using ProgressCallback = std::function<void(int done, int total)>;

struct ValidationOptions {
  AnalysisOptions analysis;    // seed, resamples, exact_max_pairs, alpha, threads
  int power_replicates = 200;  // pseudo-real experiments per candidate N
  int power_max_n = 64;        // largest N the power search tries
  double power_target = 0.8;
  int power_resamples = 1000;  // Monte Carlo draws per pairwise test inside the power search
  int bootstrap = 2000;        // bootstrap draws for effect-size intervals
  int histogram_permutations = 2000;
  int rank_resamples = 20000;  // Monte Carlo orderings of Kendall's tau beyond 10 cells
  // --margin METRIC=V or METRIC=V%: equivalence margins (default_margin for a metric not listed)
  std::map<Metric, Margin> margins;
  int family_resamples = 20000;  // relabellings per test of the verdict family (exchange tests)
  HistogramOptions histogram;
  ProgressCallback progress;  // optional
  // Which design decides the verdicts (docs/validation.md, "Designs"): anytime (the default,
  // safe to re-run after every session) or fixed (exact fixed-N tests, once, for a lab N fixed in
  // advance; the caller refuses it when the study has recorded a look).
  ValidationDesign design = ValidationDesign::anytime;
  core::ValidationLedger ledger;  // anytime: what the study recorded of its earlier looks
  // anytime: margins (copied from `margins` when empty), effect margins, forecast settings
  AnytimeOptions anytime;
  // --effect-margin METRIC=V or METRIC=V%: margins of the strategy effects (both designs)
  std::map<Metric, Margin> effect_margins;
};

// How the sim and real decisions of one pair relate (reported; not a verdict by itself).
enum class DecisionAgreement {
  same,       // both significant, same direction
  opposite,   // both significant, opposite directions
  sim_only,   // sim significant, real n.s. (yet)
  real_only,  // real significant, sim n.s.
  neither,    // both n.s.
};
[[nodiscard]] std::string to_string(DecisionAgreement agreement);

// Items 1, 2 and 7: one row per scope (setup, or "all" = the real setups pooled), metric and pair.
struct DecisionRow {
  std::string setup;  // scope
  Metric metric = Metric::efficiency;
  core::StrategyId a;  // a < b alphabetically; decisions read "a > b", "a < b" or "n.s."
  core::StrategyId b;
  Decision sim_decision = Decision::not_significant;
  Decision real_decision = Decision::not_significant;
  DecisionAgreement agreement = DecisionAgreement::neither;
  double sim_p_adjusted = 1.0;
  double real_p_adjusted = 1.0;
  int sim_n = 0;
  int real_n = 0;
  double floor_p = 1.0;  // the real test's smallest attainable Holm-adjusted p
  bool real_can_reach_alpha = true;
  // Smallest N whose exact one-tailed floor, Holm-adjusted over the scope's pairs, reaches alpha
  // (stats::min_pairs_for_alpha); nullopt when no N up to 64 does.
  std::optional<int> n_for_alpha;
  std::optional<int> n_needed;  // smallest N with >= 80 % power to reproduce the sim decision
  std::optional<double> power_at_real_n;  // of the sim decision at the real N
  std::string reason;                     // plain words
};

// Item 4: per setup, strategy and metric, d_i = real_i − mean(sim runs of instance i).
struct DiscrepancyRow {
  std::string setup;
  core::StrategyId strategy;
  Metric metric = Metric::efficiency;
  int n = 0;  // matched real runs
  std::vector<double> differences;
  double mean_difference = 0.0;
  std::optional<double> ci_low;  // 95 % sign-flip inversion; empty when unbounded at this N
  std::optional<double> ci_high;
  std::optional<double> smallest_margin;   // tightest ±Δ both one-sided tests reject (TOST)
  std::optional<double> requested_margin;  // the level's margin (absolute, metric unit)
  std::optional<bool> equivalent_at_margin;
  std::string note;
};

// Item 3: effect sizes of a − b in both sources.
struct EffectRow {
  std::string setup;
  Metric metric = Metric::efficiency;
  core::StrategyId a;
  core::StrategyId b;
  double sim_rank_biserial = 0.0;  // NaN when every difference is 0
  double real_rank_biserial = 0.0;
  double sim_ci_low = 0.0, sim_ci_high = 0.0;  // bootstrap over sim blocks, sim N
  // What sim predicts at the real N, carrying sim's own uncertainty
  // (predicted_rank_biserial_interval); never a point.
  double predicted_low = 0.0, predicted_high = 0.0;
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
  std::string verdict_text;          // headline: "inconclusive at this N (need ≈ 12 …)"
  std::optional<int> runs_needed;    // inconclusive: real runs per cell that would decide
  std::vector<std::string> reasons;  // plain words, the deciding ones first
  std::vector<std::string> notes;    // observations that do not decide (histogram shapes, ...)
};

struct ValidationResult {
  std::vector<core::Setup> real_setups;
  AnalysisResult sim;                             // analyze(sim)
  AnalysisResult real;                            // analyze(real)
  std::vector<FriedmanRow> sim_matched_friedman;  // sim pooled over the real setups (scope "all")
  std::vector<PairwiseRow> sim_matched_pairwise;
  std::vector<DecisionRow> decisions;
  std::vector<DiscrepancyRow> discrepancy;
  SimRealChecks checks;  // the family that can contradict: levels, effects, Holm over all
  std::vector<EffectRow> effects;
  std::vector<RankRow> ranks;
  std::vector<HistogramDistanceRow> histogram_distances;
  std::vector<Histogram> histograms;   // sim and real per real setup and strategy, one shared axis
  std::vector<ScopeVerdict> verdicts;  // per scope, then "overall" last
  ValidationDesign design = ValidationDesign::anytime;
  std::optional<AnytimeResult> anytime;       // the anytime design's sequences, claims and looks
  std::vector<MemberEvidence> fixed_members;  // the fixed design's members (exact tests)
  int unmatched_real_runs = 0;                // real runs whose instance has no sim run
  int real_runs = 0;                          // valid real runs
  int emulated_runs = 0;                      // of which emulated (lab profile of the simulator)
};

[[nodiscard]] ValidationResult validate(const StudyData& data, const ValidationOptions& options);

// The scopes of a validation: each real setup, then the real setups pooled ("all") when several.
using ValidationScope = Scope;
[[nodiscard]] std::vector<ValidationScope> validation_scopes(const std::vector<core::Setup>& real);

// One function per item (validate() calls them in this order).
// Items 1, 2, 7: decisions of sim and real side by side, floors, and the power search.
[[nodiscard]] std::vector<DecisionRow> decision_rows(const StudyData& data,
                                                     const ValidationResult& analyses,
                                                     const std::vector<ValidationScope>& scopes,
                                                     const ValidationOptions& options);
// Item 4: matched-instance discrepancy; adds unmatched real runs to *unmatched.
[[nodiscard]] std::vector<DiscrepancyRow> discrepancy_rows(
    const StudyData& data, const std::vector<core::Setup>& real_setups,
    const ValidationOptions& options, const SimRealChecks& checks, int* unmatched);
// Item 3: effect sizes and the interval sim predicts at the real N.
[[nodiscard]] std::vector<EffectRow> effect_rows(const StudyData& data,
                                                 const std::vector<ValidationScope>& scopes,
                                                 const ValidationOptions& options);
// Item 5: rank agreement over strategy × setup cells.
[[nodiscard]] std::vector<RankRow> rank_rows(const StudyData& data,
                                             const std::vector<core::Setup>& real_setups,
                                             const ValidationOptions& options);
// Item 6: histograms on one shared axis and distances permuting whole experiments.
void histogram_rows(const StudyData& data, const std::vector<core::Setup>& real_setups,
                    const ValidationOptions& options, ValidationResult& result);
// The power search (item 7): pseudo-real experiments of n blocks drawn from the sim blocks, run
// through the reported pipeline (Friedman, then the one-tailed tests with Holm, all stats/'s
// fast path). Returns per pair (strategy order (0,1), (0,2), ..., (1,2), ...) the fraction of
// experiments whose decision equals `sim_decisions`.
[[nodiscard]] std::vector<double> power_of_decisions(const Blocks& sim,
                                                     const std::vector<Decision>& sim_decisions,
                                                     int n, const ValidationOptions& options,
                                                     std::uint64_t seed);

}  // namespace preylab::analysis
