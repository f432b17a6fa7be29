#include "analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <thread>

#include "stats/adjust.hpp"
#include "stats/effect_size.hpp"
#include "stats/floors.hpp"
#include "stats/friedman.hpp"
#include "stats/permutation.hpp"
#include "stats/rng.hpp"

namespace preylab::analysis {

std::string metric_name(Metric metric) {
  return metric == Metric::efficiency ? "efficiency" : "captured_prey";
}

std::string metric_unit(Metric metric) {
  return metric == Metric::efficiency ? "prey per hour of colony duty time" : "prey per run";
}

std::optional<Metric> metric_from_name(const std::string& name) {
  if (name == "efficiency")
    return Metric::efficiency;
  if (name == "captured_prey" || name == "captured")
    return Metric::captured_prey;
  return std::nullopt;
}

int worker_threads(int requested) {
  if (requested > 0)
    return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

StudyData gather(const std::vector<core::Run>& runs, const std::vector<core::Instance>& instances) {
  StudyData data;
  std::map<std::string, const core::Instance*> by_id;
  for (const core::Instance& instance : instances)
    by_id[instance.id] = &instance;
  std::set<core::StrategyId> strategies;
  std::set<core::Setup> setups;
  for (const core::Run& run : runs) {
    if (run.status == core::RunStatus::discarded) {
      ++data.discarded_runs;
      data.discarded_real_runs += run.source == core::RunSource::real ? 1 : 0;
      continue;
    }
    const auto it = by_id.find(run.instance_id);
    if (it == by_id.end()) {
      data.notes.push_back("run " + run.id + " left out: its instance " + run.instance_id +
                           " is not in the study");
      continue;
    }
    RunRecord record;
    record.run_id = run.id;
    record.source = run.source;
    record.emulated = run.emulated;
    record.setup = run.setup;
    record.strategy = run.strategy;
    record.parameter_kind = run.parameter_kind;
    record.instance_id = run.instance_id;
    record.seed = run.seed;
    record.metrics = core::compute_run_metrics(run, *it->second);
    for (const core::RobotFinalParameter& robot : core::final_parameters(run)) {
      if (robot.rest_equivalent_s && std::isfinite(*robot.rest_equivalent_s)) {
        record.rest_equivalents_s.push_back(*robot.rest_equivalent_s);
      }
    }
    record.session_date = run.session_date;
    record.operator_name = run.operator_name;
    record.notes = run.notes;
    // A lab session is its manifest (sessions may share date, operator and notes).
    for (const auto& file : run.provenance.files) {
      if (file.format == "manifest")
        record.session = file.sha256;
    }
    strategies.insert(run.strategy);
    setups.insert(run.setup);
    data.runs.push_back(std::move(record));
  }
  std::sort(data.runs.begin(), data.runs.end(),
            [](const RunRecord& x, const RunRecord& y) { return x.run_id < y.run_id; });
  data.strategies.assign(strategies.begin(), strategies.end());
  data.setups.assign(setups.begin(), setups.end());
  return data;
}

double metric_value(const RunRecord& run, Metric metric) {
  return metric == Metric::efficiency ? run.metrics.efficiency_prey_per_duty_h
                                      : static_cast<double>(run.metrics.retrieved_prey);
}

std::vector<core::Setup> setups_of(const StudyData& data, core::RunSource source) {
  std::set<core::Setup> setups;
  for (const RunRecord& run : data.runs) {
    if (run.source == source)
      setups.insert(run.setup);
  }
  return {setups.begin(), setups.end()};
}

namespace {
// Sim blocks pair the strategies on one instance and one simulator seed; real runs have no seed.
std::string block_key(const RunRecord& run) {
  std::string key = run.setup.key() + "|" + run.instance_id + "|";
  if (run.source == core::RunSource::sim && run.seed)
    key += std::to_string(*run.seed);
  return key;
}
}  // namespace

Blocks build_blocks(const StudyData& data, core::RunSource source, Metric metric,
                    const std::vector<core::Setup>& scope) {
  Blocks blocks;
  const std::set<core::Setup> in_scope(scope.begin(), scope.end());
  std::map<std::string, std::map<core::StrategyId, double>> cells;
  std::set<core::StrategyId> strategies;
  for (const RunRecord& run : data.runs) {  // sorted by id: the first run of a duplicate wins
    if (run.source != source || !in_scope.contains(run.setup))
      continue;
    strategies.insert(run.strategy);
    auto [it, added] = cells[block_key(run)].try_emplace(run.strategy, metric_value(run, metric));
    if (!added)
      ++blocks.duplicates_dropped;
  }
  blocks.strategies.assign(strategies.begin(), strategies.end());
  for (const auto& [key, row] : cells) {
    if (row.size() != blocks.strategies.size()) {
      ++blocks.incomplete_dropped;
      continue;
    }
    std::vector<double> values;
    for (const core::StrategyId& s : blocks.strategies)
      values.push_back(row.at(s));
    if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); })) {
      ++blocks.incomplete_dropped;  // e.g. efficiency undefined with zero duty time
      continue;
    }
    blocks.keys.push_back(key);
    blocks.values.push_back(std::move(values));
  }
  return blocks;
}

