#include "analysis/anytime_validation.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <tuple>

#include "analysis/sim_effects.hpp"
#include "stats/exchange.hpp"
#include "stats/rng.hpp"
#include "stats/sequential.hpp"
#include "stats/shift_tally.hpp"

namespace preylab::analysis {

namespace {

constexpr int kMetricCount = 2;
int metric_index(Metric metric) {
  return metric == Metric::efficiency ? 0 : 1;
}

// ---- units ------------------------------------------------------------------------------------

// One matched cell of one look: its lab runs paired with sim runs no earlier look used.
struct Unit {
  int look = 0;
  std::string setup;  // key
  core::StrategyId strategy;
  std::string instance;
  std::vector<const RunRecord*> lab, sim;
  // Pair differences lab − sim per metric, row-major over (lab, sim); non-finite pairs left out.
  std::vector<double> pairs[kMetricCount];
};

void fill_pairs(Unit& unit) {
  for (Metric metric : kMetrics) {
    auto& out = unit.pairs[metric_index(metric)];
    out.clear();
    for (const RunRecord* lab : unit.lab) {
      for (const RunRecord* sim : unit.sim) {
        const double d = metric_value(*lab, metric) - metric_value(*sim, metric);
        if (std::isfinite(d))
          out.push_back(d);
      }
    }
  }
}

using CellKey = std::tuple<std::string, core::StrategyId, std::string>;  // setup, strategy, inst.

struct UnitBook {
  std::vector<Unit> units;  // recorded looks' units, then the new look's
  int looks = 0;            // looks including the new one (when it forms units)
  bool new_look = false;
  int lab_runs_waiting = 0;
  int replaced_runs = 0;
};

UnitBook build_units(const StudyData& data, const core::ValidationLedger& ledger) {
  UnitBook book;
  std::map<std::string, const RunRecord*> by_id;
  std::map<CellKey, std::pair<std::vector<const RunRecord*>, std::vector<const RunRecord*>>> cells;
  for (const RunRecord& run : data.runs) {
    by_id[run.run_id] = &run;
    auto& cell = cells[{run.setup.key(), run.strategy, run.instance_id}];
    (run.source == core::RunSource::real ? cell.first : cell.second).push_back(&run);
  }
  std::set<std::string> used;
  int last_look = 0;
  for (const core::ValidationLookRecord& look : ledger.looks) {
    last_look = std::max(last_look, look.look);
    for (const core::ValidationCellRecord& record : look.cells) {
      Unit unit;
      unit.look = look.look;
      unit.setup = record.setup;
      unit.strategy = record.strategy;
      unit.instance = record.instance_id;
      for (const auto* ids : {&record.lab_run_ids, &record.sim_run_ids}) {
        for (const std::string& id : *ids) {
          used.insert(id);
          const auto it = by_id.find(id);
          if (it == by_id.end()) {
            ++book.replaced_runs;
            continue;
          }
          (ids == &record.lab_run_ids ? unit.lab : unit.sim).push_back(it->second);
        }
      }
      if (unit.lab.empty() || unit.sim.empty())
        continue;
      fill_pairs(unit);
      book.units.push_back(std::move(unit));
    }
  }
  const int look = last_look + 1;
  for (auto& [key, cell] : cells) {
    std::vector<const RunRecord*> lab, sim;
    for (const RunRecord* r : cell.first) {
      if (!used.count(r->run_id))
        lab.push_back(r);
    }
    for (const RunRecord* r : cell.second) {
      if (!used.count(r->run_id))
        sim.push_back(r);
    }
    if (lab.empty())
      continue;
    if (sim.empty()) {
      book.lab_runs_waiting += static_cast<int>(lab.size());
      continue;
    }
    Unit unit;
    unit.look = look;
    std::tie(unit.setup, unit.strategy, unit.instance) = key;
    unit.lab = std::move(lab);
    unit.sim = std::move(sim);
    fill_pairs(unit);
    book.units.push_back(std::move(unit));
    book.new_look = true;
  }
  book.looks = book.new_look ? look : last_look;
  return book;
}

// ---- sim's side: means, residual noise, effects -------------------------------------------------

// Residuals of sim's runs of one setup after the additive instance + strategy fit (backfitting;
// the design may be unbalanced), both metrics per run, scaled to unbiased spread.
struct SetupNoise {
  std::vector<std::array<double, kMetricCount>> residuals;
  double rss[kMetricCount] = {0.0, 0.0};
  double df = 0.0;
};

SetupNoise setup_noise(const StudyData& data, const std::string& setup) {
  std::vector<const RunRecord*> runs;
  for (const RunRecord& r : data.runs) {
    if (r.source == core::RunSource::sim && r.setup.key() == setup &&
        std::isfinite(metric_value(r, Metric::efficiency)) &&
        std::isfinite(metric_value(r, Metric::captured_prey)))
      runs.push_back(&r);
  }
  SetupNoise noise;
  if (runs.size() < 2)
    return noise;
  std::map<std::string, int> instance_of, strategy_of;
  for (const RunRecord* r : runs) {
    instance_of.emplace(r->instance_id, static_cast<int>(instance_of.size()));
    strategy_of.emplace(r->strategy, static_cast<int>(strategy_of.size()));
  }
  const auto n = static_cast<double>(runs.size());
  double df =
      n - static_cast<double>(instance_of.size()) - static_cast<double>(strategy_of.size()) + 1.0;
  const bool two_way = df >= 2.0;
  if (!two_way)
    df = n - static_cast<double>(strategy_of.size());
  if (df < 1.0)
    return noise;
  noise.residuals.assign(runs.size(), {0.0, 0.0});
  for (Metric metric : kMetrics) {
    const int m = metric_index(metric);
    std::vector<double> y(runs.size());
    double mu = 0.0;
    for (std::size_t i = 0; i < runs.size(); ++i)
      mu += (y[i] = metric_value(*runs[i], metric)) / n;
    std::vector<double> a(instance_of.size(), 0.0), b(strategy_of.size(), 0.0);
    for (int iteration = 0; iteration < (two_way ? 20 : 1); ++iteration) {
      std::vector<double> sum(b.size(), 0.0), count(b.size(), 0.0);
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const int g = strategy_of[runs[i]->strategy];
        sum[g] += y[i] - mu - (two_way ? a[instance_of[runs[i]->instance_id]] : 0.0);
        count[g] += 1.0;
      }
      for (std::size_t g = 0; g < b.size(); ++g)
        b[g] = sum[g] / count[g];
      if (!two_way)
        break;
      std::vector<double> isum(a.size(), 0.0), icount(a.size(), 0.0);
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const int k = instance_of[runs[i]->instance_id];
        isum[k] += y[i] - mu - b[strategy_of[runs[i]->strategy]];
        icount[k] += 1.0;
      }
      for (std::size_t k = 0; k < a.size(); ++k)
        a[k] = isum[k] / icount[k];
    }
    const double inflate = std::sqrt(n / df);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const double e = y[i] - mu - b[strategy_of[runs[i]->strategy]] -
                       (two_way ? a[instance_of[runs[i]->instance_id]] : 0.0);
      noise.rss[m] += e * e;
      noise.residuals[i][static_cast<std::size_t>(m)] = e * inflate;
    }
  }
  noise.df = df;
  return noise;
}

