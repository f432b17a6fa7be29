#pragma once
// Input files for the study CLI tests, written with the parsers' own writers so they follow
// docs/formats.md. Every lab-session file is EMULATED data (the manifest says so).
//
// Each sim run: 4 robots x 5 trials; a trial lasts 240 s and trials 0, 2, 4 end with a deposit,
// so per run: colony duty time = 4 x 5 x 240 s = 4800 s, retrieved prey = 4 x 3 = 12,
// efficiency = 12 / (4800 / 3600) = 9 prey per hour of duty time.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/model.hpp"
#include "parsers/formats.hpp"

namespace preylab::cli_test {

namespace fs = std::filesystem;

inline core::Instance fixture_instance() {
  core::Instance instance;
  instance.id = "p0.01-s0001";
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  instance.seed = 1;
  for (int i = 0; i < 36; ++i) {
    // 10 s apart, so that each robot's grips below find a distinct prey that has appeared.
    instance.prey.push_back(core::Prey{static_cast<core::Millis>(i) * 10'000,
                                       30.0 + static_cast<double>(i % 5) * 10.0,
                                       -40.0 + static_cast<double>(i % 7) * 10.0});
  }
  instance.content_hash = parsers::instance_content_hash(instance);
  return instance;
}

inline core::Run fixture_run(const core::Instance& instance, const std::string& strategy,
                             std::uint64_t seed, int shift_ms = 0) {
  core::Run run;
  run.source = core::RunSource::sim;
  run.setup = core::Setup{4, 0.01};
  run.strategy = strategy;
  run.parameter_kind = *parsers::default_parameter_kind(strategy);
  run.instance_id = instance.id;
  run.instance_hash = instance.content_hash;
  run.seed = seed;
  run.run_index = static_cast<int>(seed);
  run.duration_ms = 3'600'000;
  run.parameters = {{"simulator", "preylab-test-fixture 1"}, {"search_timeout_s", "228"}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool leave_probability = run.parameter_kind == core::ParameterKind::leave_probability_per_s;
  for (int r = 1; r <= 4; ++r) {
    run.robots.push_back(core::Robot{r, ""});
    core::Millis t = 1000 * r + shift_ms;
    for (int k = 0; k < 5; ++k) {
      run.events.push_back({t, r, core::EventKind::left_nest, nan});
      if (k % 2 == 0) {
        // A distinct prey per grip (the import refuses a prey deposited twice).
        const double prey = static_cast<double>(k * 4 + (r - 1));
        run.events.push_back({t + 60'000, r, core::EventKind::prey_gripped, prey});
        run.events.push_back({t + 200'000, r, core::EventKind::prey_deposited, prey});
      } else {
        run.events.push_back({t + 228'000, r, core::EventKind::gave_up, nan});
      }
      run.events.push_back({t + 240'000, r, core::EventKind::back_in_nest, nan});
      run.events.push_back(
          {t + 240'000, r, core::EventKind::parameter, leave_probability ? 0.01 * r : 100.0 * r});
      t += 400'000;
    }
  }
  std::stable_sort(run.events.begin(), run.events.end(), [](const auto& a, const auto& b) {
    return a.t_ms != b.t_ms ? a.t_ms < b.t_ms : a.robot < b.robot;
  });
  return run;
}

inline void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

template <class Writer>
std::string written(Writer&& writer) {
  std::ostringstream out;
  writer(out);
  return out.str();
}

// DIR/good: instance + 4 sim logs; DIR/lab: an emulated lab session (manifest, 4 RCX files,
// its instance); DIR/warn: a sim log with a non-monotonic time (a warning); DIR/bad: a sim log
// cut short (an error); DIR/conflict: the good labella seed-1 run with other events.
inline void write_fixtures(const fs::path& dir) {
  const core::Instance instance = fixture_instance();
  const std::string instance_text =
      written([&](std::ostream& o) { parsers::write_instance(o, instance); });
  write_file(dir / "good/instances/p0.01-s0001.inst", instance_text);
  for (const auto& [strategy, seed] : std::vector<std::pair<std::string, std::uint64_t>>{
           {"labella", 1}, {"li", 1}, {"alliance", 1}, {"labella", 2}}) {
    const auto run = fixture_run(instance, strategy, seed);
    write_file(dir / ("good/sim/" + strategy + "-s" + std::to_string(seed) + ".log"),
               written([&](std::ostream& o) { parsers::write_simlog(o, run); }));
  }
  write_file(dir / "conflict/labella-s1.log", written([&](std::ostream& o) {
               parsers::write_simlog(o, fixture_run(instance, "labella", 1, /*shift_ms=*/500));
             }));

  auto warned = fixture_run(instance, "li", 3);
  // Time goes backwards once (two robots' grips swapped: the order of the file, not its content).
  std::swap(warned.events[4].t_ms, warned.events[5].t_ms);
  write_file(dir / "warn/li-s3.log",
             written([&](std::ostream& o) { parsers::write_simlog(o, warned); }));

  const std::string full = written(
      [&](std::ostream& o) { parsers::write_simlog(o, fixture_run(instance, "alliance", 9)); });
  write_file(dir / "bad/truncated.log", full.substr(0, full.size() / 2));

  // Emulated lab session: one real-format run of Labella on the same instance.
  write_file(dir / "lab/p0.01-s0001.inst", instance_text);
  const auto lab_events = fixture_run(instance, "labella", 1).events;
  parsers::LabSession session;
  session.date = "2005-03-14";
  session.operator_name = "lab";
  session.notes = "emulated by the simulator's lab profile";
  session.emulated = true;
  parsers::LabRun lab_run;
  lab_run.setup = core::Setup{4, 0.01};
  lab_run.strategy = "labella";
  lab_run.instance_file = "p0.01-s0001.inst";
  lab_run.run_index = 1;
  for (int r = 1; r <= 4; ++r) {
    parsers::RcxDownload download;
    download.robot = r;
    download.program = "labella";
    std::int64_t sequence = 1;
    for (const auto& e : lab_events) {
      if (e.robot != r)
        continue;
      const int code = static_cast<int>(e.kind) + 1;
      const std::int64_t value =
          e.kind == core::EventKind::parameter ? std::llround(e.value * 10000.0) : 0;
      download.records.push_back(parsers::RcxRecord{sequence++, e.t_ms, code, value});
    }
    const std::string name = "robot" + std::to_string(r) + ".rcx";
    write_file(dir / "lab" / name,
               written([&](std::ostream& o) { parsers::write_rcx(o, download); }));
    lab_run.robots.push_back(parsers::LabRobotFile{r, name});
  }
  session.runs.push_back(lab_run);
  write_file(dir / "lab/session.toml",
             written([&](std::ostream& o) { parsers::write_manifest(o, session); }));
}

}  // namespace preylab::cli_test
