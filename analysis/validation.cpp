#include "analysis/validation.hpp"

#include "analysis/fixed_design.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <numeric>
#include <set>
#include <thread>

#include "core/table.hpp"
#include "stats/adjust.hpp"
#include "stats/agreement.hpp"
#include "stats/effect_size.hpp"
#include "stats/exchange.hpp"
#include "stats/floors.hpp"
#include "stats/friedman.hpp"
#include "stats/permutation.hpp"
#include "stats/rng.hpp"

namespace preylab::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of(const std::vector<double>& v) {
  return v.empty() ? kNaN
                   : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

Eigen::Map<const Eigen::VectorXd> as_sample(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

std::string plain_number(double v, int digits = 3) {
  return core::finite_text(v, digits);
}

// Runs task(i) for i in [0, count) on `threads` workers. Tasks write only their own results, so
// the outcome does not depend on the thread count; `progress` is called under a lock.
// Once `cancel` is set the remaining tasks are skipped and Cancelled is thrown after the join.
template <class Task>
void parallel_for(int count, int threads, const ProgressCallback& progress, Task task,
                  const std::atomic<bool>* cancel = nullptr) {
  std::atomic<int> next{0};
  std::mutex lock;
  int done = 0;
  auto work = [&] {
    for (int i = next++; i < count; i = next++) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed))
        break;
      task(i);
      if (progress) {
        const std::lock_guard guard(lock);
        progress(++done, count);
      }
    }
  };
  const int workers = std::max(1, std::min(threads, count));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w)
    pool.emplace_back(work);
  work();
  for (auto& t : pool)
    t.join();
  if (cancel != nullptr && cancel->load())
    throw Cancelled();
}

std::vector<int> power_grid(int max_n) {
  std::vector<int> grid;
  for (int n = 2; n <= std::min(max_n, 16); ++n)
    grid.push_back(n);
  for (int n = 20; n <= max_n; n += n < 40 ? 4 : 8)
    grid.push_back(n);
  return grid;
}

const PairwiseRow* find_pair(const std::vector<PairwiseRow>& rows, Metric metric,
                             const std::string& scope, const core::StrategyId& x,
                             const core::StrategyId& y) {
  for (const PairwiseRow& row : rows) {
    if (row.metric == metric && row.scope == scope &&
        ((row.a == x && row.b == y) || (row.a == y && row.b == x))) {
      return &row;
    }
  }
  return nullptr;
}

DecisionAgreement agreement_of(Decision sim, Decision real) {
  const bool sim_sig = sim != Decision::not_significant;
  const bool real_sig = real != Decision::not_significant;
  if (sim_sig && real_sig)
    return sim == real ? DecisionAgreement::same : DecisionAgreement::opposite;
  if (sim_sig)
    return DecisionAgreement::sim_only;
  return real_sig ? DecisionAgreement::real_only : DecisionAgreement::neither;
}

// "alliance retrieves more than labella" for a decision about (a, b).
std::string decision_words(Decision d, const std::string& a, const std::string& b) {
  switch (d) {
    case Decision::a_greater:
      return a + " above " + b;
    case Decision::a_less:
      return a + " below " + b;
    case Decision::not_significant:
      return "no difference between " + a + " and " + b;
  }
  return "";
}

std::string decision_reason(const DecisionRow& row, double alpha, int power_max_n) {
  const std::string what = metric_name(row.metric) + ", " + row.a + " vs " + row.b;
  switch (row.agreement) {
    case DecisionAgreement::same:
      return what + ": sim and the lab runs both find " +
             decision_words(row.sim_decision, row.a, row.b);
    case DecisionAgreement::opposite:
      return what + ": opposite significant decisions (sim finds " +
             decision_words(row.sim_decision, row.a, row.b) + ", the lab runs " +
             decision_words(row.real_decision, row.a, row.b) + ")";
    case DecisionAgreement::real_only:
      return what + ": the lab runs find " + decision_words(row.real_decision, row.a, row.b) +
             " where sim finds no significant difference";
    case DecisionAgreement::neither:
      return what + ": neither source finds a difference";
    case DecisionAgreement::sim_only:
      break;
  }
  std::string reason = what + ": sim finds " + decision_words(row.sim_decision, row.a, row.b);
  if (!row.real_can_reach_alpha) {
    reason += "; the lab design (N = " + std::to_string(row.real_n) +
              ") cannot reach alpha = " + plain_number(alpha) + " (smallest Holm-adjusted p " +
              plain_number(row.floor_p) +
              (row.n_for_alpha ? "; needs N >= " + std::to_string(*row.n_for_alpha) : "") + ")";
  } else {
    reason += ", the lab runs show no significant difference at N = " + std::to_string(row.real_n);
    if (row.power_at_real_n) {
      reason += " (sim-predicted power at this N: " + plain_number(*row.power_at_real_n, 2) + ")";
    }
  }
  if (row.n_needed) {
    reason += "; about " + std::to_string(*row.n_needed) +
              " lab runs per cell would reproduce it with 80 % power";
  } else {
    reason += "; no N up to " + std::to_string(power_max_n) + " reaches 80 % power";
  }
  return reason;
}

// Stream of pseudo-experiment r of one power job: the random blocks depend only on (seed, r).
constexpr std::uint64_t kPowerStream = 1;
}  // namespace

std::string to_string(DecisionAgreement agreement) {
  switch (agreement) {
    case DecisionAgreement::same:
      return "same decision";
    case DecisionAgreement::opposite:
      return "opposite decisions";
    case DecisionAgreement::sim_only:
      return "sim only";
    case DecisionAgreement::real_only:
      return "real only";
    case DecisionAgreement::neither:
      return "neither";
  }
  return "neither";
}

