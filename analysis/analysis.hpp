#pragma once
// The thesis' analysis for any study (docs/method.md §6–§7): per-run metrics gathered from the
// model, blocks, Friedman per metric and scope, pairwise one-tailed paired permutation tests with
// Holm and each test's floor, capture-percentage tables and specialization samples.
// Works on plain std::vector<core::Run> + instances so it runs without the store.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/hashing.hpp"
#include "core/metrics.hpp"
#include "core/model.hpp"
#include "stats/permutation.hpp"

namespace preylab::analysis {

enum class Metric { efficiency, captured_prey };
inline constexpr Metric kMetrics[] = {Metric::efficiency, Metric::captured_prey};
// "efficiency" (prey per hour of colony duty time) and "captured_prey" (count per run).
[[nodiscard]] std::string metric_name(Metric metric);
[[nodiscard]] std::string metric_unit(Metric metric);
[[nodiscard]] std::optional<Metric> metric_from_name(const std::string& name);

// One valid run reduced to what the analysis needs.
struct RunRecord {
  std::string run_id;
  core::RunSource source = core::RunSource::sim;
  bool emulated = false;
  core::Setup setup;
  core::StrategyId strategy;
  core::ParameterKind parameter_kind = core::ParameterKind::rest_time_s;
  std::string instance_id;
  std::optional<std::uint64_t> seed;
  core::RunMetrics metrics;
  // Final time-in-nest equivalents (1/P_l, WINT, Task Time) in seconds of the robots that
  // logged a parameter, in robot order.
  std::vector<double> rest_equivalents_s;
  std::string session_date;
  std::string operator_name;
  std::string notes;
  std::string session;  // lab runs: SHA-256 of the session's manifest; empty when none
};

struct StudyData {
  std::vector<RunRecord> runs;               // valid runs whose instance is known, sorted by id
  std::vector<core::StrategyId> strategies;  // sorted
  std::vector<core::Setup> setups;           // sorted (size, then probability)
  int discarded_runs = 0;
  int discarded_real_runs = 0;     // of discarded_runs, the lab runs
  std::vector<std::string> notes;  // runs skipped and why (missing instance, ...)
};

// Reduces runs to records: discarded runs are counted and left out; a run whose instance is
// missing is left out with a note.
[[nodiscard]] StudyData gather(const std::vector<core::Run>& runs,
                               const std::vector<core::Instance>& instances);

[[nodiscard]] double metric_value(const RunRecord& run, Metric metric);
[[nodiscard]] std::vector<core::Setup> setups_of(const StudyData& data, core::RunSource source);

// Rows = blocks (the runs of every strategy on one instance, and in sim one seed), columns =
// strategies in `strategies` order. Blocks missing a strategy are dropped, as R's
// friedman.test drops incomplete rows.
struct Blocks {
  std::vector<std::string> keys;  // "setup|instance|seed"
  std::vector<core::StrategyId> strategies;
  std::vector<std::vector<double>> values;
  int incomplete_dropped = 0;
  int duplicates_dropped = 0;  // a second run of a strategy in the same block
};
[[nodiscard]] Blocks build_blocks(const StudyData& data, core::RunSource source, Metric metric,
                                  const std::vector<core::Setup>& scope);

struct AnalysisOptions {
  std::uint64_t seed = 1;
  int resamples = 100000;    // Monte Carlo draws per pairwise test when exact is infeasible
  int exact_max_pairs = 20;  // exact enumeration up to 2^20 sign patterns
  double alpha = 0.05;
  // Worker threads for the independent tests of a study (0: all cores). Every test draws from
  // its own seed (derive_seed), so results do not depend on this.
  int threads = 0;
  // Set (from any thread) to stop the computation: analyze() and validate() then throw Cancelled
  // between two tests. nullptr: not cancellable (the CLI).
  const std::atomic<bool>* cancel = nullptr;
  // Optional: called by analyze() after each test with (steps done, steps in all), on the
  // calling thread; a step is one test of a scope (its Friedman test or one pairwise test), a
  // scope with fewer than two strategies is one step (analysis_steps). The results do not
  // depend on it.
  std::function<void(int done, int total)> progress;
};

// Thrown by analyze() and validate() once options.cancel is set.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};
inline void throw_if_cancelled(const AnalysisOptions& options) {
  if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed))
    throw Cancelled();
}

// The steps analyze() reports for a source: for every metric, pooled and per setup, a scope of
// k >= 2 strategies is 1 + k(k-1)/2 tests (Friedman and the pairs), a scope of fewer one step.
[[nodiscard]] int analysis_steps(const StudyData& data, core::RunSource source);

