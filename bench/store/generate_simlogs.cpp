// Writes N synthetic simulator logs (realistic size: 4 robots, 1 h, ~15 trials per robot,
// a few hundred events) plus their instances, for the import benchmark. Synthetic: the event
// times are drawn to look like foraging runs, not produced by the simulator.
//   generate_simlogs DIR N
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "parsers/formats.hpp"

using namespace preylab;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: generate_simlogs DIR N\n");
    return 1;
  }
  const std::filesystem::path dir = argv[1];
  const long count = std::stol(argv[2]);
  std::filesystem::create_directories(dir / "instances");
  std::filesystem::create_directories(dir / "logs");
  const char* strategies[] = {"labella", "alliance", "li"};
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // 40 instances at p = 0.01; every run uses one of them (blocks of strategies x seeds).
  std::vector<core::Instance> instances;
  for (int i = 0; i < 40; ++i) {
    core::Instance instance;
    char id[32];
    std::snprintf(id, sizeof id, "p0.01-s%04d", i + 1);
    instance.id = id;
    instance.duration_ms = 3'600'000;
    instance.prey_probability = 0.01;
    instance.seed = static_cast<std::uint64_t>(i + 1);
    std::mt19937_64 rng(instance.seed.value());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int s = 0; s < 3600; ++s) {
      if (unit(rng) < 0.01) {
        instance.prey.push_back(
            core::Prey{s * 1000, -100.0 + 200.0 * unit(rng), -100.0 + 200.0 * unit(rng)});
      }
    }
    instance.content_hash = parsers::instance_content_hash(instance);
    std::ofstream(dir / "instances" / (instance.id + ".inst"), std::ios::binary) << [&] {
      std::ostringstream o;
      parsers::write_instance(o, instance);
      return o.str();
    }();
    instances.push_back(std::move(instance));
  }

  std::size_t events_total = 0;
  for (long n = 0; n < count; ++n) {
    const core::Instance& instance = instances[static_cast<std::size_t>(n) % instances.size()];
    core::Run run;
    run.source = core::RunSource::sim;
    run.setup = core::Setup{4, 0.01};
    run.strategy = strategies[(n / 40) % 3];
    run.parameter_kind = *parsers::default_parameter_kind(run.strategy);
    run.instance_id = instance.id;
    run.instance_hash = instance.content_hash;
    run.seed = static_cast<std::uint64_t>(n + 1);
    run.run_index = static_cast<int>(n % 40);
    run.duration_ms = 3'600'000;
    run.parameters = {{"simulator", "preylab-bench-synthetic 1"}, {"search_timeout_s", "228"}};
    std::mt19937_64 rng(static_cast<std::uint64_t>(n) * 7919u + 1u);
    std::uniform_int_distribution<int> rest_ms(5'000, 60'000), trip_ms(40'000, 228'000);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int prey_index = 0;
    for (int r = 1; r <= 4; ++r) {
      run.robots.push_back(core::Robot{r, ""});
      core::Millis t = rest_ms(rng);
      double parameter = 0.033;
      while (t < run.duration_ms) {
        run.events.push_back({t, r, core::EventKind::left_nest, nan});
        const core::Millis trip = trip_ms(rng);
        if (unit(rng) < 0.6) {
          run.events.push_back(
              {t + trip / 2, r, core::EventKind::prey_gripped, static_cast<double>(prey_index)});
          run.events.push_back(
              {t + trip, r, core::EventKind::prey_deposited, static_cast<double>(prey_index++)});
          parameter = std::min(0.05, parameter + 0.005);
        } else {
          run.events.push_back({t + trip, r, core::EventKind::gave_up, nan});
          parameter = std::max(0.0015, parameter - 0.005);
        }
        run.events.push_back({t + trip + 10'000, r, core::EventKind::back_in_nest, nan});
        run.events.push_back({t + trip + 10'000, r, core::EventKind::parameter, parameter});
        t += trip + 10'000 + rest_ms(rng);
      }
    }
    std::stable_sort(run.events.begin(), run.events.end(), [](const auto& a, const auto& b) {
      return a.t_ms != b.t_ms ? a.t_ms < b.t_ms : a.robot < b.robot;
    });
    events_total += run.events.size();
    char name[64];
    std::snprintf(name, sizeof name, "run-%06ld.log", n);
    std::ofstream out(dir / "logs" / name, std::ios::binary);
    parsers::write_simlog(out, run);
  }
  std::printf("wrote %ld logs (%zu events, %.1f per log) and %zu instances to %s\n", count,
              events_total, static_cast<double>(events_total) / static_cast<double>(count),
              instances.size(), dir.c_str());
  return 0;
}