ScopeTests test_scope(const Blocks& blocks, Metric metric, const std::string& scope,
                      core::RunSource source, const AnalysisOptions& options,
                      const std::function<void()>& after_each_test) {
  ScopeTests tests;
  stats::BlockMatrix matrix(static_cast<Eigen::Index>(blocks.values.size()),
                            static_cast<Eigen::Index>(blocks.strategies.size()));
  for (std::size_t r = 0; r < blocks.values.size(); ++r) {
    for (std::size_t c = 0; c < blocks.strategies.size(); ++c)
      matrix(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = blocks.values[r][c];
  }
  const stats::FriedmanResult f = stats::friedman_test(matrix);
  const bool defined = f.status == stats::Status::ok;
  const int k = static_cast<int>(blocks.strategies.size());
  tests.friedman =
      FriedmanRow{metric,
                  scope,
                  source,
                  defined ? f.statistic : std::nan(""),
                  static_cast<int>(f.df),
                  defined ? f.p_value : std::nan(""),
                  f.n_blocks,
                  f.n_blocks >= 1 && k >= 2
                      ? stats::friedman_floor_p(f.n_blocks, k, stats::FriedmanMethod::exact)
                      : 1.0,
                  blocks.incomplete_dropped};
  if (after_each_test)
    after_each_test();
  const bool rejected =
      std::isfinite(tests.friedman.p_value) && tests.friedman.p_value <= options.alpha;
  const std::size_t uk = blocks.strategies.size();
  std::vector<double> raw;
  for (std::size_t i = 0; i < uk; ++i) {
    for (std::size_t j = i + 1; j < uk; ++j) {
      std::vector<double> d;
      d.reserve(blocks.values.size());
      for (const auto& row : blocks.values)
        d.push_back(row[i] - row[j]);
      const double sum = std::accumulate(d.begin(), d.end(), 0.0);
      PairwiseRow row;
      row.metric = metric;
      row.scope = scope;
      row.source = source;
      row.a = blocks.strategies[i];
      row.b = blocks.strategies[j];
      if (sum < 0.0) {  // test in the direction the data point to, as the thesis did
        std::swap(row.a, row.b);
        for (double& v : d)
          v = -v;
      }
      const stats::PermutationOptions permutation = pairwise_test_options(
          options, static_cast<int>(d.size()),
          derive_seed(options.seed, to_string(source) + "|" + metric_name(metric) + "|" + scope +
                                        "|" + row.a + "|" + row.b));
      const stats::PermutationResult t = stats::sign_flip_test(
          Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size())), 0.0,
          permutation);
      const bool ok = t.status == stats::Status::ok;
      row.statistic = std::accumulate(d.begin(), d.end(), 0.0);
      row.n_pairs = static_cast<int>(d.size());
      row.mean_difference = d.empty() ? 0.0 : row.statistic / static_cast<double>(d.size());
      row.p_value = ok ? t.p_value : 1.0;
      row.method = t.method == "monte-carlo" ? "monte-carlo" : "exact";
      row.resamples = row.method == "exact" ? 0 : options.resamples;
      row.floor_p_raw = ok ? t.floor_p : 1.0;
      row.friedman_rejected = rejected;
      row.rank_biserial = stats::rank_biserial_paired(
          Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size())));
      raw.push_back(row.p_value);
      tests.pairwise.push_back(std::move(row));
      if (after_each_test)
        after_each_test();
    }
  }
  const std::vector<double> adjusted = stats::adjust_p_values(raw, stats::AdjustMethod::holm);
  const double m = static_cast<double>(raw.size());
  for (std::size_t i = 0; i < tests.pairwise.size(); ++i) {
    PairwiseRow& row = tests.pairwise[i];
    row.p_adjusted = adjusted[i];
    row.floor_p = std::min(1.0, m * row.floor_p_raw);
    row.significant = rejected && row.p_adjusted <= options.alpha && row.n_pairs > 0;
  }
  return tests;
}

