#pragma once
// Metrics computed from the model (docs/method.md §6). Units are in the names.
#include <optional>
#include <vector>

#include "core/model.hpp"

namespace preylab::core {

struct RunMetrics {
  int retrieved_prey = 0;  // prey_deposited events
  int appeared_prey = 0;   // instance prey with appear_ms < run duration
  // Σ over robots of time outside the nest; a robot still outside at the end counts until the
  // end of the run.
  double colony_duty_time_s = 0.0;
  // retrieved prey per hour of colony duty time; NaN when duty time is 0.
  double efficiency_prey_per_duty_h = 0.0;
  double capture_ratio = 0.0;  // retrieved / appeared; NaN when nothing appeared
};

// `instance` must be the run's instance (same id); it supplies the appeared prey.
[[nodiscard]] RunMetrics compute_run_metrics(const Run& run, const Instance& instance);

// A robot's trials, counted from its events: the one counter of `show`, `export --table robots`
// and the robot timelines.
struct TrialCounts {
  int trials = 0;     // left_nest events
  int successes = 0;  // prey_deposited events
  int failures = 0;   // gave_up events
  // Counts `kind` if it is one of the three; other kinds change nothing.
  void count(EventKind kind);
};

struct RobotFinalParameter : TrialCounts {
  int robot = 0;
  std::optional<double> final_parameter;    // last parameter event at or before the run's end
  std::optional<double> rest_equivalent_s;  // 1/P_l, WINT or task_time, seconds
};

// One entry per robot of run.robots (in that order).
[[nodiscard]] std::vector<RobotFinalParameter> final_parameters(const Run& run);

}  // namespace preylab::core
