// One 3600-s run per iteration (Labella, p = 0.01) for colony sizes 2..50: how the world model
// scales with the number of robots. Counters: robot-steps per second (control steps x robots,
// resting robots included) and simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include "sim/instances.hpp"
#include "sim/world.hpp"

namespace {

using namespace preylab;

void BM_Run(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const sim::WorldParams world;
  const core::Instance instance = sim::generate_instance(0.01, 0, 1, 3'600'000, world);
  const core::Setup setup{size, 0.01};
  std::int64_t runs = 0;
  std::uint64_t active_steps = 0;
  for (auto _ : state) {
    const sim::RunSpec spec{setup,     sim::find_strategy("labella"),
                            &instance, sim::run_seed(1, setup, static_cast<int>(runs)),
                            0,         3'600'000,
                            false};
    sim::RunStatistics statistics;
    core::Run run = sim::simulate_run(spec, world, &statistics);
    benchmark::DoNotOptimize(run.events.data());
    active_steps += statistics.robot_steps;
    ++runs;
  }
  const double steps_per_run = 36000.0 * size;  // 3600 s / 100 ms × robots
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(steps_per_run * static_cast<double>(runs), benchmark::Counter::kIsRate);
  state.counters["active_fraction"] =
      static_cast<double>(active_steps) / (steps_per_run * static_cast<double>(runs));
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(3600.0 * static_cast<double>(runs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Run)->Arg(2)->Arg(4)->Arg(6)->Arg(10)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