double sim_mean(const StudyData& data, const std::vector<std::string>& setups,
                const core::StrategyId& strategy, Metric metric) {
  double sum = 0.0;
  int n = 0;
  for (const RunRecord& r : data.runs) {
    if (r.source != core::RunSource::sim || r.strategy != strategy ||
        std::find(setups.begin(), setups.end(), r.setup.key()) == setups.end())
      continue;
    const double v = metric_value(r, metric);
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// ---- members --------------------------------------------------------------------------------

struct ScopeDef {
  std::string name;
  std::vector<std::string> setups;
  std::vector<core::StrategyId> strategies;  // with units in the scope, in the study's order
};

struct Member {
  SequenceMember out;
  std::size_t scope = 0;
  Metric metric = Metric::efficiency;
  MemberKind kind = MemberKind::level;
  int g = -1, a = -1, b = -1;  // strategy indices into the scope's strategies (g = -1: pooled)
  double margin = 0.0, scale = 1.0, reference = 0.0;
  Margin rule;
  bool ask_opposite = false;  // effects whose sign sim itself shows
  stats::ShiftSequence sequence;
  stats::RunningInterval running;
  stats::ShiftTally tally{{0.0}};  // shifts −Δ, 0, +Δ, −S (forecast)
  int lab_runs = 0, emulated_runs = 0;
  // Latest values (carried over looks without new units).
  double log_beyond = 0.0, log_differs = 0.0, log_opposite = 0.0;
  bool beyond = false, opposite = false, differs = false, inside = false;
};

std::string member_key(const ScopeDef& scope, const Member& m) {
  std::string key = scope.name + "|" + metric_name(m.metric) + "|" + to_string(m.kind) + "|";
  if (m.kind == MemberKind::level)
    return key + (m.g < 0 ? std::string("*") : scope.strategies[static_cast<std::size_t>(m.g)]);
  return key + scope.strategies[static_cast<std::size_t>(m.a)] + "|" +
         scope.strategies[static_cast<std::size_t>(m.b)];
}

Margin rule_for(const std::map<Metric, Margin>& rules, Metric metric) {
  const auto it = rules.find(metric);
  return it == rules.end() ? default_margin(metric) : it->second;
}

double member_log_beyond_now(const Member& m) {
  return m.sequence.units() == 0 ? 0.0 : m.sequence.log_e_outside(-m.margin, m.margin);
}

// ---- the state shared by validate_anytime and forecast_sessions -------------------------------

struct State {
  UnitBook book;
  std::vector<ScopeDef> scopes;
  std::vector<Member> members;
  std::map<std::string, SetupNoise> noise;  // per setup
  std::vector<core::ValidationMarginRecord> new_margins;
  std::vector<LookSummary> looks;
  std::vector<std::vector<VerdictOutcome>> outcomes_per_look;  // [look index][scope + overall]
  int incomplete_blocks = 0;
  double alpha = 0.05;
};

// The units of look `look` that member m takes, as pair-difference vectors.
std::vector<std::vector<double>> member_units(const State& state, const Member& m, int look,
                                              int* lab_runs, int* emulated, int* incomplete) {
  const ScopeDef& scope = state.scopes[m.scope];
  const int mi = metric_index(m.metric);
  std::vector<std::vector<double>> out;
  // (setup, instance) -> per scope strategy, the unit of this look
  std::map<std::pair<std::string, std::string>, std::vector<const Unit*>> blocks;
  for (const Unit& u : state.book.units) {
    if (u.look != look ||
        std::find(scope.setups.begin(), scope.setups.end(), u.setup) == scope.setups.end())
      continue;
    const auto it = std::find(scope.strategies.begin(), scope.strategies.end(), u.strategy);
    const int g = static_cast<int>(it - scope.strategies.begin());
    if (m.kind == MemberKind::level && m.g >= 0) {
      if (g == m.g && !u.pairs[mi].empty()) {
        out.push_back(u.pairs[mi]);
        *lab_runs += static_cast<int>(u.lab.size());
        for (const RunRecord* r : u.lab)
          *emulated += r->emulated ? 1 : 0;
      }
      continue;
    }
    auto& block = blocks[{u.setup, u.instance}];
    block.resize(scope.strategies.size(), nullptr);
    block[static_cast<std::size_t>(g)] = &u;
  }
  for (const auto& [key, block] : blocks) {
    std::vector<const std::vector<double>*> parts;
    if (m.kind == MemberKind::level) {
      for (const Unit* u : block) {
        if (u == nullptr || u->pairs[mi].empty()) {
          parts.clear();
          break;
        }
        parts.push_back(&u->pairs[mi]);
      }
      if (parts.empty()) {
        ++*incomplete;
        continue;
      }
    } else {
      const Unit* ua = block[static_cast<std::size_t>(m.a)];
      const Unit* ub = block[static_cast<std::size_t>(m.b)];
      if (ua == nullptr || ub == nullptr || ua->pairs[mi].empty() || ub->pairs[mi].empty())
        continue;
      parts = {&ua->pairs[mi], &ub->pairs[mi]};
    }
    std::size_t terms = 0;
    for (const auto* p : parts)
      terms = std::max(terms, p->size());
    std::vector<double> x(terms);
    for (std::size_t j = 0; j < terms; ++j) {
      if (m.kind == MemberKind::level) {
        double sum = 0.0;
        for (const auto* p : parts)
          sum += (*p)[j % p->size()];
        x[j] = sum / static_cast<double>(parts.size());
      } else {
        x[j] = (*parts[0])[j % parts[0]->size()] - (*parts[1])[j % parts[1]->size()];
      }
    }
    out.push_back(std::move(x));
    for (const Unit* u : block) {
      if (u == nullptr)
        continue;
      if (m.kind == MemberKind::effect && u != block[static_cast<std::size_t>(m.a)] &&
          u != block[static_cast<std::size_t>(m.b)])
        continue;
      *lab_runs += static_cast<int>(u->lab.size());
      for (const RunRecord* r : u->lab)
        *emulated += r->emulated ? 1 : 0;
    }
  }
  return out;
}

MemberEvidence evidence_of(const State& state, const Member& m) {
  MemberEvidence e;
  const ScopeDef& scope = state.scopes[m.scope];
  e.scope = scope.name;
  e.metric = m.metric;
  e.kind = m.kind;
  if (m.kind == MemberKind::level && m.g >= 0)
    e.strategy = scope.strategies[static_cast<std::size_t>(m.g)];
  if (m.kind == MemberKind::effect) {
    e.a = scope.strategies[static_cast<std::size_t>(m.a)];
    e.b = scope.strategies[static_cast<std::size_t>(m.b)];
  }
  e.noun = m.lab_runs > 0 ? real_runs_noun(m.lab_runs, m.emulated_runs) : "lab robots";
  e.cells = m.sequence.units();
  e.estimate = m.sequence.units() > 0 ? m.sequence.estimate() : 0.0;
  e.low = m.running.low;
  e.high = m.running.high;
  e.margin = m.margin;
  e.margin_rule = m.rule;
  e.sim_reference = m.reference;
  e.inside = m.inside;
  e.differs = m.differs;
  e.beyond = m.beyond;
  e.opposite_sign = m.opposite;
  return e;
}

// The verdicts of every scope and the overall one at the state's latest look; with a forecast,
// its runs needed ("need ≈ n") or the most it tried ("need more than").
std::vector<VerdictOutcome> judge(const State& state, const std::vector<int>& runs_now,
                                  const analysis::Forecast* forecast = nullptr) {
  std::vector<VerdictOutcome> outcomes;
  std::vector<std::string> names;
  for (std::size_t s = 0; s < state.scopes.size(); ++s) {
    ScopeEvidence evidence;
    evidence.scope = state.scopes[s].name;
    evidence.runs_now = runs_now[s];
    if (forecast != nullptr) {
      evidence.runs_needed = forecast->runs_needed[s];
      if (!evidence.runs_needed && !forecast->runs_per_cell.empty())
        evidence.runs_beyond = forecast->runs_per_cell.back();
    }
    for (const Member& m : state.members) {
      if (m.scope == s)
        evidence.members.push_back(evidence_of(state, m));
    }
    outcomes.push_back(decide_verdict(evidence));
    names.push_back(state.scopes[s].name);
  }
  outcomes.push_back(overall_verdict(outcomes, names));
  return outcomes;
}

// e-Holm over `log_e` (members with no unit carry e = 1); true where rejected at alpha.
std::vector<bool> e_holm_rejects(const std::vector<double>& log_e, double alpha) {
  const std::vector<double> adjusted = stats::e_holm_adjusted(log_e);
  std::vector<bool> out(adjusted.size());
  for (std::size_t i = 0; i < adjusted.size(); ++i)
    out[i] = adjusted[i] >= std::log(1.0 / alpha);
  return out;
}

// Scopes: each setup with units (the study's setup order), then "all" when several, with the
// strategies every setup has.
std::vector<ScopeDef> scopes_of(const StudyData& data, const UnitBook& book) {
  std::vector<ScopeDef> scopes;
  for (const core::Setup& setup : data.setups) {
    ScopeDef scope;
    scope.name = setup.key();
    scope.setups = {setup.key()};
    for (const core::StrategyId& strategy : data.strategies) {
      const bool has = std::any_of(book.units.begin(), book.units.end(), [&](const Unit& u) {
        return u.setup == scope.name && u.strategy == strategy;
      });
      if (has)
        scope.strategies.push_back(strategy);
    }
    if (!scope.strategies.empty())
      scopes.push_back(std::move(scope));
  }
  if (scopes.size() > 1) {
    ScopeDef all;
    all.name = "all";
    for (const ScopeDef& s : scopes)
      all.setups.push_back(s.name);
    for (const core::StrategyId& strategy : data.strategies) {
      const bool everywhere = std::all_of(scopes.begin(), scopes.end(), [&](const ScopeDef& s) {
        return std::find(s.strategies.begin(), s.strategies.end(), strategy) != s.strategies.end();
      });
      if (everywhere)
        all.strategies.push_back(strategy);
    }
    if (!all.strategies.empty())
      scopes.push_back(std::move(all));
  }
  return scopes;
}

// A new member before the study's record fixes it: the sim reference it is measured against, its
// margin (from the options' rule) and its betting scale, in the metric's unit.
Member new_member(const StudyData& data, const ScopeDef& scope, std::size_t s, Metric metric,
                  MemberKind kind, int g, int a, int b, const std::vector<double>& means,
                  double sigma, const AnytimeOptions& options) {
  const auto groups = static_cast<int>(scope.strategies.size());
  Member m;
  m.scope = s;
  m.metric = metric;
  m.kind = kind;
  m.g = g;
  m.a = a;
  m.b = b;
  // The betting scale: 1.5 sd of a pair difference under the null (√2 σ_w), so that
  // clipping touches only the tails; 1.0 and 1.5 gave the most power on the synthetic
  // world of tests/analysis/anytime_validation_test.cpp, 0.5 and 2 less (the numbers are
  // in docs/validation.md). It never affects validity, only how fast evidence accumulates.
  double reference = 0.0, base = 0.0, scale = 1.5 * std::sqrt(2.0) * sigma;
  if (kind == MemberKind::level) {
    if (g >= 0) {
      reference = means[static_cast<std::size_t>(g)];
    } else {
      reference = 0.0;
      for (double v : means)
        reference += v / static_cast<double>(means.size());
      scale /= std::sqrt(static_cast<double>(groups));
    }
    base = reference;
    m.rule = rule_for(options.margins, metric);
  } else {
    const std::vector<double> effects =
        sim_block_effects(data, scope.setups, scope.strategies[static_cast<std::size_t>(a)],
                          scope.strategies[static_cast<std::size_t>(b)], metric);
    for (double v : effects)
      reference += v / static_cast<double>(effects.size());
    base = (means[static_cast<std::size_t>(a)] + means[static_cast<std::size_t>(b)]) / 2.0;
    scale *= std::sqrt(2.0);
    m.rule =
        rule_for(options.effect_margins.empty() ? options.margins : options.effect_margins, metric);
    if (effects.size() >= 2) {
      // Ask about a sign reversal only of an effect whose sign sim itself shows.
      stats::ExchangeOptions exchange;
      exchange.seed =
          derive_seed(options.seed, "sim-sign|" + scope.name + "|" + metric_name(metric) + "|" +
                                        scope.strategies[static_cast<std::size_t>(a)] + "|" +
                                        scope.strategies[static_cast<std::size_t>(b)]);
      const auto test = stats::ExchangeLevelTest::paired(effects, exchange);
      m.ask_opposite = test.status() == stats::Status::ok && test.p_two_sided() <= options.alpha &&
                       reference != 0.0;
    }
  }
  if (!(scale > 0.0) || !std::isfinite(scale))
    scale = std::max(1e-9, 0.1 * std::abs(base));
  m.margin = m.rule.relative ? m.rule.value * std::abs(base) : m.rule.value;
  m.scale = scale;
  m.reference = reference;
  m.out.key = member_key(scope, m);
  return m;
}

// Margins are fixed at a member's first look: a recorded member takes its margin, scale and
// reference from the study; a new one is recorded at this look (state.new_margins). Then the
// member's sign question and its forecast tally.
void fix_margin(const std::map<std::string, const core::ValidationMarginRecord*>& stored, Member& m,
                State& state) {
  if (const auto it = stored.find(m.out.key); it != stored.end()) {
    m.margin = it->second->margin;
    m.scale = it->second->scale;
    m.reference = it->second->sim_reference;
    if (const auto parsed = margin_from_text(it->second->rule))
      m.rule = *parsed;
  } else if (state.book.new_look) {
    state.new_margins.push_back(
        {m.out.key, m.margin, m.scale, m.reference, margin_text(m.rule), state.book.looks});
  }
  // A sign reversal contradicts only an effect sim shows AND that is at least its margin:
  // a reversal of a smaller effect lies within what the user declared irrelevant (a
  // level shifted by one margin may reverse a near-tie such as labella vs li).
  m.ask_opposite = m.ask_opposite && std::abs(m.reference) >= m.margin;
  m.out.scale = m.scale;
  m.tally = stats::ShiftTally({-m.margin, 0.0, m.margin, -m.reference});
}

// Every member of every scope (per metric: the pooled level when several strategies, each
// strategy's level, each pair's effect), with its margin fixed.
void add_members(const StudyData& data, const core::ValidationLedger& ledger,
                 const AnytimeOptions& options, State& state) {
  std::map<std::string, const core::ValidationMarginRecord*> stored;
  for (const auto& record : ledger.margins)
    stored[record.member] = &record;
  for (std::size_t s = 0; s < state.scopes.size(); ++s) {
    const ScopeDef& scope = state.scopes[s];
    // Within-block residual noise pooled over the scope's setups.
    double rss[kMetricCount] = {0.0, 0.0}, df = 0.0;
    for (const std::string& setup : scope.setups) {
      const SetupNoise& n = state.noise[setup];
      rss[0] += n.rss[0];
      rss[1] += n.rss[1];
      df += n.df;
    }
    const auto groups = static_cast<int>(scope.strategies.size());
    for (Metric metric : kMetrics) {
      const int mi = metric_index(metric);
      const double sigma = df > 0.0 ? std::sqrt(rss[mi] / df) : 0.0;
      std::vector<double> means;
      for (const auto& strategy : scope.strategies)
        means.push_back(sim_mean(data, scope.setups, strategy, metric));
      auto add = [&](MemberKind kind, int g, int a, int b) {
        Member m = new_member(data, scope, s, metric, kind, g, a, b, means, sigma, options);
        fix_margin(stored, m, state);
        state.members.push_back(std::move(m));
      };
      if (groups >= 2)
        add(MemberKind::level, -1, -1, -1);
      for (int g = 0; g < groups; ++g)
        add(MemberKind::level, g, -1, -1);
      for (int a = 0; a < groups; ++a) {
        for (int b = a + 1; b < groups; ++b)
          add(MemberKind::effect, -1, a, b);
      }
    }
  }
  std::sort(state.new_margins.begin(), state.new_margins.end(),
            [](const auto& x, const auto& y) { return x.member < y.member; });
}

// Each member takes the units of `look`: its sequence, tally and running interval grow, its
// e-values are brought up to date. Returns the incomplete blocks met (one per metric).
int add_look_units(State& state, int look, double alpha) {
  int incomplete = 0;
  for (Member& m : state.members) {
    const auto units = member_units(state, m, look, &m.lab_runs, &m.emulated_runs, &incomplete);
    if (units.empty())
      continue;
    for (const auto& x : units) {
      m.sequence.add_unit(x, m.scale);
      m.tally.add_unit(x, m.scale);
    }
    m.running.intersect(m.sequence.confidence_interval(alpha));
    m.log_beyond = member_log_beyond_now(m);
    m.log_differs = m.sequence.log_e_differs(0.0);
    if (m.ask_opposite) {
      m.log_opposite = m.reference > 0 ? m.sequence.log_e_below(-m.reference)
                                       : m.sequence.log_e_above(-m.reference);
    }
    if (!m.inside && m.running.low > -m.margin && m.running.high < m.margin) {
      m.inside = true;
      m.out.inside_since = look;
    }
  }
  return incomplete;
}

// e-Holm over the family of this look: the members with units so far (so that replaying a
// look later gives the rejections it gave then), each "beyond" and each asked "opposite".
void reject_at_look(State& state, int look, double alpha) {
  std::vector<double> beyond_family, differs_family;
  std::vector<std::size_t> in_family;
  for (std::size_t i = 0; i < state.members.size(); ++i) {
    const Member& m = state.members[i];
    if (m.sequence.units() == 0)
      continue;
    in_family.push_back(i);
    beyond_family.push_back(m.log_beyond);
    differs_family.push_back(m.log_differs);
    if (m.ask_opposite)
      beyond_family.push_back(m.log_opposite);
  }
  const std::vector<bool> beyond = e_holm_rejects(beyond_family, alpha);
  const std::vector<bool> differs = e_holm_rejects(differs_family, alpha);
  std::size_t bi = 0;
  for (std::size_t f = 0; f < in_family.size(); ++f) {
    Member& m = state.members[in_family[f]];
    if (beyond[bi++] && !m.beyond) {
      m.beyond = true;
      m.out.beyond_since = look;
    }
    if (m.ask_opposite && beyond[bi++])
      m.opposite = true;
    if (differs[f] && !m.differs) {
      m.differs = true;
      m.out.differs_since = look;
    }
  }
}

// The lab runs up to a look: per scope, per cell (setups × strategies) and whole per cell, and
// the look's total over the setups.
struct LookRuns {
  std::vector<int> runs_now;     // per scope, whole lab runs per cell
  std::vector<double> per_cell;  // per scope
  int lab_runs = 0;
};

LookRuns lab_runs_up_to(const State& state, int look) {
  LookRuns runs;
  runs.runs_now.assign(state.scopes.size(), 0);
  runs.per_cell.assign(state.scopes.size(), 0.0);
  for (std::size_t s = 0; s < state.scopes.size(); ++s) {
    const ScopeDef& scope = state.scopes[s];
    int lab = 0;
    for (const Unit& u : state.book.units) {
      if (u.look <= look &&
          std::find(scope.setups.begin(), scope.setups.end(), u.setup) != scope.setups.end())
        lab += static_cast<int>(u.lab.size());
    }
    if (scope.name != "all" || state.scopes.size() == 1)
      runs.lab_runs += scope.name == "all" ? 0 : lab;
    const double cells = static_cast<double>(scope.setups.size() *
                                             std::max<std::size_t>(1, scope.strategies.size()));
    runs.per_cell[s] = lab / cells;
    runs.runs_now[s] = static_cast<int>(std::floor(runs.per_cell[s]));
  }
  return runs;
}

// A point on each member's path where the look added units.
void add_path_points(State& state, int look, const std::vector<double>& per_cell) {
  for (Member& m : state.members) {
    if (m.sequence.units() == 0)
      continue;
    if (!m.out.path.empty() && m.out.path.back().cells == m.sequence.units())
      continue;  // no new unit at this look
    SequencePoint p;
    p.look = look;
    p.cells = m.sequence.units();
    p.lab_runs_per_cell = per_cell[m.scope];
    p.estimate = m.sequence.estimate();
    p.low = m.running.low;
    p.high = m.running.high;
    p.log_e_beyond = m.log_beyond;
    p.log_e_differs = m.log_differs;
    p.log_e_opposite = m.log_opposite;
    m.out.path.push_back(p);
  }
}

// The look's summary: its lab runs, its record (when/which design) or, for the new look, the
// options' time; its verdicts (state.outcomes_per_look's last). A recorded look that added no
// unit (a fixed-design look) is what its record says: the replay sees nothing there to judge.
LookSummary summarise_look(const State& state, int look, const LookRuns& runs,
                           const core::ValidationLookRecord* record,
                           const AnytimeOptions& options) {
  if (record != nullptr &&
      (record->cells.empty() || record->design == to_string(ValidationDesign::fixed)))
    return look_summary_of(*record);
  LookSummary summary;
  summary.look = look;
  summary.lab_runs = runs.lab_runs;
  double cells_total = 0.0, runs_total = 0.0;
  for (std::size_t s = 0; s < state.scopes.size(); ++s) {
    if (state.scopes[s].name == "all")
      continue;
    cells_total += static_cast<double>(state.scopes[s].strategies.size());
    runs_total += runs.per_cell[s] * static_cast<double>(state.scopes[s].strategies.size());
  }
  summary.lab_runs_per_cell = cells_total > 0 ? runs_total / cells_total : 0.0;
  if (record != nullptr) {
    summary.recorded_at = record->recorded_at;
    summary.design = record->design;
  } else {
    summary.design = to_string(ValidationDesign::anytime);
    summary.is_new = true;
    summary.recorded_at = options.recorded_at;
  }
  const auto& outcomes = state.outcomes_per_look.back();
  for (std::size_t s = 0; s < state.scopes.size(); ++s)
    summary.verdicts.emplace_back(state.scopes[s].name, outcomes[s].verdict);
  summary.verdicts.emplace_back("overall", outcomes.back().verdict);
  return summary;
}

State build_state(const StudyData& data, const core::ValidationLedger& ledger,
                  const AnytimeOptions& options) {
  State state;
  state.alpha = options.alpha;
  state.book = build_units(data, ledger);
  state.scopes = scopes_of(data, state.book);
  for (const ScopeDef& scope : state.scopes) {
    for (const std::string& setup : scope.setups) {
      if (!state.noise.count(setup))
        state.noise[setup] = setup_noise(data, setup);
    }
  }
  add_members(data, ledger, options, state);

  // Replay every look, then the new one: sequences, running intervals, e-Holm, verdicts.
  std::map<int, const core::ValidationLookRecord*> recorded;
  for (const auto& look : ledger.looks)
    recorded[look.look] = &look;
  for (int look = 1; look <= state.book.looks; ++look) {
    const int incomplete = add_look_units(state, look, options.alpha);
    if (look == state.book.looks)
      state.incomplete_blocks = incomplete / kMetricCount;
    reject_at_look(state, look, options.alpha);
    const LookRuns runs = lab_runs_up_to(state, look);
    add_path_points(state, look, runs.per_cell);
    state.outcomes_per_look.push_back(judge(state, runs.runs_now));
    const auto it = recorded.find(look);
    state.looks.push_back(
        summarise_look(state, look, runs, it == recorded.end() ? nullptr : it->second, options));
  }
  return state;
}

// ---- the forecast --------------------------------------------------------------------------

struct ForecastWork {
  std::vector<int> candidates;                  // runs per cell after k sessions, k = 1..
  std::vector<std::vector<int>> conclusive_at;  // [replicate][scope + overall]: k or 0 = never
  int sim_runs = 1;
};

int median_sim_runs(const UnitBook& book) {
  std::vector<int> counts;
  for (const Unit& u : book.units)
    counts.push_back(static_cast<int>(u.sim.size()));
  if (counts.empty())
    return 1;
  std::nth_element(counts.begin(), counts.begin() + static_cast<long>(counts.size() / 2),
                   counts.end());
  return std::max(1, counts[counts.size() / 2]);
}

// The lab runs per cell after k = 1, 2, ... more sessions of forecast_session_runs, up to
// forecast_max_runs, counted from the latest look's whole runs per cell.
std::vector<int> session_candidates(const State& state, const AnytimeOptions& options) {
  int now = std::numeric_limits<int>::max();
  for (const LookSummary& look : state.looks) {
    if (look.look == state.book.looks)
      now = static_cast<int>(std::floor(look.lab_runs_per_cell));
  }
  if (now == std::numeric_limits<int>::max())
    now = 0;
  std::vector<int> candidates;
  for (int runs = now + options.forecast_session_runs; runs <= options.forecast_max_runs;
       runs += options.forecast_session_runs)
    candidates.push_back(runs);
  return candidates;
}

// A level the pseudo lab is drawn from: an estimate and its standard error (metric unit).
struct Level {
  double mean = 0.0, se = 0.0;
};
using LevelKey = std::tuple<std::string, core::StrategyId, int>;  // setup, strategy, metric index

// Each setup's current estimate per strategy and metric and its standard error, from the unit
// means: the pseudo lab's level is drawn from them per pseudo campaign, so the forecast
// carries what the lab runs so far leave open (at 5 runs per cell, a lot).
std::map<LevelKey, Level> lab_levels(const UnitBook& book) {
  std::map<LevelKey, std::vector<double>> unit_means;
  for (const Unit& u : book.units) {
    for (int mi = 0; mi < kMetricCount; ++mi) {
      const auto& pairs = u.pairs[mi];
      if (pairs.empty())
        continue;
      double sum = 0.0;
      for (double x : pairs)
        sum += x;
      unit_means[{u.setup, u.strategy, mi}].push_back(sum / static_cast<double>(pairs.size()));
    }
  }
  std::map<LevelKey, Level> levels;
  for (const auto& [key, means] : unit_means) {
    const auto n = static_cast<double>(means.size());
    double mean = 0.0, squares = 0.0;
    for (double v : means)
      mean += v / n;
    for (double v : means)
      squares += (v - mean) * (v - mean);
    levels[key] = {mean, means.size() > 1 ? std::sqrt(squares / (n - 1.0) / n) : 0.0};
  }
  return levels;
}

// Which member takes which pseudo unit of a setup.
struct Route {
  std::size_t member = 0;
  int g = -1, a = -1, b = -1;  // local strategy indices in the setup (g = -1, a = -1: pooled)
  std::vector<int> pooled;     // pooled: the local strategies of the member's scope
  std::size_t metric = 0;
};

struct SetupRoutes {
  const SetupNoise* noise = nullptr;
  std::vector<int> level_slot;  // [g * kMetricCount + mi] -> index into `levels`, or -1
  std::size_t strategies = 0;
  std::vector<Route> routes;
};

// Routes precomputed once (no string work inside the replicates): per setup, its residual
// noise, each strategy's level slot, and which member takes which pseudo unit.
struct ForecastRoutes {
  std::vector<Level> levels;
  std::vector<SetupRoutes> setups;
};

// Member mIndex's route through the setup of `setup_scope`; none when the member takes no unit
// there (another setup, or a strategy the setup lacks).
std::optional<Route> route_of(const State& state, std::size_t mIndex, const ScopeDef& setup_scope) {
  const Member& m = state.members[mIndex];
  const ScopeDef& scope = state.scopes[m.scope];
  const std::string& setup = setup_scope.setups[0];
  if (std::find(scope.setups.begin(), scope.setups.end(), setup) == scope.setups.end())
    return std::nullopt;
  const auto local = [&](int index) {  // the member scope's strategy in this setup
    const auto& id = scope.strategies[static_cast<std::size_t>(index)];
    const auto it = std::find(setup_scope.strategies.begin(), setup_scope.strategies.end(), id);
    return it == setup_scope.strategies.end()
               ? -1
               : static_cast<int>(it - setup_scope.strategies.begin());
  };
  Route route;
  route.member = mIndex;
  route.metric = static_cast<std::size_t>(metric_index(m.metric));
  if (m.kind == MemberKind::level && m.g >= 0) {
    route.g = local(m.g);
    if (route.g < 0)
      return std::nullopt;
  } else if (m.kind == MemberKind::level) {
    for (std::size_t gi = 0; gi < scope.strategies.size(); ++gi) {
      const int g = local(static_cast<int>(gi));
      if (g >= 0)
        route.pooled.push_back(g);
    }
    if (route.pooled.empty())
      return std::nullopt;
  } else {
    route.a = local(m.a);
    route.b = local(m.b);
    if (route.a < 0 || route.b < 0)
      return std::nullopt;
  }
  return route;
}

ForecastRoutes forecast_routes(const State& state, const std::map<LevelKey, Level>& bias) {
  ForecastRoutes out;
  for (const ScopeDef& setup_scope : state.scopes) {
    if (setup_scope.setups.size() != 1 || setup_scope.name == "all")
      continue;
    const std::string& setup = setup_scope.setups[0];
    SetupRoutes routes;
    routes.noise = &state.noise.at(setup);
    if (routes.noise->residuals.empty())
      continue;
    routes.strategies = setup_scope.strategies.size();
    for (const auto& strategy : setup_scope.strategies) {
      for (int mi = 0; mi < kMetricCount; ++mi) {
        const auto found = bias.find({setup, strategy, mi});
        if (found == bias.end()) {
          routes.level_slot.push_back(-1);
        } else {
          routes.level_slot.push_back(static_cast<int>(out.levels.size()));
          out.levels.push_back(found->second);
        }
      }
    }
    for (std::size_t mIndex = 0; mIndex < state.members.size(); ++mIndex) {
      if (auto route = route_of(state, mIndex, setup_scope))
        routes.routes.push_back(std::move(*route));
    }
    out.setups.push_back(std::move(routes));
  }
  return out;
}

// This pseudo campaign's levels: N(estimate, se²), Box–Muller from the replicate's stream.
std::vector<double> draw_levels(const std::vector<Level>& levels, stats::Xoshiro256& random) {
  std::vector<double> level(levels.size());
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double u1 = 1.0 - random.uniform(), u2 = random.uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.141592653589793 * u2);
    level[i] = levels[i].mean + levels[i].se * z;
  }
  return level;
}

