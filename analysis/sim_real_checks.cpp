#include "analysis/sim_real_checks.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include "analysis/matched_cells.hpp"
#include "core/table.hpp"
#include "stats/adjust.hpp"
#include "stats/effect_size.hpp"
#include "stats/exchange.hpp"
#include "stats/rng.hpp"

namespace preylab::analysis {

namespace detail {

ScopeCells match_cells(const StudyData& data, const Scope& scope, Metric metric) {
  ScopeCells out;
  out.strategies = data.strategies;
  std::map<std::tuple<int, std::string>, Cell> by_key;
  auto in_scope = [&](const core::Setup& s) {
    return std::find(scope.setups.begin(), scope.setups.end(), s) != scope.setups.end();
  };
  for (const RunRecord& run : data.runs) {
    if (!in_scope(run.setup))
      continue;
    const double value = metric_value(run, metric);
    if (!std::isfinite(value))
      continue;
    const auto it = std::find(out.strategies.begin(), out.strategies.end(), run.strategy);
    const int strategy = static_cast<int>(it - out.strategies.begin());
    Cell& cell = by_key[{strategy, run.setup.key() + "|" + run.instance_id}];
    cell.strategy = strategy;
    cell.instance_key = run.setup.key() + "|" + run.instance_id;
    if (run.source == core::RunSource::real) {
      cell.real.push_back(value);
      cell.emulated += run.emulated ? 1 : 0;
    } else {
      cell.sim.push_back(value);
    }
  }
  for (auto& [key, cell] : by_key) {
    if (cell.real.empty())
      continue;
    if (cell.sim.empty()) {
      out.unmatched_real_runs += static_cast<int>(cell.real.size());
      continue;
    }
    out.cells.push_back(std::move(cell));
  }
  return out;
}

std::vector<CellPair> matched_pairs(const ScopeCells& matched, int a, int b) {
  std::map<std::string, const Cell*> of_a, of_b;
  for (const Cell& cell : matched.cells) {
    if (cell.strategy == a)
      of_a[cell.instance_key] = &cell;
    if (cell.strategy == b)
      of_b[cell.instance_key] = &cell;
  }
  std::vector<CellPair> out;
  for (const auto& [key, cell_a] : of_a) {
    const auto it = of_b.find(key);
    if (it != of_b.end())
      out.push_back({cell_a, it->second});
  }
  return out;
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Real runs per cell for 80 % power of TOST at ±margin (normal approximation, Chow, Shao &
// Wang 2008 §3.2: n = (z_{1−α} + z_{1−β/2})² σ² / Δ²), with σ² the mean squared cell difference
// (its spread around 0, so a bias seen so far raises the estimate), and at least the 5 cells an
// exact sign-flip TOST needs to reach 0.05 (1/32), and more than the runs at hand. Per setup:
// the scope's cells are spread over its setups.
std::optional<int> runs_for_equivalence(const std::vector<double>& differences, double margin,
                                        double alpha, int setups) {
  if (differences.size() < 2 || !(margin > 0.0))
    return std::nullopt;
  double squares = 0.0;
  for (double d : differences)
    squares += d * d;
  const double spread = squares / static_cast<double>(differences.size());
  const boost::math::normal normal;
  const double z_alpha = boost::math::quantile(normal, 1.0 - alpha);
  const double z_power = boost::math::quantile(normal, 0.9);  // 80 % power, β split over 2 sides
  const double cells = std::pow(z_alpha + z_power, 2.0) * spread / (margin * margin);
  const double floor_cells = std::ceil(std::log2(1.0 / alpha));
  // Asked only where equivalence is not shown yet, so at least one run per cell more than now.
  const double now_per_cell = std::floor(static_cast<double>(differences.size()) / setups);
  return static_cast<int>(std::ceil(std::max({cells / setups, floor_cells, now_per_cell + 1.0})));
}

}  // namespace detail

using detail::Cell;
using detail::check_seed;
using detail::match_cells;
using detail::mean_of;
using detail::ScopeCells;

namespace {

// Human text with `digits` significant digits ("9.8", "−12.1", "0.0042"): core::people_number.
std::string rounded(double value, int digits = 3) {
  return core::people_number(value, digits);
}

std::string p_text(double p) {
  return p < 0.0001 ? "< 0.0001" : rounded(p, 2);
}

std::string metric_phrase(Metric metric, double difference) {
  const std::string amount = rounded(std::abs(difference));
  if (metric == Metric::captured_prey)
    return "capture " + amount + " prey per run " + (difference < 0 ? "fewer" : "more");
  return "reach an efficiency " + amount + " prey per duty hour " +
         (difference < 0 ? "lower" : "higher");
}

std::string metric_words(Metric metric) {
  return metric == Metric::captured_prey ? "captured prey" : "efficiency";
}

std::string effects_sentence(const FamilyTest& member, const std::string& noun,
                             const std::optional<PairEffect>& largest) {
  const std::string unit =
      member.metric == Metric::captured_prey ? " prey per run" : " prey per duty hour";
  std::string text =
      member.rejected
          ? "the strategies differ in " + metric_words(member.metric) + " for " + noun +
                " otherwise than in sim on the same instances (" + member.scope + ")"
          : "the differences between strategies in " + metric_words(member.metric) + " for " +
                noun + " agree with sim's on the same instances within chance (" + member.scope +
                ")";
  if (largest) {
    text += std::string(member.rejected ? ": " : "; largest gap: ") + largest->a + " − " +
            largest->b + " is " + rounded(largest->real_effect) + unit + " for " + noun +
            (member.rejected ? " but " : " and ") + rounded(largest->sim_effect) + " in sim";
  }
  return text;
}

}  // namespace

Margin default_margin(Metric) {
  return {0.10, true};
}

std::optional<Margin> margin_from_text(std::string_view text) {
  Margin margin;
  margin.relative = !text.empty() && text.back() == '%';
  if (margin.relative)
    text.remove_suffix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(value) || value < 0.0)
    return std::nullopt;
  margin.value = margin.relative ? value / 100.0 : value;
  return margin;
}

std::string margin_text(const Margin& margin) {
  return margin.relative ? rounded(100.0 * margin.value, 6) + "%" : rounded(margin.value, 6);
}

std::string to_string(CheckKind kind) {
  return kind == CheckKind::level ? "level" : "effects";
}

std::string real_runs_noun(int real_runs, int emulated_runs) {
  if (real_runs > 0 && emulated_runs == real_runs)
    return "emulated robots";
  if (emulated_runs == 0)
    return "real robots";
  return "lab robots (" + std::to_string(emulated_runs) + " of " + std::to_string(real_runs) +
         " runs emulated)";
}

std::string describe_level(const LevelCheck& level) {
  std::string subject = real_runs_noun(level.real_runs, level.emulated_runs);
  if (level.strategy)
    subject += " running " + *level.strategy;
  std::string text = subject + " " + metric_phrase(level.metric, level.difference) +
                     " than sim on the same instances (" + level.scope + ", " +
                     std::to_string(level.cells) + " matched runs; 95 % CI ";
  if (std::isinf(level.ci_low) && std::isinf(level.ci_high))
    text += "unbounded at this N";
  else
    text += rounded(level.ci_low) + " to " + rounded(level.ci_high);
  text += "; margin ±" + rounded(level.margin) + ")";
  return text;
}

std::pair<double, double> predicted_rank_biserial_interval(
    const std::vector<double>& sim_differences, int n, int draws, std::uint64_t seed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> magnitudes;
  int positive = 0, negative = 0;
  for (double d : sim_differences) {
    if (!std::isfinite(d))
      continue;
    magnitudes.push_back(std::abs(d));
    positive += d > 0 ? 1 : 0;
    negative += d < 0 ? 1 : 0;
  }
  if (magnitudes.empty() || n < 1 || draws < 1)
    return {nan, nan};
  stats::Xoshiro256 random(seed);
  std::vector<double> weights(magnitudes.size());
  std::vector<double> cumulative(magnitudes.size());
  std::vector<std::size_t> guide(magnitudes.size());
  // A draw's r from per-tie-group counts of its signed picks (no sort; the same r as
  // rank_biserial_paired of the drawn sample).
  const stats::RankBiserialResampler resampler(magnitudes);
  std::vector<std::uint32_t> plus(resampler.groups()), minus(resampler.groups());
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(draws));
  std::vector<double> order_statistics(static_cast<std::size_t>(positive + negative + 1));
  for (int draw = 0; draw < draws; ++draw) {
    // Sign probability from its Beta(1 + #pos, 1 + #neg) posterior (uniform prior), drawn as
    // the (1 + #pos)-th smallest of #pos + #neg + 1 uniforms (exact for integer parameters).
    for (double& v : order_statistics)
      v = random.uniform();
    std::nth_element(order_statistics.begin(), order_statistics.begin() + positive,
                     order_statistics.end());
    const double theta = order_statistics[static_cast<std::size_t>(positive)];
    // Bayesian bootstrap (Rubin 1981) of the magnitudes: Dirichlet(1, ..., 1) weights.
    double total = 0.0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      weights[i] = -std::log(1.0 - random.uniform());
      total += weights[i];
      cumulative[i] = total;
    }
    // A pick's index is the first cumulative weight above it (what std::upper_bound finds);
    // guide[k], the first index above k · total / m, starts the search next to it, so a pick
    // costs O(1) expected instead of a binary search (Chen & Asau 1974's guide table). The steps
    // back and forth make the index exact whatever the rounding of the bucket bounds.
    const std::size_t m = magnitudes.size();
    for (std::size_t k = 0, i = 0; k < m; ++k) {
      const double bound = total * static_cast<double>(k) / static_cast<double>(m);
      while (i < m && cumulative[i] <= bound)
        ++i;
      guide[k] = i;
    }
    std::fill(plus.begin(), plus.end(), 0U);
    std::fill(minus.begin(), minus.end(), 0U);
    for (int i = 0; i < n; ++i) {
      const double pick = random.uniform() * total;
      const double scaled = pick / total * static_cast<double>(m);
      std::size_t at = guide[std::min(m - 1, static_cast<std::size_t>(std::max(0.0, scaled)))];
      while (at > 0 && cumulative[at - 1] > pick)
        --at;
      while (at < m && cumulative[at] <= pick)
        ++at;
      const std::size_t index = std::min(at, m - 1);
      const bool positive_sign = random.uniform() < theta;
      const int group = resampler.group_of(index);
      if (group >= 0)
        ++(positive_sign ? plus : minus)[static_cast<std::size_t>(group)];
    }
    const double r = resampler(plus, minus);
    if (std::isfinite(r))
      values.push_back(r);
  }
  if (values.empty())
    return {nan, nan};
  std::sort(values.begin(), values.end());
  return {stats::quantile_sorted(values, 0.025), stats::quantile_sorted(values, 0.975)};
}

