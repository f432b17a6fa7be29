#pragma once
// The checks that can contradict the simulator (docs/validation.md, "Verdicts"): on instances
// matched between sim and real, per scope (a setup, or the real setups pooled) and metric,
//   - the level discrepancy δ = mean over (strategy, instance) cells of real − sim, and
//   - the strategy × source interaction (do the within-block effects differ from sim's?),
// both exchange tests (stats/exchange.hpp): under "the simulator matches reality" the source
// labels of a cell's runs are exchangeable, so the tests hold their level exactly and carry
// sim's own run-to-run noise (a sim run on an instance is one draw, not a point prediction).
// All of them form ONE family, Holm-adjusted together, so a simulator that matches reality is
// called contradicted in at most alpha of studies. Per strategy × metric the level also gets a
// 95 % interval and an equivalence test (TOST) at a margin: the positive evidence that
// "not invalidated" needs.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/analysis.hpp"

namespace preylab::analysis {

// Equivalence margin of a metric: absolute (metric unit) or relative to sim's mean on the
// matched cells. Default: 10 % of sim's mean (docs/validation.md, "Margins").
struct Margin {
  double value = 0.10;
  bool relative = true;
};
[[nodiscard]] Margin default_margin(Metric metric);
// "3" (absolute, metric unit) or "10%" (relative); nullopt when not a finite number >= 0.
[[nodiscard]] std::optional<Margin> margin_from_text(std::string_view text);
[[nodiscard]] std::string margin_text(const Margin& margin);  // "3", "10%"

struct Scope {
  std::string name;  // setup key or "all"
  std::vector<core::Setup> setups;
};

struct SimRealCheckOptions {
  double alpha = 0.05;
  std::uint64_t seed = 1;
  std::uint64_t resamples = 20'000;  // relabellings per test when enumeration is too large
  std::map<Metric, Margin> margins;  // a metric not listed uses default_margin
};

// Options of the fixed design's members (analysis/fixed_design.hpp): a lab N fixed in advance,
// validated once by exact exchange tests.
struct FixedMemberOptions {
  double alpha = 0.05;
  std::map<Metric, Margin> margins;  // levels; a metric not listed uses default_margin
  // Effects a − b; a metric not listed uses the level's rule, applied to the mean of the two
  // strategies' sim levels (a relative effect margin is relative to that mean too).
  std::map<Metric, Margin> effect_margins;
  std::uint64_t seed = 1;
  std::uint64_t resamples = 20'000;  // relabellings per test when enumeration is too large
};

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// Level of one strategy (or of all strategies pooled) on one metric in one scope.
struct LevelCheck {
  std::string scope;
  Metric metric = Metric::efficiency;
  std::optional<core::StrategyId> strategy;  // nullopt: all strategies pooled
  int cells = 0;                             // matched (strategy, instance) cells
  int real_runs = 0;                         // real runs in those cells
  int emulated_runs = 0;                     // of which emulated
  double sim_mean = 0.0;                     // mean over the matched cells, metric unit
  double real_mean = 0.0;
  double difference = 0.0;  // δ̂ = mean over cells of (mean real − mean sim)
  double ci_low = -kUnbounded, ci_high = kUnbounded;  // 95 %, exchange-test inversion
  double margin = 0.0;                                // absolute, metric unit
  Margin margin_rule;                                 // as given (relative or absolute)
  double p_equivalence = 1.0;                         // TOST at ±margin
  bool equivalent = false;                            // p_equivalence <= alpha
  double p_difference = 1.0;                          // two-sided, H0 δ = 0
  // Real runs per cell that would show equivalence with 80 % power if δ = 0, from the spread
  // of the cell differences (normal approximation); nullopt when the spread is unknown.
  std::optional<int> runs_for_equivalence;
};

// Within-block effect of a − b (a before b in the strategy order) on the matched instances.
struct PairEffect {
  core::StrategyId a, b;
  int instances = 0;  // instances with a matched cell of both strategies
  double sim_effect = 0.0;
  double real_effect = 0.0;
  double difference = 0.0;                            // real_effect − sim_effect
  double ci_low = -kUnbounded, ci_high = kUnbounded;  // 95 %, sign-flip inversion
};

// The strategy × source interaction on one metric in one scope.
struct EffectCheck {
  std::string scope;
  Metric metric = Metric::efficiency;
  int cells = 0;
  int strategies = 0;
  double statistic = 0.0;  // Q of stats::exchange_interaction_test
  double p_value = 1.0;
  bool exact = true;
  std::vector<PairEffect> pairs;
};

enum class CheckKind { level, effects };
[[nodiscard]] std::string to_string(CheckKind kind);  // "level", "effects"

// One member of the family that can make a verdict "contradicted".
struct FamilyTest {
  std::string scope;
  Metric metric = Metric::efficiency;
  CheckKind kind = CheckKind::level;
  double p_value = 1.0;
  double p_holm = 1.0;  // Holm over the whole family
  bool rejected = false;
  std::string sentence;  // plain words, e.g. "emulated robots capture 3.1 prey per run fewer…"
};

struct SimRealChecks {
  double alpha = 0.05;
  std::vector<LevelCheck> levels;    // per scope and metric: the pooled row, then per strategy
  std::vector<EffectCheck> effects;  // per scope and metric
  std::vector<FamilyTest> family;    // pooled level and effects per scope and metric
  int unmatched_real_runs = 0;       // real runs without a sim run on their instance
};

// Runs every check of every scope; deterministic for a given seed.
[[nodiscard]] SimRealChecks check_sim_against_real(const StudyData& data,
                                                   const std::vector<Scope>& scopes,
                                                   const SimRealCheckOptions& options);

// The same in parts, for callers that run them beside other work: one part per scope and metric
// (check_part; each draws from its own seeds, so the parts may run in any order or at once),
// then combine_check_parts in scope-then-metric order (the family's Holm step and its sentences).
// check_sim_against_real(data, scopes, options) equals combining the parts of every scope.
struct SimRealCheckPart {
  SimRealChecks checks;  // the part's levels, effects and family (not Holm-adjusted yet)
  std::vector<std::string> effect_nouns;           // per effects member: who ran the real runs
  std::vector<std::optional<PairEffect>> largest;  // per effects member: the pair furthest off
};
[[nodiscard]] SimRealCheckPart check_part(const StudyData& data, const Scope& scope, Metric metric,
                                          const SimRealCheckOptions& options);
[[nodiscard]] SimRealChecks combine_check_parts(std::vector<SimRealCheckPart> parts,
                                                const SimRealCheckOptions& options);

// "emulated robots", "real robots" or "lab robots (n of m emulated)" for a set of real runs.
[[nodiscard]] std::string real_runs_noun(int real_runs, int emulated_runs);

// Plain-words sentence of a level row: "emulated robots capture 3.1 prey per run fewer than sim
// on the same instances (95 % CI −4.2 to −2.0; margin ±2.8)".
[[nodiscard]] std::string describe_level(const LevelCheck& level);

// The interval of the matched-pairs rank-biserial r that sim predicts for a real experiment of
// n blocks, carrying sim's own uncertainty: the sign probability is drawn from its Beta(1 + #pos,
// 1 + #neg) posterior and the magnitudes by Bayesian bootstrap of sim's |d|, so 40 sim blocks of
// one sign still leave the other sign possible at n = 5. Returns {low, high} (central 95 %).
[[nodiscard]] std::pair<double, double> predicted_rank_biserial_interval(
    const std::vector<double>& sim_differences, int n, int draws, std::uint64_t seed);

}  // namespace preylab::analysis