// One replicate's claims so far, per member: the forecast tallies and what they established.
struct PseudoClaims {
  std::vector<stats::ShiftTally> tallies;
  std::vector<char> lo_hit, hi_hit, beyond, opposite;
};

PseudoClaims claims_now(const State& state) {
  PseudoClaims claims;
  for (const Member& m : state.members) {
    claims.tallies.push_back(m.tally);
    claims.lo_hit.push_back(m.inside);
    claims.hi_hit.push_back(m.inside);
    claims.beyond.push_back(m.beyond);
    claims.opposite.push_back(m.opposite);
  }
  return claims;
}

// One pseudo instance of a setup: per strategy a lab residual and `runs` sim residuals, shifted
// by the strategy's pseudo level, into x[(g * kMetricCount + mi) * runs + j] (pair differences).
void draw_pseudo_block(const SetupRoutes& setup, const std::vector<double>& level, std::size_t runs,
                       stats::Xoshiro256& random, std::vector<double>& x) {
  const auto& residuals = setup.noise->residuals;
  for (std::size_t g = 0; g < setup.strategies; ++g) {
    const auto& lab = residuals[random.below(residuals.size())];
    for (std::size_t j = 0; j < runs; ++j) {
      const auto& sim = residuals[random.below(residuals.size())];
      for (std::size_t mi = 0; mi < kMetricCount; ++mi) {
        const int slot = setup.level_slot[g * kMetricCount + mi];
        const double shift = slot < 0 ? 0.0 : level[static_cast<std::size_t>(slot)];
        x[(g * kMetricCount + mi) * runs + j] = shift + lab[mi] - sim[mi];
      }
    }
  }
}

