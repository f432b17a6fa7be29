// The family of checks that can contradict the simulator, and the verdict rule
// (analysis/sim_real_checks.hpp, analysis/verdict.hpp). Data are synthetic RunRecords whose
// metrics are drawn here, so every expectation follows from how they were drawn.
#include "analysis/sim_real_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "analysis/fixed_design.hpp"
#include "analysis/verdict.hpp"
#include "stats/adjust.hpp"
#include "stats/rng.hpp"
#include "tests/support/run_records.hpp"

namespace preylab::analysis {
namespace {

const std::vector<core::StrategyId> kStrategies{"alliance", "labella", "li"};
const std::map<std::string, double> kCapture{{"alliance", 20.0}, {"labella", 28.0}, {"li", 29.0}};

struct World {
  double real_offset = 0.0;                    // prey per run added to every real run
  std::map<std::string, std::string> relabel;  // real runs of key are reported as value
  double noise = 2.0;                          // prey per run, run-to-run spread
  // Real runs of a strategy are off by this share of its level (0.3: +30 %).
  std::map<std::string, double> relative_offset;
};

RunRecord record(core::RunSource source, const core::Setup& setup, const std::string& strategy,
                 int instance, double captured) {
  RunRecord run =
      test_support::run_record(source, setup, strategy, "p-" + std::to_string(instance));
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
          const auto offset = world.relative_offset.find(strategy);
          const double shift = offset == world.relative_offset.end() ? 0.0 : offset->second;
          const auto it = world.relabel.find(strategy);
          const std::string label = it == world.relabel.end() ? strategy : it->second;
          data.runs.push_back(record(core::RunSource::real, setup, label, i,
                                     level * (1.0 + shift) + instance_effect +
                                         world.noise * normal() + world.real_offset));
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

// A member as the verdict rule reads it: li's captured-prey level in 4x0.01, margin ±2.5.
MemberEvidence member(Metric metric, bool inside, bool differs, bool beyond) {
  MemberEvidence m;
  m.scope = "4x0.01";
  m.metric = metric;
  m.kind = MemberKind::level;
  m.strategy = "li";
  m.noun = "emulated robots";
  m.cells = 20;
  m.estimate = differs ? -1.5 : 0.2;
  m.low = m.estimate - 0.8;
  m.high = m.estimate + 0.8;
  m.margin = 2.5;
  m.margin_rule = {2.5, false};
  m.sim_reference = 25.0;
  m.inside = inside;
  m.differs = differs;
  m.beyond = beyond;
  return m;
}

ScopeEvidence scope_of(std::vector<MemberEvidence> members) {
  ScopeEvidence evidence;
  evidence.scope = "4x0.01";
  evidence.members = std::move(members);
  evidence.interval_name = "CI";
  evidence.runs_now = 5;
  return evidence;
}

TEST(VerdictRule, AMemberBeyondItsMarginContradicts) {
  MemberEvidence beyond = member(Metric::captured_prey, false, true, true);
  beyond.estimate = -9.8;
  beyond.low = -12.0;
  beyond.high = -7.5;
  const ScopeEvidence evidence = scope_of({member(Metric::efficiency, true, false, false), beyond});
  EXPECT_EQ(claim_of(beyond), Claim::beyond_margin);
  const VerdictOutcome outcome = decide_verdict(evidence);
  EXPECT_EQ(outcome.verdict, Verdict::contradicted);
  EXPECT_EQ(outcome.headline, "contradicted");
  EXPECT_FALSE(outcome.runs_needed);
  ASSERT_FALSE(outcome.reasons.empty());
  EXPECT_EQ(outcome.reasons.front(), describe_member(beyond, "CI"));
  EXPECT_NE(outcome.reasons.front().find("beyond the"), std::string::npos);
  // An effect shown of the opposite sign to sim's contradicts as well.
  MemberEvidence effect = member(Metric::captured_prey, false, false, false);
  effect.kind = MemberKind::effect;
  effect.strategy.reset();
  effect.a = "alliance";
  effect.b = "labella";
  effect.sim_reference = -8.0;
  effect.estimate = 12.0;
  effect.opposite_sign = true;
  EXPECT_EQ(
      decide_verdict(scope_of({member(Metric::efficiency, true, false, false), effect})).verdict,
      Verdict::contradicted);
}

TEST(VerdictRule, EveryLevelInsideIsNotInvalidated) {
  const ScopeEvidence evidence = scope_of({member(Metric::efficiency, true, false, false),
                                           member(Metric::captured_prey, true, false, false)});
  const VerdictOutcome outcome = decide_verdict(evidence);
  EXPECT_EQ(outcome.verdict, Verdict::not_invalidated);
  EXPECT_EQ(outcome.headline, "not invalidated");
  EXPECT_FALSE(outcome.runs_needed);
  // An effect that is only undecided does not stand in the way: only levels must be inside.
  MemberEvidence effect = member(Metric::captured_prey, false, false, false);
  effect.kind = MemberKind::effect;
  effect.a = "alliance";
  effect.b = "li";
  ScopeEvidence with_effect = evidence;
  with_effect.members.push_back(effect);
  EXPECT_EQ(decide_verdict(with_effect).verdict, Verdict::not_invalidated);
  // No member at all is never "not invalidated".
  EXPECT_EQ(decide_verdict(scope_of({})).verdict, Verdict::inconclusive);
}

TEST(VerdictRule, InsideWithZeroExcludedIsNotInvalidatedAndNamesTheBias) {
  const MemberEvidence biased = member(Metric::captured_prey, true, true, false);
  EXPECT_EQ(claim_of(biased), Claim::equivalent_with_bias);
  const VerdictOutcome outcome =
      decide_verdict(scope_of({member(Metric::efficiency, true, false, false), biased}));
  EXPECT_EQ(outcome.verdict, Verdict::not_invalidated);
  const std::string said = describe_member(biased, "CI");
  EXPECT_NE(said.find("fewer"), std::string::npos) << said;  // the bias and its direction
  EXPECT_NE(said.find("within the"), std::string::npos) << said;
  EXPECT_NE(std::find(outcome.reasons.begin(), outcome.reasons.end(), said), outcome.reasons.end());
}

TEST(VerdictRule, DiffersButNeitherInsideNorBeyondIsInconclusiveSizeNotYetKnown) {
  MemberEvidence differs = member(Metric::captured_prey, false, true, false);
  differs.low = -3.2;  // 0 excluded, the margin neither shown nor ruled out
  differs.high = -0.4;
  differs.runs_to_decide = 12;
  EXPECT_EQ(claim_of(differs), Claim::differs);
  EXPECT_EQ(to_string(Claim::differs), "differs, size not yet known");
  ScopeEvidence evidence = scope_of({member(Metric::efficiency, true, false, false), differs});
  evidence.runs_needed = 12;
  const VerdictOutcome outcome = decide_verdict(evidence);
  EXPECT_EQ(outcome.verdict, Verdict::inconclusive);
  EXPECT_EQ(outcome.runs_needed, 12);
  EXPECT_EQ(outcome.headline, "inconclusive at this N (need ≈ 12 lab runs per cell)");
  bool size_not_known = false;
  for (const std::string& reason : outcome.reasons)
    size_not_known |= reason.find("not yet known") != std::string::npos;
  EXPECT_TRUE(size_not_known);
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

// ---- The fixed design's members (analysis/fixed_design.hpp) ----

const MemberEvidence* level_of(const std::vector<MemberEvidence>& members, const std::string& scope,
                               Metric metric, const std::optional<std::string>& strategy) {
  for (const MemberEvidence& m : members)
    if (m.kind == MemberKind::level && m.scope == scope && m.metric == metric &&
        m.strategy == strategy)
      return &m;
  return nullptr;
}

const MemberEvidence* effect_of(const std::vector<MemberEvidence>& members,
                                const std::string& scope, Metric metric, const std::string& a,
                                const std::string& b) {
  for (const MemberEvidence& m : members)
    if (m.kind == MemberKind::effect && m.scope == scope && m.metric == metric && m.a == a &&
        m.b == b)
      return &m;
  return nullptr;
}

std::vector<MemberEvidence> members_of_scope(const std::vector<MemberEvidence>& members,
                                             const std::string& scope) {
  std::vector<MemberEvidence> out;
  for (const MemberEvidence& m : members)
    if (m.scope == scope)
      out.push_back(m);
  return out;
}

VerdictOutcome fixed_verdict(const std::vector<MemberEvidence>& members, const std::string& scope) {
  ScopeEvidence evidence;
  evidence.scope = scope;
  evidence.members = members_of_scope(members, scope);
  evidence.interval_name = "CI";
  return decide_verdict(evidence);
}

// The member reports the exact check's own numbers: cells, estimate, interval and sim's
// reference (metric units).
void expect_same_numbers(const MemberEvidence& m, int cells, double estimate, double low,
                         double high, double sim_reference) {
  EXPECT_EQ(m.cells, cells);
  EXPECT_DOUBLE_EQ(m.estimate, estimate);
  EXPECT_DOUBLE_EQ(m.low, low);
  EXPECT_DOUBLE_EQ(m.high, high);
  EXPECT_DOUBLE_EQ(m.sim_reference, sim_reference);
}

TEST(FixedDesign, EqualWorldHasEveryMemberInOrderAndNoneBeyond) {
  const StudyData data = study({}, 10, 11);
  const FixedDesignTests tests = fixed_design_tests(data, kScopes, {});
  // 3 scopes × 2 metrics × (pooled + 3 strategy levels + 3 pair effects).
  ASSERT_EQ(tests.members.size(), 42u);
  std::vector<MemberEvidence> members;
  for (const FixedMemberTest& t : tests.members)
    members.push_back(t.evidence);
  // Per scope and metric: the pooled level, each strategy's level, then each pair's effect.
  EXPECT_EQ(members[0].scope, "4x0.005");
  EXPECT_EQ(members[0].metric, Metric::efficiency);
  EXPECT_EQ(members[0].kind, MemberKind::level);
  EXPECT_FALSE(members[0].strategy);
  EXPECT_EQ(members[0].cells, 30);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(members[1 + s].kind, MemberKind::level);
    EXPECT_EQ(members[1 + s].strategy, kStrategies[static_cast<std::size_t>(s)]);
    EXPECT_EQ(members[1 + s].cells, 10);
  }
  EXPECT_EQ(members[4].kind, MemberKind::effect);
  EXPECT_EQ(members[4].a, "alliance");
  EXPECT_EQ(members[4].b, "labella");
  EXPECT_EQ(members[5].b, "li");
  EXPECT_EQ(members[6].a, "labella");
  EXPECT_EQ(members[6].cells, 10);
  EXPECT_EQ(members[7].metric, Metric::captured_prey);
  EXPECT_EQ(members[41].scope, "all");
  EXPECT_EQ(level_of(members, "all", Metric::captured_prey, std::nullopt)->cells, 60);

  // The levels and pair effects are the exact checks' own numbers (same cells, same seeds).
  const SimRealChecks checks = check_sim_against_real(data, kScopes, {});
  for (const LevelCheck& row : checks.levels) {
    const MemberEvidence* m = level_of(members, row.scope, row.metric, row.strategy);
    ASSERT_NE(m, nullptr);
    expect_same_numbers(*m, row.cells, row.difference, row.ci_low, row.ci_high, row.sim_mean);
    EXPECT_DOUBLE_EQ(m->margin, row.margin);
    EXPECT_EQ(m->inside, row.equivalent);
    EXPECT_EQ(m->noun, "emulated robots");
  }
  for (const EffectCheck& row : checks.effects) {
    for (const PairEffect& pair : row.pairs) {
      const MemberEvidence* m = effect_of(members, row.scope, row.metric, pair.a, pair.b);
      ASSERT_NE(m, nullptr);
      expect_same_numbers(*m, pair.instances, pair.difference, pair.ci_low, pair.ci_high,
                          pair.sim_effect);
      // Default effect margin: the level rule (10 %) of the mean of the two sim levels.
      const double level_a = level_of(members, row.scope, row.metric, pair.a)->sim_reference;
      const double level_b = level_of(members, row.scope, row.metric, pair.b)->sim_reference;
      EXPECT_NEAR(m->margin, 0.10 * (level_a + level_b) / 2.0, 1e-12);
      EXPECT_TRUE(m->margin_rule.relative);
    }
  }

  for (const MemberEvidence& m : members) {
    EXPECT_FALSE(m.beyond) << member_label(m) << " " << m.scope;
    EXPECT_FALSE(m.opposite_sign) << member_label(m) << " " << m.scope;
    EXPECT_NE(claim_of(m), Claim::beyond_margin);
    if (!m.inside) {  // what would settle it
      EXPECT_TRUE(m.runs_to_decide.has_value()) << member_label(m) << " " << m.scope;
    }
  }
  for (const Scope& scope : kScopes)
    EXPECT_NE(fixed_verdict(members, scope.name).verdict, Verdict::contradicted) << scope.name;

  // fixed_design_members is the same evidence without the p-values.
  const std::vector<MemberEvidence> plain = fixed_design_members(data, kScopes, {});
  ASSERT_EQ(plain.size(), members.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(member_label(plain[i]), member_label(members[i]));
    EXPECT_DOUBLE_EQ(plain[i].low, members[i].low);
    EXPECT_EQ(plain[i].inside, members[i].inside);
    EXPECT_EQ(plain[i].differs, members[i].differs);
  }
}

TEST(FixedDesign, ALevelThreeMarginsOffIsBeyondAndContradicts) {
  World off;
  off.relative_offset = {{"labella", 0.30}};  // 3 × the default ±10 % margin
  const std::vector<MemberEvidence> members = fixed_design_members(study(off, 40, 12), kScopes, {});
  for (const Scope& scope : kScopes) {
    for (Metric metric : kMetrics) {
      const MemberEvidence* labella = level_of(members, scope.name, metric, "labella");
      ASSERT_NE(labella, nullptr);
      EXPECT_TRUE(labella->beyond) << scope.name << " " << metric_name(metric);
      EXPECT_TRUE(labella->differs);
      EXPECT_FALSE(labella->inside);
      EXPECT_GT(labella->low, labella->margin);  // the whole interval beyond +Δ
      EXPECT_FALSE(labella->runs_to_decide);     // nothing left to decide
      EXPECT_FALSE(level_of(members, scope.name, metric, "alliance")->beyond);
    }
    const VerdictOutcome outcome = fixed_verdict(members, scope.name);
    EXPECT_EQ(outcome.verdict, Verdict::contradicted) << scope.name;
    const std::string said =
        describe_member(*level_of(members, scope.name, Metric::captured_prey, "labella"), "CI");
    EXPECT_NE(std::find(outcome.reasons.begin(), outcome.reasons.end(), said),
              outcome.reasons.end())
        << scope.name;
  }
}

TEST(FixedDesign, ALevelHalfAMarginOffWithManyCellsIsInsideAndDiffers) {
  World biased;
  biased.noise = 1.0;
  biased.relative_offset = {{"labella", 0.05}};  // half the default ±10 % margin
  const std::vector<MemberEvidence> members =
      fixed_design_members(study(biased, 40, 13), kScopes, {});
  const MemberEvidence* labella = level_of(members, "4x0.01", Metric::captured_prey, "labella");
  ASSERT_NE(labella, nullptr);
  EXPECT_TRUE(labella->inside);
  EXPECT_TRUE(labella->differs);
  EXPECT_FALSE(labella->beyond);
  EXPECT_GT(labella->low, 0.0);
  EXPECT_LT(labella->high, labella->margin);
  EXPECT_EQ(claim_of(*labella), Claim::equivalent_with_bias);
  const VerdictOutcome outcome = fixed_verdict(members, "4x0.01");
  EXPECT_EQ(outcome.verdict, Verdict::not_invalidated);
  const std::string said = describe_member(*labella, "CI");
  EXPECT_NE(said.find("more"), std::string::npos) << said;  // lab robots capture more
  EXPECT_NE(std::find(outcome.reasons.begin(), outcome.reasons.end(), said), outcome.reasons.end())
      << said;
}

// At 8 cells a strategy 75 % off cannot yet be shown beyond its margin: the exact sign flips'
// smallest p, 2 · 2^−8, times the beyond family is above alpha. What would tell is the N that
// shows it beyond (about log2(2m/α) cells), not the far larger N that equivalence would need.
TEST(FixedDesign, AMemberOffBeyondItsMarginButTooFewCellsSaysTheRunsThatWouldShowIt) {
  World off;
  off.relative_offset = {{"alliance", -0.75}};
  const FixedDesignTests tests = fixed_design_tests(study(off, 8, 16), kScopes, {});
  std::vector<MemberEvidence> members;
  for (const FixedMemberTest& t : tests.members)
    members.push_back(t.evidence);
  const MemberEvidence* alliance = level_of(members, "4x0.01", Metric::captured_prey, "alliance");
  ASSERT_NE(alliance, nullptr);
  EXPECT_LT(alliance->high, -alliance->margin);  // the 95 % interval is beyond −Δ ...
  EXPECT_FALSE(alliance->beyond);                // ... but not at the family's multiplicity
  EXPECT_EQ(fixed_verdict(members, "4x0.01").verdict, Verdict::inconclusive);
  ASSERT_TRUE(alliance->runs_to_decide.has_value());
  const int floor =
      static_cast<int>(std::ceil(std::log2(2.0 * static_cast<double>(tests.beyond_family) / 0.05)));
  EXPECT_EQ(*alliance->runs_to_decide, floor);
  EXPECT_GT(*alliance->runs_to_decide, 8);
}

TEST(FixedDesign, HolmFamiliesCountEveryHypothesisAndAnOppositeEffectContradicts) {
  World swapped;  // lab alliance captures as li does, lab labella as alliance: a − b flips sign
  swapped.relabel = {{"alliance", "labella"}, {"labella", "li"}, {"li", "alliance"}};
  const FixedDesignTests tests = fixed_design_tests(study(swapped, 15, 14), kScopes, {});
  int opposite_tests = 0;
  std::vector<double> beyond_p, differs_p;
  for (const FixedMemberTest& t : tests.members) {
    beyond_p.push_back(t.p_beyond);
    differs_p.push_back(t.p_differs);
  }
  for (const FixedMemberTest& t : tests.members) {
    // Asked only of effects whose sign sim shows and that are at least their margin.
    EXPECT_EQ(t.p_opposite.has_value(),
              t.sim_sign != 0 && std::abs(t.evidence.sim_reference) >= t.evidence.margin);
    EXPECT_EQ(t.p_opposite.has_value(), t.p_opposite_holm.has_value());
    if (t.p_opposite) {
      EXPECT_EQ(t.evidence.kind, MemberKind::effect);
      EXPECT_LE(t.p_sim_sign, 0.05);
      beyond_p.push_back(*t.p_opposite);
      ++opposite_tests;
    }
  }
  EXPECT_GT(opposite_tests, 0);
  // The beyond family: every member and every opposite-sign test; differs: every member.
  EXPECT_EQ(tests.beyond_family, static_cast<int>(tests.members.size()) + opposite_tests);
  EXPECT_EQ(tests.differs_family, static_cast<int>(tests.members.size()));
  const std::vector<double> beyond_holm = stats::adjust_p_values(beyond_p);
  const std::vector<double> differs_holm = stats::adjust_p_values(differs_p);
  std::size_t next_opposite = tests.members.size();
  for (std::size_t i = 0; i < tests.members.size(); ++i) {
    const FixedMemberTest& t = tests.members[i];
    EXPECT_DOUBLE_EQ(t.p_beyond_holm, beyond_holm[i]);
    EXPECT_DOUBLE_EQ(t.p_differs_holm, differs_holm[i]);
    if (t.p_opposite) {
      EXPECT_DOUBLE_EQ(*t.p_opposite_holm, beyond_holm[next_opposite++]);
    }
    EXPECT_EQ(t.evidence.beyond, t.p_beyond_holm <= 0.05);
    EXPECT_EQ(t.evidence.differs, t.p_differs_holm <= 0.05);
    EXPECT_EQ(t.evidence.inside, t.p_inside <= 0.05);
  }
  // The smallest beyond p is multiplied by the whole family.
  const auto smallest = std::min_element(beyond_p.begin(), beyond_p.end()) - beyond_p.begin();
  EXPECT_DOUBLE_EQ(beyond_holm[static_cast<std::size_t>(smallest)],
                   std::min(1.0, beyond_p[static_cast<std::size_t>(smallest)] *
                                     static_cast<double>(tests.beyond_family)));

  // Sim's alliance − labella is about −8 prey, the lab's about +9: shown of the opposite sign.
  std::vector<MemberEvidence> members;
  for (const FixedMemberTest& t : tests.members)
    members.push_back(t.evidence);
  const MemberEvidence* flipped =
      effect_of(members, "4x0.01", Metric::captured_prey, "alliance", "labella");
  ASSERT_NE(flipped, nullptr);
  EXPECT_LT(flipped->sim_reference, 0.0);
  EXPECT_GT(flipped->sim_reference + flipped->estimate, 0.0);
  EXPECT_TRUE(flipped->opposite_sign);
  EXPECT_EQ(fixed_verdict(members, "4x0.01").verdict, Verdict::contradicted);

  // Sim's sign comes from all of sim's 40 blocks, so it is shown even at 5 matched instances
  // (where no two-sided sign-flip test on the matched instances alone reaches 0.05).
  const FixedDesignTests five = fixed_design_tests(study(swapped, 5, 14), kScopes, {});
  const auto at_five = std::find_if(five.members.begin(), five.members.end(), [](const auto& t) {
    return t.evidence.kind == MemberKind::effect && t.evidence.scope == "4x0.01" &&
           t.evidence.metric == Metric::captured_prey && t.evidence.a == "alliance" &&
           t.evidence.b == "labella";
  });
  ASSERT_NE(at_five, five.members.end());
  EXPECT_EQ(at_five->evidence.cells, 5);
  EXPECT_EQ(at_five->sim_sign, -1);
  EXPECT_TRUE(at_five->p_opposite.has_value());
}

TEST(FixedDesign, MembersDoNotDependOnTheOrderOfScopes) {
  World off;
  off.relative_offset = {{"li", 0.08}};
  const StudyData data = study(off, 25, 15);  // 25 cells: Monte Carlo tests too
  FixedMemberOptions options;
  options.resamples = 3000;
  const std::vector<Scope> reversed(kScopes.rbegin(), kScopes.rend());
  const FixedDesignTests forward = fixed_design_tests(data, kScopes, options);
  const FixedDesignTests backward = fixed_design_tests(data, reversed, options);
  ASSERT_EQ(forward.members.size(), backward.members.size());
  EXPECT_EQ(forward.beyond_family, backward.beyond_family);
  for (const FixedMemberTest& f : forward.members) {
    const auto same = std::find_if(
        backward.members.begin(), backward.members.end(), [&](const FixedMemberTest& b) {
          return b.evidence.scope == f.evidence.scope && b.evidence.metric == f.evidence.metric &&
                 b.evidence.kind == f.evidence.kind &&
                 member_label(b.evidence) == member_label(f.evidence);
        });
    ASSERT_NE(same, backward.members.end());
    EXPECT_EQ(same->p_beyond, f.p_beyond);
    EXPECT_EQ(same->p_beyond_holm, f.p_beyond_holm);
    EXPECT_EQ(same->p_differs_holm, f.p_differs_holm);
    EXPECT_EQ(same->evidence.low, f.evidence.low);
    EXPECT_EQ(same->evidence.high, f.evidence.high);
  }
}

// The fixed design is a test too: on a world equal to sim, a study with any member beyond, of
// the opposite sign, or differing (each Holm over its family) is rare.
TEST(FixedDesign, EqualWorldRarelyClaimsAnything) {
  FixedMemberOptions options;
  options.resamples = 2000;
  int contradicted_studies = 0, differing_studies = 0;
  const int replicates = 30;
  for (int r = 0; r < replicates; ++r) {
    options.seed = 700 + static_cast<std::uint64_t>(r);
    const std::vector<MemberEvidence> members =
        fixed_design_members(study({}, 10, 9100 + static_cast<std::uint64_t>(r)), kScopes, options);
    bool beyond = false, differs = false;
    for (const MemberEvidence& m : members) {
      beyond |= m.beyond || m.opposite_sign;
      differs |= m.differs;
    }
    contradicted_studies += beyond ? 1 : 0;
    differing_studies += differs ? 1 : 0;
  }
  // Binomial(30, 0.05) exceeds 6 with probability < 0.1 %.
  EXPECT_LE(contradicted_studies, 6);
  EXPECT_LE(differing_studies, 6);
}

}  // namespace
}  // namespace preylab::analysis
