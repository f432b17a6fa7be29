#include "usecases/analyze.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace preylab::usecases {
namespace {

StudyInput sim_only_study() {
  analysis::RunRecord run;
  run.source = core::RunSource::sim;
  run.setup = core::Setup{4, 0.01};
  run.strategy = "labella";
  run.instance_id = "p0.01-s0001";
  StudyInput study;
  study.data.runs = {run};
  study.data.strategies = {"labella"};
  study.data.setups = {run.setup};
  study.data.discarded_runs = 3;
  study.data.discarded_real_runs = 1;
  study.content_hash = "abc";
  return study;
}

TEST(AnalyzeUseCase, ASourceWithoutValidRunsIsRefusedNamingIt) {
  AnalyzeRequest request;
  request.source = core::RunSource::real;
  const auto refused = analyze(sim_only_study(), request);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.errors().back().message, "the study holds no valid real run");
}

TEST(AnalyzeUseCase, OneSourceIsAnalysedAloneWithItsOwnDiscardedCount) {
  AnalyzeRequest request;
  request.source = core::RunSource::sim;
  request.options.resamples = 100;
  const auto analysed = analyze(sim_only_study(), request);
  ASSERT_TRUE(analysed.ok());
  EXPECT_EQ(analysed->source, "sim");
  ASSERT_EQ(analysed->analyses.size(), 1U);
  EXPECT_EQ(analysed->study.data.discarded_runs, 2);  // 3 discarded, 1 of them lab
  EXPECT_EQ(analysed->study.content_hash, "abc");
  EXPECT_EQ(analysed->pointers().front(), &analysed->analyses.front());
}

}  // namespace
}  // namespace preylab::usecases
