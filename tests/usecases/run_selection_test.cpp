#include "usecases/run_selection.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace preylab::usecases {
namespace {

core::Run run_of(core::RunSource source, core::Setup setup, const std::string& strategy,
                 const std::string& instance) {
  core::Run run;
  run.source = source;
  run.setup = setup;
  run.strategy = strategy;
  run.instance_id = instance;
  return run;
}

const core::Setup k4{4, 0.01};
const core::Setup k6{6, 0.02};

std::vector<core::Run> some_runs() {
  return {run_of(core::RunSource::sim, k4, "labella", "a"),
          run_of(core::RunSource::real, k4, "li", "b"), run_of(core::RunSource::sim, k6, "li", "c"),
          run_of(core::RunSource::real, k6, "labella", "d")};
}

std::vector<std::string> instances(const std::vector<core::Run>& runs) {
  std::vector<std::string> out;
  for (const auto& r : runs)
    out.push_back(r.instance_id);
  return out;
}

TEST(RunSelection, EmptyListsAndNoSourceSelectEverything) {
  EXPECT_EQ(instances(select_runs(some_runs(), RunSelection{})),
            (std::vector<std::string>{"a", "b", "c", "d"}));
}

TEST(RunSelection, SourceSetupAndStrategyEachNarrowInStoreOrder) {
  RunSelection real;
  real.source = core::RunSource::real;
  EXPECT_EQ(instances(select_runs(some_runs(), real)), (std::vector<std::string>{"b", "d"}));
  RunSelection six;
  six.setups = {k6};
  EXPECT_EQ(instances(select_runs(some_runs(), six)), (std::vector<std::string>{"c", "d"}));
  RunSelection li_sim;
  li_sim.source = core::RunSource::sim;
  li_sim.strategies = {"li", "alliance"};
  EXPECT_EQ(instances(select_runs(some_runs(), li_sim)), (std::vector<std::string>{"c"}));
}

TEST(RunSelection, SourceChoiceReadsBothSimAndRealOnly) {
  ASSERT_TRUE(source_choice("both").has_value());
  EXPECT_FALSE(source_choice("both")->has_value());
  ASSERT_TRUE(source_choice("real").has_value());
  EXPECT_EQ(**source_choice("real"), core::RunSource::real);
  EXPECT_FALSE(source_choice("lab").has_value());
}

TEST(RunSelection, StudyValuesAreSortedAndDistinct) {
  std::vector<core::RunSummary> runs(3);
  runs[0].strategy = "li";
  runs[0].setup = k6;
  runs[1].strategy = "labella";
  runs[1].setup = k4;
  runs[2].strategy = "li";
  runs[2].setup = k4;
  const StudyValues values = study_values(runs);
  EXPECT_EQ(values.strategies, (std::vector<std::string>{"labella", "li"}));
  EXPECT_EQ(values.setups, (std::vector<core::Setup>{k4, k6}));
}

TEST(RunSelection, SelectSourceTakesDiscardedCountsFromTheStudyTotals) {
  analysis::StudyData data;
  analysis::RunRecord sim;
  sim.source = core::RunSource::sim;
  sim.setup = k4;
  sim.strategy = "labella";
  analysis::RunRecord real = sim;
  real.source = core::RunSource::real;
  real.strategy = "li";
  data.runs = {sim, real};
  data.strategies = {"labella", "li"};
  data.setups = {k4};
  data.discarded_runs = 5;
  data.discarded_real_runs = 2;
  const analysis::StudyData lab = select_source(data, core::RunSource::real);
  EXPECT_EQ(lab.runs.size(), 1U);
  EXPECT_EQ(lab.strategies, (std::vector<std::string>{"li"}));
  EXPECT_EQ(lab.discarded_runs, 2);
  EXPECT_EQ(lab.discarded_real_runs, 2);
  const analysis::StudyData simulated = select_source(data, core::RunSource::sim);
  EXPECT_EQ(simulated.strategies, (std::vector<std::string>{"labella"}));
  EXPECT_EQ(simulated.discarded_runs, 3);
  EXPECT_EQ(simulated.discarded_real_runs, 0);
  EXPECT_EQ(simulated.setups, (std::vector<core::Setup>{k4}));
}

}  // namespace
}  // namespace preylab::usecases
