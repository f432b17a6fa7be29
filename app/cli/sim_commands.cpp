// `preylab instances generate | strategies | simulate`: the simulator from the command line.
// Data go to --out (and a summary table to stdout), progress and diagnostics to stderr.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>
#include <vector>

#include "app/cli/commands.hpp"
#include "parsers/formats.hpp"
#include "sim/campaign.hpp"
#include "sim/instances.hpp"
#include "sim/params.hpp"
#include "sim/strategy.hpp"

namespace preylab::app {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void reject(const std::vector<core::Diagnostic>& errors, const std::string& summary) {
  for (const core::Diagnostic& d : errors)
    std::cerr << d.to_string() << '\n';
  throw CommandFailure(kExitInputRejected, summary);
}

sim::LoadedParams world_params(const std::string& path, const sim::WorldParams& base,
                               const std::string& profile) {
  if (path.empty()) {
    sim::LoadedParams loaded;
    loaded.params = base;
    loaded.profile = profile;
    loaded.version = "built-in";
    return loaded;
  }
  auto loaded = sim::load_params_toml(path, base);
  if (!loaded.ok())
    reject(loaded.errors(), "invalid parameters file " + path);
  return loaded.value();
}

// "--shard 2/5" → (2, 5)
std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int index = 0, count = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  bool ok = slash != std::string::npos;
  if (ok) {
    auto [p1, e1] = std::from_chars(begin, begin + slash, index);
    auto [p2, e2] = std::from_chars(begin + slash + 1, end, count);
    ok = e1 == std::errc() && p1 == begin + slash && e2 == std::errc() && p2 == end;
  }
  if (!ok || count < 1 || index < 1 || index > count) {
    throw CommandFailure(kExitUsage, "--shard must be I/N with 1 <= I <= N, got '" + text + "'");
  }
  return {index, count};
}

