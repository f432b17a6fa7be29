// `preylab calibrate`: fit the simulator's assumed world parameters to target tables by ABC-SMC
// (calibration/), locally on threads or as Slurm job arrays, with a held-out check.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "app/cli/slurm_options.hpp"
#include "app/report/calibration_report.hpp"
#include "calibration/run.hpp"
#include "calibration/targets.hpp"
#include "core/files.hpp"
#include "core/hashing.hpp"
#include "core/table.hpp"
#include "core/version.hpp"
#include "sim/job_array.hpp"
#include "sim/world.hpp"

namespace preylab::app {

namespace {

namespace fs = std::filesystem;

// An input named on the command line was already read once; "" when it vanished since.
std::string read_all(const std::string& path) {
  return core::read_file(path).value_or("");
}

void write_all(const fs::path& path, const std::string& text) {
  write_folder_file(path, text);
}

struct Options {
  std::string targets, space, params, out;
  std::uint64_t seed = 1;
  std::uint64_t budget = 0;
  int threads = 0;
  int population = 24;
  int generations = 6;
  int runs_per_cell = 0;
  int held_out_seeds = -1;
  int held_out_runs = 0;
  double min_epsilon = 0.0;
  bool quiet = false;
  bool json = false;
  bool check_only = false;
  std::string executor = "local";
  std::string kernel = "global";
  sim::SlurmOptions slurm;
  // Slurm task mode (hidden): evaluate one share of a batch of candidates.
  std::string worker_batch;
  int worker_task = 0, worker_tasks = 0;
};

std::string base_key(const sim::WorldParams& params) {
  std::string text;
  for (const auto& [name, value] : sim::parameter_text(params))
    text += name + "=" + value + ";";
  return text;
}

calibration::CalibrationSetup make_setup(const Options& o) {
  calibration::CalibrationSetup setup;
  auto targets = calibration::load_targets_toml(o.targets);
  if (!targets.ok())
    reject(targets.errors(), "invalid targets file " + o.targets);
  setup.targets = targets.value();
  if (!o.check_only) {
    auto prior = calibration::load_space_toml(o.space);
    if (!prior.ok())
      reject(prior.errors(), "invalid space file " + o.space);
    setup.prior = prior.value();
  }
  const sim::WorldParams built_in =
      setup.targets.profile == "lab" ? sim::lab_profile_params() : sim::WorldParams{};
  if (o.params.empty()) {
    setup.base.params = built_in;
    setup.base.profile = setup.targets.profile;
    setup.base.version = "built-in";
  } else {
    auto loaded = sim::load_params_toml(o.params, built_in);
    if (!loaded.ok())
      reject(loaded.errors(), "invalid parameters file " + o.params);
    setup.base = loaded.value();
  }
  if (o.runs_per_cell > 0)
    setup.targets.runs_per_cell = o.runs_per_cell;
  if (o.held_out_seeds >= 0)
    setup.targets.held_out_seeds = o.held_out_seeds;
  if (o.held_out_runs > 0)
    setup.targets.held_out_runs = o.held_out_runs;
  setup.abc.population = o.population;
  setup.abc.max_generations = o.generations;
  setup.abc.budget = o.budget;
  setup.abc.seed = o.seed;
  setup.abc.min_epsilon = o.min_epsilon;
  if (!calibration::parse_kernel(o.kernel, setup.abc.kernel))
    throw CommandFailure(kExitUsage, "unknown --kernel " + o.kernel);
  setup.out_dir = o.out;
  setup.threads = o.threads > 0
                      ? o.threads
                      : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // The cache key: everything an evaluation depends on besides the candidate itself.
  std::ostringstream key;
  key << read_all(o.targets) << '\x1f' << (o.space.empty() ? std::string() : read_all(o.space))
      << '\x1f' << base_key(setup.base.params) << '\x1f' << setup.targets.runs_per_cell;
  setup.key = core::fnv1a_64_hex(key.str());
  return setup;
}

// A batch of candidates as a job array: task i evaluates candidates i, i + K, i + 2K, ...
calibration::Executor slurm_executor(const calibration::CalibrationSetup& setup, const Options& o,
                                     const CLI::App& command) {
  return [&setup, &o, &command](const std::string& name,
                                const std::vector<calibration::Candidate>& candidates) {
    const fs::path slurm_dir = fs::path(setup.out_dir) / "slurm";
    const fs::path batch_dir = fs::absolute(slurm_dir / "batches" / name);
    const int tasks =
        std::min<int>(o.slurm.tasks > 0 ? o.slurm.tasks : 4, static_cast<int>(candidates.size()));
    write_all(batch_dir / "candidates.tsv", calibration::candidates_tsv(candidates));
    sim::ArrayJob job;
    job.name = name;
    job.slurm_dir = slurm_dir;
    job.tasks = tasks;
    job.command = {sim::self_executable(),
                   "calibrate",
                   "--targets",
                   fs::absolute(o.targets).string(),
                   "--space",
                   fs::absolute(o.space).string(),
                   "--out",
                   fs::absolute(o.out).string(),
                   "--worker-batch",
                   batch_dir.string(),
                   "--worker-task",
                   "{task}",
                   "--worker-tasks",
                   std::to_string(tasks)};
    if (!o.params.empty()) {
      job.command.push_back("--params");
      job.command.push_back(fs::absolute(o.params).string());
    }
    if (o.runs_per_cell > 0) {
      job.command.push_back("--runs-per-cell");
      job.command.push_back(std::to_string(o.runs_per_cell));
    }
    (void)command;
    SlurmProgress progress("calibrate " + name, o.quiet);
    const sim::ArrayOutcome outcome = run_array_job_for_command(job, o.slurm, progress);
    if (!outcome.failed.empty()) {
      for (const sim::FailedTask& failed : outcome.failed) {
        std::cerr << "slurm calibrate: task " << failed.id << " of job " << outcome.job_id
                  << " (batch " << name << ") failed (" << failed.reason
                  << "); log: " << failed.log.string() << '\n';
      }
      throw CommandFailure(kExitInternal, count_of(outcome.failed.size(), "Slurm task") +
                                              " failed; rerun the same command to resubmit only "
                                              "those");
    }
    std::vector<calibration::Evaluation> results(candidates.size());
    std::vector<bool> seen(candidates.size(), false);
    for (int task = 1; task <= tasks; ++task) {
      const fs::path file = batch_dir / ("result-" + std::to_string(task) + ".tsv");
      std::vector<calibration::Candidate> mine;
      for (std::size_t i = static_cast<std::size_t>(task - 1); i < candidates.size();
           i += static_cast<std::size_t>(tasks))
        mine.push_back(candidates[i]);
      const auto evaluations =
          calibration::parse_evaluations_tsv(read_all(file.string()), setup.key, mine);
      if (evaluations.size() != mine.size())
        throw CommandFailure(kExitInternal, "Slurm task " + std::to_string(task) + " of batch " +
                                                name + " left no matching results in " +
                                                file.string());
      for (std::size_t k = 0; k < mine.size(); ++k) {
        const std::size_t i =
            static_cast<std::size_t>(task - 1) + k * static_cast<std::size_t>(tasks);
        results[i] = evaluations[k];
        seen[i] = true;
      }
    }
    return results;
  };
}

// The conclusions of the targets that hold on one held-out seed.
std::size_t conclusions_holding(const calibration::HeldOutSeed& h) {
  const auto& holds = h.statistics.conclusion_holds;
  return static_cast<std::size_t>(std::count(holds.begin(), holds.end(), true));
}

// "held-out seed 0: 27/27 cells within 10 points, 21 within 5, largest |delta| 6.8; conclusions
// held: 5 of 6" (the conclusions part only when the targets have some).
std::string held_out_text(const calibration::Targets& targets, const calibration::HeldOutSeed& h) {
  std::string text = "held-out seed " + std::to_string(h.k) + ": " + std::to_string(h.within_10) +
                     "/" + std::to_string(targets.cells.size()) + " cells within 10 points, " +
                     std::to_string(h.within_5) + " within 5, largest |delta| " +
                     sim::format_number(std::round(h.max_abs_delta * 100) / 100);
  if (!h.statistics.conclusion_holds.empty())
    text += "; conclusions held: " + std::to_string(conclusions_holding(h)) + " of " +
            std::to_string(h.statistics.conclusion_holds.size());
  return text;
}

nlohmann::ordered_json held_out_json(const calibration::Targets& targets,
                                     const std::vector<calibration::HeldOutSeed>& held_out) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const calibration::HeldOutSeed& h : held_out) {
    rows.push_back({{"seed_index", h.k},
                    {"cells", targets.cells.size()},
                    {"within_10_points", h.within_10},
                    {"within_5_points", h.within_5},
                    {"max_abs_delta", h.max_abs_delta},
                    {"conclusions_holding", conclusions_holding(h)},
                    {"conclusions", h.statistics.conclusion_holds.size()}});
  }
  return rows;
}

