#include "sim/campaign.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/files.hpp"
#include "core/metrics.hpp"
#include "preylab/version.hpp"
#include "sim/instances.hpp"
#include "sim/random.hpp"
#include "sim/strategy.hpp"
#include "sim/world.hpp"

namespace preylab::sim {

namespace fs = std::filesystem;

namespace {

core::Diagnostic design_error(const std::string& file, int line, std::string message) {
  return core::Diagnostic{core::Severity::error, core::SourcePosition{file, line, 0}, "design",
                          std::move(message)};
}

std::string run_name(int run_index) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%04d", run_index);
  return name;
}

// Sim-log header parameters of a run: the world, the strategy's constants, the simulator.
void describe_run(core::Run& run, const LoadedParams& params) {
  run.parameters = parameter_text(params.params, params.overridden_thesis);
  if (const StrategyInfo* info = find_strategy(run.strategy)) {
    for (const auto& [key, value] : info->constants)
      run.parameters[key] = value;
  }
  run.parameters["simulator"] = simulator_description(params);
}

CampaignRow row_from_run(const CampaignTask& task, const core::Run& run,
                         const core::Instance& instance, bool emulated) {
  CampaignRow row;
  row.task = task;
  row.emulated = emulated;
  row.status = run.status;
  const core::RunMetrics metrics = core::compute_run_metrics(run, instance);
  row.appeared_prey = metrics.appeared_prey;
  row.captured_prey = metrics.retrieved_prey;
  row.colony_duty_time_s = metrics.colony_duty_time_s;
  row.efficiency_prey_per_duty_h = metrics.efficiency_prey_per_duty_h;
  for (const core::RobotFinalParameter& f : core::final_parameters(run)) {
    row.final_rest_equivalent_s.push_back(f.rest_equivalent_s.value_or(std::nan("")));
  }
  return row;
}

struct LabDecision {
  bool discarded = false;
  int failed_robot = 0;
  core::Millis halted_ms = 0;
};

// Whether the emulated lab run is halted by a "hardware failure", from its own stream.
LabDecision lab_decision(std::uint64_t seed, const core::Setup& setup, double probability,
                         core::Millis duration_ms) {
  RandomStream rng(stream_key(seed, StreamDomain::lab, 0));
  LabDecision decision;
  decision.discarded = rng.bernoulli(probability);
  decision.failed_robot = 1 + static_cast<int>(rng.uniform() * setup.colony_size);
  // Halted between 10 % and 90 % of the run, at a whole second.
  decision.halted_ms =
      static_cast<core::Millis>(rng.uniform(0.1, 0.9) * static_cast<double>(duration_ms) / 1000.0) *
      1000;
  return decision;
}

// The manifest entry of an emulated run (no simulation): status, halt reason, robot files and
// notes that name the lab seed, so the files say how to reproduce them.
parsers::LabRun lab_entry(const CampaignTask& task, const core::Instance& instance,
                          core::Millis duration_ms, const WorldParams& lab, std::uint64_t lab_seed,
                          LabDecision* decision_out = nullptr) {
  const StrategyInfo* strategy = find_strategy(task.strategy);
  if (strategy == nullptr)
    throw std::invalid_argument("unknown strategy '" + task.strategy + "'");
  const std::uint64_t seed = lab_run_seed(lab_seed, task.setup, task.run_index);
  const LabDecision decision =
      lab_decision(seed, task.setup, lab.discard_run_probability, duration_ms);
  const std::string run_dir = task.strategy + "/" + run_name(task.run_index);
  parsers::LabRun lab_run;
  lab_run.setup = task.setup;
  lab_run.strategy = task.strategy;
  lab_run.parameter_kind = strategy->parameter_kind;
  lab_run.instance_file = "instances/" + instance.id + ".instance";
  lab_run.duration_ms = duration_ms;
  lab_run.run_index = task.run_index;
  lab_run.notes = "emulated: preylab-sim lab profile, lab seed " + std::to_string(lab_seed) +
                  ", run seed " + std::to_string(seed);
  if (decision.discarded) {
    lab_run.status = core::RunStatus::discarded;
    lab_run.discard_reason = "emulated hardware failure of robot " +
                             std::to_string(decision.failed_robot) + " at " +
                             std::to_string(decision.halted_ms / 1000) + " s; run halted";
  }
  for (int robot = 1; robot <= task.setup.colony_size; ++robot) {
    lab_run.robots.push_back(
        parsers::LabRobotFile{robot, run_dir + "/robot-" + std::to_string(robot) + ".rcx"});
  }
  if (decision_out != nullptr)
    *decision_out = decision;
  return lab_run;
}

std::string manifest_name(const CampaignOptions& options) {
  if (options.shard_count > 1) {
    return "session-shard-" + std::to_string(options.shard_index) + "-of-" +
           std::to_string(options.shard_count) + ".toml";
  }
  return "session.toml";
}

std::string lab_entry_key(const core::Setup& setup, const std::string& strategy, int run_index) {
  return setup.key() + "|" + strategy + "|" + std::to_string(run_index);
}

}  // namespace