std::vector<ValidationScope> validation_scopes(const std::vector<core::Setup>& real) {
  std::vector<ValidationScope> scopes;
  scopes.reserve(real.size() + 1);
  for (const core::Setup& s : real)
    scopes.push_back({s.key(), {s}});
  if (real.size() > 1)
    scopes.push_back({"all", real});
  return scopes;
}

std::vector<double> power_of_decisions(const Blocks& sim,
                                       const std::vector<Decision>& sim_decisions, int n,
                                       const ValidationOptions& options, std::uint64_t seed) {
  const std::size_t k = sim.strategies.size();
  const std::size_t pairs = sim_decisions.size();
  std::vector<double> hits(pairs, 0.0);
  if (sim.values.empty() || n < 1 || k < 2)
    return hits;
  const double alpha = options.analysis.alpha;
  AnalysisOptions pipeline = options.analysis;
  pipeline.resamples = options.power_resamples;
  // Workspaces: nothing is allocated inside the replicate loop once they have grown.
  const auto un = static_cast<std::size_t>(n);
  std::vector<double> values(un * k);
  std::vector<double> d(un);
  std::vector<double> raw(pairs), adjusted(pairs);
  std::vector<std::size_t> order(pairs);
  std::vector<int> direction(pairs);  // +1: tested a > b; -1: tested b > a
  stats::FriedmanWorkspace friedman;
  stats::SignFlipWorkspace sign_flip;
  stats::Xoshiro256 rng(seed, kPowerStream);
  for (int r = 0; r < options.power_replicates; ++r) {
    for (std::size_t i = 0; i < un; ++i) {
      const auto& block = sim.values[rng.below(sim.values.size())];
      std::copy(block.begin(), block.end(), values.begin() + static_cast<std::ptrdiff_t>(i * k));
    }
    const std::uint64_t replicate_seed = rng.next();
    const stats::FriedmanStatistic f =
        stats::friedman_statistic(values, static_cast<int>(k), friedman);
    if (!(std::isfinite(f.p_value) && f.p_value <= alpha)) {
      // The pipeline stops at Friedman: every pair is n.s.
      for (std::size_t p = 0; p < pairs; ++p)
        hits[p] += sim_decisions[p] == Decision::not_significant ? 1.0 : 0.0;
      continue;
    }
    std::size_t p = 0;
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j, ++p) {
        double sum = 0.0;
        for (std::size_t b = 0; b < un; ++b) {
          d[b] = values[b * k + i] - values[b * k + j];
          sum += d[b];
        }
        direction[p] = sum < 0.0 ? -1 : 1;  // test in the direction the data point to
        if (sum < 0.0) {
          for (double& v : d)
            v = -v;
        }
        const stats::PermutationOptions test =
            pairwise_test_options(pipeline, n, replicate_seed + p);
        // Only whether p <= alpha decides (a raw p above alpha is n.s. after Holm and does not
        // move the adjusted p of the smaller ones), so Monte Carlo may stop once p > alpha.
        raw[p] = stats::sign_flip_p_value(d, test, sign_flip, alpha);
        if (std::isnan(raw[p]))
          raw[p] = 1.0;  // as the reported pipeline: an undefined test is not significant
      }
    }
    stats::holm_adjust(raw, adjusted, order);
    for (p = 0; p < pairs; ++p) {
      const Decision decision = adjusted[p] <= alpha
                                    ? (direction[p] > 0 ? Decision::a_greater : Decision::a_less)
                                    : Decision::not_significant;
      hits[p] += decision == sim_decisions[p] ? 1.0 : 0.0;
    }
  }
  for (double& h : hits)
    h /= options.power_replicates;
  return hits;
}

