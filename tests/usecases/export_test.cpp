#include "usecases/export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "tests/app/study_fixtures.hpp"

namespace preylab::usecases {
namespace {

std::string cell_text(const core::Table& table, std::size_t row, const std::string& column) {
  const auto it = std::find(table.columns.begin(), table.columns.end(), column);
  EXPECT_NE(it, table.columns.end()) << column;
  return core::cell_csv(
      table.rows.at(row).at(static_cast<std::size_t>(it - table.columns.begin())));
}

TEST(ExportUseCase, RunsTableHasTheFixtureMetricsAndNaWithoutItsInstance) {
  const core::Instance instance = cli_test::fixture_instance();
  const std::vector<core::Run> runs = {cli_test::fixture_run(instance, "labella", 1)};
  const core::Table known = runs_table(runs, {{instance.id, instance}});
  ASSERT_EQ(known.rows.size(), 1U);
  EXPECT_EQ(known.columns.front(), "run_id");
  EXPECT_EQ(cell_text(known, 0, "efficiency_prey_per_duty_h"), "9");
  EXPECT_EQ(cell_text(known, 0, "retrieved_prey"), "12");
  EXPECT_EQ(cell_text(known, 0, "appeared_prey"), "36");
  const core::Table unknown = runs_table(runs, {});
  EXPECT_EQ(cell_text(unknown, 0, "appeared_prey"), "NA");
}

TEST(ExportUseCase, RobotsTableHasOneRowPerRobotWithTheParameterInItsUnitsColumn) {
  const core::Instance instance = cli_test::fixture_instance();
  const core::Table robots = robots_table({cli_test::fixture_run(instance, "labella", 1)});
  ASSERT_EQ(robots.rows.size(), 4U);
  EXPECT_EQ(cell_text(robots, 3, "robot"), "4");
  EXPECT_EQ(cell_text(robots, 0, "trials"), "5");
  // labella learns a leave probability: the rest-time column is NA.
  EXPECT_EQ(cell_text(robots, 0, "rest_time_s"), "NA");
  EXPECT_NE(cell_text(robots, 0, "leave_probability_per_s"), "NA");
}

TEST(ExportUseCase, TableNamesAreRunsRobotsAndEventsOnly) {
  EXPECT_EQ(export_table_from_name("events"), ExportTable::events);
  EXPECT_EQ(export_table_from_name("robots"), ExportTable::robots);
  EXPECT_FALSE(export_table_from_name("run").has_value());
}

}  // namespace
}  // namespace preylab::usecases
