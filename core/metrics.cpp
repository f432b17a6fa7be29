#include "core/metrics.hpp"

#include <cmath>
#include <limits>
#include <map>

namespace preylab::core {

RunMetrics compute_run_metrics(const Run& run, const Instance& instance) {
  RunMetrics m;
  for (const Prey& prey : instance.prey) {
    if (prey.appear_ms < run.duration_ms)
      ++m.appeared_prey;
  }
  // Per robot: when it left the nest, if it is outside now.
  std::map<int, Millis> outside_since;
  Millis duty_ms = 0;
  for (const Event& e : run.events) {
    if (e.t_ms > run.duration_ms)
      continue;
    switch (e.kind) {
      case EventKind::left_nest:
        outside_since.try_emplace(e.robot, e.t_ms);
        break;
      case EventKind::back_in_nest: {
        auto it = outside_since.find(e.robot);
        if (it != outside_since.end()) {
          duty_ms += e.t_ms - it->second;
          outside_since.erase(it);
        }
        break;
      }
      case EventKind::prey_deposited:
        ++m.retrieved_prey;
        break;
      default:
        break;
    }
  }
  for (const auto& [robot, since] : outside_since)
    duty_ms += run.duration_ms - since;
  m.colony_duty_time_s = static_cast<double>(duty_ms) / 1000.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.efficiency_prey_per_duty_h =
      duty_ms > 0 ? m.retrieved_prey / (m.colony_duty_time_s / 3600.0) : nan;
  m.capture_ratio =
      m.appeared_prey > 0 ? static_cast<double>(m.retrieved_prey) / m.appeared_prey : nan;
  return m;
}

void TrialCounts::count(EventKind kind) {
  switch (kind) {
    case EventKind::left_nest:
      ++trials;
      break;
    case EventKind::prey_deposited:
      ++successes;
      break;
    case EventKind::gave_up:
      ++failures;
      break;
    default:
      break;
  }
}

std::vector<RobotFinalParameter> final_parameters(const Run& run) {
  std::vector<RobotFinalParameter> out;
  std::map<int, std::size_t> index;
  for (const Robot& r : run.robots) {
    index[r.id] = out.size();
    RobotFinalParameter f;
    f.robot = r.id;
    out.push_back(f);
  }
  for (const Event& e : run.events) {
    if (e.t_ms > run.duration_ms)
      continue;
    auto it = index.find(e.robot);
    if (it == index.end())
      continue;
    RobotFinalParameter& f = out[it->second];
    if (e.kind == EventKind::parameter)
      f.final_parameter = e.value;
    f.count(e.kind);
  }
  for (RobotFinalParameter& f : out) {
    if (f.final_parameter)
      f.rest_equivalent_s = rest_equivalent_s(run.parameter_kind, *f.final_parameter);
  }
  return out;
}

}  // namespace preylab::core
