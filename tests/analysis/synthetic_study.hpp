#pragma once
// Synthetic runs with chosen metrics, so the pipeline can be checked against hand-computed
// values without the store or the simulator.
#include <string>
#include <vector>

#include "core/model.hpp"

namespace preylab::testing {

// The model's names these tests use beside the synthetic runs (`using namespace
// preylab::testing` brings them all).
using core::RunSource;
using core::Setup;

// One robot per rest value; robot 1 carries the whole duty time and all deposits.
// efficiency = retrieved / (duty_s / 3600).
inline core::Run synthetic_run(core::RunSource source, const core::Setup& setup,
                               const std::string& strategy, const std::string& instance_id,
                               std::uint64_t seed, int retrieved, double duty_s,
                               const std::vector<double>& rest_values_s = {100.0, 200.0}) {
  core::Run run;
  run.source = source;
  run.setup = setup;
  run.strategy = strategy;
  run.instance_id = instance_id;
  if (source == core::RunSource::sim)
    run.seed = seed;
  run.duration_ms = 3'600'000;
  run.id = core::to_string(source) + ":" + setup.key() + ":" + strategy + ":" + instance_id + ":" +
           std::to_string(seed);
  const auto duty_ms = static_cast<core::Millis>(duty_s * 1000.0);
  for (int r = 1; r <= static_cast<int>(rest_values_s.size()); ++r)
    run.robots.push_back({r, ""});
  run.events.push_back({0, 1, core::EventKind::left_nest, 0.0});
  for (int i = 0; i < retrieved; ++i) {
    run.events.push_back({1 + i, 1, core::EventKind::prey_deposited, static_cast<double>(i)});
  }
  run.events.push_back({duty_ms, 1, core::EventKind::back_in_nest, 0.0});
  for (int r = 1; r <= static_cast<int>(rest_values_s.size()); ++r) {
    run.events.push_back({duty_ms - 100 + r, r, core::EventKind::parameter,  // before the run ends
                          rest_values_s[static_cast<std::size_t>(r - 1)]});
  }
  return run;
}

// An instance with `prey` prey appearing in the first hour.
inline core::Instance synthetic_instance(const std::string& id, int prey) {
  core::Instance instance;
  instance.id = id;
  instance.duration_ms = 3'600'000;
  for (int i = 0; i < prey; ++i)
    instance.prey.push_back({static_cast<core::Millis>(i) * 1000, 10.0, 10.0});
  return instance;
}

}  // namespace preylab::testing
