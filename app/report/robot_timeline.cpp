#include "app/report/robot_timeline.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace preylab::report {

std::string to_string(RobotState state) {
  switch (state) {
    case RobotState::rest:
      return "rest";
    case RobotState::search:
      return "search";
    case RobotState::retrieve:
      return "retrieve";
    case RobotState::give_up:
      return "give up";
  }
  return "rest";
}

namespace {

// Closes the open span at t and opens one in `next` (merging when the state does not change).
void switch_state(RobotTimeline& timeline, RobotState next, core::Millis t_ms) {
  StateSpan& open = timeline.spans.back();
  if (open.state == next)
    return;
  t_ms = std::max(t_ms, open.begin_ms);
  if (t_ms == open.begin_ms) {
    open.state = next;  // zero-length span: replace instead of keeping an empty one
  } else {
    open.end_ms = t_ms;
    timeline.spans.push_back({next, t_ms, t_ms});
  }
  // Adjacent spans of the same state (after a replacement) are merged.
  if (timeline.spans.size() >= 2) {
    auto& previous = timeline.spans[timeline.spans.size() - 2];
    if (previous.state == timeline.spans.back().state) {
      timeline.spans.pop_back();
    }
  }
}

}  // namespace

std::vector<RobotTimeline> build_timelines(const core::Run& run) {
  std::vector<RobotTimeline> timelines;
  std::map<int, std::size_t> index_of_robot;
  auto timeline_of = [&](int robot) -> RobotTimeline& {
    auto found = index_of_robot.find(robot);
    if (found != index_of_robot.end())
      return timelines[found->second];
    index_of_robot[robot] = timelines.size();
    RobotTimeline timeline;
    timeline.robot = robot;
    timeline.spans.push_back({RobotState::rest, 0, 0});
    timelines.push_back(std::move(timeline));
    return timelines.back();
  };
  for (const core::Robot& robot : run.robots)
    timeline_of(robot.id).label = robot.label;

  std::vector<core::Event> events = run.events;
  std::stable_sort(events.begin(), events.end(),
                   [](const core::Event& a, const core::Event& b) { return a.t_ms < b.t_ms; });
  core::Millis last_event_ms = 0;
  for (const core::Event& event : events) {
    RobotTimeline& timeline = timeline_of(event.robot);
    last_event_ms = std::max(last_event_ms, event.t_ms);
    timeline.count(event.kind);
    switch (event.kind) {
      case core::EventKind::left_nest:
        switch_state(timeline, RobotState::search, event.t_ms);
        break;
      case core::EventKind::prey_gripped:
        switch_state(timeline, RobotState::retrieve, event.t_ms);
        break;
      case core::EventKind::prey_deposited:
        switch_state(timeline, RobotState::rest, event.t_ms);
        break;
      case core::EventKind::gave_up:
        switch_state(timeline, RobotState::give_up, event.t_ms);
        break;
      case core::EventKind::back_in_nest:
        switch_state(timeline, RobotState::rest, event.t_ms);
        break;
      case core::EventKind::parameter:
        if (std::isfinite(event.value)) {
          timeline.parameter.push_back(
              {event.t_ms, event.value, core::rest_equivalent_s(run.parameter_kind, event.value)});
        }
        break;
    }
  }
  const core::Millis end_ms = std::max(run.duration_ms, last_event_ms);
  for (RobotTimeline& timeline : timelines)
    timeline.spans.back().end_ms = end_ms;
  return timelines;
}

}  // namespace preylab::report