// A seed for one named test, so each result depends only on (seed, label) and not on the order
// or the thread in which tests run: core::derive_seed (core/hashing.hpp, its one home).
using core::derive_seed;
// The threads `requested` stands for (0: all cores, at least 1).
[[nodiscard]] int worker_threads(int requested);

struct FriedmanRow {
  Metric metric = Metric::efficiency;
  std::string scope;  // "all" or a setup key
  core::RunSource source = core::RunSource::sim;
  double statistic = 0.0;
  int df = 0;
  double p_value = 0.0;
  int n_blocks = 0;
  double floor_p = 1.0;  // exact smallest attainable p, (k!)^-(b-1)
  int incomplete_dropped = 0;
};

struct PairwiseRow {
  Metric metric = Metric::efficiency;
  std::string scope;
  core::RunSource source = core::RunSource::sim;
  core::StrategyId a;  // the strategy the data put ahead: alternative is "a greater than b"
  core::StrategyId b;
  std::string alternative = "greater";
  double statistic = 0.0;  // Σ over blocks of (a - b)
  double mean_difference = 0.0;
  double p_value = 1.0;
  double p_adjusted = 1.0;  // Holm over the scope's pairs
  std::string method;       // "exact" or "monte-carlo"
  double floor_p = 1.0;     // smallest attainable Holm-adjusted p: min(1, m · raw floor)
  double floor_p_raw = 1.0;
  int n_pairs = 0;
  int resamples = 0;  // 0 when exact
  bool friedman_rejected = false;
  bool significant = false;    // Friedman rejected and p_adjusted <= alpha
  double rank_biserial = 0.0;  // matched-pairs effect size of a - b
};

struct CaptureRow {
  core::RunSource source = core::RunSource::sim;
  core::Setup setup;
  core::StrategyId strategy;
  double percent = 0.0;  // 100 · Σ captured / Σ appeared
  int captured = 0;
  int appeared = 0;
  int runs = 0;
  bool best = false;  // highest percent of its setup and source
};

struct BoxStats {  // Tukey box: quartiles (R type 7), whiskers to the last point within 1.5 IQR
  double q1 = 0.0, median = 0.0, q3 = 0.0;
  double whisker_low = 0.0, whisker_high = 0.0;
  std::vector<double> outliers;
  int n = 0;
};
[[nodiscard]] BoxStats box_stats(const std::vector<double>& values);

struct CellSample {  // the values of one (source, setup, strategy) cell
  core::RunSource source = core::RunSource::sim;
  core::Setup setup;
  core::StrategyId strategy;
  std::vector<double> efficiency;
  std::vector<double> captured_prey;
  std::vector<double> rest_equivalents_s;  // all robots of all runs
  int runs = 0;
};

struct AnalysisResult {
  std::vector<FriedmanRow> friedman;
  std::vector<PairwiseRow> pairwise;
  std::vector<CaptureRow> capture_percent;
  std::vector<CellSample> cells;
};

// One source's analysis: Friedman over all blocks and per setup, pairwise one-tailed tests with
// Holm, capture percentages and per-cell samples.
[[nodiscard]] AnalysisResult analyze(const StudyData& data, core::RunSource source,
                                     const AnalysisOptions& options);

// Friedman + pairwise of one block matrix (shared by analyze, validate and the power search).
struct ScopeTests {
  FriedmanRow friedman;
  std::vector<PairwiseRow> pairwise;  // in strategy-pair order (0,1), (0,2), ..., (1,2), ...
};
// `after_each_test` (optional) is called after the Friedman test and after each pairwise test.
[[nodiscard]] ScopeTests test_scope(const Blocks& blocks, Metric metric, const std::string& scope,
                                    core::RunSource source, const AnalysisOptions& options,
                                    const std::function<void()>& after_each_test = {});

// The options of every pairwise one-tailed test (greater, exact up to options.exact_max_pairs,
// Monte Carlo beyond): the reported tests and the power search's pseudo-experiments use these.
[[nodiscard]] stats::PermutationOptions pairwise_test_options(const AnalysisOptions& options,
                                                              int pairs, std::uint64_t seed);

// The decision of a pairwise test about an ordered pair (a, b).
enum class Decision { a_greater, a_less, not_significant };
[[nodiscard]] std::string to_string(Decision decision);  // "a > b", "a < b", "n.s."
// The decision about the ordered pair (first, second) from a pairwise row of the same pair.
[[nodiscard]] Decision decision_for(const PairwiseRow& row, const core::StrategyId& first,
                                    const core::StrategyId& second);

}  // namespace preylab::analysis