std::uint64_t default_lab_seed(std::uint64_t campaign_seed) {
  return mix64(campaign_seed ^ kLabSeedDomain);
}

std::uint64_t lab_run_seed(std::uint64_t lab_seed, const core::Setup& setup, int run_index) {
  return derive_key(run_seed(lab_seed, setup, run_index),
                    static_cast<std::uint64_t>(StreamDomain::lab));
}

EmulatedRun emulate_lab_run(const CampaignTask& task, const core::Instance& instance,
                            core::Millis duration_ms, const WorldParams& lab,
                            std::uint64_t lab_seed) {
  EmulatedRun out;
  LabDecision decision;
  out.entry = lab_entry(task, instance, duration_ms, lab, lab_seed, &decision);
  const std::uint64_t seed = lab_run_seed(lab_seed, task.setup, task.run_index);
  RunSpec spec{
      task.setup, find_strategy(task.strategy), &instance, seed, task.run_index, duration_ms, true};
  RunStatistics statistics;
  out.world_run = simulate_run(spec, lab, &statistics);
  out.robot_steps = statistics.robot_steps;
  const core::Millis end_ms = decision.discarded ? decision.halted_ms : duration_ms;
  out.downloads = emulate_downloads(out.world_run, end_ms, lab.lost_record_probability, seed);
  out.world_run.status = out.entry.status;
  out.world_run.discard_reason = out.entry.discard_reason;
  std::erase_if(out.world_run.events, [end_ms](const core::Event& e) { return e.t_ms > end_ms; });
  return out;
}

std::string simulator_description(const LoadedParams& params) {
  std::string text = std::string("preylab-sim ") + preylab::kVersion + " (" +
                     (params.profile.empty() ? "default" : params.profile) + " params";
  if (!params.version.empty())
    text += " " + params.version;
  return text + ")";
}

void finalize_instance(core::Instance& instance, const WorldParams& world) {
  instance.arena_diameter_cm = 2.0 * world.arena_radius_cm;
  instance.nest_radius_cm = world.nest_radius_cm;
  instance.content_hash = parsers::instance_content_hash(instance);
}

std::optional<Emit> emit_from_string(const std::string& text) {
  if (text == "sim")
    return Emit::sim;
  if (text == "rcx")
    return Emit::rcx;
  if (text == "both")
    return Emit::both;
  if (text == "none")
    return Emit::none;
  return std::nullopt;
}

std::vector<core::Diagnostic> check_design(const CampaignDesign& design) {
  std::vector<core::Diagnostic> errors;
  const auto fail = [&errors](std::string message) {
    errors.push_back(design_error("", 0, std::move(message)));
  };
  if (design.colony_sizes.empty())
    fail("no colony sizes");
  for (int size : design.colony_sizes) {
    if (size < 1 || size > 1000)
      fail("colony size must be in [1, 1000], got " + std::to_string(size));
  }
  if (design.prey_probabilities.empty())
    fail("no prey probabilities");
  for (double p : design.prey_probabilities) {
    if (!(p > 0.0 && p <= 1.0))
      fail("prey probability must be in (0, 1], got " + format_number(p));
  }
  if (design.strategies.empty())
    fail("no strategies");
  for (const auto& id : design.strategies) {
    if (find_strategy(id) == nullptr)
      fail("unknown strategy '" + id + "' (see `preylab strategies`)");
  }
  if (design.runs < 1)
    fail("runs must be >= 1");
  if (design.first_run < 0 || design.first_run + design.runs > 10000) {
    fail("replicate indices must stay in [0, 9999]");
  }
  if (design.duration_ms < 1000)
    fail("duration must be at least 1 s");
  return errors;
}

