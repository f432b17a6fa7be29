// The family of checks that can contradict the simulator, and the verdict rule
// (analysis/sim_real_checks.hpp, analysis/verdict.hpp). Data are synthetic RunRecords whose
// metrics are drawn here, so every expectation follows from how they were drawn.
#include "analysis/sim_real_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "analysis/verdict.hpp"
#include "stats/rng.hpp"

namespace preylab::analysis {
namespace {

const std::vector<core::StrategyId> kStrategies{"alliance", "labella", "li"};
const std::map<std::string, double> kCapture{{"alliance", 20.0}, {"labella", 28.0}, {"li", 29.0}};

struct World {
  double real_offset = 0.0;                    // prey per run added to every real run
  std::map<std::string, std::string> relabel;  // real runs of key are reported as value
  double noise = 2.0;                          // prey per run, run-to-run spread
};

RunRecord record(core::RunSource source, const core::Setup& setup, const std::string& strategy,
                 int instance, double captured) {
  RunRecord run;
  run.source = source;
  run.emulated = source == core::RunSource::real;
  run.setup = setup;
  run.strategy = strategy;
  run.instance_id = "p-" + std::to_string(instance);
  run.run_id = core::to_string(source) + ":" + setup.key() + ":" + strategy + ":" + run.instance_id;
  run.metrics.retrieved_prey = static_cast<int>(std::lround(std::max(0.0, captured)));
  run.metrics.colony_duty_time_s = 7200.0;
  run.metrics.efficiency_prey_per_duty_h = run.metrics.retrieved_prey / 2.0;
  return run;
}

// 40 sim blocks per setup; real runs on the first `real_n` instances.
StudyData study(const World& world, int real_n, std::uint64_t seed) {
  StudyData data;
  data.strategies = kStrategies;
  stats::Xoshiro256 random(seed);
  const auto normal = [&] {  // Box–Muller
    const double u = 1.0 - random.uniform(), v = random.uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  };
  for (const core::Setup& setup : {core::Setup{4, 0.005}, core::Setup{4, 0.01}}) {
    data.setups.push_back(setup);
    for (int i = 0; i < 40; ++i) {
      const double instance_effect = 4.0 * normal();  // more or fewer prey on this instance
      for (const std::string& strategy : kStrategies) {
        const double level = kCapture.at(strategy) * setup.prey_probability / 0.01;
        data.runs.push_back(record(core::RunSource::sim, setup, strategy, i,
                                   level + instance_effect + world.noise * normal()));
        if (i < real_n) {
          const auto it = world.relabel.find(strategy);
          const std::string label = it == world.relabel.end() ? strategy : it->second;
          data.runs.push_back(
              record(core::RunSource::real, setup, label, i,
                     level + instance_effect + world.noise * normal() + world.real_offset));
        }
      }
    }
  }
  return data;
}

const std::vector<Scope> kScopes{{"4x0.005", {core::Setup{4, 0.005}}},
                                 {"4x0.01", {core::Setup{4, 0.01}}},
                                 {"all", {core::Setup{4, 0.005}, core::Setup{4, 0.01}}}};

bool contradicted(const SimRealChecks& checks, const std::string& scope) {
  for (const FamilyTest& member : checks.family)
    if (member.scope == scope && member.rejected)
      return true;
  return false;
}

TEST(SimRealChecks, MatchesCellsAndReportsLevelsPerStrategyAndPooled) {
  SimRealCheckOptions options;
  const SimRealChecks checks = check_sim_against_real(study({}, 5, 1), kScopes, options);
  // 3 scopes × 2 metrics × (pooled + 3 strategies).
  ASSERT_EQ(checks.levels.size(), 24u);
  const LevelCheck& pooled = checks.levels.front();
  EXPECT_EQ(pooled.scope, "4x0.005");
  EXPECT_FALSE(pooled.strategy.has_value());
  EXPECT_EQ(pooled.cells, 15);
  EXPECT_EQ(pooled.real_runs, 15);
  EXPECT_EQ(pooled.emulated_runs, 15);
  EXPECT_EQ(checks.levels[1].cells, 5);
  EXPECT_NEAR(pooled.margin, 0.10 * pooled.sim_mean, 1e-12);  // default margin: 10 % of sim
  EXPECT_EQ(checks.effects.size(), 6u);
  EXPECT_EQ(checks.effects.front().pairs.size(), 3u);
  EXPECT_EQ(checks.family.size(), 12u);  // 3 scopes × 2 metrics × {level, effects}
  EXPECT_EQ(checks.unmatched_real_runs, 0);
  // Five cells per strategy cannot bound a two-sided interval (2/32 > 0.05).
  EXPECT_TRUE(std::isinf(checks.levels[1].ci_low));
}

TEST(SimRealChecks, AWorldWhoseRobotsCaptureFewerPreyIsContradictedInPlainWords) {
  World slower;
  slower.real_offset = -6.0;
  const SimRealChecks checks = check_sim_against_real(study(slower, 10, 2), kScopes, {});
  EXPECT_TRUE(contradicted(checks, "all"));
  bool said = false;
  for (const FamilyTest& member : checks.family) {
    if (member.scope == "all" && member.kind == CheckKind::level &&
        member.metric == Metric::captured_prey) {
      EXPECT_TRUE(member.rejected);
      EXPECT_NE(member.sentence.find("emulated robots capture"), std::string::npos);
      EXPECT_NE(member.sentence.find("fewer than sim on the same instances"), std::string::npos);
      EXPECT_EQ(member.sentence.find("real robots"), std::string::npos);
      said = true;
    }
  }
  EXPECT_TRUE(said);
}

TEST(SimRealChecks, SwappedLabelsAreAnEffectsContradictionEvenAtFiveRunsPerCell) {
  World swapped;
  swapped.relabel = {{"alliance", "labella"}, {"labella", "li"}, {"li", "alliance"}};
  const SimRealChecks checks = check_sim_against_real(study(swapped, 5, 3), kScopes, {});
  bool effects_rejected = false;
  for (const FamilyTest& member : checks.family)
    effects_rejected |= member.kind == CheckKind::effects && member.rejected;
  EXPECT_TRUE(effects_rejected);
}

// A verdict is a test: on a world equal to sim the family rejects in at most about alpha of
// studies (Holm over the whole family), at N = 5 and N = 20.
TEST(SimRealChecks, EqualWorldFalseAlarmRateIsAtMostAlpha) {
  SimRealCheckOptions options;
  options.resamples = 2000;
  for (int n : {5, 20}) {
    int alarms = 0;
    const int replicates = 60;
    for (int r = 0; r < replicates; ++r) {
      options.seed = 500 + static_cast<std::uint64_t>(r);
      const SimRealChecks checks = check_sim_against_real(
          study({}, n, 9000 + static_cast<std::uint64_t>(r)), kScopes, options);
      bool any = false;
      for (const FamilyTest& member : checks.family)
        any |= member.rejected;
      alarms += any ? 1 : 0;
    }
    // Binomial(60, 0.05) exceeds 9 with probability < 0.2 %.
    EXPECT_LE(alarms, 9) << "N = " << n;
  }
}

TEST(SimRealChecks, PredictedRankBiserialIntervalIsNeverAPointForOneSignedSim) {
  const std::vector<double> sim(40, 3.0);  // every sim block favours a
  const auto [low, high] = predicted_rank_biserial_interval(sim, 5, 4000, 7);
  EXPECT_LT(low, 1.0);  // the other sign stays possible at n = 5
  EXPECT_DOUBLE_EQ(high, 1.0);
  std::vector<double> mixed;
  for (int i = 0; i < 40; ++i)
    mixed.push_back(i % 2 ? 1.0 + i : -1.0 - i);
  const auto [mlow, mhigh] = predicted_rank_biserial_interval(mixed, 5, 4000, 7);
  EXPECT_LT(mlow, -0.5);
  EXPECT_GT(mhigh, 0.5);
}

TEST(Margins, ParseAbsoluteAndRelative) {
  EXPECT_EQ(margin_from_text("3")->value, 3.0);
  EXPECT_FALSE(margin_from_text("3")->relative);
  EXPECT_DOUBLE_EQ(margin_from_text("12.5%")->value, 0.125);
  EXPECT_TRUE(margin_from_text("12.5%")->relative);
  EXPECT_FALSE(margin_from_text("-1"));
  EXPECT_FALSE(margin_from_text("abc"));
  EXPECT_FALSE(margin_from_text("%"));
  EXPECT_EQ(margin_text(*margin_from_text("10%")), "10%");
}

TEST(Nouns, EmulatedRunsAreNeverCalledReal) {
  EXPECT_EQ(real_runs_noun(15, 15), "emulated robots");
  EXPECT_EQ(real_runs_noun(15, 0), "real robots");
  EXPECT_EQ(real_runs_noun(15, 5), "lab robots (5 of 15 runs emulated)");
}

LevelCheck level(Metric metric, bool equivalent, std::optional<int> runs) {
  LevelCheck row;
  row.scope = "4x0.01";
  row.metric = metric;
  row.strategy = "li";
  row.cells = 5;
  row.real_runs = row.emulated_runs = 5;
  row.equivalent = equivalent;
  row.runs_for_equivalence = runs;
  row.margin = 2.5;
  return row;
}

TEST(VerdictRule, RejectedFamilyMemberContradicts) {
  ScopeEvidence evidence;
  evidence.scope = "4x0.01";
  FamilyTest member;
  member.rejected = true;
  member.sentence = "emulated robots capture 9.8 prey per run fewer";
  evidence.family = {member};
  evidence.levels = {level(Metric::efficiency, true, std::nullopt)};
  const VerdictOutcome outcome = decide_verdict(evidence);
  EXPECT_EQ(outcome.verdict, Verdict::contradicted);
  EXPECT_EQ(outcome.headline, "contradicted");
  ASSERT_FALSE(outcome.reasons.empty());
  EXPECT_EQ(outcome.reasons.front(), member.sentence);
}

TEST(VerdictRule, NotInvalidatedNeedsEveryLevelEquivalentAndNoOppositeDecision) {
  ScopeEvidence evidence;
  evidence.levels = {level(Metric::efficiency, true, 4), level(Metric::captured_prey, true, 4)};
  EXPECT_EQ(decide_verdict(evidence).verdict, Verdict::not_invalidated);
  evidence.opposite_decisions = true;
  evidence.opposite_decision_pairs = {"efficiency, alliance vs li"};
  EXPECT_EQ(decide_verdict(evidence).verdict, Verdict::inconclusive);
  evidence.opposite_decisions = false;
  evidence.opposite_decision_pairs.clear();
  evidence.levels[1] = level(Metric::captured_prey, false, 12);
  evidence.runs_for_decisions = 30;  // reported beside the verdict, not its N
  const VerdictOutcome outcome = decide_verdict(evidence);
  EXPECT_EQ(outcome.verdict, Verdict::inconclusive);
  EXPECT_EQ(outcome.runs_needed, 12);
  EXPECT_EQ(outcome.headline, "inconclusive at this N (need ≈ 12 lab runs per cell)");
  evidence.levels.clear();  // no evidence at all is never "not invalidated"
  EXPECT_EQ(decide_verdict(evidence).verdict, Verdict::inconclusive);
}

TEST(VerdictRule, OverallIsTheWorstScope) {
  VerdictOutcome a, b, c;
  a.verdict = Verdict::not_invalidated;
  a.headline = "not invalidated";
  b.verdict = Verdict::inconclusive;
  b.runs_needed = 9;
  b.headline = "inconclusive at this N (need ≈ 9 lab runs per cell)";
  c.verdict = Verdict::contradicted;
  c.headline = "contradicted";
  EXPECT_EQ(overall_verdict({a, b}, {"x", "y"}).verdict, Verdict::inconclusive);
  EXPECT_EQ(overall_verdict({a, b}, {"x", "y"}).runs_needed, 9);
  EXPECT_EQ(overall_verdict({a, b, c}, {"x", "y", "z"}).verdict, Verdict::contradicted);
  EXPECT_FALSE(overall_verdict({a, b, c}, {"x", "y", "z"}).runs_needed);
  EXPECT_EQ(overall_verdict({}, {}).verdict, Verdict::inconclusive);
}

}  // namespace
}  // namespace preylab::analysis