stats::PermutationOptions pairwise_test_options(const AnalysisOptions& options, int pairs,
                                                std::uint64_t seed) {
  stats::PermutationOptions permutation;
  permutation.alternative = stats::Alternative::greater;
  // Exact up to exact_max_pairs pairs, Monte Carlo beyond (the caller's speed budget).
  permutation.method = pairs <= options.exact_max_pairs ? stats::PermutationMethod::automatic
                                                        : stats::PermutationMethod::monte_carlo;
  permutation.max_exact_pairs = options.exact_max_pairs;
  permutation.resamples = static_cast<std::uint64_t>(options.resamples);
  permutation.seed = seed;
  return permutation;
}

std::string to_string(Decision decision) {
  switch (decision) {
    case Decision::a_greater:
      return "a > b";
    case Decision::a_less:
      return "a < b";
    case Decision::not_significant:
      return "n.s.";
  }
  return "n.s.";
}

Decision decision_for(const PairwiseRow& row, const core::StrategyId& first,
                      const core::StrategyId& /*second*/) {
  if (!row.significant)
    return Decision::not_significant;
  return row.a == first ? Decision::a_greater : Decision::a_less;
}

BoxStats box_stats(const std::vector<double>& values) {
  BoxStats box;
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v))
      finite.push_back(v);
  }
  box.n = static_cast<int>(finite.size());
  if (finite.empty())
    return box;
  std::sort(finite.begin(), finite.end());
  box.q1 = stats::quantile_sorted(finite, 0.25);
  box.median = stats::quantile_sorted(finite, 0.5);
  box.q3 = stats::quantile_sorted(finite, 0.75);
  const double reach = 1.5 * (box.q3 - box.q1);
  box.whisker_low = box.q1;
  box.whisker_high = box.q3;
  for (double v : finite) {
    if (v < box.q1 - reach || v > box.q3 + reach) {
      box.outliers.push_back(v);
      continue;
    }
    box.whisker_low = std::min(box.whisker_low, v);
    box.whisker_high = std::max(box.whisker_high, v);
  }
  return box;
}