core::Expected<CampaignDesign> load_design_toml(const std::string& path) {
  const std::optional<std::string> text = core::read_file(path);
  if (!text) {
    return core::Expected<CampaignDesign>::failure(
        design_error(path, 0, "cannot open the design file"));
  }
  return parse_design_toml(*text, path);
}

core::Expected<CampaignDesign> parse_design_toml(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    return core::Expected<CampaignDesign>::failure(
        design_error(path, static_cast<int>(e.source().begin.line), std::string(e.description())));
  }
  CampaignDesign design;
  std::vector<core::Diagnostic> errors;
  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    const int line = static_cast<int>(node.source().begin.line);
    const toml::array* array = node.as_array();
    if (name == "sizes" && array) {
      design.colony_sizes.clear();
      for (auto&& item : *array)
        design.colony_sizes.push_back(item.value_or(0));
    } else if (name == "prey_probabilities" && array) {
      design.prey_probabilities.clear();
      for (auto&& item : *array)
        design.prey_probabilities.push_back(item.value_or(0.0));
    } else if (name == "strategies" && array) {
      design.strategies.clear();
      for (auto&& item : *array)
        design.strategies.push_back(item.value_or(std::string()));
    } else if (name == "runs" && node.is_integer()) {
      design.runs = static_cast<int>(node.value_or(std::int64_t{0}));
    } else if (name == "first_run" && node.is_integer()) {
      design.first_run = static_cast<int>(node.value_or(std::int64_t{0}));
    } else if (name == "seed" && node.is_integer()) {
      design.seed = static_cast<std::uint64_t>(node.value_or(std::int64_t{0}));
    } else if (name == "duration_s" && (node.is_integer() || node.is_floating_point())) {
      design.duration_ms = static_cast<core::Millis>(std::llround(node.value_or(0.0) * 1000.0));
    } else {
      errors.push_back(design_error(path, line, "unknown or mistyped key '" + name + "'"));
    }
  }
  for (core::Diagnostic& d : check_design(design)) {
    d.where.file = path;
    errors.push_back(std::move(d));
  }
  if (!errors.empty())
    return core::Expected<CampaignDesign>(std::move(errors));
  return design;
}

std::vector<CampaignTask> expand_design(const CampaignDesign& design) {
  std::vector<CampaignTask> tasks;
  for (int size : design.colony_sizes) {
    for (double p : design.prey_probabilities) {
      for (int k = design.first_run; k < design.first_run + design.runs; ++k) {
        for (const auto& strategy : design.strategies) {
          tasks.push_back(CampaignTask{core::Setup{size, p}, strategy, k});
        }
      }
    }
  }
  return tasks;
}

std::vector<CampaignTask> shard_tasks(const std::vector<CampaignTask>& tasks, int index,
                                      int count) {
  if (count < 1 || index < 1 || index > count) {
    throw std::invalid_argument("shard index must be in 1..count");
  }
  std::vector<CampaignTask> out;
  std::size_t block = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (i > 0 &&
        (tasks[i].setup != tasks[i - 1].setup || tasks[i].run_index != tasks[i - 1].run_index)) {
      ++block;
    }
    if (static_cast<int>(block % static_cast<std::size_t>(count)) == index - 1) {
      out.push_back(tasks[i]);
    }
  }
  return out;
}

std::vector<parsers::RcxDownload> emulate_downloads(const core::Run& run, core::Millis end_ms,
                                                    double lost_record_probability,
                                                    std::uint64_t key) {
  std::vector<parsers::RcxDownload> downloads;
  for (const core::Robot& robot : run.robots) {
    parsers::RcxDownload download;
    download.robot = robot.id;
    download.program = run.strategy;
    RandomStream rng(stream_key(key, StreamDomain::lab, static_cast<std::uint64_t>(robot.id)));
    std::int64_t sequence = 0;
    for (const core::Event& e : run.events) {
      if (e.robot != robot.id || e.t_ms > end_ms)
        continue;
      ++sequence;  // the brick counts every record, the IR download may lose one
      if (sequence > 1 && rng.bernoulli(lost_record_probability))
        continue;
      parsers::RcxRecord record;
      record.sequence = sequence;
      record.t_ms = e.t_ms;
      record.code = static_cast<int>(e.kind) + 1;
      record.value = e.kind == core::EventKind::parameter
                         ? std::llround(e.value * static_cast<double>(download.parameter_scale))
                         : 0;
      download.records.push_back(record);
    }
    downloads.push_back(std::move(download));
  }
  return downloads;
}