// Each routed member takes its unit of the pseudo instance x into its tally.
void add_block_units(const State& state, const SetupRoutes& setup, std::size_t runs,
                     const std::vector<double>& x, std::vector<double>& unit,
                     std::vector<stats::ShiftTally>& tallies) {
  const auto at_x = [&](int g, std::size_t mi, std::size_t j) {
    return x[(static_cast<std::size_t>(g) * kMetricCount + mi) * runs + j];
  };
  for (const Route& route : setup.routes) {
    for (std::size_t j = 0; j < runs; ++j) {
      if (route.g >= 0) {
        unit[j] = at_x(route.g, route.metric, j);
      } else if (route.a >= 0) {
        unit[j] = at_x(route.a, route.metric, j) - at_x(route.b, route.metric, j);
      } else {
        double sum = 0.0;
        for (int g : route.pooled)
          sum += at_x(g, route.metric, j);
        unit[j] = sum / static_cast<double>(route.pooled.size());
      }
    }
    tallies[route.member].add_unit(unit, state.members[route.member].scale);
  }
}

// Claims after a pseudo session: inside (both one-sided tests at 2/alpha) and e-Holm over the
// members with units for beyond and opposite.
void update_claims(const State& state, double log_inside, double alpha, PseudoClaims& c) {
  std::vector<double> family;
  for (std::size_t i = 0; i < state.members.size(); ++i) {
    const Member& m = state.members[i];
    c.lo_hit[i] = c.lo_hit[i] || c.tallies[i].log_e_above(0) >= log_inside;
    c.hi_hit[i] = c.hi_hit[i] || c.tallies[i].log_e_below(2) >= log_inside;
    if (c.tallies[i].units() == 0)
      continue;
    family.push_back(c.tallies[i].log_e_outside(0, 2));
    if (m.ask_opposite)
      family.push_back(m.reference > 0 ? c.tallies[i].log_e_below(3) : c.tallies[i].log_e_above(3));
  }
  const std::vector<bool> rejected = e_holm_rejects(family, alpha);
  std::size_t fi = 0;
  for (std::size_t i = 0; i < state.members.size(); ++i) {
    if (c.tallies[i].units() == 0)
      continue;
    c.beyond[i] = c.beyond[i] || rejected[fi++];
    if (state.members[i].ask_opposite)
      c.opposite[i] = c.opposite[i] || rejected[fi++];
  }
}

