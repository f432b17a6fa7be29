// Speed targets of the "Statistics core" issue: exact paired permutation test at N = 40
// real-valued pairs <= 0.5 s; Monte Carlo at N = 360, B = 10^6 <= 1 s on one core.
#include <benchmark/benchmark.h>

#include "stats/stats.hpp"

namespace {

using namespace preylab::stats;

// Real-valued differences, slightly shifted so the p-value is neither 0 nor 1.
Sample differences(int n, std::uint64_t seed) {
  Xoshiro256 rng(seed);
  Sample d(n);
  for (Eigen::Index i = 0; i < n; ++i)
    d(i) = rng.uniform() - 0.45;
  return d;
}

void BM_ExactPermutation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Sample d = differences(n, 40);
  PermutationOptions options;
  options.method = PermutationMethod::exact;
  options.max_exact_pairs = 50;
  for (auto _ : state) {
    auto r = sign_flip_test(d, 0.0, options);
    benchmark::DoNotOptimize(r.p_value);
  }
}
BENCHMARK(BM_ExactPermutation)->Arg(20)->Arg(30)->Arg(40)->Arg(44)->Unit(benchmark::kMillisecond);

void BM_MonteCarloPermutation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Sample d = differences(n, 360);
  PermutationOptions options;
  options.method = PermutationMethod::monte_carlo;
  options.resamples = static_cast<std::uint64_t>(state.range(1));
  options.threads = 1;
  for (auto _ : state) {
    auto r = sign_flip_test(d, 0.0, options);
    benchmark::DoNotOptimize(r.p_value);
  }
}
BENCHMARK(BM_MonteCarloPermutation)
    ->Args({360, 100'000})
    ->Args({360, 1'000'000})
    ->Unit(benchmark::kMillisecond);

// n blocks of 3 treatments, U(0, 1) values from the project's generator seeded with `seed`.
BlockMatrix uniform_blocks(Eigen::Index n, std::uint64_t seed) {
  Xoshiro256 rng(seed);
  BlockMatrix m(n, 3);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m(i) = rng.uniform();
  return m;
}

void BM_FriedmanChiSquare(benchmark::State& state) {
  const BlockMatrix m = uniform_blocks(static_cast<Eigen::Index>(state.range(0)), 3);
  for (auto _ : state) {
    auto r = friedman_test(m);
    benchmark::DoNotOptimize(r.p_value);
  }
}
BENCHMARK(BM_FriedmanChiSquare)->Arg(360)->Unit(benchmark::kMicrosecond);

void BM_FriedmanExact(benchmark::State& state) {
  const BlockMatrix m = uniform_blocks(static_cast<Eigen::Index>(state.range(0)), 4);
  FriedmanOptions options;
  options.method = FriedmanMethod::exact;
  for (auto _ : state) {
    auto r = friedman_test(m, options);
    benchmark::DoNotOptimize(r.p_value);
  }
}
BENCHMARK(BM_FriedmanExact)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
