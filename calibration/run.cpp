#include "calibration/run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/files.hpp"
#include "core/table.hpp"
#include "sim/world.hpp"

namespace preylab::calibration {

namespace fs = std::filesystem;

namespace {

// The evaluation cache's number text ("%.17g", round-trip): the cache files compare candidate
// lines as text, so this stays as written for the caches already on disk. Tables go through
// core::Table (core/table.hpp).
std::string number17(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// 3 significant digits: a parameter file people read, well inside the posterior's spread.
double round_significant(double value, int digits) {
  if (value == 0.0 || !std::isfinite(value))
    return value;
  const double scale =
      std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::fabs(value)))));
  return std::round(value * scale) / scale;
}

std::string setup_key(const TargetCell& cell) {
  return std::to_string(cell.size) + "x" + sim::format_number(cell.prey_probability);
}

}  // namespace

std::string batch_name(const Candidate& first, int batch_size) {
  char name[32];
  std::snprintf(name, sizeof name, "g%02d-b%03d", first.generation,
                first.index / std::max(1, batch_size));
  return name;
}

std::string candidates_tsv(const std::vector<Candidate>& candidates) {
  std::ostringstream out;
  for (const Candidate& c : candidates) {
    out << c.generation << '\t' << c.index << '\t' << c.model_seed;
    for (double v : c.theta)
      out << '\t' << number17(v);
    out << '\n';
  }
  return out.str();
}

std::vector<Candidate> parse_candidates_tsv(const std::string& text) {
  std::vector<Candidate> candidates;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty())
      continue;
    std::istringstream fields(line);
    Candidate c;
    if (!(fields >> c.generation >> c.index >> c.model_seed))
      throw std::runtime_error("malformed candidates line: " + line);
    double v = 0.0;
    while (fields >> v)
      c.theta.push_back(v);
    candidates.push_back(std::move(c));
  }
  return candidates;
}

std::string evaluations_tsv(const std::string& key, const std::vector<Candidate>& candidates,
                            const std::vector<Evaluation>& evaluations) {
  std::ostringstream out;
  out << "# preylab-calibration-evaluations 1 key " << key << '\n';
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    out << c.generation << '\t' << c.index << '\t' << c.model_seed;
    for (double v : c.theta)
      out << '\t' << number17(v);
    out << "\t|\t" << number17(evaluations[i].distance);
    for (double v : evaluations[i].summary)
      out << '\t' << number17(v);
    out << '\n';
  }
  return out.str();
}

std::vector<Evaluation> parse_evaluations_tsv(const std::string& text, const std::string& key,
                                              const std::vector<Candidate>& candidates) {
  std::istringstream lines(text);
  std::string line;
  if (!std::getline(lines, line) || line != "# preylab-calibration-evaluations 1 key " + key)
    return {};
  std::vector<Evaluation> evaluations;
  while (std::getline(lines, line)) {
    if (evaluations.size() >= candidates.size())
      return {};
    const Candidate& c = candidates[evaluations.size()];
    const auto bar = line.find("\t|\t");
    if (bar == std::string::npos)
      return {};
    // The candidate part must be what this run proposes, to the last bit.
    std::ostringstream expected;
    expected << c.generation << '\t' << c.index << '\t' << c.model_seed;
    for (double v : c.theta)
      expected << '\t' << number17(v);
    if (line.substr(0, bar) != expected.str())
      return {};
    std::istringstream fields(line.substr(bar + 3));
    Evaluation e;
    std::string word;
    if (!(fields >> word))
      return {};
    e.distance = std::strtod(word.c_str(), nullptr);
    while (fields >> word)
      e.summary.push_back(std::strtod(word.c_str(), nullptr));
    evaluations.push_back(std::move(e));
  }
  if (evaluations.size() != candidates.size())
    return {};
  return evaluations;
}

