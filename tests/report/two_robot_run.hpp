#pragma once
// The run of the timeline tests (tests/gui/robot_timeline_test.cpp, tests/report/figures_test.cpp).
// Values by construction: robot 1 succeeds (leave 10 s, grip 20 s, deposit 30 s with a P_l
// update to 0.038, back 31 s), robot 2 fails (leave 5 s, give up 60 s with a P_l update to
// 0.028, back 70 s); the run lasts 100 s.
#include <limits>

#include "core/model.hpp"

namespace preylab::testing {

inline core::Run two_robot_run() {
  using core::EventKind;
  core::Run run;
  run.id = "sim:2x0.01:labella:p0.01-s0000:seed=1";
  run.setup = {2, 0.01};
  run.strategy = "labella";
  run.duration_ms = 100'000;
  run.parameter_kind = core::ParameterKind::leave_probability_per_s;
  run.robots = {{1, "brick-a"}, {2, ""}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  run.events = {
      {5'000, 2, EventKind::left_nest, nan},     {10'000, 1, EventKind::left_nest, nan},
      {20'000, 1, EventKind::prey_gripped, nan}, {30'000, 1, EventKind::prey_deposited, nan},
      {30'000, 1, EventKind::parameter, 0.038},  {31'000, 1, EventKind::back_in_nest, nan},
      {60'000, 2, EventKind::gave_up, nan},      {60'000, 2, EventKind::parameter, 0.028},
      {70'000, 2, EventKind::back_in_nest, nan},
  };
  return run;
}

}  // namespace preylab::testing
