// The anytime design (analysis/anytime_validation.hpp) on synthetic studies whose lab runs are
// drawn from known worlds: units, replay of recorded looks, margins fixed at the first look,
// claims that only accumulate, and the verdicts of an equal, a shifted and a slightly biased
// world after several looks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/anytime_validation.hpp"
#include "tests/support/run_records.hpp"

namespace preylab::analysis {
namespace {

const core::Setup kSetup{4, 0.01};
const std::vector<std::string> kStrategies{"alliance", "labella", "li"};
// Sim means per strategy (efficiency, prey per duty hour; captured prey per run).
constexpr double kEfficiency[] = {6.0, 8.0, 8.5};
constexpr double kCaptured[] = {20.0, 28.0, 29.0};

RunRecord record(core::RunSource source, const std::string& strategy, int instance, int copy,
                 double efficiency, double captured) {
  RunRecord r = test_support::run_record(source, kSetup, strategy,
                                         "p0.01-s" + std::to_string(1000 + instance), copy);
  r.metrics.efficiency_prey_per_duty_h = efficiency;
  r.metrics.retrieved_prey = static_cast<int>(std::lround(captured));
  return r;
}

// A world: each lab run is sim's instance effect + strategy mean + `shift` (fraction of the
// strategy's mean, per strategy) + noise of the same sd as sim's.
struct World {
  double shift[3] = {0.0, 0.0, 0.0};
};

void add_runs(StudyData& data, std::mt19937_64& random, int first_instance, int instances,
              core::RunSource source, const World& world, int copy) {
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = first_instance; i < first_instance + instances; ++i) {
    // The instance's own effect, the same for both sources (seeded by the instance alone).
    std::mt19937_64 instance_random(static_cast<std::uint64_t>(i) * 7919u + 17u);
    std::normal_distribution<double> instance_noise(0.0, 1.0);
    const double busy = instance_noise(instance_random);
    for (std::size_t g = 0; g < kStrategies.size(); ++g) {
      const double lab = source == core::RunSource::real ? world.shift[g] : 0.0;
      const double e = kEfficiency[g] * (1.0 + lab) + 0.5 * busy + 0.6 * noise(random);
      const double c = kCaptured[g] * (1.0 + lab) + 2.0 * busy + 2.0 * noise(random);
      data.runs.push_back(record(source, kStrategies[g], i, copy, e, c));
    }
  }
}

StudyData sim_study(int instances, std::uint64_t seed) {
  StudyData data;
  data.strategies = kStrategies;
  data.setups = {kSetup};
  std::mt19937_64 random(seed);
  add_runs(data, random, 0, instances, core::RunSource::sim, {}, 0);
  return data;
}

// Records a result's new look into the ledger, as the CLI does through the store.
void record(core::ValidationLedger& ledger, const AnytimeResult& result) {
  ASSERT_TRUE(result.new_look.has_value());
  ledger.looks.push_back(*result.new_look);
  for (const auto& m : result.new_margins)
    ledger.margins.push_back(m);
  std::sort(ledger.margins.begin(), ledger.margins.end(),
            [](const auto& a, const auto& b) { return a.member < b.member; });
}

AnytimeOptions quick() {
  AnytimeOptions options;
  options.forecast_replicates = 0;
  return options;
}

// The study with a first lab session: every strategy on instances 0..4, drawn from `random`
// in the equal world.
StudyData with_first_session(StudyData data, std::mt19937_64& random) {
  add_runs(data, random, 0, 5, core::RunSource::real, {}, 1);
  return data;
}

TEST(AnytimeValidation, UnitsPairLabRunsWithUnusedSimRunsAndLooksReplay) {
  std::mt19937_64 random(2);
  StudyData data = with_first_session(sim_study(40, 1), random);
  core::ValidationLedger ledger;
  const AnytimeResult first = validate_anytime(data, ledger, quick());
  ASSERT_TRUE(first.new_look);
  EXPECT_EQ(first.new_look->look, 1);
  EXPECT_EQ(first.new_look->cells.size(), 15u);  // 3 strategies x 5 instances
  for (const auto& cell : first.new_look->cells) {
    EXPECT_EQ(cell.lab_run_ids.size(), 1u);
    EXPECT_EQ(cell.sim_run_ids.size(), 1u);
  }
  // Members: per metric pooled + 3 levels + 3 effects, one scope.
  EXPECT_EQ(first.members.size(), 14u);
  EXPECT_EQ(first.new_margins.size(), 14u);
  record(ledger, first);
  // Validating again without new lab runs forms nothing and changes nothing.
  const AnytimeResult again = validate_anytime(data, ledger, quick());
  EXPECT_FALSE(again.new_look);
  EXPECT_TRUE(again.new_margins.empty());
  ASSERT_EQ(again.members.size(), first.members.size());
  for (std::size_t i = 0; i < first.members.size(); ++i) {
    EXPECT_EQ(again.members[i].evidence.low, first.members[i].evidence.low);
    EXPECT_EQ(again.members[i].evidence.high, first.members[i].evidence.high);
  }
  // A second session: look 2 takes only the new cells.
  add_runs(data, random, 5, 5, core::RunSource::real, {}, 1);
  const AnytimeResult second = validate_anytime(data, ledger, quick());
  ASSERT_TRUE(second.new_look);
  EXPECT_EQ(second.new_look->look, 2);
  EXPECT_EQ(second.new_look->cells.size(), 15u);
  EXPECT_EQ(second.looks.size(), 2u);
  // A second lab run on a cell whose only sim run is used waits for a sim run.
  add_runs(data, random, 0, 1, core::RunSource::real, {}, 2);
  const AnytimeResult waiting = validate_anytime(data, ledger, quick());
  EXPECT_EQ(waiting.lab_runs_waiting, 3);
}

TEST(AnytimeValidation, MarginsAreFixedAtTheFirstLook) {
  std::mt19937_64 random(4);
  StudyData data = with_first_session(sim_study(40, 3), random);
  core::ValidationLedger ledger;
  const AnytimeResult first = validate_anytime(data, ledger, quick());
  record(ledger, first);
  // More sim runs with a different mean arrive later: the stored margin does not move.
  std::mt19937_64 other(5);
  World faster;
  faster.shift[0] = faster.shift[1] = faster.shift[2] = 0.5;
  StudyData more = data;
  for (int i = 40; i < 60; ++i) {
    for (std::size_t g = 0; g < kStrategies.size(); ++g)
      more.runs.push_back(record(core::RunSource::sim, kStrategies[g], i, 0, 20.0, 60.0));
  }
  add_runs(more, random, 5, 5, core::RunSource::real, {}, 1);
  const AnytimeResult second = validate_anytime(more, ledger, quick());
  ASSERT_EQ(second.members.size(), first.members.size());
  for (std::size_t i = 0; i < first.members.size(); ++i) {
    EXPECT_EQ(second.members[i].evidence.margin, first.members[i].evidence.margin)
        << second.members[i].key;
    EXPECT_EQ(second.members[i].scale, first.members[i].scale);
  }
  // The default margin is 10 % of sim's mean of the strategy (alliance's efficiency ≈ 6.0).
  const auto alliance = std::find_if(first.members.begin(), first.members.end(), [](const auto& m) {
    return m.key == "4x0.01|efficiency|level|alliance";
  });
  ASSERT_NE(alliance, first.members.end());
  EXPECT_NEAR(alliance->evidence.margin, 0.6, 0.05);
}

// Runs `sessions` looks of 5 lab runs per cell in `world`; returns the overall verdict per look.
std::vector<Verdict> campaign(const World& world, std::uint64_t seed, int sessions,
                              AnytimeResult* last = nullptr) {
  StudyData data = sim_study(5 * sessions, seed);
  std::mt19937_64 random(seed + 1000);
  core::ValidationLedger ledger;
  std::vector<Verdict> verdicts;
  for (int s = 0; s < sessions; ++s) {
    add_runs(data, random, 5 * s, 5, core::RunSource::real, world, 1);
    AnytimeResult result = validate_anytime(data, ledger, quick());
    verdicts.push_back(result.outcomes.back().verdict);
    if (result.new_look)
      record(ledger, result);
    if (last != nullptr)
      *last = std::move(result);
  }
  return verdicts;
}

TEST(AnytimeValidation, EqualWorldIsNotContradictedAndAgreementArrives) {
  int contradicted = 0, agreed = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto verdicts = campaign({}, seed, 8);
    contradicted += std::count(verdicts.begin(), verdicts.end(), Verdict::contradicted) > 0;
    agreed += verdicts.back() == Verdict::not_invalidated;
  }
  EXPECT_EQ(contradicted, 0);
  EXPECT_GE(agreed, 6);  // margin/σ of d ≈ 0.7–1.0 here: most campaigns agree by N = 40
}