namespace {

// One task's outcome, filled by the worker that ran it and collected in task order.
struct Slot {
  std::optional<CampaignRow> sim_row;
  std::optional<CampaignRow> lab_row;
  std::optional<core::Run> kept;
  std::optional<parsers::LabRun> lab_run;
  std::uint64_t robot_steps = 0;
  double simulated_s = 0.0;
};

// One run of a campaign: the shard's tasks, their shared instances, the files it wrote (relative
// to OUT) and each task's slot. The workers share it; `written` is their only shared write.
class CampaignRunner {
 public:
  CampaignRunner(const CampaignDesign& design, const CampaignOptions& options)
      : design_(design),
        options_(options),
        tasks_(shard_tasks(expand_design(design), options.shard_index, options.shard_count)),
        emit_sim_(options.emit == Emit::sim || options.emit == Emit::both),
        emit_lab_(options.emit == Emit::rcx || options.emit == Emit::both),
        simulate_sim_(options.emit != Emit::rcx),
        out_dir_(options.out_dir),
        lab_seed_(options.lab_seed.value_or(default_lab_seed(design.seed))) {}

  CampaignResult run() {
    clear_leftovers();
    make_instances();
    write_instance_files();
    if (emit_lab_)
      read_existing_notes();
    run_tasks();
    return collect();
  }

 private:
  // Every writer has a temporary file of its own (core/files.cpp), so one that was killed
  // mid-write leaves it behind and nothing writes that name again. A whole-campaign run (also
  // the collect pass of a Slurm job array, after its last task) is the one writer of OUT, so it
  // clears them: the folder then holds exactly what an uninterrupted run leaves. Shards may run
  // side by side in one folder and leave them alone.
  void clear_leftovers() const {
    if (options_.shard_count != 1)
      return;
    if (emit_sim_)
      (void)core::remove_leftover_temporaries(out_dir_ / "sim");
    if (emit_lab_)
      (void)core::remove_leftover_temporaries(out_dir_ / "lab");
  }

  static std::pair<std::string, int> instance_key(const CampaignTask& task) {
    return std::make_pair(format_number(task.setup.prey_probability), task.run_index);
  }

  // Instances: one per (probability, replicate), shared by every size and strategy. Geometry
  // comes from the default world (the lab profile keeps the arena).
  void make_instances() {
    for (const CampaignTask& task : tasks_) {
      const auto key = instance_key(task);
      if (instances_.count(key) > 0)
        continue;
      core::Instance instance =
          generate_instance(task.setup.prey_probability, task.run_index, design_.seed,
                            design_.duration_ms, options_.world.params);
      finalize_instance(instance, options_.world.params);
      instances_.emplace(key, std::move(instance));
    }
  }

  const core::Instance& instance_of(const CampaignTask& task) const {
    return instances_.at(instance_key(task));
  }

  void record_written(const fs::path& path) {
    std::lock_guard<std::mutex> lock(written_mutex_);
    written_.insert(fs::relative(path, out_dir_).generic_string());
  }

  void write_instance_if_new(const fs::path& path, const core::Instance& instance) {
    std::ostringstream text;
    parsers::write_instance(text, instance);
    const std::string bytes = text.str();
    if (core::read_file(path) != bytes)
      core::write_file_atomically(path, bytes);
    record_written(path);
  }

  // Instance files first (single-threaded: a handful of files).
  void write_instance_files() {
    if (emit_sim_) {
      for (const auto& [key, instance] : instances_)
        write_instance_if_new(out_dir_ / "sim" / "instances" / (instance.id + ".instance"),
                              instance);
    }
    if (emit_lab_) {
      for (const CampaignTask& task : tasks_) {
        const core::Instance& instance = instance_of(task);
        write_instance_if_new(
            out_dir_ / "lab" / task.setup.key() / "instances" / (instance.id + ".instance"),
            instance);
      }
    }
  }

