#include "analysis/validation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "analysis/kernels.hpp"
#include "analysis/text.hpp"

namespace preylab::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kPowerExactMax = 12;  // exact sign flips inside the power search up to 2^12 patterns

double mean_of(const std::vector<double>& v) {
  return v.empty() ? kNaN
                   : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

std::vector<double> shifted(const std::vector<double>& d, double by) {
  std::vector<double> out(d);
  for (double& v : out)
    v += by;
  return out;
}

double one_tailed(const std::vector<double>& d, kernels::Tail tail, int exact_max, int resamples,
                  std::uint64_t seed) {
  kernels::Random random(seed);  // the same stream at every shift: monotone in the shift under MC
  return kernels::sign_flip_test(d, tail, exact_max, resamples, random).p_value;
}

double two_sided(const std::vector<double>& d, int exact_max, int resamples, std::uint64_t seed) {
  return std::min(1.0,
                  2.0 * std::min(one_tailed(d, kernels::Tail::greater, exact_max, resamples, seed),
                                 one_tailed(d, kernels::Tail::less, exact_max, resamples, seed)));
}

// Bisection of a monotone predicate on [good, bad]: returns the boundary within 1e-9 relative.
template <class Pred>
double bisect(double good, double bad, Pred is_good) {
  for (int i = 0; i < 200 && std::abs(bad - good) > 1e-10 * std::max(1.0, std::abs(good)); ++i) {
    const double mid = 0.5 * (good + bad);
    (is_good(mid) ? good : bad) = mid;
  }
  return 0.5 * (good + bad);
}

std::string plain_number(double v, int digits = 3) {
  if (!std::isfinite(v))
    return "NA";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string inconclusive_text(std::optional<int> need) {
  return need ? "inconclusive at this N (need ≈ " + std::to_string(*need) + ")"
              : "inconclusive at this N";
}

// Pseudo-real experiments: N blocks drawn with replacement from the sim blocks, run through the
// real pipeline (Friedman, then one-tailed tests with Holm). Returns per pair the fraction of
// experiments that reproduce the sim decision.
std::vector<double> power_at(const Blocks& sim, const std::vector<std::string>& sim_decisions,
                             int n, const ValidationOptions& options, std::uint64_t seed) {
  const std::size_t pairs = sim_decisions.size();
  std::vector<double> hits(pairs, 0.0);
  kernels::Random random(seed);
  AnalysisOptions pipeline = options.analysis;
  pipeline.exact_max_pairs = kPowerExactMax;
  pipeline.fast_kernels = true;
  pipeline.resamples = options.power_resamples;
  Blocks pseudo;
  pseudo.strategies = sim.strategies;
  for (int r = 0; r < options.power_replicates; ++r) {
    pseudo.values.clear();
    for (int i = 0; i < n; ++i)
      pseudo.values.push_back(sim.values[random.index(sim.values.size())]);
    pipeline.seed = random.bits();
    const ScopeTests tests =
        test_scope(pseudo, Metric::efficiency, "pseudo", core::RunSource::real, pipeline);
    std::size_t p = 0;
    for (std::size_t i = 0; i < sim.strategies.size(); ++i) {
      for (std::size_t j = i + 1; j < sim.strategies.size(); ++j, ++p) {
        if (decision_for(tests.pairwise[p], sim.strategies[i], sim.strategies[j]) ==
            sim_decisions[p]) {
          hits[p] += 1.0;
        }
      }
    }
  }
  for (double& h : hits)
    h /= options.power_replicates;
  return hits;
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

}  // namespace

int n_for_alpha(int comparisons, double alpha) {
  int n = 1;
  while (std::min(1.0, comparisons * std::ldexp(1.0, -n)) > alpha && n < 64)
    ++n;
  return n;
}

ShiftInterval sign_flip_interval(const std::vector<double>& d, double alpha, int exact_max,
                                 int resamples, std::uint64_t seed) {
  ShiftInterval interval;
  if (d.empty())
    return interval;
  const auto [lo_it, hi_it] = std::minmax_element(d.begin(), d.end());
  const double span = (*hi_it - *lo_it) + std::abs(*hi_it) + std::abs(*lo_it) + 1.0;
  const double centre = mean_of(d);
  // Shifts μ kept in the interval: the two-sided test of d − μ does not reject.
  auto kept = [&](double mu) {
    return two_sided(shifted(d, -mu), exact_max, resamples, seed) > alpha;
  };
  const double far_low = *lo_it - span;
  const double far_high = *hi_it + span;
  if (!kept(far_low))
    interval.low = bisect(centre, far_low, kept);
  if (!kept(far_high))
    interval.high = bisect(centre, far_high, kept);
  return interval;
}

double tost_p(const std::vector<double>& d, double margin, int exact_max, int resamples,
              std::uint64_t seed) {
  return std::max(
      one_tailed(shifted(d, margin), kernels::Tail::greater, exact_max, resamples, seed),
      one_tailed(shifted(d, -margin), kernels::Tail::less, exact_max, resamples, seed));
}

std::optional<double> smallest_equivalence_margin(const std::vector<double>& d, double alpha,
                                                  int exact_max, int resamples,
                                                  std::uint64_t seed) {
  if (d.empty())
    return std::nullopt;
  double largest = 0.0;
  for (double v : d)
    largest = std::max(largest, std::abs(v));
  const double wide = 2.0 * largest + 1.0;  // every d + Δ > 0 and every d − Δ < 0
  auto passes = [&](double margin) {
    return tost_p(d, margin, exact_max, resamples, seed) <= alpha;
  };
  if (!passes(wide))
    return std::nullopt;
  if (passes(0.0))
    return 0.0;
  return bisect(wide, 0.0, passes);
}

ValidationResult validate(const StudyData& data, const ValidationOptions& options) {
  ValidationResult result;
  const double alpha = options.analysis.alpha;
  result.real_setups = setups_of(data, core::RunSource::real);
  result.sim = analyze(data, core::RunSource::sim, options.analysis);
  result.real = analyze(data, core::RunSource::real, options.analysis);
  if (result.real_setups.empty()) {
    result.verdicts.push_back(
        {"overall",
         Verdict::inconclusive,
         "inconclusive",
         {"the study holds no valid real runs: nothing to validate against"}});
    return result;
  }
  // Scopes: each real setup, and the real setups pooled ("all") when there are several.
  std::vector<std::pair<std::string, std::vector<core::Setup>>> scopes;
  for (const core::Setup& s : result.real_setups)
    scopes.push_back({s.key(), {s}});
  if (result.real_setups.size() > 1)
    scopes.push_back({"all", result.real_setups});

  std::map<std::string, ScopeVerdict> scope_verdicts;
  for (const auto& [scope, members] : scopes)
    scope_verdicts[scope].scope = scope;

  // Items 1, 2, 7: decisions, floors and power.
  for (Metric metric : kMetrics) {
    for (const auto& [scope, members] : scopes) {
      const Blocks sim_blocks = build_blocks(data, core::RunSource::sim, metric, members);
      const Blocks real_blocks = build_blocks(data, core::RunSource::real, metric, members);
      if (sim_blocks.strategies.size() < 2 || real_blocks.strategies.size() < 2)
        continue;
      std::vector<PairwiseRow> sim_rows = result.sim.pairwise;
      if (scope == "all") {  // sim pooled over the same setups as the pooled real runs
        const ScopeTests tests =
            test_scope(sim_blocks, metric, scope, core::RunSource::sim, options.analysis);
        result.sim_matched_friedman.push_back(tests.friedman);
        for (const PairwiseRow& row : tests.pairwise)
          result.sim_matched_pairwise.push_back(row);
        sim_rows = tests.pairwise;
      }
      std::vector<std::string> sim_decisions;
      std::vector<DecisionRow> rows;
      for (std::size_t i = 0; i < sim_blocks.strategies.size(); ++i) {
        for (std::size_t j = i + 1; j < sim_blocks.strategies.size(); ++j) {
          const core::StrategyId& x = sim_blocks.strategies[i];
          const core::StrategyId& y = sim_blocks.strategies[j];
          const PairwiseRow* sim_row = find_pair(sim_rows, metric, scope, x, y);
          const PairwiseRow* real_row = find_pair(result.real.pairwise, metric, scope, x, y);
          DecisionRow row;
          row.setup = scope;
          row.metric = metric;
          row.a = x;
          row.b = y;
          row.sim_decision = sim_row ? decision_for(*sim_row, x, y) : "n.s.";
          row.real_decision = real_row ? decision_for(*real_row, x, y) : "n.s.";
          row.sim_p_adjusted = sim_row ? sim_row->p_adjusted : kNaN;
          row.real_p_adjusted = real_row ? real_row->p_adjusted : kNaN;
          row.sim_n = sim_row ? sim_row->n_pairs : 0;
          row.real_n = real_row ? real_row->n_pairs : 0;
          row.floor_p = real_row ? real_row->floor_p : 1.0;
          const int comparisons = static_cast<int>(sim_blocks.strategies.size() *
                                                   (sim_blocks.strategies.size() - 1) / 2);
          row.real_can_reach_alpha = row.floor_p <= alpha;
          row.n_for_alpha = n_for_alpha(comparisons, alpha);
          sim_decisions.push_back(row.sim_decision);
          rows.push_back(std::move(row));
        }
      }
      // Power of the real pipeline to confirm each significant sim decision.
      const bool any_significant = std::any_of(sim_decisions.begin(), sim_decisions.end(),
                                               [](const std::string& d) { return d != "n.s."; });
      if (any_significant && !sim_blocks.values.empty()) {
        const std::uint64_t seed = kernels::derive_seed(
            options.analysis.seed, "power|" + metric_name(metric) + "|" + scope);
        const int real_n = rows.front().real_n;
        std::vector<int> grid = power_grid(options.power_max_n);
        if (real_n >= 2 && std::find(grid.begin(), grid.end(), real_n) == grid.end()) {
          grid.push_back(real_n);
          std::sort(grid.begin(), grid.end());
        }
        std::vector<bool> settled(rows.size(), false);
        for (int n : grid) {
          const std::vector<double> power =
              power_at(sim_blocks, sim_decisions, n, options, seed + static_cast<std::uint64_t>(n));
          bool all_settled = true;
          for (std::size_t p = 0; p < rows.size(); ++p) {
            if (sim_decisions[p] == "n.s.")
              continue;
            if (n == real_n)
              rows[p].power_at_real_n = power[p];
            if (!settled[p] && power[p] >= options.power_target) {
              rows[p].n_needed = n;
              settled[p] = true;
            }
            all_settled = all_settled && settled[p];
          }
          if (all_settled && n >= real_n)
            break;
        }
      }
      for (DecisionRow& row : rows) {
        const std::string what =
            metric_name(metric) + ", " + row.a + " vs " + row.b + " (" + scope + ")";
        const bool sim_sig = row.sim_decision != "n.s.";
        const bool real_sig = row.real_decision != "n.s.";
        if (sim_sig && real_sig && row.sim_decision == row.real_decision) {
          row.verdict = Verdict::not_invalidated;
          row.reason = what + ": sim and real both find " + row.sim_decision;
        } else if (sim_sig && real_sig) {
          row.verdict = Verdict::contradicted;
          row.reason = what + ": opposite significant decisions (sim " + row.sim_decision +
                       ", real " + row.real_decision + ")";
        } else if (real_sig) {
          row.verdict = Verdict::contradicted;
          row.reason =
              what + ": real runs find " + row.real_decision + " where sim finds no difference";
        } else if (sim_sig) {
          row.verdict = Verdict::inconclusive;
          std::optional<int> need = row.n_needed;
          if (!row.real_can_reach_alpha) {
            need = std::max(need.value_or(0), row.n_for_alpha);
            row.reason = what + ": sim finds " + row.sim_decision +
                         "; the real design (N = " + std::to_string(row.real_n) +
                         ") cannot reach alpha = " + plain_number(alpha) +
                         " (smallest Holm-adjusted p " + plain_number(row.floor_p) +
                         "; needs N >= " + std::to_string(row.n_for_alpha) + ")";
          } else {
            row.reason = what + ": sim finds " + row.sim_decision +
                         ", real runs show n.s. at N = " + std::to_string(row.real_n);
            if (row.power_at_real_n) {
              row.reason +=
                  " (sim-predicted power at this N: " + plain_number(*row.power_at_real_n, 2) + ")";
            }
          }
          if (row.n_needed) {
            row.reason += "; about " + std::to_string(*row.n_needed) +
                          " real runs would confirm it with 80 % power";
          } else {
            row.reason +=
                "; no N up to " + std::to_string(options.power_max_n) + " reaches 80 % power";
          }
          row.verdict_text = inconclusive_text(need);
        } else {
          row.verdict = Verdict::not_invalidated;
          row.reason = what + ": neither source finds a difference";
        }
        if (row.verdict_text.empty())
          row.verdict_text = to_string(row.verdict);
        ScopeVerdict& v = scope_verdicts[scope];
        if (row.verdict != Verdict::not_invalidated)
          v.reasons.push_back(row.reason);
        v.verdict = worst(v.verdict, row.verdict);
        result.decisions.push_back(std::move(row));
      }
    }
  }

  // Item 3: matched-instance discrepancy per setup, strategy and metric.
  for (const core::Setup& setup : result.real_setups) {
    for (const core::StrategyId& strategy : data.strategies) {
      for (Metric metric : kMetrics) {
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
          result.unmatched_real_runs += unmatched;
        row.n = static_cast<int>(row.differences.size());
        if (row.n == 0)
          continue;
        row.mean_difference = mean_of(row.differences);
        const std::uint64_t seed =
            kernels::derive_seed(options.analysis.seed, "discrepancy|" + row.setup + "|" +
                                                            strategy + "|" + metric_name(metric));
        const ShiftInterval ci =
            sign_flip_interval(row.differences, alpha, options.analysis.exact_max_pairs,
                               options.analysis.resamples, seed);
        row.ci_low = ci.low;
        row.ci_high = ci.high;
        row.smallest_margin =
            smallest_equivalence_margin(row.differences, alpha, options.analysis.exact_max_pairs,
                                        options.analysis.resamples, seed);
        if (const auto m = options.margins.find(metric); m != options.margins.end()) {
          row.requested_margin = m->second;
          row.equivalent_at_margin =
              tost_p(row.differences, m->second, options.analysis.exact_max_pairs,
                     options.analysis.resamples, seed) <= alpha;
        }
        if (!ci.low || !ci.high) {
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
        result.discrepancy.push_back(std::move(row));
      }
    }
  }

  // Item 4: effect sizes per pair in sim and real, with the interval sim predicts at the real N.
  for (Metric metric : kMetrics) {
    for (const auto& [scope, members] : scopes) {
      const Blocks sim_blocks = build_blocks(data, core::RunSource::sim, metric, members);
      const Blocks real_blocks = build_blocks(data, core::RunSource::real, metric, members);
      if (sim_blocks.values.empty() || real_blocks.values.empty())
        continue;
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
          row.setup = scope;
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
          row.sim_rank_biserial = kernels::rank_biserial(sim_d);
          row.real_rank_biserial = kernels::rank_biserial(real_d);
          row.sim_cliffs_delta = kernels::cliffs_delta(sim_a, sim_b);
          row.real_cliffs_delta = kernels::cliffs_delta(real_a, real_b);
          row.sim_a12 = (row.sim_cliffs_delta + 1.0) / 2.0;
          row.real_a12 = (row.real_cliffs_delta + 1.0) / 2.0;
          kernels::Random random(kernels::derive_seed(
              options.analysis.seed,
              "effect|" + scope + "|" + metric_name(metric) + "|" + row.a + "|" + row.b));
          auto bootstrap = [&](std::size_t size) {
            std::vector<double> draws;
            std::vector<double> sample(size);
            for (int r = 0; r < options.bootstrap; ++r) {
              for (double& v : sample)
                v = sim_d[random.index(sim_d.size())];
              draws.push_back(kernels::rank_biserial(sample));
            }
            return std::pair{kernels::quantile(draws, 0.025), kernels::quantile(draws, 0.975)};
          };
          std::tie(row.sim_ci_low, row.sim_ci_high) = bootstrap(sim_d.size());
          std::tie(row.predicted_low, row.predicted_high) = bootstrap(real_d.size());
          auto sign = [](double v) { return (v > 0) - (v < 0); };
          row.direction_agrees = sign(row.sim_rank_biserial) == sign(row.real_rank_biserial);
          row.compatible = row.real_rank_biserial >= row.predicted_low - 1e-12 &&
                           row.real_rank_biserial <= row.predicted_high + 1e-12;
          if (!row.compatible) {
            scope_verdicts[scope].reasons.push_back(
                "note: " + metric_name(metric) + ", " + row.a + " vs " + row.b +
                ": the real effect r = " + plain_number(row.real_rank_biserial) +
                " lies outside the interval sim predicts at N = " + std::to_string(row.real_n) +
                " [" + plain_number(row.predicted_low) + ", " + plain_number(row.predicted_high) +
                "]");
          }
          result.effects.push_back(std::move(row));
        }
      }
    }
  }

  // Item 5: rank agreement over strategy × setup cells.
  for (Metric metric : kMetrics) {
    RankRow row;
    row.metric = metric;
    for (const core::Setup& setup : result.real_setups) {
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
    kernels::Random random(
        kernels::derive_seed(options.analysis.seed, "rank|" + metric_name(metric)));
    const kernels::RankAgreement agreement =
        kernels::rank_agreement(row.sim_means, row.real_means, options.analysis.resamples, random);
    row.tau_b = agreement.tau_b;
    row.p_greater = agreement.p_greater;
    row.p_two_sided = agreement.p_two_sided;
    row.exact = agreement.exact;
    row.pearson = agreement.pearson;
    if (row.cells <= 3) {
      row.note =
          "with " + std::to_string(row.cells) + " cells even a perfect match is not significant";
    } else {
      row.note = "few real runs per cell attenuate the correlation";
    }
    result.ranks.push_back(std::move(row));
  }

  // Item 6: histograms on one shared axis and distances permuting whole experiments.
  std::vector<std::vector<double>> all_samples;
  for (const RunRecord& run : data.runs) {
    if (std::find(result.real_setups.begin(), result.real_setups.end(), run.setup) !=
        result.real_setups.end()) {
      all_samples.push_back(run.rest_equivalents_s);
    }
  }
  const HistogramAxis axis = shared_axis(all_samples, options.histogram);
  for (const core::Setup& setup : result.real_setups) {
    std::vector<std::size_t> first_row_of_setup{result.histogram_distances.size()};
    for (const core::StrategyId& strategy : data.strategies) {
      std::vector<const std::vector<double>*> sim_runs, real_runs;
      for (const RunRecord& run : data.runs) {
        if (run.setup != setup || run.strategy != strategy || run.rest_equivalents_s.empty())
          continue;
        (run.source == core::RunSource::sim ? sim_runs : real_runs)
            .push_back(&run.rest_equivalents_s);
      }
      if (sim_runs.empty() || real_runs.empty())
        continue;
      auto flatten = [](const std::vector<const std::vector<double>*>& runs) {
        std::vector<double> out;
        for (const auto* r : runs)
          out.insert(out.end(), r->begin(), r->end());
        return out;
      };
      const std::vector<double> sim_values = flatten(sim_runs);
      const std::vector<double> real_values = flatten(real_runs);
      for (auto [source, values, runs] :
           {std::tuple{core::RunSource::sim, &sim_values, sim_runs.size()},
            std::tuple{core::RunSource::real, &real_values, real_runs.size()}}) {
        Histogram h = bin_values(*values, axis);
        h.source = source;
        h.setup = setup;
        h.strategy = strategy;
        h.runs = static_cast<int>(runs);
        result.histograms.push_back(std::move(h));
      }
      HistogramDistanceRow row;
      row.setup = setup.key();
      row.strategy = strategy;
      row.sim_runs = static_cast<int>(sim_runs.size());
      row.real_runs = static_cast<int>(real_runs.size());
      row.sim_robots = static_cast<int>(sim_values.size());
      row.real_robots = static_cast<int>(real_values.size());
      row.wasserstein1_s = kernels::wasserstein1(sim_values, real_values);
      row.ks = kernels::ks_distance(sim_values, real_values);
      row.permutations = options.histogram_permutations;
      row.effective_n = std::min(row.sim_runs, row.real_runs);
      std::vector<const std::vector<double>*> pooled = sim_runs;
      pooled.insert(pooled.end(), real_runs.begin(), real_runs.end());
      kernels::Random random(
          kernels::derive_seed(options.analysis.seed, "histogram|" + row.setup + "|" + strategy));
      int w_count = 0, ks_count = 0;
      std::vector<double> x, y;
      for (int r = 0; r < options.histogram_permutations; ++r) {
        // Permute whole experiments: a run's robots move together between sim and real.
        for (std::size_t i = pooled.size() - 1; i > 0; --i)
          std::swap(pooled[i], pooled[random.index(i + 1)]);
        x.clear();
        y.clear();
        for (std::size_t i = 0; i < pooled.size(); ++i) {
          auto& target = i < real_runs.size() ? y : x;
          target.insert(target.end(), pooled[i]->begin(), pooled[i]->end());
        }
        if (x.empty() || y.empty())
          continue;
        w_count += kernels::wasserstein1(x, y) >= row.wasserstein1_s - 1e-9 ? 1 : 0;
        ks_count += kernels::ks_distance(x, y) >= row.ks - 1e-12 ? 1 : 0;
      }
      row.p_wasserstein = (1.0 + w_count) / (1.0 + options.histogram_permutations);
      row.p_ks = (1.0 + ks_count) / (1.0 + options.histogram_permutations);
      result.histogram_distances.push_back(std::move(row));
    }
    std::vector<double> p;
    for (std::size_t i = first_row_of_setup.front(); i < result.histogram_distances.size(); ++i) {
      p.push_back(result.histogram_distances[i].p_wasserstein);
    }
    const std::vector<double> adjusted = kernels::holm(p);
    for (std::size_t i = 0; i < adjusted.size(); ++i) {
      HistogramDistanceRow& row = result.histogram_distances[first_row_of_setup.front() + i];
      row.p_wasserstein_adjusted = adjusted[i];
      if (row.p_wasserstein_adjusted <= alpha) {
        // A note, not a verdict: the thesis asks for *qualitatively* the same histograms, and
        // with 40 sim runs against 5 real ones the permutation test also detects shifts that
        // leave the shape (foragers/loafers or bunched) unchanged. The figures settle the shape.
        scope_verdicts[row.setup].reasons.push_back(
            "note: specialization histograms of " + row.strategy +
            " differ in distribution between sim and real (W1 = " +
            plain_number(row.wasserstein1_s) + " s, Holm-adjusted p = " +
            plain_number(row.p_wasserstein_adjusted) + "); compare their shape side by side");
      }
    }
  }

  // Verdicts per scope and overall.
  ScopeVerdict overall{"overall", Verdict::not_invalidated, "", {}};
  std::optional<int> overall_need;
  for (const auto& [scope, members] : scopes) {
    ScopeVerdict v = scope_verdicts[scope];
    std::optional<int> need;
    for (const DecisionRow& row : result.decisions) {
      if (row.setup != scope || row.verdict != Verdict::inconclusive)
        continue;
      int n = std::max(row.n_needed.value_or(0), row.real_can_reach_alpha ? 0 : row.n_for_alpha);
      if (!row.n_needed)
        n = 0;  // not reachable in the search: no number to promise
      if (n > 0)
        need = std::max(need.value_or(0), n);
    }
    v.verdict_text =
        v.verdict == Verdict::inconclusive ? inconclusive_text(need) : to_string(v.verdict);
    if (v.reasons.empty())
      v.reasons.push_back(
          "sim and real take the same decision on every pair (or neither finds a difference)");
    if (v.verdict == Verdict::inconclusive && need)
      overall_need = std::max(overall_need.value_or(0), *need);
    overall.verdict = worst(overall.verdict, v.verdict);
    overall.reasons.push_back(scope + ": " + v.verdict_text);
    result.verdicts.push_back(std::move(v));
  }
  overall.verdict_text = overall.verdict == Verdict::inconclusive ? inconclusive_text(overall_need)
                                                                  : to_string(overall.verdict);
  result.verdicts.push_back(std::move(overall));
  return result;
}

}  // namespace preylab::analysis
