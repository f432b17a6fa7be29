// The analysis pipeline without the store and without figures, on synthetic studies shaped like
// the thesis campaign: 9 setups × 40 blocks × 3 strategies = 1080 sim runs.
#include <benchmark/benchmark.h>

#include "analysis/analysis.hpp"
#include "analysis/validation.hpp"
#include "synthetic_study.hpp"

namespace {

using preylab::core::RunSource;

preylab::analysis::StudyData thesis_shaped_study(int real_blocks) {
  std::vector<preylab::core::Run> runs;
  std::vector<preylab::core::Instance> instances;
  std::uint64_t state = 12345;
  auto next = [&state] {  // small LCG: varied but reproducible retrieval counts
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>(state >> 59);
  };
  for (int size : {2, 4, 6}) {
    for (double p : {0.005, 0.01, 0.02}) {
      const preylab::core::Setup setup{size, p};
      for (int b = 0; b < 40; ++b) {
        const std::string id = setup.key() + "-" + std::to_string(b);
        instances.push_back(preylab::testing::synthetic_instance(id, 60));
        for (const char* s : {"alliance", "labella", "li"}) {
          const int bonus = std::string(s) == "alliance" ? 4 : 0;
          runs.push_back(preylab::testing::synthetic_run(
              RunSource::sim, setup, s, id, 7, 20 + bonus + next(), 1800.0 + 60.0 * next(),
              {30.0 + next(), 300.0 + next()}));
          if (b < real_blocks && size == 4 && p < 0.015) {
            runs.push_back(preylab::testing::synthetic_run(
                RunSource::real, setup, s, id, 0, 20 + bonus + next(), 1800.0 + 60.0 * next(),
                {30.0 + next(), 320.0 + next()}));
          }
        }
      }
    }
  }
  return preylab::analysis::gather(runs, instances);
}

void BM_Analyze1080Runs(benchmark::State& state) {
  const auto data = thesis_shaped_study(0);
  preylab::analysis::AnalysisOptions options;
  options.resamples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(preylab::analysis::analyze(data, RunSource::sim, options));
  }
  state.SetLabel("1080 sim runs, B = " + std::to_string(options.resamples));
}
BENCHMARK(BM_Analyze1080Runs)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ValidateFiveRealRunsPerStrategy(benchmark::State& state) {
  const auto data = thesis_shaped_study(5);
  preylab::analysis::ValidationOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(preylab::analysis::validate(data, options));
  }
  state.SetLabel("1080 sim + 30 real runs, B = 1e5, 200 power replicates");
}
BENCHMARK(BM_ValidateFiveRealRunsPerStrategy)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
