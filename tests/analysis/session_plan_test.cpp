// `preylab plan`'s computation (analysis/session_plan.hpp) on synthetic studies: the instances
// proposed have sim runs and no lab run, every strategy runs on each, the plan is the same for a
// seed and any thread count, chances are probabilities, setups come furthest from conclusive
// first, and more sim runs per cell never ask for more lab runs than one sim run does (beyond
// the forecast's noise).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "analysis/session_plan.hpp"
#include "core/table.hpp"
#include "tests/support/run_records.hpp"

namespace preylab::analysis {
namespace {

const core::Setup kBusy{4, 0.01};
const core::Setup kSparse{4, 0.005};
const core::Setup kUntested{6, 0.01};
const std::vector<std::string> kStrategies{"alliance", "labella", "li"};
constexpr double kEfficiency[] = {6.0, 8.0, 8.5};
constexpr double kCaptured[] = {20.0, 28.0, 29.0};

std::string instance_name(const core::Setup& setup, int i) {
  return "p" + core::number_text(setup.prey_probability) + "-s" + std::to_string(1000 + i);
}

RunRecord record(core::RunSource source, const core::Setup& setup, const std::string& strategy,
                 int instance, int copy, double efficiency, double captured) {
  RunRecord r =
      test_support::run_record(source, setup, strategy, instance_name(setup, instance), copy);
  r.metrics.efficiency_prey_per_duty_h = efficiency;
  r.metrics.retrieved_prey = static_cast<int>(std::lround(captured));
  return r;
}

// Runs of every strategy on instances [first, first + count) of `setup`; lab runs shifted by
// `shift` (a fraction of the strategy's mean); `noise` scales the run-to-run spread.
void add_runs(StudyData& data, std::mt19937_64& random, const core::Setup& setup, int first,
              int count, core::RunSource source, double shift, int copy, double noise_sd = 1.0) {
  std::normal_distribution<double> noise(0.0, 1.0);
  const double scale = setup.prey_probability / 0.01;
  for (int i = first; i < first + count; ++i) {
    std::mt19937_64 instance_random(static_cast<std::uint64_t>(i) * 7919u + 17u);
    std::normal_distribution<double> instance_noise(0.0, 1.0);
    const double busy = instance_noise(instance_random);
    for (std::size_t g = 0; g < kStrategies.size(); ++g) {
      const double lab = source == core::RunSource::real ? shift : 0.0;
      const double e =
          scale * kEfficiency[g] * (1.0 + lab) + 0.5 * busy + 0.6 * noise_sd * noise(random);
      const double c =
          scale * kCaptured[g] * (1.0 + lab) + 2.0 * busy + 2.0 * noise_sd * noise(random);
      data.runs.push_back(record(source, setup, kStrategies[g], i, copy, e, c));
    }
  }
}

// Two setups with 40 sim blocks and 5 lab blocks each (instances 0-4), and one with sim only.
StudyData study(std::uint64_t seed, double shift = 0.0, double noise_sd = 1.0) {
  StudyData data;
  data.strategies = kStrategies;
  data.setups = {kSparse, kBusy, kUntested};
  std::mt19937_64 random(seed);
  for (const core::Setup& setup : {kSparse, kBusy, kUntested}) {
    add_runs(data, random, setup, 0, 40, core::RunSource::sim, 0.0, 0, noise_sd);
  }
  add_runs(data, random, kSparse, 0, 5, core::RunSource::real, shift, 0, noise_sd);
  add_runs(data, random, kBusy, 0, 5, core::RunSource::real, shift, 0, noise_sd);
  std::sort(data.runs.begin(), data.runs.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.run_id < b.run_id; });
  return data;
}

PlanOptions quick(int runs_per_cell = 5) {
  PlanOptions options;
  options.runs_per_cell = runs_per_cell;
  options.replicates = 40;
  options.threads = 2;
  return options;
}

TEST(SessionPlan, ProposesUnusedInstancesWithSimRunsAndEveryStrategyOnEach) {
  const StudyData data = study(1);
  // A discarded lab run on instance 7 of the busy setup: StudyData does not hold it.
  const std::set<LabInstance> discarded{{kBusy.key(), instance_name(kBusy, 7)}};
  const SessionPlan plan = plan_session(data, {}, discarded, quick());
  // Default setups: those with lab runs.
  ASSERT_EQ(plan.setups.size(), 2u);
  EXPECT_EQ(plan.runs.size(), 2u * 3u * 5u);
  std::set<std::pair<std::string, std::string>> sim_cells, lab_instances;
  for (const RunRecord& r : data.runs) {
    if (r.source == core::RunSource::sim)
      sim_cells.emplace(r.setup.key() + "|" + r.strategy, r.instance_id);
    else
      lab_instances.emplace(r.setup.key(), r.instance_id);
  }
  std::map<std::pair<std::string, std::string>, std::multiset<std::string>> blocks;
  for (const PlannedRun& run : plan.runs) {
    EXPECT_TRUE(sim_cells.count({run.setup.key() + "|" + run.strategy, run.instance_id}))
        << run.instance_id << " has no sim run of " << run.strategy;
    EXPECT_FALSE(lab_instances.count({run.setup.key(), run.instance_id}))
        << run.instance_id << " has a lab run already";
    EXPECT_FALSE(discarded.count({run.setup.key(), run.instance_id}))
        << run.instance_id << " has a discarded lab run";
    blocks[{run.setup.key(), run.instance_id}].insert(run.strategy);
  }
  EXPECT_EQ(blocks.size(), 10u);
  for (const auto& [block, strategies] : blocks) {
    EXPECT_EQ(strategies, std::multiset<std::string>(kStrategies.begin(), kStrategies.end()))
        << block.second;
  }
  for (const SetupPlan& sp : plan.setups) {
    EXPECT_EQ(sp.instances.size(), 5u);
    EXPECT_EQ(sp.strategies, kStrategies);
    EXPECT_EQ(sp.sim_runs_per_cell, 1);
    EXPECT_EQ(sp.instances_available, sp.setup == kBusy ? 34 : 35);
  }
  // Runs come setup by setup in the plan's order, block by block: block b is every strategy on
  // the setup's b-th instance.
  std::size_t i = 0;
  for (const SetupPlan& sp : plan.setups) {
    for (std::size_t b = 0; b < sp.instances.size(); ++b) {
      for (std::size_t g = 0; g < sp.strategies.size(); ++g, ++i) {
        ASSERT_LT(i, plan.runs.size());
        EXPECT_EQ(plan.runs[i].setup, sp.setup);
        EXPECT_EQ(plan.runs[i].block, static_cast<int>(b) + 1);
        EXPECT_EQ(plan.runs[i].instance_id, sp.instances[b]);
      }
    }
  }
  EXPECT_EQ(i, plan.runs.size());
}

TEST(SessionPlan, SameSeedSamePlanForAnyThreadCount) {
  const StudyData data = study(2);
  PlanOptions one = quick();
  one.threads = 1;
  const SessionPlan a = plan_session(data, {}, {}, one);
  const SessionPlan b = plan_session(data, {}, {}, quick());
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].instance_id, b.runs[i].instance_id);
    EXPECT_EQ(a.runs[i].strategy, b.runs[i].strategy);
  }
  ASSERT_EQ(a.scopes.size(), b.scopes.size());
  for (std::size_t s = 0; s < a.scopes.size(); ++s) {
    EXPECT_EQ(a.scopes[s].chance_after_session, b.scopes[s].chance_after_session);
    EXPECT_EQ(a.scopes[s].runs_needed, b.scopes[s].runs_needed);
  }
  ASSERT_EQ(a.sim_runs.size(), b.sim_runs.size());
  for (std::size_t k = 0; k < a.sim_runs.size(); ++k)
    EXPECT_EQ(a.sim_runs[k].runs_needed, b.sim_runs[k].runs_needed);
  EXPECT_EQ(a.recommended_sim_runs, b.recommended_sim_runs);
  // Another seed takes other instances.
  PlanOptions other = quick();
  other.seed = 99;
  const SessionPlan c = plan_session(data, {}, {}, other);
  std::set<std::string> first, second;
  for (const auto& r : a.runs)
    first.insert(r.instance_id);
  for (const auto& r : c.runs)
    second.insert(r.instance_id);
  EXPECT_NE(first, second);
}

