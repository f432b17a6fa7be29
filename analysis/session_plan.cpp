#include "analysis/session_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "stats/rng.hpp"

namespace preylab::analysis {

namespace {

// "4x0.01|efficiency|level|labella" -> (metric, kind); nullopt when not a member key.
std::optional<std::pair<Metric, MemberKind>> member_of_key(const std::string& key) {
  const auto first = key.find('|');
  if (first == std::string::npos)
    return std::nullopt;
  const auto second = key.find('|', first + 1);
  if (second == std::string::npos)
    return std::nullopt;
  const auto third = key.find('|', second + 1);
  const auto metric = metric_from_name(key.substr(first + 1, second - first - 1));
  const std::string kind =
      key.substr(second + 1, third == std::string::npos ? std::string::npos : third - second - 1);
  if (!metric || (kind != "level" && kind != "effect"))
    return std::nullopt;
  return std::make_pair(*metric, kind == "level" ? MemberKind::level : MemberKind::effect);
}

bool same_margin(const Margin& a, const Margin& b) {
  return a.relative == b.relative && a.value == b.value;
}

// The rule every recorded member of (metric, kind) has, when they all agree.
std::optional<Margin> common_rule(const core::ValidationLedger& ledger, Metric metric,
                                  MemberKind kind) {
  std::optional<Margin> rule;
  for (const core::ValidationMarginRecord& record : ledger.margins) {
    const auto member = member_of_key(record.member);
    if (!member || member->first != metric || member->second != kind)
      continue;
    const auto parsed = margin_from_text(record.rule);
    if (!parsed || (rule && !same_margin(*rule, *parsed)))
      return std::nullopt;
    rule = parsed;
  }
  return rule;
}

std::string percent_text(double chance) {
  return std::to_string(static_cast<int>(std::lround(100.0 * chance))) + " %";
}

// Fisher–Yates with the project's generator, so the order is the same on every platform.
template <typename T>
void seeded_shuffle(std::vector<T>& items, std::uint64_t seed, std::uint64_t stream) {
  stats::Xoshiro256 random(seed, stream);
  for (std::size_t i = items.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(random.below(i));
    std::swap(items[i - 1], items[j]);
  }
}

// The chance at the first candidate (after the next session), when the forecast tries one.
std::optional<double> chance_next(const Forecast& forecast, std::size_t scope) {
  if (scope >= forecast.chance_conclusive.size() || forecast.chance_conclusive[scope].empty())
    return std::nullopt;
  return forecast.chance_conclusive[scope].front();
}

std::optional<int> needed_of(const Forecast& forecast, std::size_t scope) {
  return scope < forecast.runs_needed.size() ? forecast.runs_needed[scope] : std::nullopt;
}

// Scope s's verdict now and what `forecast` says of it; s = result.scopes.size() is "overall"
// (not forecast when the verdict has no scope).
ScopeChance forecast_chance(const AnytimeResult& result, const Forecast& forecast, std::size_t s) {
  const bool overall = s == result.scopes.size();
  ScopeChance chance;
  chance.scope = overall ? "overall" : result.scopes[s];
  chance.verdict = (overall ? result.outcomes.back() : result.outcomes[s]).verdict;
  if (!result.scopes.empty()) {
    chance.chance_after_session = chance_next(forecast, s);
    chance.runs_needed = needed_of(forecast, s);
  }
  return chance;
}

// The verdicts as validate_anytime words them when it runs the forecast itself ("need ≈ n",
// "need more than 80"): the same evidence, judged with the forecast's runs needed, so that the
// forecast runs once (tests/analysis/session_plan_test.cpp keeps the two equal).
std::vector<VerdictOutcome> outcomes_with_forecast(const AnytimeResult& result,
                                                   const Forecast& forecast) {
  const bool undecided =
      std::any_of(result.outcomes.begin(), result.outcomes.end(),
                  [](const auto& o) { return o.verdict == Verdict::inconclusive; });
  if (!undecided || result.scopes.empty() || forecast.replicates <= 0)
    return result.outcomes;
  std::vector<VerdictOutcome> judged;
  for (std::size_t s = 0; s < result.scopes.size(); ++s) {
    ScopeEvidence evidence;
    evidence.scope = result.scopes[s];
    if (s < forecast.scopes.size() && forecast.scopes[s] == result.scopes[s])
      evidence.runs_needed = forecast.runs_needed[s];
    if (!evidence.runs_needed && !forecast.runs_per_cell.empty())
      evidence.runs_beyond = forecast.runs_per_cell.back();  // "need more than 80"
    for (const SequenceMember& m : result.members) {
      if (m.evidence.scope != result.scopes[s])
        continue;
      evidence.members.push_back(m.evidence);
      if (!m.path.empty())
        evidence.runs_now = static_cast<int>(std::floor(m.path.back().lab_runs_per_cell));
    }
    judged.push_back(decide_verdict(evidence));
  }
  judged.push_back(overall_verdict(judged, result.scopes));
  return judged;
}

}  // namespace

std::string to_string(SetupStatus status) {
  switch (status) {
    case SetupStatus::no_lab_runs:
      return "no lab runs";
    case SetupStatus::inconclusive:
      return "inconclusive";
    case SetupStatus::conclusive:
      return "conclusive";
  }
  return "inconclusive";
}

void apply_recorded_margins(const core::ValidationLedger& ledger, AnytimeOptions& options) {
  bool effects_differ = false;
  std::map<Metric, Margin> levels, effects;
  for (Metric metric : kMetrics) {
    if (const auto rule = common_rule(ledger, metric, MemberKind::level))
      levels[metric] = *rule;
    if (const auto rule = common_rule(ledger, metric, MemberKind::effect))
      effects[metric] = *rule;
  }
  for (const auto& [metric, rule] : levels)
    options.margins[metric] = rule;
  for (Metric metric : kMetrics) {
    const auto effect = effects.find(metric);
    if (effect == effects.end())
      continue;
    const auto level = options.margins.find(metric);
    const Margin level_rule =
        level == options.margins.end() ? default_margin(metric) : level->second;
    effects_differ = effects_differ || !same_margin(effect->second, level_rule);
  }
  if (!effects_differ)
    return;
  // AnytimeOptions takes effect rules for every metric or none: fill the others from the levels.
  for (Metric metric : kMetrics) {
    const auto effect = effects.find(metric);
    const auto level = options.margins.find(metric);
    options.effect_margins[metric] = effect != effects.end()          ? effect->second
                                     : level != options.margins.end() ? level->second
                                                                      : default_margin(metric);
  }
}

namespace {

// What the study holds, per setup key: sim runs per (setup, strategy, instance) cell, the
// strategies with sim and with lab runs, the instances with sim runs, and the (setup, instance)
// pairs a lab run has used already (recorded in the ledger or in the study).
struct StudyInventory {
  std::map<std::tuple<std::string, core::StrategyId, std::string>, int> sim_runs;
  std::map<std::string, std::set<core::StrategyId>> sim_strategies, lab_strategies;
  std::map<std::string, std::set<std::string>> sim_instances;
  std::set<LabInstance> used;
};

StudyInventory inventory_of(const StudyData& data, const std::set<LabInstance>& lab_instances) {
  StudyInventory inventory;
  inventory.used = lab_instances;
  for (const RunRecord& run : data.runs) {
    const std::string key = run.setup.key();
    if (run.source == core::RunSource::sim) {
      ++inventory.sim_runs[{key, run.strategy, run.instance_id}];
      inventory.sim_strategies[key].insert(run.strategy);
      inventory.sim_instances[key].insert(run.instance_id);
    } else {
      inventory.lab_strategies[key].insert(run.strategy);
      inventory.used.emplace(key, run.instance_id);
    }
  }
  return inventory;
}

// The set stored under `key`, empty when there is none.
template <typename T>
const std::set<T>& set_of(const std::map<std::string, std::set<T>>& sets, const std::string& key) {
  static const std::set<T> none;
  const auto it = sets.find(key);
  return it == sets.end() ? none : it->second;
}

// The setups the session covers: those asked for (each must have sim runs), else every setup
// with lab and sim runs, else (no lab run yet, noted) every setup with sim runs; sorted, once each.
std::vector<core::Setup> setups_to_plan(const StudyData& data, const StudyInventory& inventory,
                                        const PlanOptions& options,
                                        std::vector<std::string>& notes) {
  std::vector<core::Setup> chosen = options.setups;
  for (const core::Setup& setup : chosen) {
    if (!inventory.sim_strategies.count(setup.key()))
      throw std::invalid_argument("the study has no sim run of setup " + setup.key());
  }
  if (chosen.empty()) {
    for (const core::Setup& setup : data.setups) {
      if (inventory.lab_strategies.count(setup.key()) &&
          inventory.sim_strategies.count(setup.key()))
        chosen.push_back(setup);
    }
  }
  if (chosen.empty()) {
    for (const core::Setup& setup : data.setups) {
      if (inventory.sim_strategies.count(setup.key()))
        chosen.push_back(setup);
    }
    if (!chosen.empty())
      notes.push_back(
          "the study has no lab run yet: every setup with sim runs is planned, and there is no "
          "verdict to forecast");
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

// The verdicts now, validate's own forecast (its "need ≈ n") and one forecast per K of the
// sim-runs comparison.
struct PlanForecasts {
  AnytimeResult result;  // its outcomes worded with `main`
  Forecast main;
  std::vector<int> candidates;  // K (sim runs per new cell): ascending, once each, K >= 1
  std::vector<Forecast> per_k;  // one per candidate
  int forecasts_run = 0;        // a K equal to the main forecast's reuses it
  int max_runs = 80;            // lab runs per cell the forecasts try at most
};

std::vector<int> sim_runs_candidates(std::vector<int> candidates) {
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  candidates.erase(
      std::remove_if(candidates.begin(), candidates.end(), [](int k) { return k < 1; }),
      candidates.end());
  return candidates;
}

// Each forecast spreads its replicates over the threads and is deterministic, so the plan does
// not depend on them.
PlanForecasts run_plan_forecasts(const StudyData& data, const core::ValidationLedger& ledger,
                                 const PlanOptions& options) {
  AnytimeOptions anytime;
  apply_recorded_margins(ledger, anytime);
  anytime.seed = options.seed;
  anytime.forecast_replicates = options.replicates;
  anytime.forecast_session_runs = options.runs_per_cell;
  anytime.threads = options.threads;
  AnytimeOptions verdicts_only = anytime;
  verdicts_only.forecast_replicates = 0;  // its forecast is `main` below, run once
  PlanForecasts f;
  f.result = validate_anytime(data, ledger, verdicts_only);
  f.main = forecast_sessions(data, ledger, anytime);
  f.result.outcomes = outcomes_with_forecast(f.result, f.main);
  f.forecasts_run = 1;
  f.max_runs = anytime.forecast_max_runs;
  f.candidates = sim_runs_candidates(options.sim_runs_candidates);
  for (const int k : f.candidates) {
    // validate's forecast assumes the study's median sim runs per new cell (one in a campaign):
    // that K is the very same forecast.
    if (k == f.main.sim_runs_per_cell) {
      f.per_k.push_back(f.main);
      continue;
    }
    AnytimeOptions with_k = anytime;
    with_k.forecast_sim_runs_per_cell = k;
    f.per_k.push_back(forecast_sessions(data, ledger, with_k));
    ++f.forecasts_run;
  }
  return f;
}

// plan.scopes: every scope's verdict now and its chance after the session, then "overall"; and
// whether the session covers every setup the verdict has (the forecast's pseudo sessions add lab
// runs to all of them).
void add_scope_chances(const PlanForecasts& f, const std::vector<core::Setup>& chosen,
                       SessionPlan& plan) {
  const AnytimeResult& result = f.result;
  for (std::size_t s = 0; s < result.scopes.size(); ++s) {
    ScopeChance chance = forecast_chance(result, f.main, s);
    chance.headline = result.outcomes[s].headline;
    plan.scopes.push_back(std::move(chance));
  }
  ScopeChance overall = forecast_chance(result, f.main, result.scopes.size());
  overall.headline = result.outcomes.back().headline;
  overall.runs_needed = result.outcomes.back().runs_needed;
  plan.scopes.push_back(std::move(overall));
  for (const std::string& scope : result.scopes) {
    if (scope == "all")
      continue;
    const bool planned = std::any_of(chosen.begin(), chosen.end(),
                                     [&](const core::Setup& s) { return s.key() == scope; });
    if (!planned)
      plan.forecast_covers_session = false;
  }
  if (!plan.forecast_covers_session) {
    plan.notes.push_back(
        "the session leaves out setups the verdict has: the forecast's pseudo sessions add lab "
        "runs to every one of them, so the chances of 'all' and 'overall' are those of a session "
        "that also covers them");
  }
}

// The setup's strategies: the study's, in its order, with sim runs of the setup and, once the
// setup has lab runs, with lab runs too.
std::vector<core::StrategyId> session_strategies(const StudyData& data,
                                                 const StudyInventory& inventory,
                                                 const std::string& key) {
  const auto& sim = set_of(inventory.sim_strategies, key);
  const auto& lab = set_of(inventory.lab_strategies, key);
  std::vector<core::StrategyId> strategies;
  for (const core::StrategyId& strategy : data.strategies) {
    if (sim.count(strategy) && (lab.empty() || lab.count(strategy)))
      strategies.push_back(strategy);
  }
  return strategies;
}

// The instances the session can use (sim runs of every strategy, no lab run yet): their count
// into sp.instances_available, and up to runs_per_cell of them, in a seeded order, into
// sp.instances.
void choose_instances(const StudyInventory& inventory, const PlanOptions& options, SetupPlan& sp) {
  const std::string key = sp.setup.key();
  std::vector<std::string> available;
  for (const std::string& instance : set_of(inventory.sim_instances, key)) {
    if (inventory.used.count({key, instance}))
      continue;
    const bool complete =
        std::all_of(sp.strategies.begin(), sp.strategies.end(), [&](const auto& g) {
          return inventory.sim_runs.count({key, g, instance}) > 0;
        });
    if (complete)
      available.push_back(instance);
  }
  sp.instances_available = static_cast<int>(available.size());
  seeded_shuffle(available, derive_seed(options.seed, "plan|instances|" + key), 0);
  available.resize(
      std::min<std::size_t>(available.size(), static_cast<std::size_t>(options.runs_per_cell)));
  sp.instances = available;
}

// The fewest sim runs of a planned cell (0 when nothing is planned).
int fewest_sim_runs(const StudyInventory& inventory, const SetupPlan& sp) {
  const std::string key = sp.setup.key();
  int fewest = 0;
  for (const std::string& instance : sp.instances) {
    for (const core::StrategyId& strategy : sp.strategies) {
      const int n = inventory.sim_runs.at({key, strategy, instance});
      fewest = fewest == 0 ? n : std::min(fewest, n);
    }
  }
  return fewest;
}

// Why the setup stands where it does in the session's order, in plain words.
std::string setup_reason(const SetupPlan& sp, int forecast_max_runs, int runs_per_cell) {
  std::string reason;
  switch (sp.status) {
    case SetupStatus::no_lab_runs:
      reason = "no lab runs yet: this session starts its validation (no verdict to forecast)";
      break;
    case SetupStatus::inconclusive:
      reason =
          sp.headline + "; " +
          (sp.chance_after_session ? percent_text(*sp.chance_after_session) +
                                         " chance of a conclusive verdict after this session"
                                   : "the forecast tries no session beyond " +
                                         std::to_string(forecast_max_runs) + " lab runs per cell");
      break;
    case SetupStatus::conclusive:
      reason = "already " + to_string(*sp.verdict) +
               " (conclusive): planned last, its verdict needs no more lab runs";
      break;
  }
  if (sp.instances_available == 0) {
    reason +=
        "; no instance left with sim runs of every strategy and no lab run (simulate "
        "new instances first)";
  } else if (sp.instances_available < runs_per_cell) {
    reason += "; only " + std::to_string(sp.instances_available) + " of " +
              std::to_string(runs_per_cell) +
              " instances left with sim runs of every strategy and no lab run";
  }
  return reason;
}

// One setup of the session: its strategies, its instances, its verdict now and the chance after
// the session (plan.scopes, the setup's own scope; none without lab runs), and why.
SetupPlan plan_setup(const core::Setup& setup, const StudyData& data,
                     const StudyInventory& inventory, const SessionPlan& plan,
                     std::size_t verdict_scopes, const PlanOptions& options) {
  SetupPlan sp;
  sp.setup = setup;
  sp.strategies = session_strategies(data, inventory, setup.key());
  choose_instances(inventory, options, sp);
  sp.sim_runs_per_cell = fewest_sim_runs(inventory, sp);
  const auto scopes_end = plan.scopes.begin() + static_cast<std::ptrdiff_t>(verdict_scopes);
  const auto it = std::find_if(plan.scopes.begin(), scopes_end,
                               [&](const ScopeChance& c) { return c.scope == setup.key(); });
  if (it != scopes_end) {
    sp.verdict = it->verdict;
    sp.headline = it->headline;
    sp.chance_after_session = it->chance_after_session;
    sp.runs_needed = it->runs_needed;
    sp.status =
        it->verdict == Verdict::inconclusive ? SetupStatus::inconclusive : SetupStatus::conclusive;
  }
  sp.reason = setup_reason(sp, plan.forecast_max_runs, options.runs_per_cell);
  return sp;
}

// Furthest from conclusive first: no lab run yet, then inconclusive by lowest chance, then the
// conclusive ones; the study's setup order breaks ties (std::stable_sort keeps it).
void order_furthest_from_conclusive(std::vector<SetupPlan>& setups) {
  std::stable_sort(setups.begin(), setups.end(), [](const SetupPlan& a, const SetupPlan& b) {
    const auto rank = [](const SetupPlan& p) {
      const int group = p.status == SetupStatus::no_lab_runs    ? 0
                        : p.status == SetupStatus::inconclusive ? 1
                                                                : 2;
      return std::make_pair(group, p.chance_after_session.value_or(0.0));
    };
    return rank(a) < rank(b);
  });
}

// plan.runs: setup by setup, one block per instance; the strategies in a seeded order per block,
// so a drift over the session (batteries, light) does not favour one strategy.
void schedule_runs(std::uint64_t seed, SessionPlan& plan) {
  for (const SetupPlan& sp : plan.setups) {
    const std::string key = sp.setup.key();
    for (std::size_t b = 0; b < sp.instances.size(); ++b) {
      std::vector<core::StrategyId> order = sp.strategies;
      seeded_shuffle(order, derive_seed(seed, "plan|order|" + key), b);
      for (const core::StrategyId& strategy : order)
        plan.runs.push_back({sp.setup, strategy, sp.instances[b], static_cast<int>(b) + 1});
    }
  }
}

// The scopes inconclusive now that some K brings within the forecast's reach (a scope out of
// reach with every K would make every K look alike): 1 per scope; the others are named in
// plan.out_of_reach.
std::vector<char> reachable_scopes(const PlanForecasts& f, SessionPlan& plan) {
  const AnytimeResult& result = f.result;
  std::vector<char> reachable(result.scopes.size(), 0);
  for (std::size_t s = 0; s < result.scopes.size(); ++s) {
    if (result.outcomes[s].verdict != Verdict::inconclusive)
      continue;
    for (const Forecast& forecast : f.per_k)
      reachable[s] = reachable[s] || needed_of(forecast, s).has_value();
    if (!reachable[s])
      plan.out_of_reach.push_back(result.scopes[s]);
  }
  return reachable;
}

// What K sim runs per cell bring: validate's "need ≈ n" — the largest over the reachable scopes —
// unless one of them is beyond the forecast's reach, and the overall chance after the session.
SimRunsOption sim_runs_option(const AnytimeResult& result, const Forecast& forecast, int k,
                              const std::vector<char>& reachable, bool any_out_of_reach) {
  SimRunsOption option;
  option.sim_runs_per_cell = k;
  for (std::size_t s = 0; s < result.scopes.size(); ++s) {
    ScopeChance chance = forecast_chance(result, forecast, s);
    if (reachable[s]) {
      if (!chance.runs_needed) {
        option.beyond_reach = true;
      } else if (!option.runs_needed || *chance.runs_needed > *option.runs_needed) {
        option.runs_needed = chance.runs_needed;
        option.deciding_scope = chance.scope;
      }
    }
    option.scopes.push_back(std::move(chance));
  }
  const bool any_reachable =
      std::any_of(reachable.begin(), reachable.end(), [](char r) { return r; });
  if (!any_reachable)
    option.beyond_reach = any_out_of_reach;
  if (option.beyond_reach) {
    option.runs_needed.reset();
    option.deciding_scope.clear();
  }
  ScopeChance overall = forecast_chance(result, forecast, result.scopes.size());
  option.chance_after_session = overall.chance_after_session;
  option.scopes.push_back(std::move(overall));
  return option;
}

// plan.recommended_sim_runs and plan.recommendation, in plain words, from plan.sim_runs: the
// smallest K within one session (runs_per_cell lab runs per cell) of the fewest lab runs needed.
void recommend_sim_runs(bool has_verdict, int runs_per_cell, SessionPlan& plan) {
  const bool undecided = std::any_of(plan.scopes.begin(), plan.scopes.end() - 1, [](const auto& s) {
    return s.verdict == Verdict::inconclusive;
  });
  if (plan.sim_runs.empty()) {
    plan.recommendation = "no sim runs per cell compared";
    return;
  }
  if (!has_verdict) {
    plan.recommendation = "no verdict to forecast yet (no lab run): sim runs per cell not compared";
    return;
  }
  if (!undecided) {
    plan.recommended_sim_runs = plan.sim_runs.front().sim_runs_per_cell;
    plan.recommendation =
        "every verdict is conclusive already: more sim runs per cell change "
        "nothing; " +
        std::to_string(*plan.recommended_sim_runs) + " is enough";
    return;
  }
  constexpr int kBeyond = std::numeric_limits<int>::max() / 2;
  const auto need = [&](const SimRunsOption& o) { return o.runs_needed.value_or(kBeyond); };
  const auto fewest = std::min_element(
      plan.sim_runs.begin(), plan.sim_runs.end(),
      [&](const SimRunsOption& a, const SimRunsOption& b) { return need(a) < need(b); });
  const int best = need(*fewest);
  // The smallest K within one session of the best (the best itself at the latest).
  const SimRunsOption& o =
      *std::find_if(plan.sim_runs.begin(), plan.sim_runs.end(),
                    [&](const SimRunsOption& k) { return need(k) <= best + runs_per_cell; });
  plan.recommended_sim_runs = o.sim_runs_per_cell;
  if (best == kBeyond) {
    plan.recommendation =
        "no K of those compared brings an 80 % chance of a conclusive verdict within " +
        std::to_string(plan.forecast_max_runs) +
        " lab runs per cell: more sim runs do not change that; " +
        std::to_string(o.sim_runs_per_cell) + " is enough";
  } else {
    plan.recommendation = std::to_string(o.sim_runs_per_cell) + " sim run" +
                          (o.sim_runs_per_cell == 1 ? "" : "s") + " per cell: need ≈ " +
                          std::to_string(need(o)) + " lab runs per cell (" + o.deciding_scope +
                          "), within one session (" + std::to_string(runs_per_cell) +
                          " runs per cell) of the fewest (" + std::to_string(best) + ", with " +
                          std::to_string(fewest->sim_runs_per_cell) + ")";
  }
  if (!plan.out_of_reach.empty()) {
    std::string names;
    for (const std::string& scope : plan.out_of_reach)
      names += (names.empty() ? "" : ", ") + scope;
    plan.recommendation += "; beyond " + std::to_string(plan.forecast_max_runs) +
                           " lab runs per cell with any K: " + names;
  }
}

}  // namespace

SessionPlan plan_session(const StudyData& data, const core::ValidationLedger& ledger,
                         const std::set<LabInstance>& lab_instances, const PlanOptions& options) {
  if (options.runs_per_cell < 1)
    throw std::invalid_argument("the session needs at least 1 run per cell");
  SessionPlan plan;
  plan.runs_per_cell = options.runs_per_cell;
  const StudyInventory inventory = inventory_of(data, lab_instances);
  const std::vector<core::Setup> chosen = setups_to_plan(data, inventory, options, plan.notes);

  const PlanForecasts f = run_plan_forecasts(data, ledger, options);
  plan.forecasts = f.forecasts_run;
  plan.forecast_replicates = f.main.replicates;
  plan.forecast_sim_runs_per_cell = f.main.sim_runs_per_cell;
  plan.forecast_max_runs = f.max_runs;
  if (!f.result.looks.empty())
    plan.lab_runs_per_cell_now = f.result.looks.back().lab_runs_per_cell;
  add_scope_chances(f, chosen, plan);

  for (const core::Setup& setup : chosen)
    plan.setups.push_back(
        plan_setup(setup, data, inventory, plan, f.result.scopes.size(), options));
  order_furthest_from_conclusive(plan.setups);
  schedule_runs(options.seed, plan);

  const std::vector<char> reachable = reachable_scopes(f, plan);
  for (std::size_t i = 0; i < f.candidates.size(); ++i)
    plan.sim_runs.push_back(sim_runs_option(f.result, f.per_k[i], f.candidates[i], reachable,
                                            !plan.out_of_reach.empty()));
  recommend_sim_runs(!f.result.scopes.empty(), options.runs_per_cell, plan);
  return plan;
}

}  // namespace preylab::analysis