// at[s] = k for each scope (and overall, last) first conclusive after pseudo session k.
void mark_conclusive(const State& state, const PseudoClaims& c, int k, std::vector<int>& at) {
  const int scopes = static_cast<int>(state.scopes.size());
  bool any_contradicted = false, all_not_invalidated = true;
  for (int s = 0; s < scopes; ++s) {
    bool contradicted = false, all_inside = true;
    for (std::size_t i = 0; i < state.members.size(); ++i) {
      const Member& m = state.members[i];
      if (static_cast<int>(m.scope) != s)
        continue;
      contradicted = contradicted || c.beyond[i] || c.opposite[i];
      if (m.kind == MemberKind::level)
        all_inside = all_inside && c.lo_hit[i] && c.hi_hit[i];
    }
    const bool conclusive = contradicted || all_inside;
    if (conclusive && at[static_cast<std::size_t>(s)] == 0)
      at[static_cast<std::size_t>(s)] = k;
    any_contradicted = any_contradicted || contradicted;
    all_not_invalidated = all_not_invalidated && !contradicted && all_inside;
  }
  if ((any_contradicted || all_not_invalidated) && at.back() == 0)
    at.back() = k;
}

// One pseudo campaign r: up to `sessions` pseudo sessions (every setup, forecast_session_runs new
// instances, every strategy), each followed by the claims; at: the session each scope became
// conclusive after (0 = never).
void run_replicate(const State& state, const ForecastRoutes& plan, const AnytimeOptions& options,
                   int sessions, int sim_runs, std::uint64_t seed, int r, std::vector<int>& at) {
  stats::Xoshiro256 random(seed, static_cast<std::uint64_t>(r));
  const std::vector<double> level = draw_levels(plan.levels, random);
  PseudoClaims claims = claims_now(state);
  const double log_inside = std::log(2.0 / options.alpha);
  const auto runs = static_cast<std::size_t>(sim_runs);
  std::vector<double> x, unit(runs);  // x[(g * kMetricCount + mi) * runs + j]
  for (int k = 1; k <= sessions; ++k) {
    for (const SetupRoutes& setup : plan.setups) {
      x.assign(setup.strategies * kMetricCount * runs, 0.0);
      for (int i = 0; i < options.forecast_session_runs; ++i) {
        draw_pseudo_block(setup, level, runs, random, x);
        add_block_units(state, setup, runs, x, unit, claims.tallies);
      }
    }
    update_claims(state, log_inside, options.alpha, claims);
    mark_conclusive(state, claims, k, at);
    if (std::all_of(at.begin(), at.end(), [](int v) { return v > 0; }))
      break;  // every scope decided: later sessions change no answer
  }
}

