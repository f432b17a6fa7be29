// Writes N synthetic simulator logs (realistic size: 4 robots, 1 h, ~15 trials per robot,
// a few hundred events) plus their instances, for the import benchmark. Synthetic: the event
// times are drawn to look like foraging runs, not produced by the simulator.
//   generate_simlogs DIR N
//   generate_simlogs --big DIR MB   one instance and one simulator log of about MB megabytes
//                                   (4 robots, every millisecond each logs a trial that gives
//                                   up at once plus a parameter update), for the memory and
//                                   throughput benchmark of one large log.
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

namespace {

int write_big_log(const std::filesystem::path& dir, double megabytes) {
  std::filesystem::create_directories(dir);
  core::Instance instance;
  instance.id = "p0.01-big";
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  instance.prey = {core::Prey{1000, 10.0, 10.0}};
  instance.content_hash = parsers::instance_content_hash(instance);
  {
    std::ofstream out(dir / "big.inst", std::ios::binary);
    parsers::write_instance(out, instance);
  }
  core::Run run;
  run.source = core::RunSource::sim;
  run.setup = core::Setup{4, 0.01};
  run.strategy = "labella";
  run.parameter_kind = core::ParameterKind::leave_probability_per_s;
  run.instance_id = instance.id;
  run.instance_hash = instance.content_hash;
  run.seed = 1;
  run.duration_ms = 3'600'000;
  run.parameters = {{"simulator", "preylab-bench-synthetic 1"}};
  for (int r = 1; r <= 4; ++r)
    run.robots.push_back(core::Robot{r, ""});
  // The header as write_simlog prints it, then the events streamed (the run is never held).
  std::ostringstream header;
  parsers::write_simlog(header, run);
  std::string text = header.str();
  text.erase(text.rfind("end 0"));
  std::ofstream out(dir / "big.simlog", std::ios::binary);
  out << text;
  const auto target = static_cast<std::uint64_t>(megabytes * 1e6);
  std::uint64_t bytes = text.size();
  std::uint64_t events = 0;
  std::string chunk;
  char line[64];
  for (core::Millis t = 0; t < run.duration_ms && bytes < target; ++t) {
    for (int r = 1; r <= 4; ++r) {
      const double p = 0.01 + static_cast<double>((t + r) % 900) * 1e-5;
      const int n =
          std::snprintf(line, sizeof line, "%lld %d L\n%lld %d F\n%lld %d B\n%lld %d P %.5f\n",
                        static_cast<long long>(t), r, static_cast<long long>(t), r,
                        static_cast<long long>(t), r, static_cast<long long>(t), r, p);
      chunk.append(line, static_cast<std::size_t>(n));
      events += 4;
    }
    if (chunk.size() > (1u << 20)) {
      bytes += chunk.size();
      out << chunk;
      chunk.clear();
    }
  }
  bytes += chunk.size();
  out << chunk << "end " << events << "\n";
  std::printf("wrote %s: %.1f MB, %llu events\n", (dir / "big.simlog").c_str(),
              static_cast<double>(bytes) / 1e6, static_cast<unsigned long long>(events));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--big")
    return write_big_log(argv[2], std::stod(argv[3]));
  if (argc != 3) {
    std::fprintf(stderr, "usage: generate_simlogs DIR N | generate_simlogs --big DIR MB\n");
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
    // A successful trip grips the earliest prey that has appeared and is not taken yet, so the
    // logs pass the import's semantic checks (prey index, appearance, deposited once).
    std::vector<bool> taken(instance.prey.size(), false);
    const auto take_prey = [&](core::Millis at) -> int {
      for (std::size_t i = 0; i < instance.prey.size() && instance.prey[i].appear_ms <= at; ++i) {
        if (!taken[i]) {
          taken[i] = true;
          return static_cast<int>(i);
        }
      }
      return -1;
    };
    for (int r = 1; r <= 4; ++r) {
      run.robots.push_back(core::Robot{r, ""});
      core::Millis t = rest_ms(rng);
      double parameter = 0.033;
      while (t < run.duration_ms) {
        const core::Millis trip = trip_ms(rng);
        if (t + trip + 10'000 > run.duration_ms)
          break;  // no trial ends after the run (the import refuses events past its end)
        run.events.push_back({t, r, core::EventKind::left_nest, nan});
        const int prey = unit(rng) < 0.6 ? take_prey(t + trip / 2) : -1;
        if (prey >= 0) {
          run.events.push_back(
              {t + trip / 2, r, core::EventKind::prey_gripped, static_cast<double>(prey)});
          run.events.push_back(
              {t + trip, r, core::EventKind::prey_deposited, static_cast<double>(prey)});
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
