#include "analysis/analysis.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "analysis/histogram.hpp"
#include "synthetic_study.hpp"

namespace v = preylab::analysis;
using namespace preylab::testing;  // synthetic runs and instances, RunSource, Setup

namespace {

// 8 sim blocks of one setup: alliance always retrieves most with the same duty time.
struct EightBlocks {
  std::vector<preylab::core::Run> runs;
  std::vector<preylab::core::Instance> instances;
  EightBlocks() {
    const Setup setup{4, 0.01};
    for (int b = 0; b < 8; ++b) {
      const std::string id = "i" + std::to_string(b);
      instances.push_back(synthetic_instance(id, 40));
      runs.push_back(synthetic_run(RunSource::sim, setup, "alliance", id, 100 + b, 30 + b, 3600));
      runs.push_back(
          synthetic_run(RunSource::sim, setup, "labella", id, 100 + b, 20 + (b % 3), 3600));
      runs.push_back(
          synthetic_run(RunSource::sim, setup, "li", id, 100 + b, 20 + ((b + 1) % 3), 3600));
    }
  }
};

TEST(Analysis, GatherComputesMetricsAndSkipsDiscardedAndOrphans) {
  EightBlocks s;
  s.runs[0].status = preylab::core::RunStatus::discarded;
  s.runs[1].instance_id = "missing";
  const v::StudyData data = v::gather(s.runs, s.instances);
  EXPECT_EQ(data.discarded_runs, 1);
  ASSERT_EQ(data.notes.size(), 1u);
  EXPECT_EQ(data.runs.size(), 22u);
  EXPECT_EQ(data.strategies, (std::vector<std::string>{"alliance", "labella", "li"}));
  // 30 + 7 deposits in 3600 s of duty: 37 prey per duty hour.
  for (const auto& r : data.runs) {
    if (r.strategy == "alliance" && r.instance_id == "i7") {
      EXPECT_DOUBLE_EQ(r.metrics.efficiency_prey_per_duty_h, 37.0);
      EXPECT_EQ(r.rest_equivalents_s, (std::vector<double>{100.0, 200.0}));
    }
  }
}

TEST(Analysis, BlocksDropIncompleteRows) {
  EightBlocks s;
  s.runs.pop_back();  // block i7 loses li
  const v::StudyData data = v::gather(s.runs, s.instances);
  const v::Blocks blocks =
      v::build_blocks(data, RunSource::sim, v::Metric::captured_prey, data.setups);
  EXPECT_EQ(blocks.values.size(), 7u);
  EXPECT_EQ(blocks.incomplete_dropped, 1);
}

TEST(Analysis, FriedmanThenExactPairwiseWithHolmAndFloors) {
  EightBlocks s;
  const v::StudyData data = v::gather(s.runs, s.instances);
  const v::AnalysisResult result = v::analyze(data, RunSource::sim, v::AnalysisOptions{});
  // Scopes "all" and "4x0.01" for two metrics.
  ASSERT_EQ(result.friedman.size(), 4u);
  const v::FriedmanRow& f = result.friedman.front();
  EXPECT_EQ(f.scope, "all");
  EXPECT_EQ(f.n_blocks, 8);
  EXPECT_LT(f.p_value, 0.01);
  // alliance beats both others in all 8 blocks: exact one-tailed p = 1/2^8, Holm x3 then x2.
  int alliance_rows = 0;
  for (const v::PairwiseRow& row : result.pairwise) {
    if (row.scope != "all" || row.metric != v::Metric::efficiency)
      continue;
    EXPECT_EQ(row.method, "exact");
    EXPECT_DOUBLE_EQ(row.floor_p_raw, 1.0 / 256.0);
    EXPECT_DOUBLE_EQ(row.floor_p, 3.0 / 256.0);
    if (row.b == "alliance")
      ADD_FAILURE() << "alliance should be the larger side";
    if (row.a == "alliance") {
      ++alliance_rows;
      EXPECT_DOUBLE_EQ(row.p_value, 1.0 / 256.0);
      EXPECT_DOUBLE_EQ(row.p_adjusted, 3.0 / 256.0);
      EXPECT_TRUE(row.significant);
      EXPECT_EQ(v::decision_for(row, "alliance", row.b), v::Decision::a_greater);
      EXPECT_EQ(v::decision_for(row, row.b, "alliance"), v::Decision::a_less);
    } else {
      EXPECT_FALSE(row.significant);
      EXPECT_EQ(v::decision_for(row, row.a, row.b), v::Decision::not_significant);
    }
  }
  EXPECT_EQ(alliance_rows, 2);
}

TEST(Analysis, CapturePercentMarksBestPerSetup) {
  EightBlocks s;
  const v::StudyData data = v::gather(s.runs, s.instances);
  const v::AnalysisResult result = v::analyze(data, RunSource::sim, v::AnalysisOptions{});
  ASSERT_EQ(result.capture_percent.size(), 3u);
  for (const v::CaptureRow& row : result.capture_percent) {
    EXPECT_EQ(row.appeared, 8 * 40);
    EXPECT_EQ(row.runs, 8);
    EXPECT_EQ(row.best, row.strategy == "alliance");
    if (row.strategy == "alliance") {
      EXPECT_EQ(row.captured, 8 * 30 + 28);  // Σ (30 + b), b = 0..7
      EXPECT_DOUBLE_EQ(row.percent, 100.0 * 268.0 / 320.0);
    }
  }
}

TEST(Analysis, ResultsAreIdenticalForTheSameSeedWithMonteCarlo) {
  EightBlocks s;
  const v::StudyData data = v::gather(s.runs, s.instances);
  v::AnalysisOptions options;
  options.exact_max_pairs = 4;  // force Monte Carlo
  options.resamples = 2000;
  const auto first = v::analyze(data, RunSource::sim, options);
  const auto second = v::analyze(data, RunSource::sim, options);
  ASSERT_EQ(first.pairwise.size(), second.pairwise.size());
  for (std::size_t i = 0; i < first.pairwise.size(); ++i) {
    EXPECT_EQ(first.pairwise[i].method, "monte-carlo");
    EXPECT_EQ(first.pairwise[i].p_value, second.pairwise[i].p_value);
  }
}

// EightBlocks plus a setup of one strategy only (8x0.01, alliance): nothing to test there.
struct EightBlocksAndALoneStrategy : EightBlocks {
  EightBlocksAndALoneStrategy() {
    for (int b = 0; b < 3; ++b) {
      const std::string id = "j" + std::to_string(b);
      instances.push_back(synthetic_instance(id, 40));
      runs.push_back(
          synthetic_run(RunSource::sim, Setup{8, 0.01}, "alliance", id, 200 + b, 40 + b, 3600));
    }
  }
};

TEST(Analysis, ProgressCountsEveryTestInOrderAndEndsAtTheTotal) {
  EightBlocksAndALoneStrategy s;
  const v::StudyData data = v::gather(s.runs, s.instances);
  // Per metric: "all" and 4x0.01 have 3 strategies (Friedman + 3 pairs = 4 tests each), 8x0.01
  // one strategy (1 step): 9; two metrics: 18.
  ASSERT_EQ(v::analysis_steps(data, RunSource::sim), 18);
  EXPECT_EQ(v::analysis_steps(data, RunSource::real), 0);
  v::AnalysisOptions options;
  options.exact_max_pairs = 4;  // Monte Carlo: the draws would show any change of order
  options.resamples = 2000;
  std::vector<std::pair<int, int>> calls;
  options.progress = [&](int done, int total) { calls.emplace_back(done, total); };
  const v::AnalysisResult with_progress = v::analyze(data, RunSource::sim, options);
  ASSERT_EQ(calls.size(), 18u);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].first, static_cast<int>(i) + 1);  // one step per call, never backwards
    EXPECT_EQ(calls[i].second, 18);
  }
  EXPECT_EQ(calls.back().first, calls.back().second);
  // The same results without a callback and on any number of threads.
  for (int threads : {1, 4}) {
    v::AnalysisOptions plain = options;
    plain.progress = nullptr;
    plain.threads = threads;
    const v::AnalysisResult without = v::analyze(data, RunSource::sim, plain);
    ASSERT_EQ(without.friedman.size(), with_progress.friedman.size());
    for (std::size_t i = 0; i < without.friedman.size(); ++i) {
      EXPECT_EQ(without.friedman[i].statistic, with_progress.friedman[i].statistic);
      EXPECT_EQ(without.friedman[i].p_value, with_progress.friedman[i].p_value);
    }
    ASSERT_EQ(without.pairwise.size(), with_progress.pairwise.size());
    for (std::size_t i = 0; i < without.pairwise.size(); ++i) {
      EXPECT_EQ(without.pairwise[i].method, "monte-carlo");
      EXPECT_EQ(without.pairwise[i].a, with_progress.pairwise[i].a);
      EXPECT_EQ(without.pairwise[i].p_value, with_progress.pairwise[i].p_value);
      EXPECT_EQ(without.pairwise[i].p_adjusted, with_progress.pairwise[i].p_adjusted);
    }
  }
}

