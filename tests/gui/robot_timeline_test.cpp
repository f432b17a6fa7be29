// Unit tests of the run timeline's state strips and parameter trajectory
// (app/report/robot_timeline).
#include "app/report/robot_timeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/gui/study_matrix.hpp"
#include "tests/report/two_robot_run.hpp"

namespace preylab::gui {
namespace {

using core::EventKind;
using report::build_timelines;
using report::RobotState;
using report::RobotTimeline;
using report::to_string;

using testing::two_robot_run;

TEST(RobotTimeline, SuccessfulTrialGoesRestSearchRetrieveRest) {
  const auto timelines = build_timelines(two_robot_run());
  ASSERT_EQ(timelines.size(), 2U);
  const RobotTimeline& robot1 = timelines[0];
  EXPECT_EQ(robot1.robot, 1);
  EXPECT_EQ(robot1.label, "brick-a");
  ASSERT_EQ(robot1.spans.size(), 4U);
  EXPECT_EQ(robot1.spans[0].state, RobotState::rest);
  EXPECT_EQ(robot1.spans[0].end_ms, 10'000);
  EXPECT_EQ(robot1.spans[1].state, RobotState::search);
  EXPECT_EQ(robot1.spans[1].begin_ms, 10'000);
  EXPECT_EQ(robot1.spans[1].end_ms, 20'000);
  EXPECT_EQ(robot1.spans[2].state, RobotState::retrieve);
  EXPECT_EQ(robot1.spans[2].end_ms, 30'000);
  // Deposit ends the trial's work: rest from the deposit on, merged with back_in_nest.
  EXPECT_EQ(robot1.spans[3].state, RobotState::rest);
  EXPECT_EQ(robot1.spans[3].begin_ms, 30'000);
  EXPECT_EQ(robot1.spans[3].end_ms, 100'000);
  EXPECT_EQ(robot1.trials, 1);
  EXPECT_EQ(robot1.successes, 1);
  EXPECT_EQ(robot1.failures, 0);
}

TEST(RobotTimeline, FailedTrialShowsGiveUpUntilBackInNest) {
  const auto timelines = build_timelines(two_robot_run());
  const RobotTimeline& robot2 = timelines[1];
  ASSERT_EQ(robot2.spans.size(), 4U);
  EXPECT_EQ(robot2.spans[1].state, RobotState::search);
  EXPECT_EQ(robot2.spans[2].state, RobotState::give_up);
  EXPECT_EQ(robot2.spans[2].begin_ms, 60'000);
  EXPECT_EQ(robot2.spans[2].end_ms, 70'000);
  EXPECT_EQ(robot2.spans[3].state, RobotState::rest);
  EXPECT_EQ(robot2.failures, 1);
}

TEST(RobotTimeline, SpansAreContiguousFromZeroToTheEnd) {
  for (const RobotTimeline& timeline : build_timelines(two_robot_run())) {
    ASSERT_FALSE(timeline.spans.empty());
    EXPECT_EQ(timeline.spans.front().begin_ms, 0);
    EXPECT_EQ(timeline.spans.back().end_ms, 100'000);
    for (std::size_t i = 1; i < timeline.spans.size(); ++i) {
      EXPECT_EQ(timeline.spans[i].begin_ms, timeline.spans[i - 1].end_ms);
      EXPECT_NE(timeline.spans[i].state, timeline.spans[i - 1].state);
    }
  }
}

TEST(RobotTimeline, ParameterTrajectoryUsesTheRestEquivalent) {
  const auto timelines = build_timelines(two_robot_run());
  ASSERT_EQ(timelines[0].parameter.size(), 1U);
  EXPECT_EQ(timelines[0].parameter[0].t_ms, 30'000);
  EXPECT_DOUBLE_EQ(timelines[0].parameter[0].value, 0.038);
  // Labella's rest equivalent is 1/P_l seconds (docs/method.md §5.1).
  EXPECT_DOUBLE_EQ(timelines[0].parameter[0].rest_equivalent_s, 1.0 / 0.038);
  EXPECT_DOUBLE_EQ(timelines[1].parameter[0].rest_equivalent_s, 1.0 / 0.028);
}

TEST(RobotTimeline, RestTimeStrategiesKeepTheValue) {
  core::Run run = two_robot_run();
  run.parameter_kind = core::ParameterKind::rest_time_s;  // Li's WINT (docs/method.md §5.3)
  const auto timelines = build_timelines(run);
  EXPECT_DOUBLE_EQ(timelines[0].parameter[0].rest_equivalent_s, 0.038);
}

TEST(RobotTimeline, RobotOnlyInEventsIsAppendedAndGripWhileRestingSwitchesToRetrieve) {
  core::Run run;
  run.duration_ms = 50'000;
  // A lost left_nest record: the grip implies the robot was out.
  run.events = {{10'000, 7, EventKind::prey_gripped, 0.0}};
  const auto timelines = build_timelines(run);
  ASSERT_EQ(timelines.size(), 1U);
  EXPECT_EQ(timelines[0].robot, 7);
  ASSERT_EQ(timelines[0].spans.size(), 2U);
  EXPECT_EQ(timelines[0].spans[1].state, RobotState::retrieve);
  EXPECT_EQ(timelines[0].spans[1].end_ms, 50'000);
}

TEST(RobotTimeline, EventAtTimeZeroReplacesTheInitialRest) {
  core::Run run;
  run.duration_ms = 20'000;
  run.robots = {{1, ""}};
  run.events = {{0, 1, EventKind::left_nest, 0.0}};
  const auto timelines = build_timelines(run);
  ASSERT_EQ(timelines[0].spans.size(), 1U);
  EXPECT_EQ(timelines[0].spans[0].state, RobotState::search);
}

// ---- study matrix ---------------------------------------------------------------------------
core::RunSummary summary(const char* setup, const char* strategy, core::RunSource source,
                         core::RunStatus status = core::RunStatus::valid, bool emulated = false) {
  core::RunSummary run;
  run.setup = *core::Setup::from_key(setup);
  run.strategy = strategy;
  run.source = source;
  run.status = status;
  run.emulated = emulated;
  return run;
}

TEST(StudyMatrix, CountsRunsPerSetupStrategyAndSource) {
  using core::RunSource;
  using core::RunStatus;
  const std::vector<core::RunSummary> runs = {
      summary("4x0.01", "li", RunSource::sim),
      summary("4x0.01", "li", RunSource::sim),
      summary("2x0.005", "labella", RunSource::sim),
      summary("4x0.01", "li", RunSource::real, RunStatus::valid, true),
      summary("4x0.01", "li", RunSource::real, RunStatus::discarded, true),
      summary("4x0.01", "labella", RunSource::real),
  };
  const StudyMatrix matrix = build_study_matrix(runs);
  ASSERT_EQ(matrix.setups.size(), 2U);
  EXPECT_EQ(matrix.setups[0].key(), "2x0.005");  // sorted by colony size first
  EXPECT_EQ(matrix.setups[1].key(), "4x0.01");
  ASSERT_EQ(matrix.columns.size(), 4U);
  EXPECT_EQ(matrix.columns[0], (MatrixColumn{"labella", RunSource::sim}));
  EXPECT_EQ(matrix.columns[1], (MatrixColumn{"labella", RunSource::real}));
  EXPECT_EQ(matrix.columns[2], (MatrixColumn{"li", RunSource::sim}));
  EXPECT_EQ(matrix.columns[3], (MatrixColumn{"li", RunSource::real}));
  EXPECT_EQ(matrix.at(1, 2).valid_runs, 2);
  EXPECT_EQ(matrix.at(1, 3).valid_runs, 1);
  EXPECT_EQ(matrix.at(1, 3).discarded_runs, 1);
  EXPECT_EQ(matrix.at(1, 3).emulated_runs, 2);
  EXPECT_EQ(matrix.at(0, 2).valid_runs, 0);
  EXPECT_EQ(matrix.total_runs(), 6);
  EXPECT_EQ(cell_text(matrix.at(1, 2)), "2");
  EXPECT_EQ(cell_text(matrix.at(1, 3)), "1 + 1 discarded emulated");
  EXPECT_EQ(cell_text(matrix.at(0, 2)), "");
}

TEST(StudyMatrix, EmptyStudyHasNoRowsOrColumns) {
  const StudyMatrix matrix = build_study_matrix({});
  EXPECT_TRUE(matrix.setups.empty());
  EXPECT_TRUE(matrix.columns.empty());
  EXPECT_EQ(matrix.total_runs(), 0);
}

}  // namespace
}  // namespace preylab::gui