ForecastWork run_forecast(const State& state, const AnytimeOptions& options) {
  ForecastWork work;
  const int scopes = static_cast<int>(state.scopes.size());
  if (scopes == 0 || options.forecast_replicates <= 0 || options.forecast_session_runs <= 0)
    return work;
  work.sim_runs = options.forecast_sim_runs_per_cell.value_or(median_sim_runs(state.book));
  work.candidates = session_candidates(state, options);
  const int sessions = static_cast<int>(work.candidates.size());
  const std::uint64_t seed = derive_seed(options.seed, "forecast");
  work.conclusive_at.assign(static_cast<std::size_t>(options.forecast_replicates),
                            std::vector<int>(static_cast<std::size_t>(scopes + 1), 0));
  const ForecastRoutes plan = forecast_routes(state, lab_levels(state.book));
  // Replicates on worker threads; each writes only its own row from its own stream, so the
  // forecast does not depend on the thread count.
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int r = next.fetch_add(1); r < options.forecast_replicates; r = next.fetch_add(1))
      run_replicate(state, plan, options, sessions, work.sim_runs, seed, r,
                    work.conclusive_at[static_cast<std::size_t>(r)]);
  };
  std::vector<std::thread> pool;
  const int threads = std::min(worker_threads(options.threads), options.forecast_replicates);
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool)
    thread.join();
  return work;
}