namespace {

// The level check of the matched cells of one strategy (subset; none: all strategies pooled),
// real − sim, in the metric's unit; none when no cell has the strategy.
std::optional<LevelCheck> level_check(const ScopeCells& matched, const Scope& scope, Metric metric,
                                      const std::optional<int>& subset, const Margin& rule,
                                      const std::string& label, const SimRealCheckOptions& options,
                                      stats::ExchangeOptions exchange) {
  std::vector<stats::ExchangeUnit> units;
  std::vector<double> differences;
  LevelCheck level;
  level.scope = scope.name;
  level.metric = metric;
  double sim_sum = 0.0, real_sum = 0.0;
  for (const Cell& cell : matched.cells) {
    if (subset && cell.strategy != *subset)
      continue;
    units.push_back({cell.real, cell.sim, cell.strategy});
    sim_sum += mean_of(cell.sim);
    real_sum += mean_of(cell.real);
    differences.push_back(mean_of(cell.real) - mean_of(cell.sim));
    level.real_runs += static_cast<int>(cell.real.size());
    level.emulated_runs += cell.emulated;
  }
  if (units.empty())
    return std::nullopt;
  if (subset)
    level.strategy = matched.strategies[static_cast<std::size_t>(*subset)];
  level.cells = static_cast<int>(units.size());
  level.sim_mean = sim_sum / level.cells;
  level.real_mean = real_sum / level.cells;
  exchange.seed = check_seed(options.seed, "level|" + label + "|" + level.strategy.value_or("*"));
  const stats::ExchangeLevelTest test(units, exchange);
  level.difference = test.estimate();
  std::tie(level.ci_low, level.ci_high) = test.confidence_interval(0.95);
  level.margin_rule = rule;
  level.margin = rule.relative ? rule.value * std::abs(level.sim_mean) : rule.value;
  level.p_equivalence = test.tost_p(level.margin);
  level.equivalent = level.p_equivalence <= options.alpha;
  level.p_difference = test.p_two_sided(0.0);
  level.runs_for_equivalence = detail::runs_for_equivalence(
      differences, level.margin, options.alpha, static_cast<int>(scope.setups.size()));
  return level;
}

// Strategies a and b's effect a − b on matched blocks: sim's, real's, and real − sim with its
// interval; none without a matched block.
std::optional<PairEffect> pair_effect(const ScopeCells& matched, std::size_t a, std::size_t b,
                                      const std::string& label, const SimRealCheckOptions& options,
                                      const stats::ExchangeOptions& exchange) {
  PairEffect pair;
  pair.a = matched.strategies[a];
  pair.b = matched.strategies[b];
  std::vector<double> e;
  double sim_sum = 0.0, real_sum = 0.0;
  for (const detail::CellPair& cells :
       detail::matched_pairs(matched, static_cast<int>(a), static_cast<int>(b))) {
    const double sim_effect = mean_of(cells.a->sim) - mean_of(cells.b->sim);
    const double real_effect = mean_of(cells.a->real) - mean_of(cells.b->real);
    sim_sum += sim_effect;
    real_sum += real_effect;
    e.push_back(real_effect - sim_effect);
  }
  if (e.empty())
    return std::nullopt;
  pair.instances = static_cast<int>(e.size());
  pair.sim_effect = sim_sum / pair.instances;
  pair.real_effect = real_sum / pair.instances;
  stats::ExchangeOptions pair_options = exchange;
  pair_options.seed = check_seed(options.seed, "pair|" + label + "|" + pair.a + "|" + pair.b);
  const stats::ExchangeLevelTest test = stats::ExchangeLevelTest::paired(e, pair_options);
  pair.difference = test.estimate();
  std::tie(pair.ci_low, pair.ci_high) = test.confidence_interval(0.95);
  return pair;
}

// Effects: the strategy × source interaction (a family member) and each pair's effect on
// matched blocks, with the largest difference; nothing when the interaction test cannot run.
void add_effect_check(const ScopeCells& matched, const Scope& scope, Metric metric,
                      const std::string& label, const SimRealCheckOptions& options,
                      stats::ExchangeOptions exchange, SimRealCheckPart& part) {
  std::vector<stats::ExchangeUnit> units;
  int real_runs = 0, emulated_runs = 0;
  for (const Cell& cell : matched.cells) {
    units.push_back({cell.real, cell.sim, cell.strategy});
    real_runs += static_cast<int>(cell.real.size());
    emulated_runs += cell.emulated;
  }
  exchange.seed = check_seed(options.seed, "effects|" + label);
  const stats::ExchangeInteractionResult interaction =
      stats::exchange_interaction_test(units, exchange);
  if (interaction.status != stats::Status::ok)
    return;
  EffectCheck effect;
  effect.scope = scope.name;
  effect.metric = metric;
  effect.cells = interaction.units;
  effect.strategies = interaction.groups;
  effect.statistic = interaction.statistic;
  effect.p_value = interaction.p_value;
  effect.exact = interaction.exact;
  for (std::size_t a = 0; a < matched.strategies.size(); ++a) {
    for (std::size_t b = a + 1; b < matched.strategies.size(); ++b) {
      if (auto pair = pair_effect(matched, a, b, label, options, exchange))
        effect.pairs.push_back(std::move(*pair));
    }
  }
  const PairEffect* largest = nullptr;
  for (const PairEffect& pair : effect.pairs) {
    if (!largest || std::abs(pair.difference) > std::abs(largest->difference))
      largest = &pair;
  }
  FamilyTest member;
  member.scope = scope.name;
  member.metric = metric;
  member.kind = CheckKind::effects;
  member.p_value = effect.p_value;
  part.effect_nouns.push_back(real_runs_noun(real_runs, emulated_runs));
  part.largest.push_back(largest ? std::optional<PairEffect>(*largest) : std::nullopt);
  part.checks.family.push_back(std::move(member));
  part.checks.effects.push_back(std::move(effect));
}

}  // namespace

