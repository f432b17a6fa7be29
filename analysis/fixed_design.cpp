#include "analysis/fixed_design.hpp"

#include <algorithm>
#include <array>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "analysis/matched_cells.hpp"
#include "analysis/sim_effects.hpp"
#include "stats/adjust.hpp"
#include "stats/exchange.hpp"

namespace preylab::analysis {

namespace {

using detail::Cell;
using detail::check_seed;
using detail::mean_of;

// A member measured, before the family-wide Holm steps.
struct Measured {
  FixedMemberTest test;
  std::vector<double> differences;  // per cell (level) or instance (effect), for runs_to_decide
  int setups = 1;
};

// Sim's own a − b per instance of the scope's setups with sim runs of both strategies (the mean
// over seeds), every sim instance and not only the matched ones: what sim itself shows.
std::vector<double> sim_scope_effects(const StudyData& data, const Scope& scope,
                                      const core::StrategyId& a, const core::StrategyId& b,
                                      Metric metric) {
  std::vector<std::string> setups;
  for (const core::Setup& setup : scope.setups)
    setups.push_back(setup.key());
  return sim_block_effects(data, setups, a, b, metric);
}

// Lab runs per cell for an 80 % chance that a member whose estimate lies beyond its margin is
// shown beyond it (normal approximation: n = (z_{1−α/(2m)} + z_{0.8})² s² / (|δ̂| − Δ)², the
// Holm step's worst case α/m and the two sides of the minimal-effect test), and at least the
// cells whose exact sign flips can reach that level at all (2 · 2^−n · m <= α), and one more per
// cell than now; spread over the scope's setups as runs_for_equivalence. nullopt when fewer
// than 2 differences or |δ̂| <= Δ.
std::optional<int> runs_for_beyond(const std::vector<double>& differences, double estimate,
                                   double margin, double alpha, int family, int setups) {
  const double excess = std::abs(estimate) - margin;
  if (differences.size() < 2 || !(excess > 0.0) || family < 1)
    return std::nullopt;
  const auto n = static_cast<double>(differences.size());
  double mean = 0.0;
  for (double d : differences)
    mean += d / n;
  double squares = 0.0;
  for (double d : differences)
    squares += (d - mean) * (d - mean);
  const double variance = squares / (n - 1.0);
  const boost::math::normal normal;
  const double level = alpha / (2.0 * static_cast<double>(family));
  const double z = boost::math::quantile(normal, 1.0 - level) + boost::math::quantile(normal, 0.8);
  const double cells = z * z * variance / (excess * excess);
  const double floor_cells = std::ceil(std::log2(1.0 / level));
  const double now_per_cell = std::floor(n / setups);
  return static_cast<int>(std::ceil(std::max({cells / setups, floor_cells, now_per_cell + 1.0})));
}

double margin_of(const Margin& rule, double reference) {
  return rule.relative ? rule.value * std::abs(reference) : rule.value;
}

// Everything but the Holm-adjusted claims, from one exchange test of the member.
void measure(Measured& measured, const stats::ExchangeLevelTest& test) {
  FixedMemberTest& t = measured.test;
  MemberEvidence& m = t.evidence;
  const double margin = m.margin;
  m.estimate = test.estimate();
  std::tie(m.low, m.high) = test.confidence_interval(0.95);
  t.exact = test.exact();
  t.p_inside = test.tost_p(margin);
  t.p_beyond = std::min(1.0, 2.0 * std::min(test.p_greater(margin), test.p_less(-margin)));
  t.p_differs = test.p_two_sided(0.0);
}

// The level member of the matched cells of one strategy (subset; none: all strategies pooled),
// lab − sim in the metric's unit; none without cells or when the test cannot run.
std::optional<Measured> level_member(const detail::ScopeCells& matched, const Scope& scope,
                                     Metric metric, const std::optional<int>& subset,
                                     const Margin& rule, const std::string& label, int setups,
                                     const FixedMemberOptions& options,
                                     stats::ExchangeOptions exchange) {
  Measured measured;
  measured.setups = setups;
  std::vector<stats::ExchangeUnit> units;
  double sim_sum = 0.0;
  int real_runs = 0, emulated_runs = 0;
  for (const Cell& cell : matched.cells) {
    if (subset && cell.strategy != *subset)
      continue;
    units.push_back({cell.real, cell.sim, cell.strategy});
    sim_sum += mean_of(cell.sim);
    measured.differences.push_back(mean_of(cell.real) - mean_of(cell.sim));
    real_runs += static_cast<int>(cell.real.size());
    emulated_runs += cell.emulated;
  }
  if (units.empty())
    return std::nullopt;
  MemberEvidence& m = measured.test.evidence;
  m.scope = scope.name;
  m.metric = metric;
  m.kind = MemberKind::level;
  if (subset)
    m.strategy = matched.strategies[static_cast<std::size_t>(*subset)];
  m.noun = real_runs_noun(real_runs, emulated_runs);
  m.cells = static_cast<int>(units.size());
  m.sim_reference = sim_sum / m.cells;
  m.margin_rule = rule;
  m.margin = margin_of(rule, m.sim_reference);
  // The same seed as check_part's LevelCheck, so the two report the same interval.
  exchange.seed = check_seed(options.seed, "level|" + label + "|" + m.strategy.value_or("*"));
  const stats::ExchangeLevelTest test(units, exchange);
  if (test.status() != stats::Status::ok)
    return std::nullopt;
  measure(measured, test);
  return measured;
}

// Sim's own sign of the effect a − b (on every sim instance of the scope): t.p_sim_sign, and
// t.sim_sign = ±1 where it is significant at alpha.
void test_sim_sign(const StudyData& data, const Scope& scope, Metric metric,
                   const std::string& label, const FixedMemberOptions& options,
                   const stats::ExchangeOptions& exchange, FixedMemberTest& t) {
  const MemberEvidence& m = t.evidence;
  const std::vector<double> sim_effects = sim_scope_effects(data, scope, m.a, m.b, metric);
  if (sim_effects.size() < 2)
    return;
  stats::ExchangeOptions sign_options = exchange;
  sign_options.seed = check_seed(options.seed, "sim-sign|" + label + "|" + m.a + "|" + m.b);
  const stats::ExchangeLevelTest sim_test =
      stats::ExchangeLevelTest::paired(sim_effects, sign_options);
  if (sim_test.status() == stats::Status::ok) {
    t.p_sim_sign = sim_test.p_two_sided(0.0);
    if (t.p_sim_sign <= options.alpha && sim_test.estimate() != 0.0)
      t.sim_sign = sim_test.estimate() > 0.0 ? 1 : -1;
  }
}

// The effect member a − b on the instances where both cells are matched (lab effect − sim
// effect); its margin from the two strategies' sim levels (sim_level, metric unit). None without
// a matched pair or when the test cannot run.
std::optional<Measured> effect_member(const StudyData& data, const detail::ScopeCells& matched,
                                      const Scope& scope, Metric metric, int a, int b,
                                      const Margin& effect_rule, const std::string& label,
                                      int setups,
                                      const std::vector<std::optional<double>>& sim_level,
                                      const FixedMemberOptions& options,
                                      const stats::ExchangeOptions& exchange) {
  const std::vector<detail::CellPair> pairs = detail::matched_pairs(matched, a, b);
  if (pairs.empty())
    return std::nullopt;
  Measured measured;
  measured.setups = setups;
  double sim_sum = 0.0, sim_a = 0.0, sim_b = 0.0;
  int real_runs = 0, emulated_runs = 0;
  for (const detail::CellPair& cells : pairs) {
    const double sim_effect = mean_of(cells.a->sim) - mean_of(cells.b->sim);
    const double real_effect = mean_of(cells.a->real) - mean_of(cells.b->real);
    sim_sum += sim_effect;
    sim_a += mean_of(cells.a->sim);
    sim_b += mean_of(cells.b->sim);
    measured.differences.push_back(real_effect - sim_effect);
    real_runs += static_cast<int>(cells.a->real.size() + cells.b->real.size());
    emulated_runs += cells.a->emulated + cells.b->emulated;
  }
  const auto n = static_cast<double>(pairs.size());
  MemberEvidence& m = measured.test.evidence;
  m.scope = scope.name;
  m.metric = metric;
  m.kind = MemberKind::effect;
  m.a = matched.strategies[static_cast<std::size_t>(a)];
  m.b = matched.strategies[static_cast<std::size_t>(b)];
  m.noun = real_runs_noun(real_runs, emulated_runs);
  m.cells = static_cast<int>(pairs.size());
  m.sim_reference = sim_sum / n;
  m.margin_rule = effect_rule;
  // The mean of the two strategies' sim levels (their level members'; the pair's own
  // instances only if a level is missing, which a matched pair's cells rule out).
  const std::optional<double>& level_a = sim_level[static_cast<std::size_t>(a)];
  const std::optional<double>& level_b = sim_level[static_cast<std::size_t>(b)];
  const double level_mean =
      level_a && level_b ? (*level_a + *level_b) / 2.0 : (sim_a + sim_b) / (2.0 * n);
  m.margin = margin_of(effect_rule, level_mean);
  // The same seed as check_part's PairEffect, so the two report the same interval.
  stats::ExchangeOptions pair_options = exchange;
  pair_options.seed = check_seed(options.seed, "pair|" + label + "|" + m.a + "|" + m.b);
  const stats::ExchangeLevelTest test =
      stats::ExchangeLevelTest::paired(measured.differences, pair_options);
  if (test.status() != stats::Status::ok)
    return std::nullopt;
  measure(measured, test);
  // Then "the lab effect on the matched instances has sim's sign" against the opposite.
  FixedMemberTest& t = measured.test;
  test_sim_sign(data, scope, metric, label, options, exchange, t);
  // Only an effect at least its margin can be contradicted by a reversal (as in the anytime
  // design): reversing a smaller one stays within what the margin declares irrelevant.
  const bool relevant = std::abs(m.sim_reference) >= m.margin;
  if (relevant && t.sim_sign > 0)  // lab effect = sim effect + δ >= 0 ⇔ δ >= −sim effect
    t.p_opposite = test.p_less(-m.sim_reference);
  else if (relevant && t.sim_sign < 0)
    t.p_opposite = test.p_greater(-m.sim_reference);
  return measured;
}

void measure_scope(const StudyData& data, const Scope& scope, Metric metric,
                   const FixedMemberOptions& options, std::vector<Measured>& out) {
  const detail::ScopeCells matched = detail::match_cells(data, scope, metric);
  if (matched.cells.empty())
    return;
  const Margin rule =
      options.margins.count(metric) ? options.margins.at(metric) : default_margin(metric);
  const Margin effect_rule =
      options.effect_margins.count(metric) ? options.effect_margins.at(metric) : rule;
  const std::string label = scope.name + "|" + metric_name(metric);
  const int setups = std::max(1, static_cast<int>(scope.setups.size()));
  stats::ExchangeOptions exchange;
  exchange.resamples = options.resamples;

  // Levels: all strategies pooled, then each strategy.
  const int strategies = static_cast<int>(matched.strategies.size());
  std::vector<std::optional<double>> sim_level(static_cast<std::size_t>(strategies));
  std::vector<std::optional<int>> subsets{std::nullopt};
  for (int s = 0; s < strategies; ++s)
    subsets.push_back(s);
  for (const std::optional<int>& subset : subsets) {
    std::optional<Measured> measured =
        level_member(matched, scope, metric, subset, rule, label, setups, options, exchange);
    if (!measured)
      continue;
    if (subset)
      sim_level[static_cast<std::size_t>(*subset)] = measured->test.evidence.sim_reference;
    out.push_back(std::move(*measured));
  }

  // Effects a − b on the instances where both cells are matched.
  for (int a = 0; a < strategies; ++a) {
    for (int b = a + 1; b < strategies; ++b) {
      std::optional<Measured> measured =
          effect_member(data, matched, scope, metric, a, b, effect_rule, label, setups, sim_level,
                        options, exchange);
      if (measured)
        out.push_back(std::move(*measured));
    }
  }
}

}  // namespace

FixedDesignTests fixed_design_tests(const StudyData& data, const std::vector<Scope>& scopes,
                                    const FixedMemberOptions& options) {
  std::vector<Measured> measured;
  for (const Scope& scope : scopes) {
    for (Metric metric : kMetrics)
      measure_scope(data, scope, metric, options, measured);
  }

  // The beyond family: every member's |δ| <= margin and every opposite-sign test, one Holm step.
  std::vector<double> beyond_p;
  beyond_p.reserve(2 * measured.size());
  for (const Measured& item : measured)
    beyond_p.push_back(item.test.p_beyond);
  for (const Measured& item : measured) {
    if (item.test.p_opposite)
      beyond_p.push_back(*item.test.p_opposite);
  }
  const std::vector<double> beyond_holm =
      stats::adjust_p_values(beyond_p, stats::AdjustMethod::holm);
  // The differs family: every member's δ = 0.
  std::vector<double> differs_p;
  differs_p.reserve(measured.size());
  for (const Measured& item : measured)
    differs_p.push_back(item.test.p_differs);
  const std::vector<double> differs_holm =
      stats::adjust_p_values(differs_p, stats::AdjustMethod::holm);

  FixedDesignTests out;
  out.beyond_family = static_cast<int>(beyond_p.size());
  out.differs_family = static_cast<int>(differs_p.size());
  std::size_t opposite_index = measured.size();
  for (std::size_t i = 0; i < measured.size(); ++i) {
    FixedMemberTest& t = measured[i].test;
    MemberEvidence& m = t.evidence;
    t.p_beyond_holm = beyond_holm[i];
    t.p_differs_holm = differs_holm[i];
    if (t.p_opposite)
      t.p_opposite_holm = beyond_holm[opposite_index++];
    m.inside = t.p_inside <= options.alpha;
    m.beyond = t.p_beyond_holm <= options.alpha;
    m.differs = t.p_differs_holm <= options.alpha;
    m.opposite_sign = t.p_opposite_holm && *t.p_opposite_holm <= options.alpha;
    // Lab runs per cell for the claim the estimate points to: inside its margin, or beyond it
    // when the estimate already lies beyond; asked only where no claim settles the member yet.
    if (!m.inside && !m.beyond && !m.opposite_sign) {
      const Measured& item = measured[i];
      m.runs_to_decide = std::abs(m.estimate) > m.margin
                             ? runs_for_beyond(item.differences, m.estimate, m.margin,
                                               options.alpha, out.beyond_family, item.setups)
                             : detail::runs_for_equivalence(item.differences, m.margin,
                                                            options.alpha, item.setups);
    }
    out.members.push_back(std::move(t));
  }
  return out;
}

std::vector<MemberEvidence> fixed_design_members(const StudyData& data,
                                                 const std::vector<Scope>& scopes,
                                                 const FixedMemberOptions& options) {
  FixedDesignTests tests = fixed_design_tests(data, scopes, options);
  std::vector<MemberEvidence> members;
  members.reserve(tests.members.size());
  for (FixedMemberTest& test : tests.members)
    members.push_back(std::move(test.evidence));
  return members;
}

}  // namespace preylab::analysis
