// Step-by-step traces of the three strategies against values computed by hand from the rules
// in docs/method.md §5 (thesis Algorithms 1 and 2, §5.2 equations 5.1–5.5).
#include <gtest/gtest.h>

#include <cmath>

#include "core/strategy_kinds.hpp"
#include "sim/random.hpp"
#include "sim/strategy.hpp"

namespace preylab::sim {
namespace {

constexpr core::Millis kStep = 100;  // thesis: 100 ms control step

// First whole second of rest at which can_go is true (0 = never within `limit_s`).
int first_exit_s(Strategy& strategy, int limit_s, std::uint64_t key = 7) {
  RandomStream rng(key);
  for (core::Millis rested = kStep; rested <= limit_s * 1000; rested += kStep) {
    if (strategy.can_go(rested, kStep, rng))
      return static_cast<int>((rested + 999) / 1000);
  }
  return 0;
}

TEST(Labella, VariableDeltaRuleTrace) {
  LabellaStrategy labella;
  EXPECT_DOUBLE_EQ(labella.parameter(), 0.033);  // thesis §5.1: initial P_l
  // Successes add successes·Δ (Δ = 0.005, methodology decision): 0.033 → 0.038 → 0.048 → max.
  labella.on_trial_end(true, 100.0);
  EXPECT_NEAR(labella.parameter(), 0.038, 1e-15);
  labella.on_trial_end(true, 100.0);
  EXPECT_NEAR(labella.parameter(), 0.048, 1e-15);
  labella.on_trial_end(true, 100.0);
  EXPECT_DOUBLE_EQ(labella.parameter(), 0.05);  // 0.063 clamped to P_max
  // Failures reset the success count and subtract failures·Δ: 0.045, 0.035, 0.020, then min.
  labella.on_trial_end(false, 300.0);
  EXPECT_NEAR(labella.parameter(), 0.045, 1e-15);
  labella.on_trial_end(false, 300.0);
  EXPECT_NEAR(labella.parameter(), 0.035, 1e-15);
  labella.on_trial_end(false, 300.0);
  EXPECT_NEAR(labella.parameter(), 0.020, 1e-15);
  labella.on_trial_end(false, 300.0);
  EXPECT_DOUBLE_EQ(labella.parameter(), 0.0015);  // 0.0 clamped to P_min
  // A success after failures starts counting from one again: 0.0015 + 0.005.
  labella.on_trial_end(true, 100.0);
  EXPECT_NEAR(labella.parameter(), 0.0065, 1e-15);
}

TEST(Labella, FourSuccessesSpanTheRange) {
  // Thesis §5.1/§5.3: four consecutive successes take P_l from its lowest to its highest value.
  LabellaStrategy labella;
  for (int i = 0; i < 6; ++i)
    labella.on_trial_end(false, 300.0);
  ASSERT_DOUBLE_EQ(labella.parameter(), 0.0015);
  for (int i = 0; i < 3; ++i)
    labella.on_trial_end(true, 100.0);
  EXPECT_LT(labella.parameter(), 0.05);  // 0.0315 after three
  labella.on_trial_end(true, 100.0);
  EXPECT_DOUBLE_EQ(labella.parameter(), 0.05);
}

TEST(Labella, DrawsOncePerSecondWithProbabilityPl) {
  LabellaStrategy labella;
  RandomStream rng(42);
  // Between whole seconds no draw is made (and no exit can happen).
  for (core::Millis rested = 100; rested < 1000; rested += kStep) {
    EXPECT_FALSE(labella.can_go(rested, kStep, rng));
  }
  // Over many seconds the exit frequency is P_l = 0.033 (binomial sd ≈ 0.0004 for 2e5 draws).
  int exits = 0;
  const int seconds = 200000;
  for (int s = 1; s <= seconds; ++s)
    exits += labella.can_go(s * 1000, kStep, rng) ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(exits) / seconds, 0.033, 0.002);
}

TEST(Alliance, FirstExitAfterThirtySeconds) {
  // m0 = 0.87·θ and task_time = max_delay = 228 s: m > θ first at 30 s (0.87 + 30/228 =
  // 1.0016; at 29 s 0.9972) — the thesis' "about 30 seconds".
  AllianceStrategy alliance;
  EXPECT_DOUBLE_EQ(alliance.parameter(), 228.0);
  EXPECT_EQ(first_exit_s(alliance, 100), 30);
}

TEST(Alliance, TaskTimeIsMeanPlusSampleSdAndSetsTheExitTime) {
  AllianceStrategy alliance;
  // One trial of 30 s: mean 30, sd 0 (fewer than two trials), clamped up to min_delay = 45 s.
  alliance.on_trial_end(true, 30.0);
  EXPECT_DOUBLE_EQ(alliance.parameter(), 45.0);
  EXPECT_DOUBLE_EQ(alliance.motivation(), 0.0);  // decision: a rest starts from m = 0

  AllianceStrategy two;
  two.on_trial_end(true, 100.0);
  EXPECT_DOUBLE_EQ(two.parameter(), 100.0);
  two.on_trial_end(false, 200.0);
  // mean 150 + sample sd sqrt(5000) = 220.7107 s
  EXPECT_NEAR(two.parameter(), 150.0 + std::sqrt(5000.0), 1e-9);
  // m grows by 1/220.71 per second: m > 1 first at 221 s.
  EXPECT_EQ(first_exit_s(two, 400), 221);
  two.on_trial_end(true, 600.0);
  // durations 100, 200, 600: mean 300 + sd sqrt(70000) = 564.575 s, no upper clamp
  EXPECT_NEAR(two.parameter(), 300.0 + std::sqrt(70000.0), 1e-9);
  EXPECT_EQ(first_exit_s(two, 1000), 565);
}

TEST(Li, AlgorithmTwoTrace) {
  // Hand-computed with Algorithm 2 (thesis §5.3) and the initial values of Table 5.3:
  // WINT 30, Δ+ 5, Δ− −5, δ+ 2.4, δ− 0.5; E 1.9, F 0.3, U 2, V 0.5.
  LiStrategy li;
  EXPECT_DOUBLE_EQ(li.parameter(), 30.0);
  li.on_trial_end(true, 80.0);  // r = none: WINT = 0.5·(30 − 5)
  EXPECT_DOUBLE_EQ(li.parameter(), 12.5);
  EXPECT_EQ(li.state().repeat, 0);
  li.on_trial_end(true, 80.0);  // r = success, repeat 0 → flip to 1; WINT = 0.5·(12.5 − 5)
  EXPECT_DOUBLE_EQ(li.parameter(), 3.75);
  EXPECT_EQ(li.state().repeat, 1);
  li.on_trial_end(true, 80.0);  // repeat 1: Δ− = −9.5, δ− = 0.35; WINT = 0.35·(3.75 − 9.5) → 1
  EXPECT_DOUBLE_EQ(li.state().offset_down, -9.5);
  EXPECT_NEAR(li.state().factor_down, 0.35, 1e-15);
  EXPECT_DOUBLE_EQ(li.parameter(), 1.0);
  EXPECT_EQ(li.state().repeat, 0);
  // Failure after success: undo (WINT = 1/0.35 + 9.5), Δ− = −4.75, δ− = 0.675; then
  // WINT = 2.4·(12.357 + 5) = 41.657142857.
  li.on_trial_end(false, 300.0);
  EXPECT_NEAR(li.parameter(), 41.65714285714286, 1e-9);
  EXPECT_DOUBLE_EQ(li.state().offset_down, -4.75);
  EXPECT_NEAR(li.state().factor_down, 0.675, 1e-15);
  li.on_trial_end(false, 300.0);  // repeat 0 → 1; WINT = 2.4·(41.657 + 5)
  EXPECT_NEAR(li.parameter(), 111.97714285714285, 1e-9);
  li.on_trial_end(false, 300.0);  // repeat 1: Δ+ = 9.5, δ+ = 2.82; WINT = 2.82·(111.977 + 9.5)
  EXPECT_DOUBLE_EQ(li.state().offset_up, 9.5);
  EXPECT_NEAR(li.state().factor_up, 2.82, 1e-15);
  EXPECT_NEAR(li.parameter(), 342.5655428571428, 1e-9);
  li.on_trial_end(false, 300.0);  // 2.82·(342.57 + 9.5) = 992.8 → clamped to 667
  EXPECT_DOUBLE_EQ(li.parameter(), 667.0);
  // Success after failure: undo (667/2.82 − 9.5), Δ+ = 4.75, δ+ = 1.91; WINT = 0.675·(… − 4.75)
  li.on_trial_end(true, 80.0);
  EXPECT_NEAR(li.parameter(), 150.03550531914897, 1e-9);
  EXPECT_DOUBLE_EQ(li.state().offset_up, 4.75);
  EXPECT_NEAR(li.state().factor_up, 1.91, 1e-15);
}

TEST(Li, OffsetsAndFactorsStayInTheirBounds) {
  LiStrategy li;
  for (int i = 0; i < 40; ++i)
    li.on_trial_end(true, 60.0);
  EXPECT_DOUBLE_EQ(li.state().offset_down, -30.0);  // Table 5.2: Δ− ∈ [−30, −2]
  EXPECT_DOUBLE_EQ(li.state().factor_down, 0.2);    // δ− ∈ [0.2, 0.9]
  EXPECT_DOUBLE_EQ(li.parameter(), 1.0);            // WINT ∈ [1, 667]
  for (int i = 0; i < 40; ++i)
    li.on_trial_end(false, 300.0);
  EXPECT_DOUBLE_EQ(li.state().offset_up, 30.0);  // Δ+ ∈ [2, 30]
  EXPECT_DOUBLE_EQ(li.state().factor_up, 5.0);   // δ+ ∈ [1.1, 5]
  EXPECT_DOUBLE_EQ(li.parameter(), 667.0);
}

TEST(Li, RestsExactlyWint) {
  LiStrategy li;  // WINT = 30 s
  RandomStream rng(1);
  EXPECT_FALSE(li.can_go(29'900, kStep, rng));
  EXPECT_TRUE(li.can_go(30'000, kStep, rng));
}

TEST(Registry, ListsTheBuiltInStrategiesWithKinds) {
  ASSERT_NE(find_strategy("labella"), nullptr);
  EXPECT_EQ(find_strategy("labella")->parameter_kind, core::ParameterKind::leave_probability_per_s);
  ASSERT_NE(find_strategy("alliance"), nullptr);
  EXPECT_EQ(find_strategy("alliance")->parameter_kind, core::ParameterKind::rest_time_s);
  ASSERT_NE(find_strategy("li"), nullptr);
  ASSERT_NE(find_strategy("fixed"), nullptr);
  EXPECT_EQ(find_strategy("nope"), nullptr);
  for (const StrategyInfo& info : strategy_registry()) {
    EXPECT_FALSE(info.description.empty()) << info.id;
    EXPECT_NE(info.make(), nullptr) << info.id;
  }
}

TEST(RandomStream, IsAPureFunctionOfKeyAndPosition) {
  RandomStream a(stream_key(99, StreamDomain::robot, 3));
  RandomStream b(stream_key(99, StreamDomain::robot, 3));
  RandomStream c(stream_key(99, StreamDomain::robot, 4));
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    differs = differs || (x != c.uniform());
  }
  EXPECT_TRUE(differs);
  // SplitMix64 reference output (Vigna's splitmix64.c, seed 0): first value 0xe220a8397b1dcdaf.
  RandomStream zero(0);
  EXPECT_EQ(zero.next_u64(), 0xe220a8397b1dcdafULL);
}

}  // namespace
}  // namespace preylab::sim

// The registry takes its parameter kinds from core's one table (parsers read the same one).
TEST(StrategyRegistry, EveryStrategyHasTheKindOfCoresTable) {
  for (const preylab::sim::StrategyInfo& info : preylab::sim::strategy_registry())
    EXPECT_EQ(preylab::core::builtin_parameter_kind(info.id), info.parameter_kind) << info.id;
}
