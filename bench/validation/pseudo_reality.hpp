#pragma once
// Pseudo-realities for measuring `preylab validate`: a sim campaign of the default world and
// emulated "real" lab sessions whose world differs from it in one known way (or not at all),
// validated exactly as `preylab validate` does (analysis::gather, then analysis::validate).
// Used by bench/validation/validation_bench.cpp (the full table in docs/benchmarks.md) and by
// the short fixed-seed ctest in tests/bench/. The anytime workflow (a look after every lab
// session, analysis::validate_anytime with the study's ledger) is at the end: used by
// bench/validation/anytime_bench.cpp and tests/bench/anytime_workflow_test.cpp.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/validation.hpp"
#include "core/model.hpp"
#include "sim/campaign.hpp"
#include "sim/params.hpp"

namespace preylab::bench {

// What happens to the emulated runs after they were simulated in `lab`.
enum class Relabel {
  none,
  cyclic,      // strategy labels rotated (labella -> alliance -> li -> labella): bricks mixed up
  best_worst,  // per setup, the best and the worst strategy by sim mean efficiency swapped
};

struct PseudoCase {
  std::string name;         // short id, e.g. "slower-20"
  std::string description;  // what differs, in words
  sim::WorldParams lab;     // the lab world the emulated runs are simulated in
  Relabel relabel = Relabel::none;
  bool equal_world = false;  // the case the false-alarm target applies to
};

// The cases of issue 9 over `world` (the default world as read from default.toml): the equal
// world (no lost records, no halts), slower robots (search and carry speed −10/−20/−30 %),
// worse prey sensing, earlier give-up, heavier record loss, swapped labels, reversed ranking.
[[nodiscard]] std::vector<PseudoCase> standard_cases(const sim::WorldParams& world);

struct Design {
  std::vector<double> prey_probabilities{0.005, 0.01};
  int colony_size = 4;
  std::vector<core::StrategyId> strategies{"labella", "alliance", "li"};
  int sim_runs = 40;           // sim runs per cell, on instances 0..sim_runs-1
  std::uint64_t sim_seed = 1;  // campaign seed: instances and sim runs
  core::Millis duration_ms = 3'600'000;
};

// The instances and sim runs of the design (as `preylab simulate --emit sim` makes them).
struct SimSide {
  std::vector<core::Instance> instances;  // per probability, replicates 0..sim_runs-1
  std::vector<core::Run> runs;
};
[[nodiscard]] SimSide simulate_sim_side(const Design& design, const sim::WorldParams& world,
                                        int threads);

// The emulated runs of one lab session: every strategy of every setup on the instances with
// replicate indices `replicates`, noise from `lab_seed` (sim::emulate_lab_run, the campaign's
// path), RCX downloads written and parsed back with the RCX parser and assembled as an import
// does (parsers::assemble_lab_run), then relabelled as the case says.
[[nodiscard]] std::vector<core::Run> emulate_session(const Design& design, const SimSide& sim,
                                                     const PseudoCase& pseudo,
                                                     const std::vector<int>& replicates,
                                                     std::uint64_t lab_seed);

// emulate_session in two steps, so that cases whose lab worlds differ only in what the download
// loses (lost_record_probability) or in the relabelling share the simulation (the costly part).
struct SimulatedSession {
  sim::WorldParams lab;
  std::uint64_t lab_seed = 0;
  std::vector<sim::EmulatedRun> runs;
};
[[nodiscard]] SimulatedSession simulate_session(const Design& design, const SimSide& sim,
                                                const sim::WorldParams& lab,
                                                const std::vector<int>& replicates,
                                                std::uint64_t lab_seed);
// The downloads are emulated again (sim::emulate_downloads, same key as the campaign) when the
// case loses records with another probability than `session.lab`.
[[nodiscard]] std::vector<core::Run> import_session(const Design& design, const SimSide& sim,
                                                    const SimulatedSession& session,
                                                    const PseudoCase& pseudo);
// Whether two lab worlds give the same simulated runs (all parameters equal except
// lost_record_probability, which only the download uses).
[[nodiscard]] bool same_simulated_world(const sim::WorldParams& a, const sim::WorldParams& b);

// The replicate indices a lab session of replicate `r` runs on: a random subset of
// 0..sim_runs-1 of size `count`, in random order (nested: the first 5 of the 10, ...).
[[nodiscard]] std::vector<int> session_replicates(std::uint64_t bench_seed, int r, int sim_runs,
                                                  int count);
// The lab seed of replicate r (shared by every case: common random numbers across cases).
[[nodiscard]] std::uint64_t replicate_lab_seed(std::uint64_t bench_seed, int r);

// How far the emulated world is from sim on the same instances, over all cells: capture
// percentage points (Σ captured / Σ appeared) and efficiency in % of sim's mean.
struct Shift {
  double capture_pp = 0.0;          // mean over cells of real − sim capture %
  double efficiency_percent = 0.0;  // mean over cells of 100 (real mean / sim mean − 1)
  double max_abs_capture_pp = 0.0;  // largest |cell shift|
  double max_abs_efficiency_percent = 0.0;
};
[[nodiscard]] Shift measure_shift(const SimSide& sim, const std::vector<core::Run>& real);

// Validates sim + real as `preylab validate --study S.db` would and returns the overall verdict.
[[nodiscard]] analysis::Verdict overall_verdict(const SimSide& sim,
                                                const std::vector<core::Run>& real,
                                                const analysis::ValidationOptions& options);

// The first `n` replicates' runs of a session (real runs whose run_index is in the first n of
// `replicates`).
[[nodiscard]] std::vector<core::Run> first_replicates(const std::vector<core::Run>& runs,
                                                      const std::vector<int>& replicates, int n);

// ---- The anytime workflow: a look after every lab session (docs/benchmarks.md, "Validator
// across lab sessions (anytime design)") ----------------------------------------------------

// Campaign c's own sim seed (its instances and sim runs), derived from the bench seed.
[[nodiscard]] std::uint64_t campaign_sim_seed(std::uint64_t bench_seed, int campaign);
// The lab seed of session s of campaign c: independent per session (and of the sim's streams).
[[nodiscard]] std::uint64_t session_lab_seed(std::uint64_t bench_seed, int campaign, int session);
// The replicate indices (instances) of session s of campaign c: positions
// s·session_runs .. s·session_runs + session_runs − 1 of a random permutation of 0..sim_runs−1
// drawn per campaign (session_replicates(bench_seed, campaign, sim_runs, sim_runs)), so every
// session runs on fresh instances.
[[nodiscard]] std::vector<int> campaign_session_replicates(std::uint64_t bench_seed, int campaign,
                                                           int sim_runs, int session,
                                                           int session_runs);

// Runs `worker` on max(1, threads) threads at once and returns when every one has returned.
void run_workers(int threads, const std::function<void()>& worker);

// `text` into `file`, or onto stdout when no file is named (the benches' --table).
void write_text_or_stdout(const std::string& file, const std::string& text);

// The world of a --params file (sim::load_params_toml); none, with its errors on stderr, when it
// does not load.
[[nodiscard]] std::optional<sim::WorldParams> load_world(const std::string& params_file);

// Changes the gathered study before it is validated (e.g. shift_level); may be empty.
using StudyAdjust = std::function<void(analysis::StudyData&)>;

// Sim + the lab runs of sessions[0..count) as `preylab validate` reads the study
// (analysis::gather), then `adjust`.
[[nodiscard]] analysis::StudyData gather_sessions(
    const SimSide& sim, const std::vector<std::vector<core::Run>>& sessions, std::size_t count,
    const StudyAdjust& adjust = {});

// Shifts the level of `strategy`'s lab runs in every setup by `margins` times its level margin
// (analysis::default_margin: 10 % of sim's mean of that strategy over the setup's sim runs, as
// the anytime design fixes the margin) on both metrics, in the gathered data (RunRecord metrics).
// Efficiency moves by exactly that much in every lab run. Captured prey is a count: the lab run
// whose instance sits at position i of the campaign's instance order (`position_of_instance`,
// instance id -> 0, 1, ...) moves by round((i + 1) s) − round(i s), so the first n runs of a
// setup move by round(n s) in total (the mean shift is s to within 1 / (2 n)).
void shift_level(analysis::StudyData& data, const core::StrategyId& strategy, double margins,
                 const std::map<std::string, int>& position_of_instance);

// The time every look of the benchmark is recorded at (the store would set the wall clock).
inline constexpr const char* kLookRecordedAt = "2000-01-01T00:00:00Z";

// Records a validation's new look and new margins in the ledger, as `preylab validate` records
// them in the study: the look appended (recorded_at = kLookRecordedAt), the margins added and
// kept sorted by member. Nothing when the validation formed no new unit.
void record_look(core::ValidationLedger& ledger, const analysis::AnytimeResult& result);

struct AnytimeLook {
  int sessions = 0;  // lab sessions in the data at this look
  int look = 0;      // the ledger's look number after it (the previous one when nothing new)
  analysis::Verdict verdict = analysis::Verdict::inconclusive;            // overall
  std::vector<std::pair<std::string, analysis::Verdict>> scope_verdicts;  // per scope
};

struct AnytimeCampaign {
  std::vector<AnytimeLook> looks;  // one per session
  analysis::AnytimeResult last;    // the validation after the last session
  core::ValidationLedger ledger;   // what the study recorded
};

// The users' workflow: after each session, gather sim + all lab runs so far (then `adjust`),
// analysis::validate_anytime with the ledger of the earlier looks, record_look.
[[nodiscard]] AnytimeCampaign validate_after_each_session(
    const SimSide& sim, const std::vector<std::vector<core::Run>>& sessions,
    const analysis::AnytimeOptions& options, const StudyAdjust& adjust = {});

}  // namespace preylab::bench