namespace {
// The scopes analyze() tests for a source: pooled over the setups ("all"), then each setup.
std::vector<std::pair<std::string, std::vector<core::Setup>>> analysis_scope_list(
    const std::vector<core::Setup>& setups) {
  std::vector<std::pair<std::string, std::vector<core::Setup>>> scopes{{"all", setups}};
  for (const core::Setup& setup : setups)
    scopes.push_back({setup.key(), {setup}});
  return scopes;
}

// Tests of a scope of k strategies (as build_blocks collects them): Friedman and the k(k-1)/2
// pairs, or one step when there is nothing to test.
int scope_steps(const StudyData& data, core::RunSource source,
                const std::vector<core::Setup>& members) {
  const std::set<core::Setup> in_scope(members.begin(), members.end());
  std::set<core::StrategyId> strategies;
  for (const RunRecord& run : data.runs) {
    if (run.source == source && in_scope.contains(run.setup))
      strategies.insert(run.strategy);
  }
  const int k = static_cast<int>(strategies.size());
  return k >= 2 ? 1 + k * (k - 1) / 2 : 1;
}
}  // namespace

int analysis_steps(const StudyData& data, core::RunSource source) {
  const std::vector<core::Setup> setups = setups_of(data, source);
  if (setups.empty())
    return 0;  // analyze() has nothing to test
  int steps = 0;
  for (const auto& [scope, members] : analysis_scope_list(setups))
    steps += scope_steps(data, source, members);
  return static_cast<int>(std::size(kMetrics)) * steps;
}

AnalysisResult analyze(const StudyData& data, core::RunSource source,
                       const AnalysisOptions& options) {
  AnalysisResult result;
  const std::vector<core::Setup> setups = setups_of(data, source);
  if (setups.empty())
    return result;
  const int steps_total = analysis_steps(data, source);
  int steps_done = 0;
  // After each test: the progress count, and a Cancel is honoured before the next test.
  const std::function<void()> step = [&] {
    if (options.progress)
      options.progress(++steps_done, steps_total);
    throw_if_cancelled(options);
  };
  for (Metric metric : kMetrics) {
    for (const auto& [scope, members] : analysis_scope_list(setups)) {
      throw_if_cancelled(options);
      const Blocks blocks = build_blocks(data, source, metric, members);
      if (blocks.strategies.size() >= 2) {
        ScopeTests tests = test_scope(blocks, metric, scope, source, options, step);
        result.friedman.push_back(tests.friedman);
        for (PairwiseRow& row : tests.pairwise)
          result.pairwise.push_back(std::move(row));
      } else {
        step();
      }
    }
  }
  std::map<std::pair<core::Setup, core::StrategyId>, CellSample> cells;
  for (const RunRecord& run : data.runs) {
    if (run.source != source)
      continue;
    CellSample& cell = cells[{run.setup, run.strategy}];
    cell.source = source;
    cell.setup = run.setup;
    cell.strategy = run.strategy;
    cell.efficiency.push_back(run.metrics.efficiency_prey_per_duty_h);
    cell.captured_prey.push_back(run.metrics.retrieved_prey);
    cell.rest_equivalents_s.insert(cell.rest_equivalents_s.end(), run.rest_equivalents_s.begin(),
                                   run.rest_equivalents_s.end());
    ++cell.runs;
  }
  for (auto& [key, cell] : cells)
    result.cells.push_back(std::move(cell));
  std::map<std::pair<core::Setup, core::StrategyId>, CaptureRow> capture;
  for (const RunRecord& run : data.runs) {
    if (run.source != source)
      continue;
    CaptureRow& row = capture[{run.setup, run.strategy}];
    row.source = source;
    row.setup = run.setup;
    row.strategy = run.strategy;
    row.captured += run.metrics.retrieved_prey;
    row.appeared += run.metrics.appeared_prey;
    ++row.runs;
  }
  std::map<core::Setup, double> best;
  for (auto& [key, row] : capture) {
    row.percent = row.appeared > 0 ? 100.0 * row.captured / row.appeared : std::nan("");
    if (std::isfinite(row.percent))
      best[row.setup] = std::max(best[row.setup], row.percent);
  }
  for (auto& [key, row] : capture) {
    row.best = std::isfinite(row.percent) && row.percent == best[row.setup];
    result.capture_percent.push_back(row);
  }
  return result;
}

}  // namespace preylab::analysis