  // Notes of the runs the existing manifests list (resume check), read before the workers start:
  // session.toml and the shards' manifests, the newest manifest listing a run counting (it was
  // written after that run's downloads).
  void read_existing_notes() {
    std::set<std::string> setup_keys;
    for (const CampaignTask& task : tasks_)
      setup_keys.insert(task.setup.key());
    for (const std::string& key : setup_keys) {
      std::vector<std::pair<fs::file_time_type, fs::path>> manifests;
      std::error_code error;
      for (const auto& entry : fs::directory_iterator(out_dir_ / "lab" / key, error)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_regular_file() && name.starts_with("session") && name.ends_with(".toml"))
          manifests.emplace_back(entry.last_write_time(), entry.path());
      }
      std::sort(manifests.begin(), manifests.end());  // oldest first: newer ones overwrite
      for (const auto& [time, path] : manifests) {
        const auto bytes = core::read_file(path);
        if (!bytes)
          continue;
        std::istringstream in(*bytes);
        const auto parsed = parsers::parse_manifest(in, path.string());
        if (!parsed.ok())
          continue;
        for (const parsers::LabRun& listed : parsed->runs) {
          existing_notes_[lab_entry_key(listed.setup, listed.strategy,
                                        listed.run_index.value_or(-1))] = listed.notes;
        }
      }
    }
  }

  // The sim log already in OUT when it is this very run (same seed, strategy and instance).
  std::optional<core::Run> reusable_simlog(const fs::path& path, const CampaignTask& task,
                                           std::uint64_t seed,
                                           const core::Instance& instance) const {
    const auto bytes = core::read_file(path);
    if (!bytes)
      return std::nullopt;
    std::istringstream in(*bytes);
    auto parsed = parsers::parse_simlog(in, path.string());
    if (!parsed.ok() || parsed->seed != seed || parsed->strategy != task.strategy ||
        parsed->instance_hash != instance.content_hash)
      return std::nullopt;
    return std::move(*parsed);
  }

  // The task's sim run: reused from OUT when it is there, else simulated (and written with
  // --emit sim|both).
  void simulate_task(const CampaignTask& task, const core::Instance& instance, Slot& slot) {
    const std::uint64_t seed = run_seed(design_.seed, task.setup, task.run_index);
    const fs::path path = out_dir_ / "sim" / task.setup.key() / task.strategy /
                          (run_name(task.run_index) + ".simlog");
    if (emit_sim_) {
      if (auto existing = reusable_simlog(path, task, seed, instance)) {
        slot.sim_row = row_from_run(task, *existing, instance, false);
        slot.sim_row->skipped = true;
        if (options_.keep_runs)
          slot.kept = std::move(*existing);
        record_written(path);
        return;
      }
    }
    RunSpec spec{task.setup,     find_strategy(task.strategy), &instance, seed,
                 task.run_index, design_.duration_ms,          false};
    RunStatistics statistics;
    core::Run run = simulate_run(spec, options_.world.params, &statistics);
    describe_run(run, options_.world);
    slot.robot_steps += statistics.robot_steps;
    slot.simulated_s += static_cast<double>(design_.duration_ms) / 1000.0;
    slot.sim_row = row_from_run(task, run, instance, false);
    if (emit_sim_) {
      std::ostringstream text;
      parsers::write_simlog(text, run);
      core::write_file_atomically(path, text.str());
      record_written(path);
    }
    if (options_.keep_runs)
      slot.kept = std::move(run);
  }

  // Downloads are reused only when they parse and the existing manifest lists this run with
  // the same notes (so the same lab seed): a rerun with another --lab-seed redoes them.
  bool lab_downloads_present(const CampaignTask& task, const parsers::LabRun& lab_run,
                             const fs::path& session) const {
    const auto listed =
        existing_notes_.find(lab_entry_key(task.setup, task.strategy, task.run_index));
    if (listed == existing_notes_.end() || listed->second != lab_run.notes)
      return false;
    for (const auto& file : lab_run.robots) {
      const auto bytes = core::read_file(session / file.file);
      if (!bytes)
        return false;
      std::istringstream in(*bytes);
      if (!parsers::parse_rcx(in, file.file).ok())
        return false;
    }
    return true;
  }

