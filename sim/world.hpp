#pragma once
// The 2D world of one run: circular arena, light-marked nest, MindS-bots with bumpers, a front
// light sensor for prey, a back light sensor for the nest, a gripper with open/close delays,
// and the controller state machine of docs/method.md §4 (behaviours of thesis Table 5.1).
// Model and assumptions: docs/simulator.md.
#include <cstdint>

#include "core/diagnostic.hpp"
#include "core/model.hpp"
#include "sim/params.hpp"
#include "sim/strategy.hpp"

namespace preylab::sim {

struct RunSpec {
  core::Setup setup;
  const StrategyInfo* strategy = nullptr;  // from strategy_registry() (or a test's own)
  const core::Instance* instance = nullptr;
  std::uint64_t run_seed = 0;  // robot streams are derived from (run_seed, robot id)
  int run_index = 0;
  core::Millis duration_ms = 3'600'000;
  bool emulated = false;  // recorded in the Run (lab profile)
};

struct RunStatistics {
  std::uint64_t robot_steps = 0;  // control steps × robots actually simulated
  int appeared_prey = 0;
  int captured_prey = 0;
};

// Simulates one run and returns it as a model Run (source = sim, events sorted by (t, robot),
// parameters = every world parameter + the strategy's constants). Deterministic in
// (spec, params). The instance's content_hash is copied as the run's instance_hash.
[[nodiscard]] core::Run simulate_run(const RunSpec& spec, const WorldParams& params,
                                     RunStatistics* statistics = nullptr);

// The thesis' min_delay measurement (§5.2: "we placed a prey just outside the nest's perimeter
// and in front of the robot"): one robot that leaves at once, one prey just outside the nest in
// front of it; the mean time from `left_nest` to `prey_deposited` over `seeds` run seeds
// (0..seeds-1), in s. A world whose robot does not deposit the prey within 300 s (a parameters
// file's too slow or too blind world) is an input error "no-prey-deposited", with no file: the
// caller names the parameters' source in its `where`.
[[nodiscard]] core::Expected<double> min_delay_scenario_s(const WorldParams& params,
                                                          int seeds = 20);

// The seed of replicate `run_index` of `setup`: shared by every strategy (blocking).
[[nodiscard]] std::uint64_t run_seed(std::uint64_t campaign_seed, const core::Setup& setup,
                                     int run_index);

}  // namespace preylab::sim