Forecast forecast_from(const State& state, const ForecastWork& work, int replicates) {
  Forecast forecast;
  for (const ScopeDef& s : state.scopes)
    forecast.scopes.push_back(s.name);
  forecast.scopes.push_back("overall");
  forecast.runs_per_cell = work.candidates;
  forecast.replicates = replicates;
  forecast.sim_runs_per_cell = work.sim_runs;
  for (std::size_t s = 0; s < forecast.scopes.size(); ++s) {
    std::vector<double> chance;
    std::optional<int> needed;
    for (std::size_t k = 0; k < work.candidates.size(); ++k) {
      int hits = 0;
      for (const auto& at : work.conclusive_at)
        hits += at[s] > 0 && at[s] <= static_cast<int>(k) + 1 ? 1 : 0;
      const double share =
          work.conclusive_at.empty()
              ? 0.0
              : static_cast<double>(hits) / static_cast<double>(work.conclusive_at.size());
      chance.push_back(share);
      if (!needed && share >= 0.8)
        needed = work.candidates[k];
    }
    forecast.chance_conclusive.push_back(std::move(chance));
    forecast.runs_needed.push_back(needed);
  }
  return forecast;
}

}  // namespace

std::string to_string(ValidationDesign design) {
  return design == ValidationDesign::fixed ? "fixed" : "anytime";
}

