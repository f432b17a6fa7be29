#pragma once
// What the run timeline figure draws, derived from a run's events (no Qt here, so it is unit-tested
// on its own): one strip of controller states per robot and each robot's parameter trajectory.
// States follow the controller of docs/method.md §4; Deposit is instantaneous in the logs and is
// drawn as the end of Retrieve.
#include <string>
#include <vector>

#include "core/metrics.hpp"
#include "core/model.hpp"

namespace preylab::report {

enum class RobotState { rest, search, retrieve, give_up };
[[nodiscard]] std::string to_string(RobotState state);  // "rest", "search", "retrieve", "give up"

struct StateSpan {
  RobotState state = RobotState::rest;
  core::Millis begin_ms = 0;  // inclusive
  core::Millis end_ms = 0;    // exclusive; the run's end for the last span
};

struct ParameterPoint {
  core::Millis t_ms = 0;
  double value = 0.0;              // the strategy's parameter, natural units
  double rest_equivalent_s = 0.0;  // time-in-nest equivalent (1/P_l, WINT, task_time), seconds
};

// Its trials, successes and failures are core::TrialCounts (core/metrics.hpp), counted as `show`
// counts them.
struct RobotTimeline : core::TrialCounts {
  int robot = 0;
  std::string label;
  std::vector<StateSpan> spans;           // contiguous, from 0 to the run's end
  std::vector<ParameterPoint> parameter;  // in time order
};

// One timeline per robot of run.robots (in that order; robots that appear only in events are
// appended by id). Every robot starts resting in the nest at t = 0. Events out of the usual order
// (e.g. prey_gripped while resting, from a lost record) switch to the state the event implies.
[[nodiscard]] std::vector<RobotTimeline> build_timelines(const core::Run& run);

}  // namespace preylab::report
