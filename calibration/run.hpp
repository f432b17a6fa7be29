#pragma once
// One calibration end to end: ABC-SMC over the space against the targets, with every model
// evaluation cached under OUT/evaluations/ (resume = run again), then the chosen parameter set,
// a held-out check on fresh seeds, the CSV outputs and the HTML report. Layout of OUT:
// docs/calibration.md.
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibration/abc_smc.hpp"
#include "calibration/targets.hpp"
#include "core/diagnostic.hpp"
#include "sim/params.hpp"

namespace preylab::calibration {

struct CalibrationSetup {
  Targets targets;
  Prior prior;
  sim::LoadedParams base;  // the world the fit starts from (unfitted values stay)
  AbcOptions abc;
  std::string out_dir;
  int threads = 1;
  std::string key;           // identifies targets + space + base + runs per cell in the cache files
  std::string command_line;  // recorded in the report
};

// Evaluates candidates somewhere (threads, Slurm); results must equal evaluate() on each.
using Executor = std::function<std::vector<Evaluation>(const std::string& batch_name,
                                                       const std::vector<Candidate>& candidates)>;

// The thread-pool executor.
[[nodiscard]] Executor local_executor(const CalibrationSetup& setup);

// "g03-b001": generation 3, batch 1.
[[nodiscard]] std::string batch_name(const Candidate& first, int batch_size);

// Candidates and evaluations as TSV lines (%.17g, round trip exact).
[[nodiscard]] std::string candidates_tsv(const std::vector<Candidate>& candidates);
[[nodiscard]] std::vector<Candidate> parse_candidates_tsv(const std::string& text);
[[nodiscard]] std::string evaluations_tsv(const std::string& key,
                                          const std::vector<Candidate>& candidates,
                                          const std::vector<Evaluation>& evaluations);
// The evaluations of `candidates` from a cache file's text, or empty when it does not match
// (another key, other candidates, incomplete).
[[nodiscard]] std::vector<Evaluation> parse_evaluations_tsv(
    const std::string& text, const std::string& key, const std::vector<Candidate>& candidates);

struct HeldOutSeed {
  int k = 0;
  std::uint64_t seed = 0;
  ModelStatistics statistics;
  int within_10 = 0, within_5 = 0;
  double max_abs_delta = 0.0;
  std::vector<int> session_holds;  // per conclusion: sessions where it holds
  int sessions = 0;
};

struct CalibrationOutcome {
  AbcResult abc;
  std::vector<double> chosen;  // in prior order
  sim::WorldParams chosen_params;
  std::vector<HeldOutSeed> held_out;
  double min_delay_s = std::nan("");  // the chosen set's min_delay scenario (targets with one)
  double wall_s = 0.0;
};

// Runs everything and writes OUT's tables, chosen.toml and caches (the app draws report.html from
// the outcome: app/report/calibration_report.hpp). `log` gets one line per generation and stage;
// `on_batch` (optional) is told after each batch of candidates (progress). Fails (nothing but the
// cached evaluations written) when the budget ends before the first generation is complete.
[[nodiscard]] core::Expected<CalibrationOutcome> run_calibration(
    const CalibrationSetup& setup, const Executor& executor,
    const std::function<void(const std::string&)>& log, const BatchCallback& on_batch = {});

// The held-out check alone (also used by the tests and benchmarks).
[[nodiscard]] std::vector<HeldOutSeed> held_out_check(const Targets& targets,
                                                      const sim::WorldParams& params,
                                                      std::uint64_t seed, int seeds, int runs,
                                                      int threads);

// heldout.csv and heldout-conclusions.csv under out_dir.
void write_held_out(const Targets& targets, const std::vector<HeldOutSeed>& held_out,
                    const std::string& out_dir);

}  // namespace preylab::calibration