std::string format_duration(double seconds) {
  const int s = static_cast<int>(std::lround(std::max(0.0, seconds)));
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

// "[#####.....] 120/1080 runs  11 %  elapsed 0:00:02  ETA 0:00:19" on a terminal.
class ProgressBar {
 public:
  ProgressBar() : start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t total) {
    if (total == 0)
      return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    const std::string eta =
        done > 0 ? format_duration(elapsed / fraction - elapsed) : std::string("?");
    std::fprintf(stderr, "\r[%s] %zu/%zu runs %3d %%  elapsed %s  ETA %s ", bar.c_str(), done,
                 total, static_cast<int>(fraction * 100.0), format_duration(elapsed).c_str(),
                 eta.c_str());
    if (done == total)
      std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

void add_instances_command(CLI::App& app) {
  CLI::App* instances =
      app.add_subcommand("instances", "Prey instances (appearance times and places)");
  instances->require_subcommand(1);
  CLI::App* generate = instances->add_subcommand(
      "generate",
      "Generate instance files: each second a prey appears with the given probability at a "
      "uniform random place of the arena outside the nest. Instance k of --seed S is the one "
      "`preylab simulate --seed S` uses for replicate k.");
  struct Options {
    double probability = 0.0;
    int count = 0;
    int first = 0;
    double duration_s = 3600.0;
    std::uint64_t seed = 0;
    std::string out;
    std::string params;
  };
  auto options = std::make_shared<Options>();
  generate->add_option("--prey-probability", options->probability, "Probability per second, (0, 1]")
      ->required()
      ->check(CLI::Range(1e-9, 1.0));
  generate->add_option("--count", options->count, "Number of instances")
      ->required()
      ->check(CLI::Range(1, 10000));
  generate->add_option("--first", options->first, "Index of the first instance (default 0)")
      ->check(CLI::Range(0, 9999));
  generate
      ->add_option("--duration", options->duration_s, "Instance length in seconds (default 3600)")
      ->check(CLI::Range(1.0, 1e7));
  generate->add_option("--seed", options->seed, "Generator seed")->required();
  generate->add_option("--out", options->out, "Output folder")->required();
  generate->add_option("--params", options->params,
                       "World parameters TOML (arena geometry; default: built-in defaults)");
  generate->callback([options] {
    const sim::LoadedParams world = world_params(options->params, sim::WorldParams{}, "default");
    if (options->first + options->count > 10000) {
      throw CommandFailure(kExitUsage, "instance indices must stay below 10000");
    }
    fs::create_directories(options->out);
    const auto duration_ms = static_cast<core::Millis>(std::llround(options->duration_s * 1000.0));
    for (int k = options->first; k < options->first + options->count; ++k) {
      core::Instance instance =
          sim::generate_instance(options->probability, k, options->seed, duration_ms, world.params);
      sim::finalize_instance(instance, world.params);
      const fs::path path = fs::path(options->out) / (instance.id + ".instance");
      std::ofstream out(path, std::ios::binary);
      parsers::write_instance(out, instance);
      if (!out)
        throw CommandFailure(kExitInternal, "cannot write " + path.string());
      std::cout << path.string() << '\t' << instance.prey.size() << " prey\t"
                << instance.content_hash << '\n';
    }
  });
}

void add_strategies_command(CLI::App& app) {
  CLI::App* strategies =
      app.add_subcommand("strategies", "List the simulator's learning strategies");
  auto json = std::make_shared<bool>(false);
  strategies->add_flag("--json", *json, "Machine-readable output");
  strategies->callback([json] {
    if (*json) {
      nlohmann::ordered_json out;
      out["schema_version"] = 1;
      out["strategies"] = nlohmann::ordered_json::array();
      for (const sim::StrategyInfo& info : sim::strategy_registry()) {
        out["strategies"].push_back({{"id", info.id},
                                     {"description", info.description},
                                     {"parameter_kind", core::to_string(info.parameter_kind)},
                                     {"constants", info.constants}});
      }
      std::cout << out.dump(2) << '\n';
      return;
    }
    for (const sim::StrategyInfo& info : sim::strategy_registry()) {
      std::cout << info.id << "\t" << core::to_string(info.parameter_kind) << "\t"
                << info.description << '\n';
    }
  });
}

template <class T>
std::vector<T> parse_list(const std::string& text, const char* option) {
  std::vector<T> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (item.empty())
      continue;
    if constexpr (std::is_same_v<T, std::string>) {
      values.push_back(item);
    } else {
      T value{};
      auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
      if (ec != std::errc() || end != item.data() + item.size()) {
        throw CommandFailure(kExitUsage, std::string(option) + ": not a number: '" + item + "'");
      }
      values.push_back(value);
    }
  }
  return values;
}

void print_summary(const sim::CampaignResult& result, const std::string& summary_csv) {
  struct Cell {
    double captured = 0, appeared = 0, efficiency_sum = 0;
    int runs = 0, discarded = 0, skipped = 0;
  };
  std::map<std::tuple<bool, int, double, std::string>, Cell> cells;
  for (const sim::CampaignRow& row : result.rows) {
    Cell& cell = cells[{row.emulated, row.task.setup.colony_size, row.task.setup.prey_probability,
                        row.task.strategy}];
    cell.skipped += row.skipped ? 1 : 0;
    if (row.status == core::RunStatus::discarded) {
      ++cell.discarded;
      continue;
    }
    if (row.skipped && row.emulated)
      continue;  // not re-read
    cell.captured += row.captured_prey;
    cell.appeared += row.appeared_prey;
    if (std::isfinite(row.efficiency_prey_per_duty_h))
      cell.efficiency_sum += row.efficiency_prey_per_duty_h;
    ++cell.runs;
  }
  std::ostringstream csv;
  csv << "data,colony_size,prey_probability,strategy,runs,discarded,reused,capture_percent,"
         "mean_efficiency_prey_per_duty_h\n";
  for (const auto& [key, cell] : cells) {
    const auto& [emulated, size, p, strategy] = key;
    csv << (emulated ? "emulated" : "sim") << ',' << size << ',' << sim::format_number(p) << ','
        << strategy << ',' << cell.runs << ',' << cell.discarded << ',' << cell.skipped << ',';
    if (cell.appeared > 0) {
      csv << sim::format_number(std::round(10000.0 * cell.captured / cell.appeared) / 100.0);
    } else {
      csv << "NA";
    }
    csv << ',';
    if (cell.runs > 0) {
      csv << sim::format_number(std::round(100.0 * cell.efficiency_sum / cell.runs) / 100.0);
    } else {
      csv << "NA";
    }
    csv << '\n';
  }
  if (summary_csv.empty()) {
    std::cout << csv.str();
  } else {
    std::ofstream out(summary_csv, std::ios::binary);
    out << csv.str();
    if (!out)
      throw CommandFailure(kExitInternal, "cannot write " + summary_csv);
  }
}

void add_simulate_command(CLI::App& app) {
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Run a campaign: colony sizes x prey probabilities x strategies x replicates. Within a "
      "block (setup x replicate) every strategy gets the same instance and seed; results are "
      "identical for any --threads and --shard split. Existing valid outputs are skipped.");
  struct Options {
    std::string design;
    std::string sizes, probabilities, strategies;
    int runs = 0;
    int first_run = -1;
    double duration_s = 0.0;
    std::uint64_t seed = 0;
    bool seed_given = false;
    std::uint64_t lab_seed = 0;
    std::string out;
    int threads = 0;
    std::string shard = "1/1";
    std::string emit = "sim";
    std::string params, lab_params, summary;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  simulate->add_option("--design", o->design,
                       "Design TOML (sizes, prey_probabilities, strategies, runs, seed, "
                       "first_run, duration_s); other options override it");
  simulate->add_option("--sizes", o->sizes, "Colony sizes, comma-separated (default 2,4,6)");
  simulate->add_option("--prey-probabilities", o->probabilities,
                       "Prey probabilities per second, comma-separated (default 0.005,0.01,0.02)");
  simulate->add_option("--strategies", o->strategies,
                       "Strategy ids, comma-separated (default labella,alliance,li; see "
                       "`preylab strategies`)");
  simulate->add_option("--runs", o->runs, "Replicates per setup and strategy (default 40)")
      ->check(CLI::Range(1, 10000));
  simulate->add_option("--first-run", o->first_run, "Index of the first replicate (default 0)")
      ->check(CLI::Range(0, 9999));
  simulate->add_option("--duration", o->duration_s, "Run length in seconds (default 3600)")
      ->check(CLI::Range(1.0, 1e7));
  CLI::Option* seed = simulate->add_option("--seed", o->seed, "Campaign seed (default 1)");
  simulate->add_option("--out", o->out, "Output folder")->required();
  simulate->add_option("--threads", o->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  simulate->add_option("--shard", o->shard, "Run only share I of N of the design, e.g. 2/4");
  simulate
      ->add_option("--emit", o->emit,
                   "sim = simulator logs; rcx = emulated RCX downloads + lab-session "
                   "manifest (lab profile); both")
      ->check(CLI::IsMember({"sim", "rcx", "both"}));
  CLI::Option* lab_seed = simulate->add_option(
      "--lab-seed", o->lab_seed,
      "Seed of the emulated runs' robot, sensor and lab noise for --emit rcx|both, independent "
      "of the sim runs' streams (the instances still come from --seed); default: derived from "
      "--seed (docs/simulator.md)");
  simulate->add_option("--params", o->params,
                       "World parameters TOML (default: built-in = sim/params/default.toml)");
  simulate->add_option(
      "--lab-params", o->lab_params,
      "Lab-profile parameters TOML for --emit rcx (default: built-in = sim/params/lab.toml)");
  simulate->add_option("--summary", o->summary,
                       "Write the per-cell summary CSV here instead of stdout");
  simulate->add_flag("--quiet", o->quiet, "No progress bar");
  simulate->callback([o, seed, lab_seed] {
    sim::CampaignDesign design;
    if (!o->design.empty()) {
      auto loaded = sim::load_design_toml(o->design);
      if (!loaded.ok())
        reject(loaded.errors(), "invalid design file " + o->design);
      design = loaded.value();
    }
    if (!o->sizes.empty())
      design.colony_sizes = parse_list<int>(o->sizes, "--sizes");
    if (!o->probabilities.empty()) {
      design.prey_probabilities = parse_list<double>(o->probabilities, "--prey-probabilities");
    }
    if (!o->strategies.empty())
      design.strategies = parse_list<std::string>(o->strategies, "--strategies");
    if (o->runs > 0)
      design.runs = o->runs;
    if (o->first_run >= 0)
      design.first_run = o->first_run;
    if (o->duration_s > 0)
      design.duration_ms = static_cast<core::Millis>(std::llround(o->duration_s * 1000.0));
    if (seed->count() > 0)
      design.seed = o->seed;
    if (const auto errors = sim::check_design(design); !errors.empty()) {
      reject(errors, "invalid design");
    }
    sim::CampaignOptions options;
    options.out_dir = o->out;
    options.threads = o->threads > 0
                          ? o->threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::tie(options.shard_index, options.shard_count) = parse_shard(o->shard);
    options.emit = *sim::emit_from_string(o->emit);
    options.world = world_params(o->params, sim::WorldParams{}, "default");
    options.lab = world_params(o->lab_params, sim::lab_profile_params(), "lab");
    if (lab_seed->count() > 0)
      options.lab_seed = o->lab_seed;
    if (!o->quiet && isatty(STDERR_FILENO) != 0) {
      auto bar = std::make_shared<ProgressBar>();
      options.progress = [bar](std::size_t done, std::size_t total) { (*bar)(done, total); };
    }
    sim::CampaignResult result;
    try {
      result = sim::run_campaign(design, options);
    } catch (const std::runtime_error& e) {
      throw CommandFailure(kExitInternal, e.what());
    }
    int reused = 0;
    for (const sim::CampaignRow& row : result.rows)
      reused += row.skipped ? 1 : 0;
    std::cerr << "simulate: " << result.rows.size() << " runs (" << reused << " reused) in "
              << sim::format_number(std::round(result.wall_s * 100.0) / 100.0) << " s wall, "
              << result.robot_steps << " robot-steps, seed " << design.seed;
    if (options.emit == sim::Emit::rcx || options.emit == sim::Emit::both) {
      std::cerr << ", lab seed " << options.lab_seed.value_or(sim::default_lab_seed(design.seed));
    }
    std::cerr << ", shard " << options.shard_index << "/" << options.shard_count << ", "
              << options.threads << " threads -> " << o->out << '\n';
    print_summary(result, o->summary);
  });
}

}  // namespace

void add_sim_commands(CLI::App& app) {
  add_instances_command(app);
  add_strategies_command(app);
  add_simulate_command(app);
}

}  // namespace preylab::app
