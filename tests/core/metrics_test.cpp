// core/metrics on a hand-built run whose every number is worked out in the comments.
#include "core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace preylab {
namespace {
using namespace core;  // NOLINT(google-build-using-namespace)

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Event ev(double t_s, int robot, EventKind kind, double value = kNan) {
  return Event{static_cast<Millis>(std::llround(t_s * 1000)), robot, kind, value};
}

// Duration 1000 s, Labella (parameter = P_l per second), three robots:
//  robot 1: out 10 s -> deposit 100 s -> back 100 s (P_l 0.02); out 200 s -> gave up 428 s ->
//           back 450 s (P_l 0.015); out 900 s, still outside at the end.
//           duty = 90 + 250 + (1000 - 900) = 440 s; trials 3, successes 1, failures 1.
//  robot 2: out 0 s -> deposit 300 s -> back 320 s (P_l 0.025); out 500 s -> deposit 700 s;
//           its back_in_nest at 1100 s and P_l 0.04 at 1200 s are after the end (ignored), so
//           it counts as outside until 1000 s. duty = 320 + 500 = 820 s; trials 2, successes 2.
//  robot 3: never leaves. duty 0, no parameter.
// Colony duty = 1260 s; retrieved = 3; efficiency = 3 / (1260 / 3600) = 8.571428... prey/h.
core::Run hand_run() {
  core::Run run;
  run.setup = {3, 0.01};
  run.strategy = "labella";
  run.parameter_kind = ParameterKind::leave_probability_per_s;
  run.instance_id = "hand";
  run.duration_ms = 1'000'000;
  run.robots = {{1, ""}, {2, ""}, {3, ""}};
  run.events = {
      ev(0, 2, EventKind::left_nest),           ev(10, 1, EventKind::left_nest),
      ev(50, 1, EventKind::prey_gripped, 0),    ev(100, 1, EventKind::prey_deposited, 0),
      ev(100, 1, EventKind::back_in_nest),      ev(100, 1, EventKind::parameter, 0.02),
      ev(200, 1, EventKind::left_nest),         ev(300, 2, EventKind::prey_deposited, 1),
      ev(320, 2, EventKind::back_in_nest),      ev(320, 2, EventKind::parameter, 0.025),
      ev(428, 1, EventKind::gave_up),           ev(450, 1, EventKind::back_in_nest),
      ev(450, 1, EventKind::parameter, 0.015),  ev(500, 2, EventKind::left_nest),
      ev(700, 2, EventKind::prey_deposited, 2), ev(900, 1, EventKind::left_nest),
      ev(1100, 2, EventKind::back_in_nest),     ev(1200, 2, EventKind::parameter, 0.04),
  };
  return run;
}

// Six prey; appeared = appear_ms < 1'000'000: 0, 100 s, 500 s and 999.999 s -> 4.
Instance hand_instance() {
  Instance instance;
  instance.id = "hand";
  instance.duration_ms = 3'600'000;
  for (Millis t : {0, 100'000, 500'000, 999'999, 1'000'000, 2'000'000}) {
    instance.prey.push_back(Prey{t, 0.0, 0.0});
  }
  return instance;
}

TEST(RunMetrics, HandComputedDutyTimeEfficiencyAndCaptureRatio) {
  const RunMetrics m = compute_run_metrics(hand_run(), hand_instance());
  EXPECT_EQ(m.retrieved_prey, 3);
  EXPECT_EQ(m.appeared_prey, 4);
  EXPECT_DOUBLE_EQ(m.colony_duty_time_s, 1260.0);
  EXPECT_DOUBLE_EQ(m.efficiency_prey_per_duty_h, 3.0 * 3600.0 / 1260.0);  // 8.5714285714...
  EXPECT_DOUBLE_EQ(m.capture_ratio, 0.75);
}

TEST(RunMetrics, NoDutyTimeAndNoAppearedPreyGiveNaN) {
  core::Run idle = hand_run();
  idle.events.clear();
  Instance empty;
  const RunMetrics m = compute_run_metrics(idle, empty);
  EXPECT_EQ(m.retrieved_prey, 0);
  EXPECT_DOUBLE_EQ(m.colony_duty_time_s, 0.0);
  EXPECT_TRUE(std::isnan(m.efficiency_prey_per_duty_h));
  EXPECT_TRUE(std::isnan(m.capture_ratio));
}

TEST(RunMetrics, ARobotOutsideFromTheStartUntilTheEndCountsTheWholeDuration) {
  core::Run run;
  run.duration_ms = 3'600'000;
  run.robots = {{1, ""}};
  run.events = {ev(0, 1, EventKind::left_nest), ev(1800, 1, EventKind::prey_deposited, 0)};
  const RunMetrics m = compute_run_metrics(run, Instance{});
  EXPECT_DOUBLE_EQ(m.colony_duty_time_s, 3600.0);
  EXPECT_DOUBLE_EQ(m.efficiency_prey_per_duty_h, 1.0);  // 1 prey in 1 h of duty
}

TEST(FinalParameters, LastParameterAtOrBeforeTheEndWithTrialCounts) {
  const auto finals = final_parameters(hand_run());
  ASSERT_EQ(finals.size(), 3u);
  EXPECT_EQ(finals[0].robot, 1);
  ASSERT_TRUE(finals[0].final_parameter.has_value());
  EXPECT_DOUBLE_EQ(*finals[0].final_parameter, 0.015);
  EXPECT_DOUBLE_EQ(*finals[0].rest_equivalent_s, 1.0 / 0.015);  // 66.67 s
  EXPECT_EQ(finals[0].trials, 3);
  EXPECT_EQ(finals[0].successes, 1);
  EXPECT_EQ(finals[0].failures, 1);
  EXPECT_EQ(finals[1].robot, 2);
  EXPECT_DOUBLE_EQ(*finals[1].final_parameter, 0.025);  // the 0.04 at 1200 s is after the end
  EXPECT_DOUBLE_EQ(*finals[1].rest_equivalent_s, 40.0);
  EXPECT_EQ(finals[1].trials, 2);
  EXPECT_EQ(finals[1].successes, 2);
  EXPECT_EQ(finals[1].failures, 0);
  EXPECT_EQ(finals[2].robot, 3);
  EXPECT_FALSE(finals[2].final_parameter.has_value());
  EXPECT_FALSE(finals[2].rest_equivalent_s.has_value());
  EXPECT_EQ(finals[2].trials, 0);
}

TEST(FinalParameters, RestTimeStrategiesReportTheParameterItself) {
  core::Run run = hand_run();
  run.parameter_kind = ParameterKind::rest_time_s;  // e.g. Li's WINT in seconds
  const auto finals = final_parameters(run);
  EXPECT_DOUBLE_EQ(*finals[0].rest_equivalent_s, 0.015);
}

}  // namespace
}  // namespace preylab
