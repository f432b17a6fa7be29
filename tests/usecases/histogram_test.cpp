#include "usecases/histogram.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace preylab::usecases {
namespace {

const core::Setup k4{4, 0.01};
const core::Setup k6{6, 0.02};

analysis::RunRecord record(core::RunSource source, core::Setup setup, const std::string& strategy,
                           std::vector<double> rest_s) {
  analysis::RunRecord r;
  r.source = source;
  r.setup = setup;
  r.strategy = strategy;
  r.rest_equivalents_s = std::move(rest_s);
  return r;
}

analysis::StudyData study() {
  analysis::StudyData data;
  data.runs = {record(core::RunSource::sim, k4, "li", {10.0, 30.0}),
               record(core::RunSource::sim, k4, "labella", {50.0}),
               record(core::RunSource::real, k4, "li", {70.0}),
               record(core::RunSource::sim, k4, "li", {15.0}),
               // another setup: never counted, and its 900 s do not stretch the axis
               record(core::RunSource::real, k6, "labella", {900.0})};
  data.strategies = {"labella", "li"};
  data.setups = {k4, k6};
  return data;
}

TEST(HistogramUseCase, BothSourcesSideBySideStrategyMajorOnOneAxis) {
  HistogramRequest request;
  request.setup = k4;
  const auto result = histogram(study(), request);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->sources,
            (std::vector<core::RunSource>{core::RunSource::sim, core::RunSource::real}));
  ASSERT_EQ(result->histograms.size(), 4U);  // labella sim, labella real, li sim, li real
  EXPECT_EQ(result->histograms[0].strategy, "labella");
  EXPECT_EQ(result->histograms[1].source, core::RunSource::real);
  EXPECT_EQ(result->histograms[1].runs, 0);  // labella has no lab run of 4x0.01
  EXPECT_EQ(result->histograms[2].strategy, "li");
  EXPECT_EQ(result->histograms[2].runs, 2);
  EXPECT_EQ(result->histograms[2].robots, 3);
  EXPECT_EQ(result->histograms[3].runs, 1);
  EXPECT_DOUBLE_EQ(result->axis.high_s, 700.0);  // the default axis: 6x0.02's run is left out
}

TEST(HistogramUseCase, OneSourceAndStrategiesAskedNarrowTheDrawingNotTheAxis) {
  HistogramRequest request;
  request.setup = k4;
  request.source = core::RunSource::sim;
  request.strategies = {"li"};
  request.options.bin_width_s = 10.0;
  const auto result = histogram(study(), request);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result->histograms.size(), 1U);
  EXPECT_EQ(result->histograms[0].counts.size(), 70U);
  EXPECT_EQ(result->histograms[0].counts[1], 2);  // 10 s and 15 s
  EXPECT_EQ(result->histograms[0].counts[3], 1);  // 30 s
}

TEST(HistogramUseCase, NoMatchingRunIsARejectedRequestNamingWhatWasAsked) {
  HistogramRequest request;
  request.setup = k6;
  request.source = core::RunSource::sim;
  const auto result = histogram(study(), request);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.errors().back().message, "no valid sim run of setup 6x0.02");
  request.source.reset();
  request.strategies = {"li"};
  EXPECT_EQ(histogram(study(), request).errors().back().message,
            "no valid run of setup 6x0.02 for the strategies asked");
}

}  // namespace
}  // namespace preylab::usecases