Executor local_executor(const CalibrationSetup& setup) {
  return [&setup](const std::string&, const std::vector<Candidate>& candidates) {
    std::vector<Evaluation> results(candidates.size());
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto work = [&] {
      for (std::size_t i = next++; i < candidates.size(); i = next++) {
        try {
          results[i] = evaluate(setup.targets, setup.base.params, setup.prior, candidates[i]);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    const int n = std::max(1, std::min<int>(setup.threads, static_cast<int>(candidates.size())));
    for (int t = 1; t < n; ++t)
      pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
      t.join();
    if (failure)
      std::rethrow_exception(failure);
    return results;
  };
}

std::vector<HeldOutSeed> held_out_check(const Targets& targets, const sim::WorldParams& params,
                                        std::uint64_t seed, int seeds, int runs, int threads) {
  std::vector<HeldOutSeed> out;
  for (int k = 0; k < seeds; ++k) {
    HeldOutSeed h;
    h.k = k;
    h.seed = held_out_seed(seed, k);
    const auto rows = simulate_design(targets, params, runs, h.seed, threads);
    h.statistics = statistics_from_rows(targets, rows);
    for (std::size_t i = 0; i < targets.cells.size(); ++i) {
      const double delta = std::fabs(h.statistics.capture[i] - targets.cells[i].capture_percent);
      h.within_10 += delta <= 10.0 ? 1 : 0;
      h.within_5 += delta <= 5.0 ? 1 : 0;
      h.max_abs_delta = std::max(h.max_abs_delta, delta);
    }
    h.session_holds.assign(targets.conclusions.size(), 0);
    if (targets.session_runs > 0) {
      h.sessions = runs / targets.session_runs;
      for (int s = 0; s < h.sessions; ++s) {
        const ModelStatistics session = statistics_from_rows(
            targets, rows, s * targets.session_runs, (s + 1) * targets.session_runs);
        for (std::size_t c = 0; c < targets.conclusions.size(); ++c)
          h.session_holds[c] += session.conclusion_holds[c] ? 1 : 0;
      }
    }
    out.push_back(std::move(h));
  }
  return out;
}

void write_held_out(const Targets& targets, const std::vector<HeldOutSeed>& held_out,
                    const std::string& out_dir) {
  const fs::path out(out_dir);
  const auto cents = [](double value) { return core::Cell::of(std::round(value * 100.0) / 100.0); };
  core::Table cells({"held_out_seed", "seed", "setup", "strategy", "target_capture_percent",
                     "model_capture_percent", "delta", "model_mean_efficiency"});
  core::Table conclusions({"held_out_seed", "seed", "conclusion", "text", "value", "holds",
                           "sessions", "sessions_holding"});
  for (const HeldOutSeed& h : held_out) {
    for (std::size_t i = 0; i < targets.cells.size(); ++i) {
      const TargetCell& c = targets.cells[i];
      cells.add({core::Cell::of_int(h.k), core::Cell::of_unsigned(h.seed),
                 core::Cell::of(setup_key(c)), core::Cell::of(c.strategy),
                 core::Cell::of(c.capture_percent), cents(h.statistics.capture[i]),
                 cents(h.statistics.capture[i] - c.capture_percent),
                 cents(h.statistics.efficiency[i])});
    }
    for (std::size_t c = 0; c < targets.conclusions.size(); ++c) {
      conclusions.add({core::Cell::of_int(h.k), core::Cell::of_unsigned(h.seed),
                       core::Cell::of_int(static_cast<std::int64_t>(c + 1)),
                       core::Cell::of(targets.conclusions[c].text),
                       core::Cell::of(h.statistics.conclusion_value[c]),
                       core::Cell::of_bool(h.statistics.conclusion_holds[c]),
                       core::Cell::of_int(h.sessions), core::Cell::of_int(h.session_holds[c])});
    }
  }
  core::write_file_atomically(out / "heldout.csv", core::csv_text(cells));
  core::write_file_atomically(out / "heldout-conclusions.csv", core::csv_text(conclusions));
}

namespace {

// Evaluates a batch through its file evaluations/<batch>.tsv: a file of this calibration (same
// key and candidates) is reused (counted in *cached_batches), else the executor evaluates it.
BatchEvaluator cached_evaluator(const CalibrationSetup& setup, const Executor& executor,
                                const std::function<void(const std::string&)>& log,
                                int* cached_batches) {
  const fs::path dir = fs::path(setup.out_dir) / "evaluations";
  const int batch = setup.abc.batch > 0 ? setup.abc.batch : setup.abc.population;
  return [&setup, &executor, &log, cached_batches, dir,
          batch](const std::vector<Candidate>& candidates) {
    const std::string name = batch_name(candidates.front(), batch);
    const fs::path path = dir / (name + ".tsv");
    if (const auto text = core::read_file(path)) {
      auto cached = parse_evaluations_tsv(*text, setup.key, candidates);
      if (!cached.empty()) {
        ++*cached_batches;
        return cached;
      }
      log("evaluations/" + name + ".tsv does not match this calibration; evaluating again");
    }
    std::vector<Evaluation> results = executor(name, candidates);
    // Through the text form, so a fresh and a resumed run use bit-identical values.
    const std::string text = evaluations_tsv(setup.key, candidates, results);
    core::write_file_atomically(path, text);
    return parse_evaluations_tsv(text, setup.key, candidates);
  };
}

// Simulated runs per second of a generation (0 when it took no time).
double runs_per_s(const Generation& g, int runs_per_evaluation) {
  return g.wall_s > 0 ? g.evaluated * runs_per_evaluation / g.wall_s : 0.0;
}

void log_generation(const Generation& g, int runs_per_evaluation,
                    const std::function<void(const std::string&)>& log) {
  char line[256];
  std::snprintf(line, sizeof line,
                "generation %d: epsilon %.4g, %d/%d accepted (%.3f), ESS %.1f, %.1f s, %.0f "
                "runs/s",
                g.t, g.epsilon, static_cast<int>(g.particles.size()), g.evaluated, g.acceptance,
                g.ess, g.wall_s, runs_per_s(g, runs_per_evaluation));
  log(line);
}

// The chosen set: the posterior's weighted mean, rounded to 3 significant digits, within the
// prior's bounds.
std::vector<double> chosen_set(const Generation& last, const Prior& prior) {
  std::vector<double> chosen(prior.dimension(), 0.0);
  for (const Particle& p : last.particles)
    for (std::size_t i = 0; i < p.theta.size(); ++i)
      chosen[i] += p.weight * p.theta[i];
  for (std::size_t i = 0; i < chosen.size(); ++i)
    chosen[i] = std::clamp(round_significant(chosen[i], 3), prior.low[i], prior.high[i]);
  return chosen;
}

// posterior.csv: every particle of every generation, its weight, distance and parameters.
void write_posterior_csv(const fs::path& out, const Prior& prior,
                         const std::vector<Generation>& generations) {
  std::vector<std::string> columns = {"generation", "particle", "candidate",
                                      "model_seed", "weight",   "distance"};
  columns.insert(columns.end(), prior.names.begin(), prior.names.end());
  core::Table table(std::move(columns));
  for (const Generation& g : generations) {
    for (std::size_t i = 0; i < g.particles.size(); ++i) {
      const Particle& p = g.particles[i];
      std::vector<core::Cell> row = {
          core::Cell::of_int(g.t),         core::Cell::of_int(static_cast<std::int64_t>(i)),
          core::Cell::of_int(p.candidate), core::Cell::of_unsigned(p.model_seed),
          core::Cell::of(p.weight),        core::Cell::of(p.distance)};
      for (double v : p.theta)
        row.push_back(core::Cell::of(v));
      table.add(std::move(row));
    }
  }
  core::write_file_atomically(out / "posterior.csv", core::csv_text(table));
}

// generations.csv: one row per generation (tolerance, acceptance, ESS, distances, speed).
void write_generations_csv(const fs::path& out, const std::vector<Generation>& generations,
                           int runs_per_evaluation) {
  core::Table table({"generation", "epsilon", "evaluated", "accepted", "acceptance", "ess",
                     "min_distance", "median_distance", "wall_s", "runs_per_s"});
  for (const Generation& g : generations) {
    std::vector<double> d;
    for (const Particle& p : g.particles)
      d.push_back(p.distance);
    std::sort(d.begin(), d.end());
    table.add({core::Cell::of_int(g.t), core::Cell::of(g.epsilon), core::Cell::of_int(g.evaluated),
               core::Cell::of_int(static_cast<std::int64_t>(g.particles.size())),
               core::Cell::of(g.acceptance), core::Cell::of(g.ess), core::Cell::of(d.front()),
               core::Cell::of(d[d.size() / 2]), core::Cell::of(g.wall_s),
               core::Cell::of(runs_per_s(g, runs_per_evaluation))});
  }
  core::write_file_atomically(out / "generations.csv", core::csv_text(table));
}

// chosen.toml: the chosen parameters for --params, headed by what was fitted and how.
void write_chosen_toml(const fs::path& out, const CalibrationSetup& setup,
                       const CalibrationOutcome& outcome) {
  std::vector<std::string> header = {
      "preylab calibrate: targets " + setup.targets.name + " (" + setup.targets.source_file + ")",
      "fitted (posterior weighted mean, 3 significant digits):"};
  for (std::size_t i = 0; i < setup.prior.names.size(); ++i)
    header.push_back("  " + setup.prior.names[i] + " = " + sim::format_number(outcome.chosen[i]) +
                     "  prior [" + sim::format_number(setup.prior.low[i]) + ", " +
                     sim::format_number(setup.prior.high[i]) + "]");
  if (setup.targets.min_delay)
    header.push_back("min_delay scenario: " +
                     min_delay_text(*setup.targets.min_delay, outcome.min_delay_s));
  header.push_back("seed " + std::to_string(setup.abc.seed) + ", " +
                   core::count_of(outcome.abc.generations.size(), "generation") + ", " +
                   core::count_of(static_cast<std::size_t>(outcome.abc.evaluations), "evaluation") +
                   "; report: report.html");
  core::write_file_atomically(
      out / "chosen.toml",
      params_toml(outcome.chosen_params, setup.targets.profile,
                  "calibrated " + setup.targets.name + " seed " + std::to_string(setup.abc.seed),
                  header));
}

// The diagnostics of a failure that names no file, placed at `where` (an option or what the
// fit made).
std::vector<core::Diagnostic> located(std::vector<core::Diagnostic> diagnostics,
                                      const std::string& where) {
  for (core::Diagnostic& d : diagnostics) {
    if (d.where.file.empty())
      d.where.file = where;
  }
  return diagnostics;
}

}  // namespace

core::Expected<CalibrationOutcome> run_calibration(
    const CalibrationSetup& setup, const Executor& executor,
    const std::function<void(const std::string&)>& log, const BatchCallback& on_batch) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path out(setup.out_dir);
  fs::create_directories(out / "evaluations");
  int cached_batches = 0;
  const BatchEvaluator evaluator = cached_evaluator(setup, executor, log, &cached_batches);
  const int runs_per_evaluation =
      static_cast<int>(setup.targets.cells.size()) * setup.targets.runs_per_cell;
  const auto on_generation = [&](const Generation& g) {
    log_generation(g, runs_per_evaluation, log);
  };
  CalibrationOutcome outcome;
  const Prior prior = constrained_prior(setup.prior, setup.targets, setup.base.params);
  core::Expected<AbcResult> abc = run_abc_smc(prior, setup.abc, evaluator, on_generation, on_batch);
  if (!abc)
    return located(abc.take_diagnostics(), "--space");
  outcome.abc = std::move(*abc);
  if (cached_batches > 0)
    log("reused " + std::to_string(cached_batches) + " cached evaluation batches");
  log("stopped: " + outcome.abc.stop_reason);
  if (outcome.abc.generations.empty()) {
    return core::input_error({"--budget", 0, 0}, "budget-too-small",
                             "no complete generation within the budget; raise --budget");
  }
  outcome.chosen = chosen_set(outcome.abc.generations.back(), setup.prior);
  outcome.chosen_params = apply_theta(setup.base.params, setup.prior, outcome.chosen);
  if (setup.targets.min_delay) {
    // The weighted mean of constrained particles need not satisfy the constraint itself.
    core::Expected<double> min_delay_s =
        sim::min_delay_scenario_s(outcome.chosen_params, setup.targets.min_delay->seeds);
    if (!min_delay_s)
      return located(min_delay_s.take_diagnostics(), "the chosen set");
    outcome.min_delay_s = *min_delay_s;
    log("min_delay of the chosen set: " +
        min_delay_text(*setup.targets.min_delay, outcome.min_delay_s));
  }
  log("held-out check: " +
      core::count_of(static_cast<std::size_t>(setup.targets.held_out_seeds), "fresh seed") + " x " +
      core::count_of(static_cast<std::size_t>(setup.targets.held_out_runs), "run") + " per cell");
  outcome.held_out =
      held_out_check(setup.targets, outcome.chosen_params, setup.abc.seed,
                     setup.targets.held_out_seeds, setup.targets.held_out_runs, setup.threads);

  write_posterior_csv(out, setup.prior, outcome.abc.generations);
  write_generations_csv(out, outcome.abc.generations, runs_per_evaluation);
  write_chosen_toml(out, setup, outcome);
  write_held_out(setup.targets, outcome.held_out, out.string());
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace preylab::calibration