SimRealCheckPart check_part(const StudyData& data, const Scope& scope, Metric metric,
                            const SimRealCheckOptions& options) {
  SimRealCheckPart part;
  SimRealChecks& result = part.checks;
  result.alpha = options.alpha;
  const ScopeCells matched = match_cells(data, scope, metric);
  if (metric == Metric::efficiency && scope.name != "all")
    result.unmatched_real_runs += matched.unmatched_real_runs;
  if (matched.cells.empty())
    return part;
  const Margin rule =
      options.margins.count(metric) ? options.margins.at(metric) : default_margin(metric);
  const std::string label = scope.name + "|" + metric_name(metric);
  stats::ExchangeOptions exchange;
  exchange.resamples = options.resamples;

  // Levels: all strategies pooled (a family member), then each strategy.
  std::vector<std::optional<int>> subsets{std::nullopt};
  for (int s = 0; s < static_cast<int>(matched.strategies.size()); ++s)
    subsets.push_back(s);
  for (const std::optional<int>& subset : subsets) {
    std::optional<LevelCheck> level =
        level_check(matched, scope, metric, subset, rule, label, options, exchange);
    if (!level)
      continue;
    if (!subset) {
      FamilyTest member;
      member.scope = scope.name;
      member.metric = metric;
      member.kind = CheckKind::level;
      member.p_value = level->p_difference;
      member.sentence = describe_level(*level);
      result.family.push_back(std::move(member));
    }
    result.levels.push_back(std::move(*level));
  }
  add_effect_check(matched, scope, metric, label, options, exchange, part);
  return part;
}