TEST(SessionPlan, ChancesAreProbabilitiesAndTheOrderIsFurthestFromConclusiveFirst) {
  const StudyData data = study(3, 0.05);
  PlanOptions options = quick();
  options.setups = {kBusy, kSparse, kUntested};
  const SessionPlan plan = plan_session(data, {}, {}, options);
  ASSERT_EQ(plan.setups.size(), 3u);
  // The setup without lab runs has no verdict and comes first.
  EXPECT_EQ(plan.setups.front().setup, kUntested);
  EXPECT_EQ(plan.setups.front().status, SetupStatus::no_lab_runs);
  EXPECT_FALSE(plan.setups.front().chance_after_session);
  // Scopes: both setups, all, overall.
  ASSERT_EQ(plan.scopes.size(), 4u);
  EXPECT_EQ(plan.scopes.back().scope, "overall");
  for (const ScopeChance& s : plan.scopes) {
    ASSERT_TRUE(s.chance_after_session) << s.scope;
    EXPECT_GE(*s.chance_after_session, 0.0);
    EXPECT_LE(*s.chance_after_session, 1.0);
  }
  for (const SimRunsOption& k : plan.sim_runs) {
    for (const ScopeChance& s : k.scopes) {
      ASSERT_TRUE(s.chance_after_session);
      EXPECT_GE(*s.chance_after_session, 0.0);
      EXPECT_LE(*s.chance_after_session, 1.0);
    }
  }
  int last_group = -1;
  double last_chance = -1.0;
  for (const SetupPlan& sp : plan.setups) {
    const int group = sp.status == SetupStatus::no_lab_runs    ? 0
                      : sp.status == SetupStatus::inconclusive ? 1
                                                               : 2;
    EXPECT_GE(group, last_group);
    if (group == 1 && last_group == 1) {
      EXPECT_GE(*sp.chance_after_session, last_chance);
    }
    if (group == 1)
      last_chance = *sp.chance_after_session;
    last_group = group;
    EXPECT_FALSE(sp.reason.empty());
  }
  // The forecast covers every setup the verdict has.
  EXPECT_TRUE(plan.forecast_covers_session);
  options.setups = {kBusy};
  const SessionPlan partial = plan_session(data, {}, {}, options);
  EXPECT_FALSE(partial.forecast_covers_session);
  EXPECT_EQ(partial.runs.size(), 15u);
}

