// Parse throughput (bytes/s) of generated simulator logs and RCX downloads. The inputs are
// generated in memory with the project's writers (a 6-robot, 3600 s Labella-like event stream
// with parameter values at full double precision), so the numbers measure the parsers only.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <streambuf>
#include <string>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"

namespace {

using namespace preylab;

// Read-only istream over the text, as load_inputs() parses files already in memory.
class ViewStreambuf : public std::streambuf {
 public:
  explicit ViewStreambuf(const std::string& text) {
    char* begin = const_cast<char*>(text.data());  // NOLINT: the get area is never written
    setg(begin, begin, begin + text.size());
  }
};

// Simulator log with about `events` events over 6 robots.
std::string make_simlog(int events) {
  core::Run run;
  run.parameters = {{"simulator", "preylab-sim 0.1.0"}, {"speed_cm_s", "12.5 assumed"}};
  run.strategy = "labella";
  run.parameter_kind = core::ParameterKind::leave_probability_per_s;
  run.setup = {6, 0.02};
  run.instance_id = "p0.02-s0001";
  run.instance_hash = std::string(64, 'a');
  run.seed = 1;
  run.duration_ms = 3'600'000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> p(0.0015, 0.05);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  core::Millis t = 0;
  for (int i = 0; i < events; ++i) {
    t += 1 + static_cast<core::Millis>(rng() % 200);  // written in time order, as a simulator logs
    const int robot = 1 + static_cast<int>(rng() % 6);
    const auto kind = static_cast<core::EventKind>(i % 6);
    const double value =
        kind == core::EventKind::parameter ? p(rng)
        : (kind == core::EventKind::prey_gripped || kind == core::EventKind::prey_deposited)
            ? static_cast<double>(rng() % 80)
            : nan;
    run.events.push_back({t, robot, kind, value});
  }
  std::ostringstream out;
  parsers::write_simlog(out, run);
  return out.str();
}

std::string make_rcx(int records) {
  parsers::RcxDownload download;
  download.robot = 3;
  download.program = "labella";
  std::mt19937_64 rng(11);
  std::int64_t t = 0;
  for (int i = 0; i < records; ++i) {
    t += static_cast<std::int64_t>(rng() % 2000);
    const int code = 1 + i % 6;
    download.records.push_back(
        {i + 1, t, code, code == 6 ? static_cast<std::int64_t>(15 + rng() % 485) : 0});
  }
  std::ostringstream out;
  parsers::write_rcx(out, download);
  return out.str();
}

void BM_ParseSimlog(benchmark::State& state) {
  const std::string text = make_simlog(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    ViewStreambuf buffer(text);
    std::istream in(&buffer);
    auto result = parsers::parse_simlog(in, "bench.simlog");
    if (!result.ok())
      state.SkipWithError("simlog rejected");
    benchmark::DoNotOptimize(result);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
}
BENCHMARK(BM_ParseSimlog)->Arg(10'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

void BM_ParseRcx(benchmark::State& state) {
  const std::string text = make_rcx(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    ViewStreambuf buffer(text);
    std::istream in(&buffer);
    auto result = parsers::parse_rcx(in, "bench.rcx");
    if (!result.ok())
      state.SkipWithError("rcx rejected");
    benchmark::DoNotOptimize(result);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
}
// A brick's datalog holds a few thousand records; 1e6 shows the asymptotic rate.
BENCHMARK(BM_ParseRcx)->Arg(2'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

void BM_WriteSimlog(benchmark::State& state) {
  const std::string text = make_simlog(1'000'000);
  std::istringstream in(text);
  const auto run = parsers::parse_simlog(in, "bench.simlog").value();
  for (auto _ : state) {
    std::ostringstream out;
    parsers::write_simlog(out, run);
    benchmark::DoNotOptimize(out);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_WriteSimlog)->Unit(benchmark::kMillisecond);

// The semantic rules (core::check_run) on the parsed run of bench/store's 200 MB log: 4 robots
// each leaving, giving up, coming back and updating its parameter every millisecond. Measures
// the rules' share of an import (docs/benchmarks.md, "Semantic rules").
void BM_CheckRun(benchmark::State& state) {
  core::Instance instance;
  instance.id = "p0.01-big";
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  instance.prey = {core::Prey{1000, 10.0, 10.0}};
  core::Run run;
  run.source = core::RunSource::sim;
  run.setup = core::Setup{4, 0.01};
  run.strategy = "labella";
  run.parameter_kind = core::ParameterKind::leave_probability_per_s;
  run.instance_id = instance.id;
  run.duration_ms = 3'600'000;
  for (int r = 1; r <= 4; ++r)
    run.robots.push_back(core::Robot{r, ""});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (core::Millis t = 0; static_cast<std::int64_t>(run.events.size()) < state.range(0); ++t) {
    for (int r = 1; r <= 4; ++r) {
      run.events.push_back({t, r, core::EventKind::left_nest, nan});
      run.events.push_back({t, r, core::EventKind::gave_up, nan});
      run.events.push_back({t, r, core::EventKind::back_in_nest, nan});
      run.events.push_back({t, r, core::EventKind::parameter, 0.01});
    }
  }
  core::RunCheckContext context;
  context.instance = &instance;
  for (auto _ : state) {
    auto findings = core::check_run(run, context);
    if (!findings.empty())
      state.SkipWithError("the run breaks a rule");
    benchmark::DoNotOptimize(findings);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(run.events.size()));
}
BENCHMARK(BM_CheckRun)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