TEST(AnytimeValidation, AWorldFarBeyondTheMarginIsContradictedAndClaimsAccumulate) {
  World slow;
  slow.shift[0] = slow.shift[1] = slow.shift[2] = -0.3;  // 3 margins below sim
  AnytimeResult last;
  const auto verdicts = campaign(slow, 7, 6, &last);
  EXPECT_EQ(verdicts.back(), Verdict::contradicted);
  // Once contradicted, it stays contradicted (rejections accumulate over looks).
  const auto first = std::find(verdicts.begin(), verdicts.end(), Verdict::contradicted);
  for (auto it = first; it != verdicts.end(); ++it)
    EXPECT_EQ(*it, Verdict::contradicted);
  // The running confidence sequences only narrow.
  for (const SequenceMember& m : last.members) {
    for (std::size_t i = 1; i < m.path.size(); ++i) {
      EXPECT_GE(m.path[i].low, m.path[i - 1].low) << m.key;
      EXPECT_LE(m.path[i].high, m.path[i - 1].high) << m.key;
    }
  }
}

TEST(AnytimeValidation, ABiasInsideTheMarginIsAgreementWithTheBiasNamed) {
  World biased;
  biased.shift[0] = biased.shift[1] = biased.shift[2] = -0.04;  // 0.4 margins
  int named = 0, contradicted = 0;
  for (std::uint64_t seed = 20; seed < 26; ++seed) {
    AnytimeResult last;
    const auto verdicts = campaign(biased, seed, 8, &last);
    contradicted += verdicts.back() == Verdict::contradicted;
    for (const std::string& reason : last.outcomes.front().reasons)
      named += (reason.find("less efficient than sim") != std::string::npos ||
                reason.find("fewer prey than sim") != std::string::npos) &&
               reason.find("within the ±10 % margin") != std::string::npos;
  }
  EXPECT_EQ(contradicted, 0);
  EXPECT_GE(named, 1);  // the bias, once shown, is named within the margin
}