std::string look_summary_json_text(const LookSummary& look) {
  nlohmann::json verdicts = nlohmann::json::array();
  for (const auto& [scope, verdict] : look.verdicts)
    verdicts.push_back({{"scope", scope}, {"verdict", to_string(verdict)}});
  nlohmann::json out{{"look", look.look},
                     {"design", look.design},
                     {"lab_runs", look.lab_runs},
                     {"verdicts", verdicts}};
  // A count per cell is finite; null keeps the text JSON should it ever not be.
  out["lab_runs_per_cell"] = std::isfinite(look.lab_runs_per_cell)
                                 ? nlohmann::json(look.lab_runs_per_cell)
                                 : nlohmann::json(nullptr);
  return out.dump();
}

LookSummary look_summary_of(const core::ValidationLookRecord& record) {
  LookSummary summary;
  summary.look = record.look;
  summary.recorded_at = record.recorded_at;
  summary.design = record.design;
  summary.lab_runs = record.lab_runs;
  summary.lab_runs_per_cell = record.lab_runs_per_cell;
  // The verdicts its summary_json holds (none when it holds none or is not JSON).
  const nlohmann::json json = nlohmann::json::parse(record.summary_json, nullptr, false);
  if (!json.is_object() || !json.contains("verdicts") || !json["verdicts"].is_array())
    return summary;
  for (const nlohmann::json& row : json["verdicts"]) {
    if (!row.is_object() || !row.contains("scope") || !row.contains("verdict") ||
        !row["scope"].is_string() || !row["verdict"].is_string())
      continue;
    const std::string text = row["verdict"].get<std::string>();
    for (Verdict verdict :
         {Verdict::not_invalidated, Verdict::contradicted, Verdict::inconclusive}) {
      if (to_string(verdict) == text)
        summary.verdicts.emplace_back(row["scope"].get<std::string>(), verdict);
    }
  }
  return summary;
}

std::optional<ValidationDesign> design_from_name(const std::string& name) {
  if (name == "anytime")
    return ValidationDesign::anytime;
  if (name == "fixed")
    return ValidationDesign::fixed;
  return std::nullopt;
}

AnytimeResult validate_anytime(const StudyData& data, const core::ValidationLedger& ledger,
                               const AnytimeOptions& options) {
  State state = build_state(data, ledger, options);
  AnytimeResult result;
  result.lab_runs_waiting = state.book.lab_runs_waiting;
  result.incomplete_blocks = state.incomplete_blocks;
  result.replaced_runs = state.book.replaced_runs;
  for (const ScopeDef& s : state.scopes)
    result.scopes.push_back(s.name);
  if (state.scopes.empty()) {
    result.outcomes.push_back(overall_verdict({}, {}));
    result.looks = state.looks;
    return result;
  }
  // "need ≈ n lab runs per cell": the forecast, for the scopes still inconclusive.
  std::vector<VerdictOutcome> outcomes = state.outcomes_per_look.back();
  const bool undecided = std::any_of(outcomes.begin(), outcomes.end(), [](const auto& o) {
    return o.verdict == Verdict::inconclusive;
  });
  if (undecided && options.forecast_replicates > 0) {
    const Forecast forecast =
        forecast_from(state, run_forecast(state, options), options.forecast_replicates);
    std::vector<int> runs_now(state.scopes.size(), 0);
    for (std::size_t s = 0; s < state.scopes.size(); ++s) {
      if (!state.members.empty()) {
        for (const Member& m : state.members) {
          if (m.scope == s && !m.out.path.empty())
            runs_now[s] = static_cast<int>(std::floor(m.out.path.back().lab_runs_per_cell));
        }
      }
    }
    std::vector<VerdictOutcome> judged = judge(state, runs_now, &forecast);
    outcomes = std::move(judged);
  }
  result.outcomes = outcomes;
  for (Member& m : state.members) {
    m.out.evidence = evidence_of(state, m);
    result.members.push_back(m.out);
  }
  result.looks = state.looks;
  result.new_margins = state.new_margins;
  if (state.book.new_look) {
    core::ValidationLookRecord look;
    look.look = state.book.looks;
    look.design = "anytime";
    look.recorded_at = options.recorded_at;
    for (const LookSummary& summary : state.looks) {
      if (summary.look == look.look) {
        look.lab_runs = summary.lab_runs;
        look.lab_runs_per_cell = summary.lab_runs_per_cell;
        look.summary_json = look_summary_json_text(summary);
      }
    }
    for (const Unit& u : state.book.units) {
      if (u.look != look.look)
        continue;
      core::ValidationCellRecord cell;
      cell.setup = u.setup;
      cell.strategy = u.strategy;
      cell.instance_id = u.instance;
      for (const RunRecord* r : u.lab)
        cell.lab_run_ids.push_back(r->run_id);
      for (const RunRecord* r : u.sim)
        cell.sim_run_ids.push_back(r->run_id);
      std::sort(cell.lab_run_ids.begin(), cell.lab_run_ids.end());
      std::sort(cell.sim_run_ids.begin(), cell.sim_run_ids.end());
      look.cells.push_back(std::move(cell));
    }
    std::sort(look.cells.begin(), look.cells.end(), [](const auto& x, const auto& y) {
      return std::tie(x.setup, x.strategy, x.instance_id) <
             std::tie(y.setup, y.strategy, y.instance_id);
    });
    result.new_look = std::move(look);
  }
  // Say plainly what a short sequence cannot do (docs/validation.md, "What 5 lab runs per cell
  // can decide"): with fewer than 9 units even lab runs all on one side leave it unbounded.
  {
    int short_members = 0;
    for (const Member& m : state.members)
      short_members += m.sequence.units() < 9 ? 1 : 0;
    if (short_members > 0)
      result.notes.push_back(
          std::to_string(short_members) + " of " + std::to_string(state.members.size()) +
          " members have fewer than 9 matched cells or blocks: an anytime-valid interval stays "
          "unbounded there whatever the lab runs show (a sign-flip e-value of n cells is at most "
          "2^n), so nothing is decided on them before about 9 lab runs per cell");
  }
  if (result.lab_runs_waiting > 0)
    result.notes.push_back(std::to_string(result.lab_runs_waiting) +
                           " lab runs wait for a sim run on their instance that no earlier look "
                           "used: a second lab run on a cell needs a sim run of its own (preylab "
                           "plan proposes instances that have none yet)");
  if (result.incomplete_blocks > 0)
    result.notes.push_back(std::to_string(result.incomplete_blocks) +
                           " instance blocks are left out of the pooled level and the effects: "
                           "their strategies' lab runs came in different looks");
  if (result.replaced_runs > 0)
    result.notes.push_back(std::to_string(result.replaced_runs) +
                           " runs of recorded looks are no longer in the study (replaced): the "
                           "earlier looks are rebuilt without them");
  return result;
}

Forecast forecast_sessions(const StudyData& data, const core::ValidationLedger& ledger,
                           const AnytimeOptions& options) {
  const State state = build_state(data, ledger, options);
  return forecast_from(state, run_forecast(state, options), options.forecast_replicates);
}

}  // namespace preylab::analysis