TEST(SessionPlan, MoreSimRunsPerCellNeverNeedMoreLabRunsThanOneBeyondNoise) {
  for (std::uint64_t seed : {4u, 5u}) {
    // Lab runs 2 % off sim, spread small enough for some verdicts to be within the forecast's
    // reach.
    const StudyData data = study(seed, 0.02, 0.4);
    PlanOptions options = quick();
    options.replicates = 60;
    const SessionPlan plan = plan_session(data, {}, {}, options);
    ASSERT_EQ(plan.sim_runs.size(), 4u);
    EXPECT_EQ(plan.sim_runs.front().sim_runs_per_cell, 1);
    constexpr int kBeyond = 1000;  // beyond what the forecast tries
    const SimRunsOption& one = plan.sim_runs.front();
    bool some_within_reach = false;
    for (const SimRunsOption& k : plan.sim_runs) {
      ASSERT_EQ(k.scopes.size(), one.scopes.size());
      for (std::size_t s = 0; s < k.scopes.size(); ++s) {
        const int with_k = k.scopes[s].runs_needed.value_or(kBeyond);
        const int with_one = one.scopes[s].runs_needed.value_or(kBeyond);
        some_within_reach = some_within_reach || with_k < kBeyond;
        // One session of noise: each forecast is 60 pseudo continuations of 5-run steps.
        EXPECT_LE(with_k, with_one + options.runs_per_cell)
            << "K = " << k.sim_runs_per_cell << ", " << k.scopes[s].scope;
      }
    }
    EXPECT_TRUE(some_within_reach);
    // The recommendation: the smallest K within one session of the fewest lab runs.
    ASSERT_TRUE(plan.recommended_sim_runs);
    const auto need = [&](const SimRunsOption& k) { return k.runs_needed.value_or(kBeyond); };
    int best = kBeyond;
    for (const SimRunsOption& k : plan.sim_runs)
      best = std::min(best, need(k));
    for (const SimRunsOption& k : plan.sim_runs) {
      if (k.sim_runs_per_cell == *plan.recommended_sim_runs) {
        EXPECT_LE(need(k), best + options.runs_per_cell);
      }
      if (k.sim_runs_per_cell < *plan.recommended_sim_runs) {
        EXPECT_GT(need(k), best + options.runs_per_cell);
      }
    }
  }
}