namespace {
// Each item below is prepared (cheap, in order), then runs as independent tasks that write only
// their own slots (each drawing from its own derived seed), then is finished in order: validate()
// runs the tasks of every item in one pool, so both cores stay busy, and any thread count gives
// the same rows.
struct DecisionWork {
  struct Job {
    Metric metric;
    const ValidationScope* scope;
    Blocks sim_blocks;
    std::vector<DecisionRow> rows;
  };
  std::vector<Job> jobs;
  const ValidationOptions* settings = nullptr;
  [[nodiscard]] int tasks() const { return static_cast<int>(jobs.size()); }
  void run(int index);
  std::vector<DecisionRow> finish();
};

DecisionWork prepare_decisions(const StudyData& data, const ValidationResult& analyses,
                               const std::vector<ValidationScope>& scopes,
                               const ValidationOptions& options) {
  const double alpha = options.analysis.alpha;
  DecisionWork work;
  work.settings = &options;
  auto& jobs = work.jobs;
  using Job = DecisionWork::Job;
  for (Metric metric : kMetrics) {
    for (const ValidationScope& scope : scopes) {
      Blocks sim_blocks = build_blocks(data, core::RunSource::sim, metric, scope.setups);
      const Blocks real_blocks = build_blocks(data, core::RunSource::real, metric, scope.setups);
      if (sim_blocks.strategies.size() < 2 || real_blocks.strategies.size() < 2)
        continue;
      const std::vector<PairwiseRow>& sim_rows =
          scope.name == "all" ? analyses.sim_matched_pairwise : analyses.sim.pairwise;
      Job job{metric, &scope, std::move(sim_blocks), {}};
      const auto& strategies = job.sim_blocks.strategies;
      const int comparisons = static_cast<int>(strategies.size() * (strategies.size() - 1) / 2);
      const int min_pairs =
          stats::min_pairs_for_alpha(alpha, comparisons, stats::Alternative::greater);
      for (std::size_t i = 0; i < strategies.size(); ++i) {
        for (std::size_t j = i + 1; j < strategies.size(); ++j) {
          const core::StrategyId& x = strategies[i];
          const core::StrategyId& y = strategies[j];
          const PairwiseRow* sim_row = find_pair(sim_rows, metric, scope.name, x, y);
          const PairwiseRow* real_row = find_pair(analyses.real.pairwise, metric, scope.name, x, y);
          DecisionRow row;
          row.setup = scope.name;
          row.metric = metric;
          row.a = x;
          row.b = y;
          row.sim_decision = sim_row ? decision_for(*sim_row, x, y) : Decision::not_significant;
          row.real_decision = real_row ? decision_for(*real_row, x, y) : Decision::not_significant;
          row.agreement = agreement_of(row.sim_decision, row.real_decision);
          row.sim_p_adjusted = sim_row ? sim_row->p_adjusted : kNaN;
          row.real_p_adjusted = real_row ? real_row->p_adjusted : kNaN;
          row.sim_n = sim_row ? sim_row->n_pairs : 0;
          row.real_n = real_row ? real_row->n_pairs : 0;
          row.floor_p = real_row ? real_row->floor_p : 1.0;
          row.real_can_reach_alpha = row.floor_p <= alpha;
          if (min_pairs > 0)
            row.n_for_alpha = min_pairs;
          job.rows.push_back(std::move(row));
        }
      }
      jobs.push_back(std::move(job));
    }
  }
  return work;
}

// The power search of one (metric, scope): its own seed, so the order of the jobs is free.
void DecisionWork::run(int index) {
  const ValidationOptions& options = *settings;
  Job& job = jobs[static_cast<std::size_t>(index)];
  std::vector<Decision> sim_decisions;
  for (const DecisionRow& row : job.rows)
    sim_decisions.push_back(row.sim_decision);
  const bool any_significant =
      std::any_of(sim_decisions.begin(), sim_decisions.end(),
                  [](Decision d) { return d != Decision::not_significant; });
  if (!any_significant || job.sim_blocks.values.empty())
    return;
  const std::uint64_t seed = derive_seed(
      options.analysis.seed, "power|" + metric_name(job.metric) + "|" + job.scope->name);
  const int real_n = job.rows.front().real_n;
  std::vector<int> grid = power_grid(options.power_max_n);
  if (real_n >= 2 && std::find(grid.begin(), grid.end(), real_n) == grid.end()) {
    grid.push_back(real_n);
    std::sort(grid.begin(), grid.end());
  }
  std::vector<bool> settled(job.rows.size(), false);
  for (std::size_t g = 0; g < grid.size(); ++g) {
    if (options.analysis.cancel != nullptr && options.analysis.cancel->load())
      return;  // parallel_for throws Cancelled after the join
    const int n = grid[g];
    const std::vector<double> power = power_of_decisions(job.sim_blocks, sim_decisions, n, options,
                                                         seed + static_cast<std::uint64_t>(n));
    bool all_settled = true;
    for (std::size_t p = 0; p < job.rows.size(); ++p) {
      if (sim_decisions[p] == Decision::not_significant)
        continue;
      if (n == real_n)
        job.rows[p].power_at_real_n = power[p];
      if (!settled[p] && power[p] >= options.power_target) {
        job.rows[p].n_needed = n;
        settled[p] = true;
      }
      all_settled = all_settled && settled[p];
    }
    if (all_settled) {
      // Every N needed is known; only the power at the real N is left (each N has its own seed,
      // so skipping the N between changes nothing).
      const auto at_real = std::find(grid.begin(), grid.end(), real_n);
      if (n >= real_n || at_real == grid.end())
        break;
      g = static_cast<std::size_t>(at_real - grid.begin()) - 1;
    }
  }
}

std::vector<DecisionRow> DecisionWork::finish() {
  std::vector<DecisionRow> rows;
  for (Job& job : jobs) {
    for (DecisionRow& row : job.rows) {
      row.reason = decision_reason(row, settings->analysis.alpha, settings->power_max_n);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}
}  // namespace

std::vector<DecisionRow> decision_rows(const StudyData& data, const ValidationResult& analyses,
                                       const std::vector<ValidationScope>& scopes,
                                       const ValidationOptions& options) {
  DecisionWork work = prepare_decisions(data, analyses, scopes, options);
  parallel_for(work.tasks(), worker_threads(options.analysis.threads), options.progress,
               [&](int index) { work.run(index); });
  return work.finish();
}

std::vector<DiscrepancyRow> discrepancy_rows(const StudyData& data,
                                             const std::vector<core::Setup>& real_setups,
                                             const ValidationOptions& options,
                                             const SimRealChecks& checks, int* unmatched_total) {
  const double alpha = options.analysis.alpha;
  struct Slot {
    const core::Setup* setup;
    const core::StrategyId* strategy;
    Metric metric;
    std::optional<DiscrepancyRow> row;
    int unmatched = 0;
  };
  std::vector<Slot> slots;
  for (const core::Setup& setup : real_setups) {
    for (const core::StrategyId& strategy : data.strategies) {
      for (Metric metric : kMetrics)
        slots.push_back({&setup, &strategy, metric, std::nullopt, 0});
    }
  }
  // One task per row: each test draws from its own derived seed, so any thread count gives these.
  parallel_for(
      static_cast<int>(slots.size()), worker_threads(options.analysis.threads), {},
      [&](int index) {
        Slot& slot = slots[static_cast<std::size_t>(index)];
        const core::Setup& setup = *slot.setup;
        const core::StrategyId& strategy = *slot.strategy;
        const Metric metric = slot.metric;
        std::map<std::string, std::vector<double>> sim_by_instance;
        for (const RunRecord& run : data.runs) {
          if (run.source == core::RunSource::sim && run.setup == setup &&
              run.strategy == strategy) {
            const double v = metric_value(run, metric);
            if (std::isfinite(v))
              sim_by_instance[run.instance_id].push_back(v);
          }
        }
        DiscrepancyRow row;
        row.setup = setup.key();
        row.strategy = strategy;
        row.metric = metric;
        int unmatched = 0;
        for (const RunRecord& run : data.runs) {
          if (run.source != core::RunSource::real || run.setup != setup || run.strategy != strategy)
            continue;
          const auto it = sim_by_instance.find(run.instance_id);
          const double v = metric_value(run, metric);
          if (it == sim_by_instance.end() || !std::isfinite(v)) {
            ++unmatched;
            continue;
          }
          row.differences.push_back(v - mean_of(it->second));
        }
        if (metric == Metric::efficiency)
          slot.unmatched = unmatched;
        row.n = static_cast<int>(row.differences.size());
        if (row.n == 0)
          return;
        row.mean_difference = mean_of(row.differences);
        // The exact (or Monte Carlo) sign-flip test of stats/, kept as relabellings linear in the
        // shift: the interval, the TOST and the smallest margin all come from one set of draws.
        stats::ExchangeOptions exchange;
        exchange.seed =
            derive_seed(options.analysis.seed,
                        "discrepancy|" + row.setup + "|" + strategy + "|" + metric_name(metric));
        const stats::ExchangeLevelTest test =
            stats::ExchangeLevelTest::paired(row.differences, exchange);
        if (test.status() == stats::Status::ok) {
          const auto [low, high] = test.confidence_interval(1.0 - alpha);
          if (std::isfinite(low))
            row.ci_low = low;
          if (std::isfinite(high))
            row.ci_high = high;
          const double margin = test.smallest_equivalence_margin(alpha);
          if (std::isfinite(margin))
            row.smallest_margin = margin;
          // The margin of the verdict family's level row (absolute, from --margin or the
          // default).
          for (const LevelCheck& level : checks.levels) {
            if (level.scope == row.setup && level.metric == metric && level.strategy &&
                *level.strategy == strategy) {
              row.requested_margin = level.margin;
              row.equivalent_at_margin = test.tost_p(level.margin) <= alpha;
            }
          }
        }
        if (!row.ci_low || !row.ci_high) {
          row.note = "95 % interval unbounded at N = " + std::to_string(row.n) +
                     " (an exact two-sided sign-flip test needs N >= 6 to reach 0.05)";
        }
        if (!row.smallest_margin) {
          row.note += std::string(row.note.empty() ? "" : "; ") +
                      "no equivalence margin is supportable at this N";
        }
        if (unmatched > 0) {
          row.note += std::string(row.note.empty() ? "" : "; ") + std::to_string(unmatched) +
                      " real runs without a sim run on their instance left out";
        }
        slot.row = std::move(row);
      },
      options.analysis.cancel);
  std::vector<DiscrepancyRow> rows;
  for (Slot& slot : slots) {
    if (unmatched_total)
      *unmatched_total += slot.unmatched;
    if (slot.row)
      rows.push_back(std::move(*slot.row));
  }
  return rows;
}

namespace {
// The effect rows of one (metric, scope); each pair draws from its own derived seed.
void effect_rows_of(const StudyData& data, Metric metric, const ValidationScope& scope,
                    const ValidationOptions& options, std::vector<EffectRow>& rows) {
  stats::RankWorkspace workspace;
  {
    const Blocks sim_blocks = build_blocks(data, core::RunSource::sim, metric, scope.setups);
    const Blocks real_blocks = build_blocks(data, core::RunSource::real, metric, scope.setups);
    if (sim_blocks.values.empty() || real_blocks.values.empty())
      return;
    for (std::size_t i = 0; i < sim_blocks.strategies.size(); ++i) {
      for (std::size_t j = i + 1; j < sim_blocks.strategies.size(); ++j) {
        const auto ri = std::find(real_blocks.strategies.begin(), real_blocks.strategies.end(),
                                  sim_blocks.strategies[i]);
        const auto rj = std::find(real_blocks.strategies.begin(), real_blocks.strategies.end(),
                                  sim_blocks.strategies[j]);
        if (ri == real_blocks.strategies.end() || rj == real_blocks.strategies.end())
          continue;
        const auto real_i = static_cast<std::size_t>(ri - real_blocks.strategies.begin());
        const auto real_j = static_cast<std::size_t>(rj - real_blocks.strategies.begin());
        EffectRow row;
        row.setup = scope.name;
        row.metric = metric;
        row.a = sim_blocks.strategies[i];
        row.b = sim_blocks.strategies[j];
        std::vector<double> sim_d, sim_a, sim_b, real_d, real_a, real_b;
        for (const auto& v : sim_blocks.values) {
          sim_d.push_back(v[i] - v[j]);
          sim_a.push_back(v[i]);
          sim_b.push_back(v[j]);
        }
        for (const auto& v : real_blocks.values) {
          real_d.push_back(v[real_i] - v[real_j]);
          real_a.push_back(v[real_i]);
          real_b.push_back(v[real_j]);
        }
        row.sim_n = static_cast<int>(sim_d.size());
        row.real_n = static_cast<int>(real_d.size());
        row.sim_rank_biserial = stats::rank_biserial_paired(sim_d, workspace);
        row.real_rank_biserial = stats::rank_biserial_paired(real_d, workspace);
        const stats::DominanceResult sim_dom =
            stats::cliffs_delta(as_sample(sim_a), as_sample(sim_b));
        const stats::DominanceResult real_dom =
            stats::cliffs_delta(as_sample(real_a), as_sample(real_b));
        row.sim_cliffs_delta = sim_dom.cliffs_delta;
        row.real_cliffs_delta = real_dom.cliffs_delta;
        row.sim_a12 = sim_dom.a12;
        row.real_a12 = real_dom.a12;
        stats::Xoshiro256 random(derive_seed(
            options.analysis.seed,
            "effect|" + scope.name + "|" + metric_name(metric) + "|" + row.a + "|" + row.b));
        // sim's own interval: bootstrap over its blocks at its N (a resample is counted
        // per tie group of |d|, not sorted: the same r as rank_biserial_paired).
        std::vector<double> magnitudes(sim_d.size());
        for (std::size_t k = 0; k < sim_d.size(); ++k)
          magnitudes[k] = std::abs(sim_d[k]);
        const stats::RankBiserialResampler resampler(magnitudes);
        std::vector<std::uint32_t> positive(resampler.groups()), negative(resampler.groups());
        std::vector<double> draws;
        for (int r = 0; r < options.bootstrap; ++r) {
          std::fill(positive.begin(), positive.end(), 0U);
          std::fill(negative.begin(), negative.end(), 0U);
          for (std::size_t k = 0; k < sim_d.size(); ++k) {
            const std::size_t at = random.below(sim_d.size());
            const int group = resampler.group_of(at);
            if (group >= 0)
              ++(sim_d[at] > 0.0 ? positive : negative)[static_cast<std::size_t>(group)];
          }
          const double effect = resampler(positive, negative);
          if (!std::isnan(effect))
            draws.push_back(effect);
        }
        std::sort(draws.begin(), draws.end());
        row.sim_ci_low = stats::quantile_sorted(draws, 0.025);
        row.sim_ci_high = stats::quantile_sorted(draws, 0.975);
        // What a real experiment of real_n blocks would show if sim were right, with sim's
        // uncertainty about the sign and size of the effect (never a point interval).
        std::tie(row.predicted_low, row.predicted_high) =
            predicted_rank_biserial_interval(sim_d, row.real_n, options.bootstrap, random.next());
        auto sign = [](double v) { return (v > 0) - (v < 0); };
        row.direction_agrees = sign(row.sim_rank_biserial) == sign(row.real_rank_biserial);
        row.compatible = row.real_rank_biserial >= row.predicted_low - 1e-12 &&
                         row.real_rank_biserial <= row.predicted_high + 1e-12;
        rows.push_back(std::move(row));
      }
    }
  }
}

// One job per (metric, scope), metric-major: the order of the rows.
std::vector<std::pair<Metric, const ValidationScope*>> effect_jobs(
    const std::vector<ValidationScope>& scopes) {
  std::vector<std::pair<Metric, const ValidationScope*>> jobs;
  for (Metric metric : kMetrics) {
    for (const ValidationScope& scope : scopes)
      jobs.emplace_back(metric, &scope);
  }
  return jobs;
}

template <class T>
std::vector<T> concatenated(std::vector<std::vector<T>>& parts) {
  std::vector<T> all;
  for (auto& part : parts) {
    for (T& item : part)
      all.push_back(std::move(item));
  }
  return all;
}
}  // namespace

std::vector<EffectRow> effect_rows(const StudyData& data,
                                   const std::vector<ValidationScope>& scopes,
                                   const ValidationOptions& options) {
  const auto jobs = effect_jobs(scopes);
  std::vector<std::vector<EffectRow>> per_job(jobs.size());
  parallel_for(static_cast<int>(jobs.size()), worker_threads(options.analysis.threads), {},
               [&](int index) {
                 const auto i = static_cast<std::size_t>(index);
                 effect_rows_of(data, jobs[i].first, *jobs[i].second, options, per_job[i]);
               });
  return concatenated(per_job);
}

std::vector<RankRow> rank_rows(const StudyData& data, const std::vector<core::Setup>& real_setups,
                               const ValidationOptions& options) {
  std::vector<RankRow> rows;
  for (Metric metric : kMetrics) {
    RankRow row;
    row.metric = metric;
    for (const core::Setup& setup : real_setups) {
      for (const core::StrategyId& strategy : data.strategies) {
        std::vector<double> sim_values, real_values;
        for (const RunRecord& run : data.runs) {
          if (run.setup != setup || run.strategy != strategy)
            continue;
          const double v = metric_value(run, metric);
          if (!std::isfinite(v))
            continue;
          (run.source == core::RunSource::sim ? sim_values : real_values).push_back(v);
        }
        if (sim_values.empty() || real_values.empty())
          continue;
        row.cell_labels.push_back(setup.key() + "/" + strategy);
        row.sim_means.push_back(mean_of(sim_values));
        row.real_means.push_back(mean_of(real_values));
      }
    }
    row.cells = static_cast<int>(row.cell_labels.size());
    if (row.cells < 2)
      continue;
    stats::KendallOptions kendall;
    kendall.max_exact_items = 8;  // 8! = 40320 orderings; Monte Carlo beyond
    kendall.resamples = static_cast<std::uint64_t>(options.rank_resamples);
    kendall.seed = derive_seed(options.analysis.seed, "rank|" + metric_name(metric));
    kendall.alternative = stats::Alternative::greater;
    const stats::KendallResult greater =
        stats::kendall_tau_b(as_sample(row.sim_means), as_sample(row.real_means), kendall);
    kendall.alternative = stats::Alternative::two_sided;
    const stats::KendallResult two_sided =
        stats::kendall_tau_b(as_sample(row.sim_means), as_sample(row.real_means), kendall);
    row.tau_b = greater.tau_b;
    row.p_greater = greater.p_value;
    row.p_two_sided = two_sided.p_value;
    row.exact = greater.method == "exact-permutation";
    row.pearson = stats::pearson_correlation(row.sim_means, row.real_means);
    if (row.cells <= 3) {
      row.note = "with " + core::count_of(static_cast<std::size_t>(row.cells), "cell") +
                 " even a perfect match is not significant";
    } else {
      row.note = "few real runs per cell attenuate the correlation";
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void histogram_rows(const StudyData& data, const std::vector<core::Setup>& real_setups,
                    const ValidationOptions& options, ValidationResult& result) {
  std::vector<std::vector<double>> all_samples;
  for (const RunRecord& run : data.runs) {
    if (std::find(real_setups.begin(), real_setups.end(), run.setup) != real_setups.end())
      all_samples.push_back(run.rest_equivalents_s);
  }
  const HistogramAxis axis = shared_axis(all_samples, options.histogram);
  struct Cell {
    core::Setup setup;
    core::StrategyId strategy;
    std::vector<const std::vector<double>*> sim_runs, real_runs;
    HistogramDistanceRow row;
  };
  std::vector<Cell> cells;
  for (const core::Setup& setup : real_setups) {
    for (const core::StrategyId& strategy : data.strategies) {
      Cell cell{setup, strategy, {}, {}, {}};
      for (const RunRecord& run : data.runs) {
        if (run.setup != setup || run.strategy != strategy || run.rest_equivalents_s.empty())
          continue;
        (run.source == core::RunSource::sim ? cell.sim_runs : cell.real_runs)
            .push_back(&run.rest_equivalents_s);
      }
      if (!cell.sim_runs.empty() && !cell.real_runs.empty())
        cells.push_back(std::move(cell));
    }
  }
  auto flatten = [](const std::vector<const std::vector<double>*>& runs) {
    std::vector<double> out;
    for (const auto* r : runs)
      out.insert(out.end(), r->begin(), r->end());
    return out;
  };
  // Each cell's permutations draw from the cell's own seed: any thread count gives these rows.
  parallel_for(
      static_cast<int>(cells.size()), worker_threads(options.analysis.threads), {},
      [&](int index) {
        Cell& cell = cells[static_cast<std::size_t>(index)];
        HistogramDistanceRow& row = cell.row;
        const std::vector<double> sim_values = flatten(cell.sim_runs);
        const std::vector<double> real_values = flatten(cell.real_runs);
        row.setup = cell.setup.key();
        row.strategy = cell.strategy;
        row.sim_runs = static_cast<int>(cell.sim_runs.size());
        row.real_runs = static_cast<int>(cell.real_runs.size());
        row.sim_robots = static_cast<int>(sim_values.size());
        row.real_robots = static_cast<int>(real_values.size());
        row.wasserstein1_s =
            stats::wasserstein1_distance(as_sample(sim_values), as_sample(real_values));
        row.ks = stats::ks_distance(as_sample(sim_values), as_sample(real_values));
        row.permutations = options.histogram_permutations;
        row.effective_n = std::min(row.sim_runs, row.real_runs);
        // Runs 0 .. S-1 are the sim runs, S .. the real ones; a permutation deals the first R
        // positions of the shuffled order to y ("real") and the rest to x, as the observed split.
        std::vector<std::span<const double>> runs;
        for (const auto* run : cell.sim_runs)
          runs.emplace_back(*run);
        for (const auto* run : cell.real_runs)
          runs.emplace_back(*run);
        stats::SplitDistances distances(runs);
        std::vector<std::size_t> pooled(runs.size());
        std::iota(pooled.begin(), pooled.end(), std::size_t{0});
        std::vector<std::uint8_t> in_y(runs.size());
        stats::Xoshiro256 random(
            derive_seed(options.analysis.seed, "histogram|" + row.setup + "|" + row.strategy));
        int w_count = 0, ks_count = 0;
        for (int r = 0; r < options.histogram_permutations; ++r) {
          // Permute whole experiments: a run's robots move together.
          for (std::size_t i = pooled.size() - 1; i > 0; --i)
            std::swap(pooled[i], pooled[random.below(i + 1)]);
          for (std::size_t i = 0; i < pooled.size(); ++i)
            in_y[pooled[i]] = i < cell.real_runs.size() ? 1 : 0;
          const stats::SplitDistances::Distances d = distances(in_y);
          if (std::isnan(d.wasserstein1))
            continue;
          w_count += d.wasserstein1 >= row.wasserstein1_s - 1e-9 ? 1 : 0;
          ks_count += d.ks >= row.ks - 1e-12 ? 1 : 0;
        }
        row.p_wasserstein = (1.0 + w_count) / (1.0 + options.histogram_permutations);
        row.p_ks = (1.0 + ks_count) / (1.0 + options.histogram_permutations);
      },
      options.analysis.cancel);
  for (const core::Setup& setup : real_setups) {
    std::vector<std::size_t> members;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].setup == setup)
        members.push_back(c);
    }
    std::vector<double> p;
    p.reserve(members.size());
    for (std::size_t c : members)
      p.push_back(cells[c].row.p_wasserstein);
    const std::vector<double> adjusted = stats::adjust_p_values(p, stats::AdjustMethod::holm);
    for (std::size_t m = 0; m < members.size(); ++m) {
      Cell& cell = cells[members[m]];
      cell.row.p_wasserstein_adjusted = adjusted[m];
      const std::vector<double> sim_values = flatten(cell.sim_runs);
      const std::vector<double> real_values = flatten(cell.real_runs);
      for (auto [source, values, runs] :
           {std::tuple{core::RunSource::sim, &sim_values, cell.sim_runs.size()},
            std::tuple{core::RunSource::real, &real_values, cell.real_runs.size()}}) {
        Histogram h = bin_values(*values, axis);
        h.source = source;
        h.setup = cell.setup;
        h.strategy = cell.strategy;
        h.runs = static_cast<int>(runs);
        result.histograms.push_back(std::move(h));
      }
      result.histogram_distances.push_back(cell.row);
    }
  }
}

namespace {
// What the verdict does not rest on but a researcher should see next to it.
std::vector<std::string> scope_notes(const ValidationResult& result, const std::string& scope,
                                     double alpha) {
  std::vector<std::string> notes;
  for (const DecisionRow& row : result.decisions) {
    if (row.setup == scope && (row.agreement == DecisionAgreement::sim_only ||
                               row.agreement == DecisionAgreement::real_only)) {
      notes.push_back(row.reason);
    }
  }
  for (const EffectRow& e : result.effects) {
    if (e.setup == scope && !e.compatible && std::isfinite(e.real_rank_biserial)) {
      notes.push_back(metric_name(e.metric) + ", " + e.a + " vs " + e.b +
                      ": the lab effect r = " + plain_number(e.real_rank_biserial) +
                      " lies outside the 95 % range sim predicts for " + std::to_string(e.real_n) +
                      " blocks [" + plain_number(e.predicted_low) + ", " +
                      plain_number(e.predicted_high) + "]");
    }
  }
  for (const HistogramDistanceRow& h : result.histogram_distances) {
    if (h.setup == scope && h.p_wasserstein_adjusted <= alpha) {
      // A note, not a verdict: the thesis asks for *qualitatively* the same histograms.
      notes.push_back("specialization histograms of " + h.strategy +
                      " differ in distribution between sim and the lab runs (W1 = " +
                      plain_number(h.wasserstein1_s) +
                      " s, Holm-adjusted p = " + plain_number(h.p_wasserstein_adjusted) +
                      "); compare their shape side by side");
    }
  }
  return notes;
}
}  // namespace

namespace {
// The fixed design's "need ≈ n": the largest of the lab runs per cell its members not yet
// decided need (MemberEvidence::runs_to_decide: to show a level or effect inside its margin, or
// beyond it when the estimate is outside).
std::optional<int> fixed_runs_needed(const std::vector<MemberEvidence>& members,
                                     const std::string& scope) {
  std::optional<int> runs;
  for (const MemberEvidence& m : members) {
    if (m.scope == scope && m.runs_to_decide)
      runs = std::max(runs.value_or(0), *m.runs_to_decide);
  }
  return runs;
}

// Sim's Friedman and pairwise tests on the pooled "all" scope, sim pooled over the same setups
// as the pooled real runs.
void add_sim_matched_tests(const StudyData& data, const std::vector<ValidationScope>& scopes,
                           const ValidationOptions& options, ValidationResult& result) {
  for (Metric metric : kMetrics) {
    for (const ValidationScope& scope : scopes) {
      if (scope.name != "all")
        continue;
      const Blocks sim_blocks = build_blocks(data, core::RunSource::sim, metric, scope.setups);
      if (sim_blocks.strategies.size() < 2)
        continue;
      const ScopeTests tests =
          test_scope(sim_blocks, metric, scope.name, core::RunSource::sim, options.analysis);
      result.sim_matched_friedman.push_back(tests.friedman);
      for (const PairwiseRow& row : tests.pairwise)
        result.sim_matched_pairwise.push_back(row);
    }
  }
}

// The power search, the check family and the effect rows are independent tasks (each draws
// from its own derived seed and writes only its own slot): one pool runs them all, the largest
// (pooled scope, power search) first so that no core idles at the end; any thread count gives
// the same results, and the progress bar counts every task.
void run_decisions_checks_effects(const StudyData& data, const std::vector<ValidationScope>& scopes,
                                  const ValidationOptions& options, ValidationResult& result) {
  SimRealCheckOptions family;
  family.alpha = options.analysis.alpha;
  family.seed = options.analysis.seed;
  family.resamples = static_cast<std::uint64_t>(options.family_resamples);
  family.margins = options.margins;
  DecisionWork decisions = prepare_decisions(data, result, scopes, options);
  std::vector<std::pair<const ValidationScope*, Metric>> check_jobs;
  for (const ValidationScope& scope : scopes) {
    for (Metric metric : kMetrics)
      check_jobs.emplace_back(&scope, metric);
  }
  std::vector<SimRealCheckPart> check_parts(check_jobs.size());
  const auto effect_job_list = effect_jobs(scopes);
  std::vector<std::vector<EffectRow>> effect_parts(effect_job_list.size());
  struct Task {
    std::size_t weight;  // rough cost: setups in the scope, times 4 for a power search
    std::function<void()> run;
  };
  std::vector<Task> tasks;
  tasks.reserve(static_cast<std::size_t>(decisions.tasks()) + check_jobs.size() +
                effect_job_list.size());
  for (int j = 0; j < decisions.tasks(); ++j) {
    tasks.push_back({4 * decisions.jobs[static_cast<std::size_t>(j)].scope->setups.size(),
                     [&decisions, j] { decisions.run(j); }});
  }
  for (std::size_t j = 0; j < check_jobs.size(); ++j) {
    tasks.push_back({check_jobs[j].first->setups.size(), [&, j] {
                       check_parts[j] =
                           check_part(data, *check_jobs[j].first, check_jobs[j].second, family);
                     }});
  }
  for (std::size_t j = 0; j < effect_job_list.size(); ++j) {
    tasks.push_back({effect_job_list[j].second->setups.size(), [&, j] {
                       effect_rows_of(data, effect_job_list[j].first, *effect_job_list[j].second,
                                      options, effect_parts[j]);
                     }});
  }
  std::stable_sort(tasks.begin(), tasks.end(),
                   [](const Task& x, const Task& y) { return x.weight > y.weight; });
  parallel_for(
      static_cast<int>(tasks.size()), worker_threads(options.analysis.threads), options.progress,
      [&](int index) { tasks[static_cast<std::size_t>(index)].run(); }, options.analysis.cancel);
  result.decisions = decisions.finish();
  result.checks = combine_check_parts(std::move(check_parts), family);
  result.effects = concatenated(effect_parts);
}

// The verdict of each scope, then the overall one (names: the scopes), from the anytime design's
// confidence sequences over the study's looks (result.anytime).
std::vector<VerdictOutcome> anytime_outcomes(const StudyData& data,
                                             const ValidationOptions& options,
                                             ValidationResult& result,
                                             std::vector<std::string>& names) {
  AnytimeOptions anytime = options.anytime;
  anytime.alpha = options.analysis.alpha;
  anytime.seed = options.analysis.seed;
  anytime.threads = options.analysis.threads;
  if (anytime.margins.empty())
    anytime.margins = options.margins;
  if (anytime.effect_margins.empty())
    anytime.effect_margins = options.effect_margins;
  result.anytime = validate_anytime(data, options.ledger, anytime);
  names = result.anytime->scopes;
  return result.anytime->outcomes;
}

// The same from the fixed design's exact fixed-N members (result.fixed_members).
std::vector<VerdictOutcome> fixed_outcomes(const StudyData& data,
                                           const std::vector<ValidationScope>& scopes,
                                           const ValidationOptions& options,
                                           ValidationResult& result,
                                           std::vector<std::string>& names) {
  FixedMemberOptions fixed;
  fixed.alpha = options.analysis.alpha;
  fixed.margins = options.margins;
  fixed.effect_margins = options.effect_margins;
  fixed.seed = options.analysis.seed;
  fixed.resamples = static_cast<std::uint64_t>(options.family_resamples);
  result.fixed_members = fixed_design_members(data, scopes, fixed);
  std::vector<VerdictOutcome> outcomes;
  for (const ValidationScope& scope : scopes) {
    ScopeEvidence evidence;
    evidence.scope = scope.name;
    evidence.interval_name = "CI";
    for (const MemberEvidence& m : result.fixed_members) {
      if (m.scope == scope.name)
        evidence.members.push_back(m);
    }
    evidence.runs_needed = fixed_runs_needed(result.fixed_members, scope.name);
    outcomes.push_back(decide_verdict(evidence));
    names.push_back(scope.name);
  }
  outcomes.push_back(overall_verdict(outcomes, names));
  return outcomes;
}

// result.verdicts: each scope's with its notes, then the overall one with the anytime notes.
void add_verdicts(const std::vector<VerdictOutcome>& outcomes,
                  const std::vector<std::string>& names, double alpha, ValidationResult& result) {
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const bool overall = i + 1 == outcomes.size();
    const std::string name = overall ? "overall" : names[i];
    result.verdicts.push_back(
        {name, outcomes[i].verdict, outcomes[i].headline, outcomes[i].runs_needed,
         outcomes[i].reasons,
         overall ? std::vector<std::string>{} : scope_notes(result, name, alpha)});
  }
  if (result.anytime && !result.verdicts.empty()) {
    for (const std::string& note : result.anytime->notes)
      result.verdicts.back().notes.push_back(note);
  }
}

}  // namespace

ValidationResult validate(const StudyData& data, const ValidationOptions& options) {
  ValidationResult result;
  result.real_setups = setups_of(data, core::RunSource::real);
  for (const RunRecord& run : data.runs) {
    if (run.source == core::RunSource::real) {
      ++result.real_runs;
      result.emulated_runs += run.emulated ? 1 : 0;
    }
  }
  result.sim = analyze(data, core::RunSource::sim, options.analysis);
  result.real = analyze(data, core::RunSource::real, options.analysis);
  throw_if_cancelled(options.analysis);
  if (result.real_setups.empty()) {
    const VerdictOutcome overall = overall_verdict({}, {});
    result.verdicts.push_back(
        {"overall", overall.verdict, overall.headline, std::nullopt, overall.reasons, {}});
    return result;
  }
  const std::vector<ValidationScope> scopes = validation_scopes(result.real_setups);
  add_sim_matched_tests(data, scopes, options, result);
  run_decisions_checks_effects(data, scopes, options, result);
  result.discrepancy = discrepancy_rows(data, result.real_setups, options, result.checks,
                                        &result.unmatched_real_runs);
  result.ranks = rank_rows(data, result.real_setups, options);
  histogram_rows(data, result.real_setups, options, result);
  throw_if_cancelled(options.analysis);

  // The verdicts come only from the members' claims (verdict.hpp), measured by the design asked.
  result.design = options.design;
  std::vector<std::string> names;
  const std::vector<VerdictOutcome> outcomes =
      options.design == ValidationDesign::anytime
          ? anytime_outcomes(data, options, result, names)
          : fixed_outcomes(data, scopes, options, result, names);
  add_verdicts(outcomes, names, options.analysis.alpha, result);
  return result;
}

}  // namespace preylab::analysis