SimRealChecks combine_check_parts(std::vector<SimRealCheckPart> parts,
                                  const SimRealCheckOptions& options) {
  SimRealChecks result;
  result.alpha = options.alpha;
  std::vector<std::string> nouns;
  std::vector<std::optional<PairEffect>> largest;
  for (SimRealCheckPart& part : parts) {
    auto move_all = [](auto& from, auto& to) {
      for (auto& item : from)
        to.push_back(std::move(item));
    };
    move_all(part.checks.levels, result.levels);
    move_all(part.checks.effects, result.effects);
    move_all(part.checks.family, result.family);
    move_all(part.effect_nouns, nouns);
    move_all(part.largest, largest);
    result.unmatched_real_runs += part.checks.unmatched_real_runs;
  }
  // One family: Holm over every member of every scope.
  std::vector<double> p;
  for (const FamilyTest& member : result.family)
    p.push_back(member.p_value);
  const std::vector<double> adjusted = stats::adjust_p_values(p, stats::AdjustMethod::holm);
  std::size_t effect_index = 0;
  for (std::size_t i = 0; i < result.family.size(); ++i) {
    FamilyTest& member = result.family[i];
    member.p_holm = adjusted[i];
    member.rejected = member.p_holm <= options.alpha;
    if (member.kind == CheckKind::effects) {
      member.sentence = effects_sentence(member, nouns[effect_index], largest[effect_index]);
      ++effect_index;
    }
    member.sentence += " (p = " + p_text(member.p_value) + ", Holm-adjusted over " +
                       core::count_of(result.family.size(), "check") + " " + p_text(member.p_holm) +
                       ")";
  }
  return result;
}

SimRealChecks check_sim_against_real(const StudyData& data, const std::vector<Scope>& scopes,
                                     const SimRealCheckOptions& options) {
  std::vector<SimRealCheckPart> parts;
  for (const Scope& scope : scopes) {
    for (Metric metric : kMetrics)
      parts.push_back(check_part(data, scope, metric, options));
  }
  return combine_check_parts(std::move(parts), options);
}

}  // namespace preylab::analysis