TEST(SessionPlan, VerdictsAndNeedAreValidatesOwn) {
  // N = 5 runs per cell and the same seed and replicates: validate's "need ≈ n" exactly, for
  // scopes within the forecast's reach and beyond it ("need more than 80").
  bool within = false, beyond = false;
  for (const double noise_sd : {0.4, 1.0, 2.0}) {
    const StudyData data = study(9, 0.03, noise_sd);
    const SessionPlan plan = plan_session(data, {}, {}, quick());
    AnytimeOptions options;
    options.forecast_replicates = quick().replicates;
    options.forecast_session_runs = 5;
    const AnytimeResult validated = validate_anytime(data, {}, options);
    ASSERT_EQ(plan.scopes.size(), validated.outcomes.size());
    for (std::size_t s = 0; s < plan.scopes.size(); ++s) {
      EXPECT_EQ(plan.scopes[s].verdict, validated.outcomes[s].verdict) << plan.scopes[s].scope;
      EXPECT_EQ(plan.scopes[s].headline, validated.outcomes[s].headline) << plan.scopes[s].scope;
      within = within || validated.outcomes[s].runs_needed.has_value();
      beyond = beyond || validated.outcomes[s].runs_beyond > 0;
    }
    // The main forecast is forecast_sessions' own.
    const Forecast forecast = forecast_sessions(data, {}, options);
    for (std::size_t s = 0; s + 1 < plan.scopes.size(); ++s) {
      EXPECT_EQ(plan.scopes[s].runs_needed, forecast.runs_needed[s]);
      ASSERT_FALSE(forecast.chance_conclusive[s].empty());
      EXPECT_EQ(*plan.scopes[s].chance_after_session, forecast.chance_conclusive[s].front());
    }
    EXPECT_EQ(plan.forecasts, 4);  // the main one is K = 1's
  }
  EXPECT_TRUE(within);
  EXPECT_TRUE(beyond);
}

TEST(SessionPlan, FewerInstancesThanAsked) {
  StudyData data = study(6);
  // Lab runs on instances 0-37 of the busy setup leave 2.
  std::mt19937_64 random(7);
  add_runs(data, random, kBusy, 5, 33, core::RunSource::real, 0.0, 0);
  const SessionPlan plan = plan_session(data, {}, {}, quick());
  const auto busy = std::find_if(plan.setups.begin(), plan.setups.end(),
                                 [](const SetupPlan& s) { return s.setup == kBusy; });
  ASSERT_NE(busy, plan.setups.end());
  EXPECT_EQ(busy->instances_available, 2);
  EXPECT_EQ(busy->instances.size(), 2u);
  EXPECT_NE(busy->reason.find("only 2 of 5"), std::string::npos) << busy->reason;
  EXPECT_EQ(plan.runs.size(), 3u * (5u + 2u));
}

TEST(SessionPlan, UsesTheMarginRulesTheStudyRecorded) {
  core::ValidationLedger ledger;
  ledger.margins.push_back({"4x0.01|efficiency|level|*", 0.4, 1.0, 8.0, "5%", 1});
  ledger.margins.push_back({"4x0.01|efficiency|level|li", 0.42, 1.0, 8.5, "5%", 1});
  ledger.margins.push_back({"4x0.01|captured_prey|level|li", 3.0, 1.0, 29.0, "3", 1});
  ledger.margins.push_back({"4x0.01|captured_prey|effect|labella|li", 3.0, 1.0, -1.0, "3", 1});
  AnytimeOptions options;
  apply_recorded_margins(ledger, options);
  ASSERT_TRUE(options.margins.count(Metric::efficiency));
  EXPECT_TRUE(options.margins[Metric::efficiency].relative);
  EXPECT_DOUBLE_EQ(options.margins[Metric::efficiency].value, 0.05);
  ASSERT_TRUE(options.margins.count(Metric::captured_prey));
  EXPECT_FALSE(options.margins[Metric::captured_prey].relative);
  EXPECT_TRUE(options.effect_margins.empty());  // the effect rule is the level rule
  // Disagreeing rules leave the default.
  ledger.margins.push_back({"4x0.005|efficiency|level|li", 0.2, 1.0, 4.0, "10%", 1});
  AnytimeOptions mixed;
  apply_recorded_margins(ledger, mixed);
  EXPECT_FALSE(mixed.margins.count(Metric::efficiency));
}

TEST(SessionPlan, RefusesASetupWithoutSimRuns) {
  const StudyData data = study(8);
  PlanOptions options = quick();
  options.setups = {core::Setup{10, 0.02}};
  EXPECT_THROW((void)plan_session(data, {}, {}, options), std::invalid_argument);
  options.setups.clear();
  options.runs_per_cell = 0;
  EXPECT_THROW((void)plan_session(data, {}, {}, options), std::invalid_argument);
}

}  // namespace
}  // namespace preylab::analysis