// The progress bar of a whole calibration: "calibrate generation 2 (of 0-5) [###...] 140/376
// evaluations ... ETA". A generation needs N accepted candidates, so its total is estimated as
// N / acceptance (this generation's so far, else the previous one's), in whole batches; the
// generations still to come are estimated at the latest acceptance, and the whole total is capped
// by --budget. The total grows when the acceptance falls, so the ETA is an estimate that firms up
// as the fit goes on (a fit may also stop early, at --min-epsilon or a low acceptance).
class CalibrationProgress {
 public:
  CalibrationProgress(const calibration::AbcOptions& abc, bool quiet)
      : population_(abc.population),
        batch_(abc.batch > 0 ? abc.batch : abc.population),
        generations_(abc.max_generations),
        budget_(abc.budget),
        bar_("calibrate", "evaluations", quiet) {}

  void operator()(int t, int evaluated, int accepted) {
    if (t != generation_) {
      if (generation_ >= 0)
        done_before_ += last_evaluated_;
      generation_ = t;
      bar_.set_label("calibrate generation " + std::to_string(t) + " (of 0-" +
                     std::to_string(generations_ - 1) + ")");
    }
    last_evaluated_ = evaluated;
    const double acceptance =
        accepted > 0 ? static_cast<double>(accepted) / evaluated : last_acceptance_;
    std::uint64_t this_total = static_cast<std::uint64_t>(evaluated);
    if (accepted < population_)
      this_total = std::max<std::uint64_t>(evaluated + batch_, generation_estimate(acceptance));
    else
      last_acceptance_ = acceptance;
    const int later = std::max(0, generations_ - 1 - t);
    std::uint64_t total = done_before_ + this_total +
                          static_cast<std::uint64_t>(later) * generation_estimate(acceptance);
    const std::uint64_t done = done_before_ + static_cast<std::uint64_t>(evaluated);
    if (budget_ > 0)
      total = std::max(done, std::min(total, budget_));
    open_ = done < total;
    bar_(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
  }

  // Ends an unfinished bar's line, so a message starts on a line of its own.
  void end_line() {
    if (open_ && bar_.shown())
      std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  // Evaluations one generation needs at this acceptance, in whole batches.
  [[nodiscard]] std::uint64_t generation_estimate(double acceptance) const {
    const double expected = static_cast<double>(population_) / std::max(acceptance, 1e-3);
    const auto batches = static_cast<std::uint64_t>(std::ceil(expected / batch_ - 1e-9));
    return batches * static_cast<std::uint64_t>(batch_);
  }

  int population_, batch_, generations_;
  std::uint64_t budget_;
  ProgressBar bar_;
  int generation_ = -1;
  int last_evaluated_ = 0;
  std::uint64_t done_before_ = 0;  // evaluations of the finished generations
  double last_acceptance_ = 1.0;
  bool open_ = false;
};

void run_worker(const Options& o) {
  const calibration::CalibrationSetup setup = make_setup(o);
  const fs::path batch_dir(o.worker_batch);
  const auto candidates =
      calibration::parse_candidates_tsv(read_all((batch_dir / "candidates.tsv").string()));
  std::vector<calibration::Candidate> mine;
  for (std::size_t i = static_cast<std::size_t>(o.worker_task - 1); i < candidates.size();
       i += static_cast<std::size_t>(o.worker_tasks))
    mine.push_back(candidates[i]);
  std::vector<calibration::Evaluation> evaluations;
  for (const calibration::Candidate& c : mine)
    evaluations.push_back(calibration::evaluate(setup.targets, setup.base.params, setup.prior, c));
  write_all(batch_dir / ("result-" + std::to_string(o.worker_task) + ".tsv"),
            calibration::evaluations_tsv(setup.key, mine, evaluations));
  std::cerr << "calibrate worker: " << mine.size() << " candidates of "
            << batch_dir.filename().string() << " evaluated\n";
}

// What the fit starts from and where it writes (--targets .. --seed).
void add_fit_inputs(CLI::App& cmd, Options& o) {
  cmd.add_option("--targets", o.targets,
                 "Targets TOML (capture % cells and published conclusions), e.g. "
                 "sim/targets/thesis-sim.toml")
      ->required();
  cmd.add_option("--space", o.space,
                 "Parameter space TOML: [name] low = .., high = .. (uniform priors); required "
                 "unless --check-only");
  cmd.add_option("--out", o.out, "Output folder")->required();
  cmd.add_option("--params", o.params,
                 "Base parameters TOML the fit starts from (default: built-in world of the "
                 "targets' profile)");
  cmd.add_option("--seed", o.seed, "Seed of the whole calibration (default 1)");
}

// How long ABC-SMC runs and how it proposes (--budget .. --kernel).
void add_abc_options(CLI::App& cmd, Options& o) {
  cmd.add_option("--budget", o.budget,
                 "Most model evaluations (default: unlimited); the last complete generation "
                 "counts");
  cmd.add_option("--threads", o.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd.add_option("--population", o.population, "Particles per generation (default 24)")
      ->check(CLI::Range(2, 100000));
  cmd.add_option("--generations", o.generations, "Most generations (default 6)")
      ->check(CLI::Range(1, 1000));
  cmd.add_option("--min-epsilon", o.min_epsilon, "Stop once the tolerance is this small");
  cmd.add_option("--kernel", o.kernel,
                 "Perturbation kernel: global = one multivariate normal, covariance optimal "
                 "for the new tolerance (Filippi et al. 2013; default); local = one covariance "
                 "per particle (Filippi's OLCM); silverman = pyABC's default (weighted "
                 "covariance x Silverman's factor of the ESS); silverman-n = the factor of the "
                 "population size, the kernel the shipped profiles were fitted with")
      ->check(CLI::IsMember({"global", "local", "silverman", "silverman-n"}));
}

// How many runs each model evaluation and the held-out check simulate, over the targets file's.
void add_run_counts(CLI::App& cmd, Options& o) {
  cmd.add_option("--runs-per-cell", o.runs_per_cell,
                 "Runs per cell in each model evaluation (default: the targets file's)")
      ->check(CLI::Range(1, 10000));
  cmd.add_option("--held-out-seeds", o.held_out_seeds,
                 "Fresh seeds in the held-out check (default: the targets file's)")
      ->check(CLI::Range(0, 1000));
  cmd.add_option("--held-out-runs", o.held_out_runs,
                 "Runs per cell in the held-out check (default: the targets file's)")
      ->check(CLI::Range(1, 10000));
}

// What is printed, --check-only, the executor and the hidden options of a Slurm worker task.
void add_mode_options(CLI::App& cmd, Options& o) {
  add_quiet_flag(cmd, o.quiet);
  cmd.add_flag("--json", o.json,
               "Print the chosen parameters and the held-out check as JSON (schema_version, "
               "parameters[], held_out[]) instead of the CSV");
  cmd.add_flag("--check-only", o.check_only,
               "No fitting: run the held-out check of --params (or the built-in world) on the "
               "fresh seeds of --seed and write heldout.csv, heldout-conclusions.csv; prints "
               "the world's min_delay against the targets' [min_delay] and a line per seed");
  add_slurm_options(cmd, o.executor, o.slurm);
  cmd.add_option("--worker-batch", o.worker_batch, "Slurm task: batch folder")->group("");
  cmd.add_option("--worker-task", o.worker_task, "Slurm task: task id")->group("");
  cmd.add_option("--worker-tasks", o.worker_tasks, "Slurm task: array size")->group("");
}

// --check-only: the held-out check of the base parameters (and their min_delay), no fit.
void run_check_only(const Options& o, const calibration::CalibrationSetup& setup) {
  // The targets' min_delay constraint is checked too: a params file that breaks it would
  // not be a world the fit could have chosen.
  double min_delay_s = std::nan("");
  if (setup.targets.min_delay) {
    core::Expected<double> measured =
        sim::min_delay_scenario_s(setup.base.params, setup.targets.min_delay->seeds);
    if (!measured) {
      std::vector<core::Diagnostic> errors = measured.take_diagnostics();
      for (core::Diagnostic& d : errors)
        d.where.file = o.params.empty() ? std::string("--params") : o.params;
      reject(errors, "the world of --params breaks the targets' [min_delay]");
    }
    min_delay_s = *measured;
  }
  const auto held_out = calibration::held_out_check(setup.targets, setup.base.params, o.seed,
                                                    setup.targets.held_out_seeds,
                                                    setup.targets.held_out_runs, setup.threads);
  calibration::write_held_out(setup.targets, held_out, o.out);
  if (o.json) {
    const nlohmann::ordered_json out{{"schema_version", core::kJsonSchemaVersion},
                                     {"command", "calibrate"},
                                     {"check_only", true},
                                     {"out", o.out},
                                     {"seed", o.seed},
                                     {"min_delay_s", core::cell_json(core::Cell::of(min_delay_s))},
                                     {"held_out", held_out_json(setup.targets, held_out)}};
    std::cout << out.dump(2) << '\n';
    return;
  }
  if (setup.targets.min_delay)
    std::cout << "min_delay: " << calibration::min_delay_text(*setup.targets.min_delay, min_delay_s)
              << '\n';
  for (const calibration::HeldOutSeed& h : held_out)
    std::cout << held_out_text(setup.targets, h) << '\n';
}

// The command line that reproduces the fit, as the report shows it.
std::string fit_command_line(const Options& o, const calibration::CalibrationSetup& setup) {
  std::ostringstream line;
  line << "preylab calibrate --targets " << o.targets << " --space " << o.space << " --out "
       << o.out << " --seed " << o.seed << " --population " << o.population << " --generations "
       << o.generations << " --runs-per-cell " << setup.targets.runs_per_cell << " --kernel "
       << o.kernel;
  if (!o.params.empty())
    line << " --params " << o.params;
  if (o.budget > 0)
    line << " --budget " << o.budget;
  return line.str();
}

// Runs the fit on the chosen executor with its progress bar and log; a refused input exits 2,
// the machine failing 3.
calibration::CalibrationOutcome run_fit(const Options& o, const CLI::App& cmd,
                                        const calibration::CalibrationSetup& full) {
  const calibration::Executor executor =
      o.executor == "slurm" ? slurm_executor(full, o, cmd) : calibration::local_executor(full);
  CalibrationProgress progress(full.abc, o.quiet);
  core::Expected<calibration::CalibrationOutcome> result = [&] {
    try {
      return calibration::run_calibration(
          full, executor,
          [&o, &progress](const std::string& message) {
            progress.end_line();
            if (!o.quiet)
              std::cerr << "calibrate: " << message << '\n';
          },
          [&progress](int t, int evaluated, int accepted) { progress(t, evaluated, accepted); });
    } catch (const CommandFailure&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw CommandFailure(kExitInternal, e.what());
    }
  }();
  if (!result)
    throw CommandFailure(kExitInputRejected, result.errors().front().to_string());
  return std::move(*result);
}

// The fit's report.html, the chosen set on stdout (CSV or --json) and the closing notes.
void report_fit(const Options& o, const calibration::CalibrationSetup& full,
                const calibration::CalibrationOutcome& outcome) {
  write_all(fs::path(full.out_dir) / "report.html", report::calibration_report_html(full, outcome));
  core::Table chosen({"parameter", "chosen", "prior_low", "prior_high"});
  for (std::size_t i = 0; i < full.prior.names.size(); ++i) {
    chosen.add({core::Cell::of(full.prior.names[i]), core::Cell::of(outcome.chosen[i]),
                core::Cell::of(full.prior.low[i]), core::Cell::of(full.prior.high[i])});
  }
  if (o.json) {
    const nlohmann::ordered_json out{
        {"schema_version", core::kJsonSchemaVersion},
        {"command", "calibrate"},
        {"out", o.out},
        {"seed", o.seed},
        {"evaluations", outcome.abc.evaluations},
        {"wall_s", outcome.wall_s},
        {"parameters", core::rows_json(chosen)},
        {"min_delay_s", core::cell_json(core::Cell::of(outcome.min_delay_s))},
        {"held_out", held_out_json(full.targets, outcome.held_out)}};
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << core::csv_text(chosen);
  }
  if (o.quiet)
    return;
  for (const calibration::HeldOutSeed& h : outcome.held_out)
    std::cerr << "calibrate: " << held_out_text(full.targets, h) << '\n';
  std::cerr << "calibrate: " << outcome.abc.evaluations << " evaluations, "
            << sim::format_number(std::round(outcome.wall_s * 10) / 10) << " s -> " << o.out
            << "/report.html\n";
}

}  // namespace

void add_calibrate_commands(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the simulator's assumed world parameters (never the strategies' rules, never values "
      "the thesis gives) to a targets table by ABC-SMC: populations, adaptive tolerance (weighted "
      "median), multivariate normal perturbation (--kernel), importance weights, ESS; one progress "
      "bar over the whole fit on a terminal. Resumable (rerun the "
      "same command); same --seed, same result for any --threads or executor. Writes "
      "posterior.csv, generations.csv, chosen.toml (for --params/--lab-params), heldout.csv and "
      "report.html under --out; the held-out check runs the chosen set on fresh seeds. "
      "Formats: docs/calibration.md.");
  auto o = std::make_shared<Options>();
  add_fit_inputs(*cmd, *o);
  add_abc_options(*cmd, *o);
  add_run_counts(*cmd, *o);
  add_mode_options(*cmd, *o);
  cmd->callback([o, cmd] {
    if (!o->worker_batch.empty()) {
      if (o->worker_task < 1 || o->worker_tasks < o->worker_task)
        throw CommandFailure(kExitUsage, "--worker-task must be in 1..--worker-tasks");
      run_worker(*o);
      return;
    }
    require_folder_out(o->out, "posterior.csv, generations.csv, chosen.toml and report.html");
    if (!o->check_only && o->space.empty())
      throw CommandFailure(kExitUsage, "--space is required (unless --check-only)");
    const calibration::CalibrationSetup setup = make_setup(*o);
    if (o->check_only) {
      run_check_only(*o, setup);
      return;
    }
    calibration::CalibrationSetup full = setup;
    full.command_line = fit_command_line(*o, full);
    report_fit(*o, full, run_fit(*o, *cmd, full));
  });
}

}  // namespace preylab::app