  // The task's emulated lab run (--emit rcx|both): its RCX downloads, unless present already,
  // and its manifest entry.
  void emulate_lab_task(const CampaignTask& task, const core::Instance& instance, Slot& slot) {
    const fs::path session = out_dir_ / "lab" / task.setup.key();
    parsers::LabRun lab_run =
        lab_entry(task, instance, design_.duration_ms, options_.lab.params, lab_seed_);
    if (!lab_downloads_present(task, lab_run, session)) {
      EmulatedRun emulated =
          emulate_lab_run(task, instance, design_.duration_ms, options_.lab.params, lab_seed_);
      slot.robot_steps += emulated.robot_steps;
      slot.simulated_s += static_cast<double>(design_.duration_ms) / 1000.0;
      for (std::size_t r = 0; r < emulated.downloads.size(); ++r) {
        std::ostringstream text;
        parsers::write_rcx(text, emulated.downloads[r]);
        core::write_file_atomically(session / lab_run.robots[r].file, text.str());
      }
      slot.lab_row = row_from_run(task, emulated.world_run, instance, true);
    } else {
      slot.lab_row = CampaignRow{};
      slot.lab_row->task = task;
      slot.lab_row->emulated = true;
      slot.lab_row->skipped = true;
      slot.lab_row->status = lab_run.status;
    }
    for (const auto& file : lab_run.robots)
      record_written(session / file.file);
    slot.lab_run = std::move(lab_run);
  }

  void run_task(std::size_t i) {
    const CampaignTask& task = tasks_[i];
    const core::Instance& instance = instance_of(task);
    if (simulate_sim_)
      simulate_task(task, instance, slots_[i]);
    if (emit_lab_)
      emulate_lab_task(task, instance, slots_[i]);
  }

  // The tasks on options.threads workers, each taking the next task; the first failure stops
  // them all and is rethrown. Progress every 200 ms while they run.
  void run_tasks() {
    slots_.resize(tasks_.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto worker = [&] {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= tasks_.size())
          return;
        try {
          run_task(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure)
            failure = std::current_exception();
          next.store(tasks_.size());
        }
        done.fetch_add(1);
      }
    };
    const int thread_count = std::max(1, options_.threads);
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(thread_count));
    for (int t = 0; t < thread_count; ++t)
      pool.emplace_back(worker);
    if (options_.progress) {
      while (done.load() < tasks_.size() && !failure) {
        options_.progress(done.load(), tasks_.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    for (std::thread& thread : pool)
      thread.join();
    if (failure)
      std::rethrow_exception(failure);
    if (options_.progress)
      options_.progress(tasks_.size(), tasks_.size());
  }

  // Each setup's emulated session manifest, listing its lab runs in task order.
  void write_manifest(const std::string& setup_key, parsers::LabSession& session) {
    session.date = "2000-01-01";  // fixed: emulated sessions carry no real date
    session.operator_name = "preylab-sim lab profile";
    session.emulated = true;
    session.notes = "EMULATED stand-in data generated by " + simulator_description(options_.lab) +
                    ", campaign seed " + std::to_string(design_.seed) + " (instances), lab seed " +
                    std::to_string(lab_seed_) +
                    " (robot, sensor and lab noise); not real robot downloads";
    std::ostringstream text;
    parsers::write_manifest(text, session);
    const fs::path path = out_dir_ / "lab" / setup_key / manifest_name(options_);
    core::write_file_atomically(path, text.str());
    record_written(path);
  }

  // The slots in task order into the result, then the manifests.
  CampaignResult collect() {
    CampaignResult result;
    std::map<std::string, parsers::LabSession> sessions;
    for (Slot& slot : slots_) {
      if (slot.sim_row)
        result.rows.push_back(std::move(*slot.sim_row));
      if (slot.lab_row)
        result.rows.push_back(std::move(*slot.lab_row));
      if (slot.kept)
        result.runs.push_back(std::move(*slot.kept));
      if (slot.lab_run) {
        parsers::LabSession& session = sessions[slot.lab_run->setup.key()];
        session.runs.push_back(std::move(*slot.lab_run));
      }
      result.robot_steps += slot.robot_steps;
      result.simulated_s += slot.simulated_s;
    }
    for (auto& [setup_key, session] : sessions)
      write_manifest(setup_key, session);
    result.written_files.assign(written_.begin(), written_.end());
    return result;
  }

  const CampaignDesign& design_;
  const CampaignOptions& options_;
  const std::vector<CampaignTask> tasks_;
  const bool emit_sim_, emit_lab_, simulate_sim_;
  const fs::path out_dir_;
  const std::uint64_t lab_seed_;
  std::map<std::pair<std::string, int>, core::Instance> instances_;
  std::map<std::string, std::string> existing_notes_;  // lab entry key -> its manifest notes
  std::vector<Slot> slots_;
  std::set<std::string> written_;
  std::mutex written_mutex_;
};

}  // namespace

CampaignResult run_campaign(const CampaignDesign& design, const CampaignOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CampaignResult result = CampaignRunner(design, options).run();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace preylab::sim
