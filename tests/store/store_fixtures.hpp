#pragma once
// Synthetic instances, runs and raw files for the store tests, built directly (no parser), so
// the store is tested on exactly the values it is given.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/import_batch.hpp"
#include "core/model.hpp"
#include "core/sha256.hpp"

namespace preylab::store_test {

inline core::Instance make_instance(const std::string& id, int prey_count, std::uint64_t seed) {
  core::Instance instance;
  instance.id = id;
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  instance.seed = seed;
  std::string canonical = "duration_ms 3600000\n";
  for (int i = 0; i < prey_count; ++i) {
    core::Prey prey{
        static_cast<core::Millis>(i) * 97'000 + static_cast<core::Millis>(seed % 7) * 1000,
        10.0 + i * 1.5, -20.0 + static_cast<double>(seed % 11)};
    instance.prey.push_back(prey);
    canonical += std::to_string(prey.appear_ms) + " " + std::to_string(prey.x_cm) + " " +
                 std::to_string(prey.y_cm) + "\n";
  }
  instance.content_hash = core::sha256_hex(canonical);
  return instance;
}

// A sim run on `instance` with `robots` robots and `trials` trials each; `variant` changes the
// recorded data without changing the key.
inline core::Run make_run(const core::Instance& instance, const std::string& strategy,
                          std::uint64_t seed, int robots = 4, int trials = 5, int variant = 0) {
  core::Run run;
  run.source = core::RunSource::sim;
  run.setup = core::Setup{robots, instance.prey_probability};
  run.strategy = strategy;
  run.parameter_kind = strategy == "labella" ? core::ParameterKind::leave_probability_per_s
                                             : core::ParameterKind::rest_time_s;
  run.instance_id = instance.id;
  run.instance_hash = instance.content_hash;
  run.seed = seed;
  run.run_index = static_cast<int>(seed % 40);
  run.duration_ms = 3'600'000;
  run.parameters = {{"controller_period_ms", "100"}, {"search_timeout_s", "228"}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int r = 1; r <= robots; ++r) {
    run.robots.push_back(core::Robot{r, "robot-" + std::to_string(r)});
    core::Millis t = 1000 * r + variant;
    for (int k = 0; k < trials; ++k) {
      run.events.push_back({t, r, core::EventKind::left_nest, nan});
      if (k % 2 == 0) {
        run.events.push_back(
            {t + 60'000, r, core::EventKind::prey_gripped, static_cast<double>(k)});
        run.events.push_back(
            {t + 90'000, r, core::EventKind::prey_deposited, static_cast<double>(k)});
      } else {
        run.events.push_back({t + 228'000, r, core::EventKind::gave_up, nan});
      }
      run.events.push_back({t + 240'000, r, core::EventKind::back_in_nest, nan});
      run.events.push_back({t + 240'000, r, core::EventKind::parameter, 0.01 + 0.005 * k});
      t += 300'000;
    }
  }
  run.id = core::run_key(run);
  return run;
}

// Raw bytes standing for the run's log file; provenance points at them.
inline core::RawFile attach_raw_file(core::Run& run, const std::string& path,
                                     const std::string& extra = {}) {
  core::RawFile file;
  file.path = path;
  file.format = "simlog";
  file.bytes = "# synthetic log of " + core::run_key(run) + "\r\n" + extra +
               std::string("\0binary\xff", 8) + std::to_string(run.events.size()) + " " +
               (run.events.empty() ? std::string() : std::to_string(run.events.front().t_ms));
  file.sha256 = core::sha256_hex(file.bytes);
  run.provenance.files = {
      core::SourceFile{path, file.sha256, static_cast<std::int64_t>(file.bytes.size()), "simlog"}};
  run.provenance.importer_version = "preylab test";
  return file;
}

inline core::ImportBatch batch_of(const std::vector<core::Instance>& instances,
                                  std::vector<core::Run> runs) {
  core::ImportBatch batch;
  batch.instances = instances;
  for (core::Run& run : runs) {
    batch.files.push_back(attach_raw_file(run, "logs/" + core::run_key(run) + ".log"));
    // Keys contain ':'; the path is only a label here.
    batch.runs.push_back(std::move(run));
  }
  return batch;
}

// A fresh temporary folder per test.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("preylab-store-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The schema-1 fixture study (study-schema-v1.db): its content hash, printed by `preylab ls`
// when the fixture was written, and the runs and events (in all) it holds.
constexpr const char* kV1ContentHash =
    "e7930b8c66ac5069c5c4b2c1c4574a5a8cc43192fec77015428f4e033e949075";
constexpr std::size_t kV1Runs = 17;
constexpr std::size_t kV1Events = 3494;

// The events of every run.
inline std::size_t event_count(const std::vector<core::Run>& runs) {
  std::size_t events = 0;
  for (const auto& run : runs)
    events += run.events.size();
  return events;
}

}  // namespace preylab::store_test
