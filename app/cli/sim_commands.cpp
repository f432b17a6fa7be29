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
#include "app/cli/options.hpp"
#include "app/cli/slurm_options.hpp"
#include "core/table.hpp"
#include "core/version.hpp"
#include "parsers/formats.hpp"
#include "sim/campaign.hpp"
#include "sim/instances.hpp"
#include "sim/job_array.hpp"
#include "sim/params.hpp"
#include "sim/strategy.hpp"

namespace preylab::app {

namespace {

namespace fs = std::filesystem;

sim::LoadedParams world_params(const std::string& path, const sim::WorldParams& base,
                               const std::string& profile) {
  if (path.empty()) {
    sim::LoadedParams loaded;
    loaded.params = base;
    loaded.profile = profile;
    loaded.version = "built-in";
    return loaded;
  }
  // "-": the TOML from stdin, named <stdin> in errors.
  auto loaded = is_stdout(path) ? sim::parse_params_toml(read_input(path), kStdinName, base)
                                : sim::load_params_toml(path, base);
  if (!loaded.ok())
    reject(loaded.errors(), "invalid parameters file " + (is_stdout(path) ? kStdinName : path));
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
    bool json = false;
    bool quiet = false;  // one vocabulary: this command prints no notes to silence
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
  generate->add_option(
      "--params", options->params,
      "World parameters TOML (arena geometry; - = stdin; default: built-in defaults)");
  generate->add_flag("--json", options->json,
                     "Print the instances written as JSON (schema_version, instances[] with path, "
                     "prey and content_hash) instead of one tab-separated line each");
  add_quiet_flag(*generate, options->quiet);
  generate->callback([options] {
    require_folder_out(options->out, "one .instance file per instance");
    const sim::LoadedParams world = world_params(options->params, sim::WorldParams{}, "default");
    if (options->first + options->count > 10000) {
      throw CommandFailure(kExitUsage, "instance indices must stay below 10000");
    }
    fs::create_directories(options->out);
    const auto duration_ms = static_cast<core::Millis>(std::llround(options->duration_s * 1000.0));
    nlohmann::ordered_json written = nlohmann::ordered_json::array();
    for (int k = options->first; k < options->first + options->count; ++k) {
      core::Instance instance =
          sim::generate_instance(options->probability, k, options->seed, duration_ms, world.params);
      sim::finalize_instance(instance, world.params);
      const fs::path path = fs::path(options->out) / (instance.id + ".instance");
      std::ostringstream text;
      parsers::write_instance(text, instance);
      write_folder_file(path, text.str());
      if (options->json) {
        written.push_back({{"path", path.string()},
                           {"id", instance.id},
                           {"prey", instance.prey.size()},
                           {"content_hash", instance.content_hash}});
      } else {
        std::cout << path.string() << '\t' << instance.prey.size() << " prey\t"
                  << instance.content_hash << '\n';
      }
    }
    if (options->json) {
      const nlohmann::ordered_json out{{"schema_version", core::kJsonSchemaVersion},
                                       {"seed", options->seed},
                                       {"prey_probability_per_s", options->probability},
                                       {"instances", written}};
      std::cout << out.dump(2) << '\n';
    }
  });
}

void add_strategies_command(CLI::App& app) {
  CLI::App* strategies =
      app.add_subcommand("strategies", "List the simulator's learning strategies");
  auto json = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);  // one vocabulary: no notes to silence
  strategies->add_flag("--json", *json, "Machine-readable output");
  add_quiet_flag(*strategies, *quiet);
  strategies->callback([json] {
    if (*json) {
      nlohmann::ordered_json out;
      out["schema_version"] = core::kJsonSchemaVersion;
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

// One row per cell (source, emulated, setup, strategy), with the column names of every other
// table (docs/formats.md): emulated lab-profile runs are source real, emulated TRUE.
core::Table summary_table(const sim::CampaignResult& result) {
  struct Totals {
    double captured = 0, appeared = 0, efficiency_sum = 0;
    int runs = 0, discarded = 0, skipped = 0;
  };
  std::map<std::tuple<bool, int, double, std::string>, Totals> cells;
  for (const sim::CampaignRow& row : result.rows) {
    Totals& cell = cells[{row.emulated, row.task.setup.colony_size, row.task.setup.prey_probability,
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
  core::Table table({"source", "emulated", "setup", "colony_size", "prey_probability_per_s",
                     "strategy", "runs", "discarded", "reused", "capture_percent",
                     "mean_efficiency_prey_per_duty_h"});
  using core::Cell;
  for (const auto& [key, cell] : cells) {
    const auto& [emulated, size, p, strategy] = key;
    const core::Setup setup{size, p};
    table.add({Cell::of(emulated ? "real" : "sim"), Cell::of_bool(emulated), Cell::of(setup.key()),
               Cell::of_int(size), Cell::of(p), Cell::of(strategy), Cell::of_int(cell.runs),
               Cell::of_int(cell.discarded), Cell::of_int(cell.skipped),
               cell.appeared > 0
                   ? Cell::of(std::round(10000.0 * cell.captured / cell.appeared) / 100.0)
                   : Cell::missing(),
               cell.runs > 0 ? Cell::of(std::round(100.0 * cell.efficiency_sum / cell.runs) / 100.0)
                             : Cell::missing()});
  }
  return table;
}

// The summary as CSV to --summary (stdout by default), or as JSON to stdout with --json.
void print_summary(const sim::CampaignResult& result, const std::string& summary_csv, bool json,
                   nlohmann::ordered_json facts) {
  const core::Table table = summary_table(result);
  if (json) {
    if (!summary_csv.empty() && !is_stdout(summary_csv))
      write_output(summary_csv, core::csv_text(table));
    nlohmann::ordered_json out{{"schema_version", core::kJsonSchemaVersion}};
    out.update(facts);
    out["cells"] = core::rows_json(table);
    std::cout << out.dump(2) << '\n';
    return;
  }
  write_output(summary_csv, core::csv_text(table));
}

// Per-run rows of a campaign as TSV: what print_summary needs, so the shards of a Slurm job can
// be summarized as one local run would be.
void write_rows_tsv(const std::vector<sim::CampaignRow>& rows, const std::string& path) {
  std::ostringstream text;
  text << "emulated\tcolony_size\tprey_probability\tstrategy\trun\tskipped\tstatus\tappeared\t"
          "captured\tefficiency\n";
  char efficiency[64];
  for (const sim::CampaignRow& row : rows) {
    std::snprintf(efficiency, sizeof efficiency, "%.17g", row.efficiency_prey_per_duty_h);
    text << (row.emulated ? 1 : 0) << '\t' << row.task.setup.colony_size << '\t'
         << sim::format_number(row.task.setup.prey_probability) << '\t' << row.task.strategy << '\t'
         << row.task.run_index << '\t' << (row.skipped ? 1 : 0) << '\t'
         << (row.status == core::RunStatus::discarded ? "discarded" : "valid") << '\t'
         << row.appeared_prey << '\t' << row.captured_prey << '\t' << efficiency << '\n';
  }
  write_folder_file(path, text.str());
}

std::vector<sim::CampaignRow> read_rows_tsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw CommandFailure(kExitInternal, "cannot read " + path);
  std::vector<sim::CampaignRow> rows;
  std::string line;
  std::getline(in, line);  // header
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream fields(line);
    sim::CampaignRow row;
    int emulated = 0, skipped = 0;
    std::string status;
    if (!(fields >> emulated >> row.task.setup.colony_size >> row.task.setup.prey_probability >>
          row.task.strategy >> row.task.run_index >> skipped >> status >> row.appeared_prey >>
          row.captured_prey >> row.efficiency_prey_per_duty_h)) {
      throw CommandFailure(kExitInternal,
                           path + ":" + std::to_string(line_number) + ": malformed row");
    }
    row.emulated = emulated != 0;
    row.skipped = skipped != 0;
    row.status = status == "discarded" ? core::RunStatus::discarded : core::RunStatus::valid;
    rows.push_back(std::move(row));
  }
  return rows;
}

// The command line of one array task: this run's options except the executor's, plus
// --shard {task}/N. Options are copied generically, so options added later travel too.
std::vector<std::string> task_command(const CLI::App& command, const std::string& name,
                                      const std::vector<std::string>& drop,
                                      const std::vector<std::string>& extra) {
  std::vector<std::string> argv{sim::self_executable(), name};
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() == 0)
      continue;
    const std::string flag = option->get_name();
    if (flag.rfind("--", 0) != 0 || std::find(drop.begin(), drop.end(), flag) != drop.end())
      continue;
    if (option->get_expected_max() == 0) {
      argv.push_back(flag);
      continue;
    }
    for (const std::string& value : option->results()) {
      argv.push_back(flag);
      argv.push_back(value);
    }
  }
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

void report_failed_tasks(const sim::ArrayOutcome& outcome, const std::string& what) {
  for (const sim::FailedTask& failed : outcome.failed) {
    std::cerr << "slurm " << what << ": task " << failed.id << " of job " << outcome.job_id
              << " failed (" << failed.reason << "); log: " << failed.log.string() << '\n';
  }
  throw CommandFailure(kExitInternal, count_of(outcome.failed.size(), "Slurm task") + " of " +
                                          what +
                                          " failed; rerun the same command to resubmit only those");
}

// `simulate --executor slurm`: shards as array tasks, then one local pass that reuses every
// output and writes what only a whole-campaign run writes (the lab-session manifests).
void simulate_on_slurm(const CLI::App& command, const sim::CampaignDesign& design,
                       sim::CampaignOptions options, const sim::SlurmOptions& slurm,
                       const std::string& summary, bool quiet, bool json) {
  const int tasks = slurm.tasks > 0 ? slurm.tasks : 4;
  const fs::path slurm_dir = fs::path(options.out_dir) / "slurm";
  sim::ArrayJob job;
  job.name = "simulate-" + std::to_string(tasks);
  job.slurm_dir = slurm_dir;
  job.tasks = tasks;
  job.command = task_command(
      command, "simulate",
      {"--executor", "--slurm-tasks", "--slurm-partition", "--slurm-time", "--slurm-args",
       "--threads", "--summary", "--quiet", "--rows-out", "--shard", "--json"},
      {"--shard", "{task}/" + std::to_string(tasks), "--threads", "1", "--quiet", "--summary",
       (fs::absolute(slurm_dir) / "shards" /
        ("summary-{task}-of-" + std::to_string(tasks) + ".csv"))
           .string(),
       "--rows-out",
       (fs::absolute(slurm_dir) / "shards" / ("rows-{task}-of-" + std::to_string(tasks) + ".tsv"))
           .string()});
  const auto start = std::chrono::steady_clock::now();
  SlurmProgress progress("simulate", quiet);
  const sim::ArrayOutcome outcome = run_array_job_for_command(job, slurm, progress);
  if (!outcome.failed.empty())
    report_failed_tasks(outcome, "simulate");
  // Collect: every output exists now; this pass only checks and reuses them.
  options.shard_index = 1;
  options.shard_count = 1;
  options.progress = {};
  sim::CampaignResult collected;
  try {
    collected = sim::run_campaign(design, options);
  } catch (const std::runtime_error& e) {
    throw CommandFailure(kExitInternal, e.what());
  }
  // The shards' own manifests are not part of a whole-campaign run's output.
  const std::string shard_suffix = "-of-" + std::to_string(tasks) + ".toml";
  if (fs::exists(fs::path(options.out_dir) / "lab")) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(options.out_dir) / "lab")) {
      const std::string file = entry.path().filename().string();
      if (file.rfind("session-shard-", 0) == 0 && file.size() > shard_suffix.size() &&
          file.compare(file.size() - shard_suffix.size(), shard_suffix.size(), shard_suffix) == 0)
        fs::remove(entry.path());
    }
  }
  // The summary of the runs as the tasks made them, in task order (as a local run prints it).
  sim::CampaignResult result;
  for (int id = 1; id <= tasks; ++id) {
    auto rows =
        read_rows_tsv((slurm_dir / "shards" /
                       ("rows-" + std::to_string(id) + "-of-" + std::to_string(tasks) + ".tsv"))
                          .string());
    result.rows.insert(result.rows.end(), rows.begin(), rows.end());
  }
  std::map<std::tuple<int, double, int, std::string>, std::size_t> order;
  const auto tasks_in_order = sim::expand_design(design);
  for (std::size_t i = 0; i < tasks_in_order.size(); ++i) {
    const auto& t = tasks_in_order[i];
    order[{t.setup.colony_size, t.setup.prey_probability, t.run_index, t.strategy}] = i;
  }
  std::stable_sort(result.rows.begin(), result.rows.end(),
                   [&](const sim::CampaignRow& a, const sim::CampaignRow& b) {
                     const auto ka = order[{a.task.setup.colony_size, a.task.setup.prey_probability,
                                            a.task.run_index, a.task.strategy}];
                     const auto kb = order[{b.task.setup.colony_size, b.task.setup.prey_probability,
                                            b.task.run_index, b.task.strategy}];
                     return std::tie(ka, a.emulated) < std::tie(kb, b.emulated);
                   });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  {
    notes_stream(quiet) << "simulate: " << count_of(result.rows.size(), "run") << " on Slurm (job "
                        << (outcome.job_id.empty() ? std::string("none: all tasks had finished")
                                                   : outcome.job_id)
                        << ", " << outcome.submitted.size() << " of " << count_of(tasks, "task")
                        << " submitted) in " << core::rounded_text(wall, 3) << " s wall, seed "
                        << design.seed << " -> " << options.out_dir << '\n';
  }
  print_summary(result, summary, json,
                {{"command", "simulate"},
                 {"out", options.out_dir},
                 {"seed", design.seed},
                 {"executor", "slurm"},
                 {"runs", result.rows.size()},
                 {"wall_s", wall}});
}

// The values of `preylab simulate`'s options, as CLI11 fills them.
struct SimulateOptions {
  std::string design;
  std::string sizes, probabilities;
  std::vector<std::string> strategies;
  int runs = 0;
  int first_run = -1;
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  std::uint64_t lab_seed = 0;
  std::string out;
  int threads = 0;
  std::string shard = "1/1";
  std::string emit = "sim";
  std::string params, lab_params, summary;
  bool quiet = false;
  bool json = false;
  std::string executor = "local";
  sim::SlurmOptions slurm;
  std::string rows_out;
};

// The design's options (--design .. --seed); returns --seed, whose default is the design's.
CLI::Option* add_design_options(CLI::App& simulate, SimulateOptions& o) {
  simulate.add_option("--design", o.design,
                      "Design TOML (sizes, prey_probabilities, strategies, runs, seed, "
                      "first_run, duration_s; - = stdin); other options override it");
  simulate.add_option("--sizes", o.sizes, "Colony sizes, comma-separated (default 2,4,6)");
  simulate.add_option("--prey-probabilities", o.probabilities,
                      "Prey probabilities per second, comma-separated (default 0.005,0.01,0.02)");
  add_strategy_option(simulate, o.strategies,
                      "Strategy ids (default labella,alliance,li; see `preylab strategies`)");
  simulate.add_option("--runs", o.runs, "Replicates per setup and strategy (default 40)")
      ->check(CLI::Range(1, 10000));
  simulate.add_option("--first-run", o.first_run, "Index of the first replicate (default 0)")
      ->check(CLI::Range(0, 9999));
  simulate.add_option("--duration", o.duration_s, "Run length in seconds (default 3600)")
      ->check(CLI::Range(1.0, 1e7));
  return simulate.add_option("--seed", o.seed, "Campaign seed (default 1)");
}

// How the campaign runs and what it writes (--out .. --lab-params); returns --lab-seed, whose
// default is derived from --seed.
CLI::Option* add_run_options(CLI::App& simulate, SimulateOptions& o) {
  simulate.add_option("--out", o.out, "Output folder")->required();
  simulate.add_option("--threads", o.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  simulate.add_option("--shard", o.shard, "Run only share I of N of the design, e.g. 2/4");
  simulate
      .add_option("--emit", o.emit,
                  "sim = simulator logs; rcx = emulated RCX downloads + lab-session "
                  "manifest (lab profile); both")
      ->check(CLI::IsMember({"sim", "rcx", "both"}));
  CLI::Option* lab_seed = simulate.add_option(
      "--lab-seed", o.lab_seed,
      "Seed of the emulated runs' robot, sensor and lab noise for --emit rcx|both, independent "
      "of the sim runs' streams (the instances still come from --seed); default: derived from "
      "--seed (docs/simulator.md)");
  simulate.add_option(
      "--params", o.params,
      "World parameters TOML (- = stdin; default: built-in = sim/params/default.toml)");
  simulate.add_option("--lab-params", o.lab_params,
                      "Lab-profile parameters TOML for --emit rcx (- = stdin; default: built-in = "
                      "sim/params/lab.toml)");
  return lab_seed;
}

// What is printed (--summary, --json, --quiet), the executor and the Slurm tasks' --rows-out.
void add_report_options(CLI::App& simulate, SimulateOptions& o) {
  simulate.add_option("--summary", o.summary,
                      "Write the per-cell summary CSV here instead of stdout (- = stdout)");
  simulate.add_flag("--json", o.json,
                    "Print the run facts and the per-cell summary as JSON to stdout "
                    "(schema_version, cells[] with the summary CSV's columns)");
  add_quiet_flag(simulate, o.quiet);
  add_slurm_options(simulate, o.executor, o.slurm);
  simulate.add_option("--rows-out", o.rows_out, "Per-run rows as TSV (used by Slurm tasks)")
      ->group("");
}

// The design file (if any) with the options that override it; rejects an invalid design.
sim::CampaignDesign campaign_design(const SimulateOptions& o, bool seed_given) {
  sim::CampaignDesign design;
  if (!o.design.empty()) {
    auto loaded = is_stdout(o.design) ? sim::parse_design_toml(read_input(o.design), kStdinName)
                                      : sim::load_design_toml(o.design);
    if (!loaded.ok())
      reject(loaded.errors(), "invalid design file " + o.design);
    design = loaded.value();
  }
  if (!o.sizes.empty())
    design.colony_sizes = parse_list<int>(o.sizes, "--sizes");
  if (!o.probabilities.empty()) {
    design.prey_probabilities = parse_list<double>(o.probabilities, "--prey-probabilities");
  }
  if (!o.strategies.empty()) {
    std::vector<std::string> known;
    for (const sim::StrategyInfo& info : sim::strategy_registry())
      known.push_back(info.id);
    require_known("--strategy", o.strategies, known);
    design.strategies = o.strategies;
  }
  if (o.runs > 0)
    design.runs = o.runs;
  if (o.first_run >= 0)
    design.first_run = o.first_run;
  if (o.duration_s > 0)
    design.duration_ms = static_cast<core::Millis>(std::llround(o.duration_s * 1000.0));
  if (seed_given)
    design.seed = o.seed;
  if (const auto errors = sim::check_design(design); !errors.empty()) {
    reject(errors, "invalid design");
  }
  return design;
}

// Where and how the campaign runs: folder, threads, shard, what it emits, the world and lab
// parameters, the lab seed and the progress bar.
sim::CampaignOptions campaign_options(const SimulateOptions& o, bool lab_seed_given) {
  sim::CampaignOptions options;
  options.out_dir = o.out;
  options.threads = o.threads > 0
                        ? o.threads
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::tie(options.shard_index, options.shard_count) = parse_shard(o.shard);
  options.emit = *sim::emit_from_string(o.emit);
  options.world = world_params(o.params, sim::WorldParams{}, "default");
  options.lab = world_params(o.lab_params, sim::lab_profile_params(), "lab");
  if (lab_seed_given)
    options.lab_seed = o.lab_seed;
  if (auto bar = std::make_shared<ProgressBar>("simulate", "runs", o.quiet); bar->shown())
    options.progress = [bar](std::size_t done, std::size_t total) { (*bar)(done, total); };
  return options;
}

// --executor slurm's own refusals: inputs on stdin (every task re-reads them) and --shard.
void require_slurm_inputs(const SimulateOptions& o, const sim::CampaignOptions& options) {
  // Every array task re-reads the inputs named on the command line; stdin is read once.
  for (const auto* input : {&o.design, &o.params, &o.lab_params}) {
    if (is_stdout(*input)) {
      throw CommandFailure(kExitUsage,
                           "--executor slurm: the tasks read --design, --params and "
                           "--lab-params again; give them as files, not -");
    }
  }
  if (options.shard_count > 1)
    throw CommandFailure(kExitUsage, "--shard and --executor slurm exclude each other");
}

// Runs the campaign (or its shard) in this process and prints its note and summary.
void simulate_locally(const SimulateOptions& o, const sim::CampaignDesign& design,
                      const sim::CampaignOptions& options) {
  sim::CampaignResult result;
  try {
    result = sim::run_campaign(design, options);
  } catch (const std::runtime_error& e) {
    throw CommandFailure(kExitInternal, e.what());
  }
  if (!o.rows_out.empty())
    write_rows_tsv(result.rows, o.rows_out);
  int reused = 0;
  for (const sim::CampaignRow& row : result.rows)
    reused += row.skipped ? 1 : 0;
  const std::uint64_t lab_seed_used = options.lab_seed.value_or(sim::default_lab_seed(design.seed));
  const bool lab = options.emit == sim::Emit::rcx || options.emit == sim::Emit::both;
  {
    std::ostream& notes = notes_stream(o.quiet);
    notes << "simulate: " << count_of(result.rows.size(), "run") << " (" << reused << " reused) in "
          << core::rounded_text(result.wall_s, 3) << " s wall, " << result.robot_steps
          << " robot-steps, seed " << design.seed;
    if (lab)
      notes << ", lab seed " << lab_seed_used;
    notes << ", shard " << options.shard_index << "/" << options.shard_count << ", "
          << count_of(static_cast<std::size_t>(options.threads), "thread") << " -> " << o.out
          << '\n';
  }
  nlohmann::ordered_json facts{
      {"command", "simulate"},
      {"out", o.out},
      {"seed", design.seed},
      {"lab_seed", lab ? nlohmann::ordered_json(lab_seed_used) : nlohmann::ordered_json()},
      {"shard", o.shard},
      {"runs", result.rows.size()},
      {"reused", reused},
      {"robot_steps", result.robot_steps},
      {"wall_s", result.wall_s}};
  print_summary(result, o.summary, o.json, std::move(facts));
}

void add_simulate_command(CLI::App& app) {
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Run a campaign: colony sizes x prey probabilities x strategies x replicates. Within a "
      "block (setup x replicate) every strategy gets the same instance and seed; results are "
      "identical for any --threads and --shard split. Existing valid outputs are skipped.");
  auto o = std::make_shared<SimulateOptions>();
  CLI::Option* seed = add_design_options(*simulate, *o);
  CLI::Option* lab_seed = add_run_options(*simulate, *o);
  add_report_options(*simulate, *o);
  simulate->callback([o, seed, lab_seed, simulate] {
    require_folder_out(o->out, "the campaign's logs, instances and manifests");
    const sim::CampaignDesign design = campaign_design(*o, seed->count() > 0);
    const sim::CampaignOptions options = campaign_options(*o, lab_seed->count() > 0);
    if (o->executor == "slurm") {
      require_slurm_inputs(*o, options);
      simulate_on_slurm(*simulate, design, options, o->slurm, o->summary, o->quiet, o->json);
      return;
    }
    simulate_locally(*o, design, options);
  });
}

}  // namespace

void add_sim_commands(CLI::App& app) {
  add_instances_command(app);
  add_strategies_command(app);
  add_simulate_command(app);
}

}  // namespace preylab::app