TEST(AnytimeValidation, FiveCellsDecideNothing) {
  StudyData data = sim_study(40, 9);
  std::mt19937_64 random(10);
  add_runs(data, random, 0, 5, core::RunSource::real, {}, 1);
  const AnytimeResult result = validate_anytime(data, {}, quick());
  for (const SequenceMember& m : result.members) {
    if (m.evidence.kind == MemberKind::level && m.evidence.strategy) {
      EXPECT_TRUE(std::isinf(m.evidence.low)) << m.key;  // 2^5 < 2/alpha · grid size
      EXPECT_TRUE(std::isinf(m.evidence.high)) << m.key;
    }
  }
  EXPECT_EQ(result.outcomes.back().verdict, Verdict::inconclusive);
}

TEST(AnytimeValidation, ForecastGivesRunsNeededAndIsDeterministic) {
  StudyData data = sim_study(40, 11);
  std::mt19937_64 random(12);
  add_runs(data, random, 0, 10, core::RunSource::real, {}, 1);
  AnytimeOptions options;
  options.forecast_replicates = 40;
  const Forecast a = forecast_sessions(data, {}, options);
  const Forecast b = forecast_sessions(data, {}, options);
  ASSERT_FALSE(a.runs_per_cell.empty());
  EXPECT_EQ(a.runs_per_cell.front(), 15);
  EXPECT_EQ(a.chance_conclusive, b.chance_conclusive);
  for (const auto& row : a.chance_conclusive) {
    for (std::size_t k = 1; k < row.size(); ++k)
      EXPECT_GE(row[k], row[k - 1]);  // a conclusive verdict stays conclusive
  }
  const AnytimeResult result = validate_anytime(data, {}, options);
  EXPECT_EQ(result.outcomes.back().verdict, Verdict::inconclusive);
  EXPECT_EQ(result.outcomes.back().runs_needed, a.runs_needed.back());
}

}  // namespace
}  // namespace preylab::analysis