TEST(Analysis, CancelStopsAtTheNextTest) {
  EightBlocks s;
  const v::StudyData data = v::gather(s.runs, s.instances);
  std::atomic<bool> cancel{false};
  v::AnalysisOptions options;
  options.cancel = &cancel;
  int calls = 0;
  options.progress = [&](int done, int) {
    ++calls;
    if (done == 5)
      cancel = true;  // as the desktop app's Cancel, from the progress report of test 5
  };
  EXPECT_THROW((void)v::analyze(data, RunSource::sim, options), v::Cancelled);
  EXPECT_EQ(calls, 5);  // no test ran after the flag was set
}

TEST(Analysis, BoxStatsTukeyWhiskers) {
  // Quartiles type 7 of 1..9 and 100: q1 3.25, median 5.5, q3 7.75; 100 lies beyond 1.5 IQR.
  const v::BoxStats box = v::box_stats({1, 2, 3, 4, 5, 6, 7, 8, 9, 100});
  EXPECT_DOUBLE_EQ(box.q1, 3.25);
  EXPECT_DOUBLE_EQ(box.median, 5.5);
  EXPECT_DOUBLE_EQ(box.q3, 7.75);
  EXPECT_DOUBLE_EQ(box.whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(box.whisker_high, 9.0);
  EXPECT_EQ(box.outliers, (std::vector<double>{100.0}));
}

TEST(Histogram, SharedAxisCoversEveryStrategyAndBinsEdges) {
  const v::HistogramAxis axis = v::shared_axis({{20.0, 667.0}, {250.0, 810.0}}, {});
  EXPECT_DOUBLE_EQ(axis.low_s, 0.0);
  EXPECT_DOUBLE_EQ(axis.high_s, 820.0);  // 810 rounded up to a 20 s bin
  EXPECT_EQ(axis.bins(), 41);
  const v::Histogram h = v::bin_values({0.0, 19.999, 20.0, 820.0, -1.0, 900.0}, axis);
  EXPECT_EQ(h.counts[0], 2);
  EXPECT_EQ(h.counts[1], 1);
  EXPECT_EQ(h.counts[40], 1);  // the upper edge falls in the last bin
  EXPECT_EQ(h.below_range, 1);
  EXPECT_EQ(h.above_range, 1);
  EXPECT_EQ(h.robots, 6);
  v::HistogramOptions fixed;
  fixed.bin_width_s = 50.0;
  fixed.high_s = 700.0;
  EXPECT_EQ(v::shared_axis({{1000.0}}, fixed).bins(), 14);
}

}  // namespace
