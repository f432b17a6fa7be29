#pragma once
// Campaigns: a design (sizes × prey probabilities × strategies × replicates) run in parallel,
// written as simulator logs and/or emulated lab sessions (RCX downloads + manifest).
//
// Blocking: replicate k of a setup uses instance k of its prey probability and one seed for
// every strategy. Robot streams come from (seed, run, robot), so the outputs are identical for
// any thread count, shard split and run order. Existing valid outputs are skipped (resumable).
//
// Emulated lab runs use the instances of the campaign seed but draw every robot, sensor and lab
// random number (tracks, sensors, lost records, halts) from the lab seed, a stream independent
// of the sim runs': with equal parameters an emulated run is a new realisation on the same
// instance, never a copy of the sim run.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/model.hpp"
#include "parsers/formats.hpp"
#include "sim/params.hpp"

namespace preylab::sim {

struct CampaignDesign {
  std::vector<int> colony_sizes{2, 4, 6};
  std::vector<double> prey_probabilities{0.005, 0.01, 0.02};
  std::vector<core::StrategyId> strategies{"labella", "alliance", "li"};
  int runs = 40;      // replicates per setup and strategy
  int first_run = 0;  // index of the first replicate (instances p…-s<first_run> onwards)
  std::uint64_t seed = 1;
  core::Millis duration_ms = 3'600'000;
};

// A design file (TOML): sizes = [2,4,6], prey_probabilities = [...], strategies = [...],
// runs = 40, seed = 1, optional first_run and duration_s.
[[nodiscard]] core::Expected<CampaignDesign> load_design_toml(const std::string& path);
// The same from TOML text (e.g. read from stdin); `path` names it in errors.
[[nodiscard]] core::Expected<CampaignDesign> parse_design_toml(const std::string& text,
                                                               const std::string& path);
// Checks strategies exist, sizes >= 1, probabilities in (0, 1], runs >= 1.
[[nodiscard]] std::vector<core::Diagnostic> check_design(const CampaignDesign& design);

struct CampaignTask {
  core::Setup setup;
  core::StrategyId strategy;
  int run_index = 0;
};
// Every run of the design, in a fixed order (size, probability, replicate, strategy).
[[nodiscard]] std::vector<CampaignTask> expand_design(const CampaignDesign& design);
// Shard `index` (1-based) of `count`: every count-th block of the design, so all strategies of
// a block stay in one shard.
[[nodiscard]] std::vector<CampaignTask> shard_tasks(const std::vector<CampaignTask>& tasks,
                                                    int index, int count);

enum class Emit { none, sim, rcx, both };  // none: simulate only (benchmarks, calibration)
[[nodiscard]] std::optional<Emit> emit_from_string(const std::string& text);

struct CampaignOptions {
  std::string out_dir;  // required unless emit == none
  int threads = 1;
  int shard_index = 1;
  int shard_count = 1;
  Emit emit = Emit::sim;
  LoadedParams world;  // default world (sim logs)
  LoadedParams lab;    // lab profile (emulated RCX downloads)
  // Seed of the emulated runs' noise; empty = default_lab_seed(design.seed).
  std::optional<std::uint64_t> lab_seed;
  bool keep_runs = false;  // return the simulated Runs (tests)
  // Called from the calling thread about every 200 ms and at the end: runs done, total.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct CampaignRow {  // one simulated or emulated run
  CampaignTask task;
  bool emulated = false;
  bool skipped = false;  // an existing valid output was reused
  core::RunStatus status = core::RunStatus::valid;
  int appeared_prey = 0;
  int captured_prey = 0;
  double colony_duty_time_s = 0.0;
  double efficiency_prey_per_duty_h = 0.0;
  std::vector<double> final_rest_equivalent_s;  // per robot
};

struct CampaignResult {
  std::vector<CampaignRow> rows;  // in task order (sim rows, then lab rows of the same task)
  std::vector<core::Run> runs;    // when keep_runs: the simulated sim-profile runs, task order
  std::uint64_t robot_steps = 0;  // active robot control steps actually simulated
  double simulated_s = 0.0;       // run seconds actually simulated
  double wall_s = 0.0;
  std::vector<std::string> written_files;  // relative to out_dir, sorted
};

// Throws std::runtime_error only when a file cannot be written.
[[nodiscard]] CampaignResult run_campaign(const CampaignDesign& design,
                                          const CampaignOptions& options);

// The lab seed when none is given: SplitMix64's mixer of the campaign seed XOR a fixed domain
// constant (the bytes of "lab-seed"), so that it differs from the campaign seed's own streams.
inline constexpr std::uint64_t kLabSeedDomain = 0x6c61622d73656564ULL;
[[nodiscard]] std::uint64_t default_lab_seed(std::uint64_t campaign_seed);
// The seed of emulated replicate `run_index` of `setup` (shared by every strategy of the block,
// like run_seed): run_seed(lab_seed, setup, run_index) moved into the lab domain, so even a lab
// seed equal to the campaign seed never reproduces a sim run's streams.
[[nodiscard]] std::uint64_t lab_run_seed(std::uint64_t lab_seed, const core::Setup& setup,
                                         int run_index);

// One emulated lab run as a campaign writes it: the manifest entry (status, halt reason, notes
// naming the lab seed) and the RCX download of every robot. `world_run` is the lab-profile
// simulation before the halt truncation (for the campaign's summary row).
struct EmulatedRun {
  parsers::LabRun entry;
  std::vector<parsers::RcxDownload> downloads;
  core::Run world_run;
  std::uint64_t robot_steps = 0;  // active robot control steps simulated
};
// Simulates task on instance with the lab profile and the noise of `lab_seed`.
[[nodiscard]] EmulatedRun emulate_lab_run(const CampaignTask& task, const core::Instance& instance,
                                          core::Millis duration_ms, const WorldParams& lab,
                                          std::uint64_t lab_seed);

// The RCX downloads of one emulated run (lab profile): integer records per robot, occasionally
// lost records (sequence gaps); `end_ms` truncates a halted run.
[[nodiscard]] std::vector<parsers::RcxDownload> emulate_downloads(const core::Run& run,
                                                                  core::Millis end_ms,
                                                                  double lost_record_probability,
                                                                  std::uint64_t key);

// Completes a generated instance for writing: content hash and arena geometry.
void finalize_instance(core::Instance& instance, const WorldParams& world);

// "preylab-sim <version> (<profile> params <version>)" — the simulator key of a log header.
[[nodiscard]] std::string simulator_description(const LoadedParams& params);

}  // namespace preylab::sim
