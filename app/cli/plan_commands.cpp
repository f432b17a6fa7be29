// `preylab plan`: the next lab session of a study (docs/plan.md). The plan itself is computed by
// analysis/session_plan (no Qt); here: the study is read, and the manifest skeleton and the
// instance files are written, each file atomically.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/results.hpp"
#include "analysis/session_plan.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "core/files.hpp"
#include "core/study_store.hpp"
#include "core/table.hpp"
#include "core/version.hpp"
#include "parsers/formats.hpp"

namespace preylab::app {

namespace {

namespace fs = std::filesystem;
namespace v = analysis;
using nlohmann::ordered_json;

constexpr const char* kPlaceholder = "FILL-IN";

struct PlanCommandOptions {
  std::string study;
  std::string out;
  int runs_per_cell = 5;
  std::vector<std::string> setups;
  int replicates = 200;
  std::uint64_t seed = 1;
  int sim_runs_per_instance = 0;  // 0: the recommended K
  bool write_sim_design = false;
  bool force = false;
  int threads = 0;
  bool json = false;
  bool quiet = false;
};

// --out: a folder that does not exist, an empty one, or (with --force) one with files.
void check_plan_folder(const std::string& out, bool force) {
  require_folder_out(out, "session.toml and instances/");
  std::error_code ec;
  const auto status = fs::status(out, ec);
  if (!fs::exists(status))
    return;
  if (!fs::is_directory(status))
    throw CommandFailure(kExitUsage, "--out " + out + " is a file; the plan is a folder");
  if (!force && !fs::is_empty(out, ec)) {
    throw CommandFailure(kExitUsage, "--out " + out +
                                         " is not empty; nothing written (pass --force to "
                                         "write the plan into it: session.toml and "
                                         "instances/*.instance of the same names are replaced, "
                                         "nothing is removed)");
  }
}

std::string percent(const std::optional<double>& chance) {
  return chance ? std::to_string(static_cast<int>(std::lround(100.0 * *chance))) + " %" : "n/a";
}

ordered_json optional_json(const std::optional<double>& value) {
  return value ? ordered_json(*value) : ordered_json();
}
ordered_json optional_json(const std::optional<int>& value) {
  return value ? ordered_json(*value) : ordered_json();
}

std::string today_utc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &utc);
  return text;
}

// An instance id as a file name: no folder separators, never "." or "..".
std::string instance_file_name(const std::string& id) {
  std::string name = id;
  std::replace(name.begin(), name.end(), '/', '_');
  std::replace(name.begin(), name.end(), '\\', '_');
  if (name.empty() || name.front() == '.')
    name = "_" + name;
  return name + ".instance";
}

// What the manifest needs of each planned cell, from the study's sim runs.
struct CellFacts {
  core::ParameterKind parameter_kind = core::ParameterKind::rest_time_s;
  core::Millis duration_ms = 0;
  std::set<int> run_indices;
};

// Why `simulate --design` cannot give the planned instances more sim runs, in plain words.
std::string sim_design_reason(const std::string& instances_dir) {
  return "a `preylab simulate --design` file cannot name instances: a campaign derives replicate "
         "k's instance and run seed from its one campaign seed (docs/simulator.md), so rerunning "
         "the campaign of these instances reproduces the sim runs the study has (a no-op on "
         "import) and another seed makes other instances under the same ids; no simulate option "
         "runs on given instance files. The planned instances are in " +
         instances_dir +
         " for a simulator that runs on given instances (its logs import as usual, one run per "
         "seed)";
}

// A plan computed from the study, with what its files and its output need.
struct PlanContext {
  std::vector<core::Instance> instances;
  std::map<std::tuple<std::string, std::string, std::string>, CellFacts> facts;
  v::SessionPlan plan;
  double seconds = 0.0;
  std::string content_hash;
  fs::path out;
  std::string manifest_path;
  std::string instances_dir;
  std::vector<std::string> planned_instances;  // ids, first use first
  int have_sim_runs = 0;                       // fewest sim runs of a planned cell
  int sim_k = 1;
  int more_sim_runs = 0;
  std::string sim_note, sim_note_short;  // JSON: the whole reason; text: its gist
};

// The study read, the plan computed, and what the files and the output say of its sim runs.
PlanContext make_plan(const PlanCommandOptions& o) {
  check_plan_folder(o.out, o.force);
  const auto started = std::chrono::steady_clock::now();
  auto store = open_existing(o.study);
  const std::vector<core::Run> runs = store->load_runs();
  PlanContext c;
  c.instances = store->load_instances();
  const std::vector<core::Instance>& instances = c.instances;
  const v::StudyData data = v::gather(runs, instances);
  for (const auto& note : data.notes)
    notes_stream(o.quiet) << "preylab: " << note << '\n';
  if (data.runs.empty())
    throw CommandFailure(kExitInputRejected, "the study " + o.study + " holds no valid run");
  auto ledger = store->load_validation_ledger();
  if (!ledger.ok())
    reject(ledger.errors(), "cannot read the validation ledger of " + o.study);

  std::set<v::LabInstance> lab_instances;
  auto& facts = c.facts;
  for (const core::Run& run : runs) {
    if (run.source == core::RunSource::real) {
      lab_instances.emplace(run.setup.key(), run.instance_id);
      continue;
    }
    if (run.status != core::RunStatus::valid)
      continue;
    CellFacts& cell = facts[{run.setup.key(), run.strategy, run.instance_id}];
    cell.parameter_kind = run.parameter_kind;
    cell.duration_ms = std::max(cell.duration_ms, run.duration_ms);
    if (run.run_index)
      cell.run_indices.insert(*run.run_index);
  }

  v::PlanOptions options;
  options.runs_per_cell = o.runs_per_cell;
  options.replicates = o.replicates;
  options.seed = o.seed;
  options.threads = o.threads;
  if (o.sim_runs_per_instance > 0)
    options.sim_runs_candidates.push_back(o.sim_runs_per_instance);
  if (!o.setups.empty()) {
    std::vector<core::Setup> simulated;
    for (const core::Setup& setup : data.setups) {
      const bool has_sim =
          std::any_of(data.runs.begin(), data.runs.end(), [&](const v::RunRecord& r) {
            return r.source == core::RunSource::sim && r.setup == setup;
          });
      if (has_sim)
        simulated.push_back(setup);
    }
    options.setups = parse_setups(o.setups, simulated);
  }
  v::SessionPlan& plan = c.plan;
  try {
    plan = v::plan_session(data, ledger.value(), lab_instances, options);
  } catch (const std::invalid_argument& e) {
    throw CommandFailure(kExitInputRejected, e.what());
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  c.content_hash = store->content_hash();

  c.out = fs::path(o.out);
  c.manifest_path = (c.out / "session.toml").lexically_normal().string();
  c.instances_dir = (c.out / "instances").lexically_normal().string() + "/";
  const std::string& instances_dir = c.instances_dir;
  std::vector<std::string>& planned_instances = c.planned_instances;
  for (const v::PlannedRun& run : plan.runs) {
    if (std::find(planned_instances.begin(), planned_instances.end(), run.instance_id) ==
        planned_instances.end())
      planned_instances.push_back(run.instance_id);
  }
  int& have_sim_runs = c.have_sim_runs;
  for (const v::SetupPlan& sp : plan.setups) {
    if (sp.sim_runs_per_cell > 0)
      have_sim_runs =
          have_sim_runs == 0 ? sp.sim_runs_per_cell : std::min(have_sim_runs, sp.sim_runs_per_cell);
  }
  c.sim_k =
      o.sim_runs_per_instance > 0 ? o.sim_runs_per_instance : plan.recommended_sim_runs.value_or(1);
  // The sim runs the K asks for beyond those the planned cells have, and whether a design file
  // could simulate them (it cannot: see sim_design_reason).
  const int sim_k = c.sim_k;
  c.more_sim_runs = std::max(0, sim_k - have_sim_runs);
  const int more_sim_runs = c.more_sim_runs;
  std::string& sim_note = c.sim_note;
  std::string& sim_note_short = c.sim_note_short;
  if (!plan.runs.empty()) {
    if (more_sim_runs == 0) {
      sim_note = "the planned cells have " +
                 count_of(static_cast<std::size_t>(have_sim_runs), "sim run") +
                 " each, as many as " + std::to_string(sim_k) + " asks: no simulation needed";
      sim_note_short = sim_note;
    } else {
      const std::string more = std::to_string(sim_k) + " sim runs per cell means " +
                               std::to_string(more_sim_runs) +
                               " more of every strategy on each planned instance (they have " +
                               std::to_string(have_sim_runs) + ")";
      sim_note = more + "; " + sim_design_reason(instances_dir);
      sim_note_short = more +
                       "; `preylab simulate` cannot add runs on existing instances "
                       "(docs/plan.md, \"Sim runs\"): " +
                       instances_dir + " holds them for a simulator that runs on given instances";
    }
  }

  return c;
}

// DIR/session.toml (the manifest skeleton, checked to parse back) and DIR/instances/, each
// atomically; and the warning for --write-sim-design.
void write_plan_files(const PlanCommandOptions& o, const PlanContext& c) {
  const auto& [instances, facts, plan, seconds, content_hash, out, manifest_path, instances_dir,
               planned_instances, have_sim_runs, sim_k, more_sim_runs, sim_note, sim_note_short] =
      c;
  if (!plan.runs.empty()) {
    parsers::LabSession session;
    session.date = today_utc();
    session.operator_name = kPlaceholder;
    session.emulated = false;
    session.notes = "planned by preylab plan (seed " + std::to_string(o.seed) + ", " +
                    std::to_string(o.runs_per_cell) + " runs per cell) from the study " + o.study +
                    " (content hash " + content_hash + ")";
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      const v::PlannedRun& run = plan.runs[i];
      const std::string key = run.setup.key();
      const auto found = facts.find({key, run.strategy, run.instance_id});
      parsers::LabRun entry;
      entry.setup = run.setup;
      entry.strategy = run.strategy;
      entry.instance_file = "instances/" + instance_file_name(run.instance_id);
      if (found != facts.end()) {
        entry.parameter_kind = found->second.parameter_kind;
        entry.duration_ms = found->second.duration_ms;
        if (found->second.run_indices.size() == 1)
          entry.run_index = *found->second.run_indices.begin();
      }
      entry.notes = "planned run " + std::to_string(i + 1) + " of " +
                    std::to_string(plan.runs.size()) + ": block " + std::to_string(run.block) +
                    " of " + key;
      for (int robot = 1; robot <= run.setup.colony_size; ++robot) {
        entry.robots.push_back({robot,
                                std::string(kPlaceholder) + "/" + key + "/" + run.instance_id +
                                    "/" + run.strategy + "/robot-" + std::to_string(robot) + ".rcx",
                                0});
      }
      session.runs.push_back(std::move(entry));
    }
    std::ostringstream written;
    parsers::write_manifest(written, session);
    std::ostringstream text;
    text << "# Lab-session manifest skeleton written by `preylab plan` (docs/plan.md): the runs\n"
            "# of the next session, in the order to run them. Before `preylab import --manifest`:\n"
            "# replace every "
         << kPlaceholder
         << " below (the RCX download of each robot, the "
            "date, the\n"
            "# operator), set each robot id to the one on its brick (the ROBOT line of its\n"
            "# download), and mark a run that failed with status = \"discarded\" and a\n"
            "# discard_reason. The import refuses this file until every RCX file exists.\n";
    std::istringstream lines(written.str());
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind("date = ", 0) == 0)
        text << "# " << kPlaceholder << ": the day of the session (set to the day of the plan)\n";
      if (line.rfind("operator = ", 0) == 0)
        text << "# " << kPlaceholder << ": who ran the session\n";
      if (line.rfind("emulated = ", 0) == 0)
        text << "# real robots: keep false\n";
      if (line.rfind("file = ", 0) == 0)
        text << "# " << kPlaceholder
             << ": this robot's RCX download (no such file yet): put it at this path or change "
                "the path\n";
      text << line << '\n';
    }
    // The skeleton must be exactly what `import --manifest` reads: parse it back.
    std::istringstream check(text.str());
    const auto parsed = parsers::parse_manifest(check, manifest_path);
    if (!parsed.ok() || parsed.value().runs.size() != plan.runs.size()) {
      for (const auto& d : parsed.errors())
        std::cerr << d.to_string() << '\n';
      throw CommandFailure(kExitInternal, "the manifest skeleton does not parse back");
    }
    try {
      for (const std::string& id : planned_instances) {
        const auto instance =
            std::find_if(instances.begin(), instances.end(),
                         [&](const core::Instance& candidate) { return candidate.id == id; });
        if (instance == instances.end())
          throw CommandFailure(kExitInputRejected, "the study has no instance " + id);
        std::ostringstream bytes;
        parsers::write_instance(bytes, *instance);
        core::write_file_atomically(out / "instances" / instance_file_name(id), bytes.str());
      }
      core::write_file_atomically(out / "session.toml", text.str());
    } catch (const CommandFailure&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw CommandFailure(kExitInternal, e.what());
    }
  }
  if (o.write_sim_design && !plan.runs.empty()) {
    std::cerr << "preylab: warning: --write-sim-design: no sim-design.toml written: "
              << (more_sim_runs == 0 ? "the planned cells have the sim runs already"
                                     : "a simulate --design file cannot name instances")
              << " (see the plan's sim runs line)\n";
  }
}

// `plan --json`.
void print_plan_json(const PlanCommandOptions& o, const PlanContext& c) {
  const auto& [instances, facts, plan, seconds, content_hash, out, manifest_path, instances_dir,
               planned_instances, have_sim_runs, sim_k, more_sim_runs, sim_note, sim_note_short] =
      c;
  const auto scope_json = [](const v::ScopeChance& s) {
    return ordered_json{{"scope", s.scope},
                        {"verdict", v::to_string(s.verdict)},
                        {"headline", s.headline},
                        {"chance_after_session", optional_json(s.chance_after_session)},
                        {"runs_needed", optional_json(s.runs_needed)}};
  };
  ordered_json setups = ordered_json::array();
  for (std::size_t i = 0; i < plan.setups.size(); ++i) {
    const v::SetupPlan& sp = plan.setups[i];
    setups.push_back(
        {{"order", i + 1},
         {"setup", sp.setup.key()},
         {"colony_size", sp.setup.colony_size},
         {"prey_probability_per_s", sp.setup.prey_probability},
         {"status", v::to_string(sp.status)},
         {"verdict", sp.verdict ? ordered_json(v::to_string(*sp.verdict)) : ordered_json()},
         {"chance_after_session", optional_json(sp.chance_after_session)},
         {"runs_needed", optional_json(sp.runs_needed)},
         {"strategies", sp.strategies},
         {"instances", sp.instances},
         {"instances_available", sp.instances_available},
         {"sim_runs_per_cell", sp.sim_runs_per_cell},
         {"reason", sp.reason}});
  }
  ordered_json run_rows = ordered_json::array();
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const v::PlannedRun& r = plan.runs[i];
    run_rows.push_back({{"order", i + 1},
                        {"setup", r.setup.key()},
                        {"colony_size", r.setup.colony_size},
                        {"prey_probability_per_s", r.setup.prey_probability},
                        {"strategy", r.strategy},
                        {"instance_id", r.instance_id},
                        {"block", r.block}});
  }
  ordered_json scopes = ordered_json::array();
  for (const v::ScopeChance& s : plan.scopes)
    scopes.push_back(scope_json(s));
  ordered_json options_json = ordered_json::array();
  for (const v::SimRunsOption& k : plan.sim_runs) {
    ordered_json per_scope = ordered_json::array();
    for (const v::ScopeChance& s : k.scopes)
      per_scope.push_back({{"scope", s.scope},
                           {"chance_after_session", optional_json(s.chance_after_session)},
                           {"runs_needed", optional_json(s.runs_needed)}});
    options_json.push_back(
        {{"sim_runs_per_cell", k.sim_runs_per_cell},
         {"runs_needed", optional_json(k.runs_needed)},
         {"deciding_scope",
          k.deciding_scope.empty() ? ordered_json() : ordered_json(k.deciding_scope)},
         {"beyond_reach", k.beyond_reach},
         {"chance_after_session", optional_json(k.chance_after_session)},
         {"scopes", per_scope}});
  }
  ordered_json files = ordered_json::object();
  if (!plan.runs.empty()) {
    ordered_json instance_files = ordered_json::array();
    for (const std::string& id : planned_instances)
      instance_files.push_back(
          (out / "instances" / instance_file_name(id)).lexically_normal().string());
    files = {
        {"manifest", manifest_path}, {"instances", instance_files}, {"sim_design", ordered_json()}};
  }
  const ordered_json document{{"schema_version", v::kResultsSchemaVersion},
                              {"command", "plan"},
                              {"provenance",
                               {{"tool", core::tool_version()},
                                {"study", o.study},
                                {"study_content_hash", content_hash},
                                {"seed", o.seed},
                                {"replicates", plan.forecast_replicates}}},
                              {"out", o.out},
                              {"runs_per_cell", plan.runs_per_cell},
                              {"lab_runs_per_cell_now", plan.lab_runs_per_cell_now},
                              {"session_runs", plan.runs.size()},
                              {"setups", setups},
                              {"runs", run_rows},
                              {"forecast",
                               {{"replicates", plan.forecast_replicates},
                                {"session_runs_per_cell", plan.runs_per_cell},
                                {"sim_runs_per_cell", plan.forecast_sim_runs_per_cell},
                                {"max_runs_per_cell", plan.forecast_max_runs},
                                {"covers_session", plan.forecast_covers_session},
                                {"scopes", scopes}}},
                              {"sim_runs",
                               {{"options", options_json},
                                {"recommended", optional_json(plan.recommended_sim_runs)},
                                {"out_of_reach", plan.out_of_reach},
                                {"recommendation", plan.recommendation},
                                {"planned_cells_have", have_sim_runs},
                                {"planned_for", sim_k},
                                {"more_needed_per_cell", more_sim_runs},
                                {"sim_design_written", false},
                                {"note", sim_note}}},
                              {"files", files},
                              {"notes", plan.notes}};
  std::cout << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

// The plan in words.
void print_plan_text(const PlanCommandOptions& o, const PlanContext& c, std::size_t strategies) {
  const auto& [instances, facts, plan, seconds, content_hash, out, manifest_path, instances_dir,
               planned_instances, have_sim_runs, sim_k, more_sim_runs, sim_note, sim_note_short] =
      c;
  std::cout << "plan: the next lab session, " << count_of(plan.runs.size(), "run") << " ("
            << count_of(plan.setups.size(), "setup") << " x "
            << count_of(strategies, "strategy", "strategies") << " x up to "
            << count_of(static_cast<std::size_t>(plan.runs_per_cell), "instance") << "), seed "
            << o.seed << '\n';
  std::cout << "verdicts now, and the chance each is conclusive after this session ("
            << plan.forecast_replicates << " pseudo sessions from sim's runs):\n";
  for (const v::ScopeChance& s : plan.scopes) {
    std::cout << "  " << s.scope << ": " << s.headline;
    if (s.chance_after_session)
      std::cout << "; " << percent(s.chance_after_session) << " after this session";
    std::cout << '\n';
  }
  std::cout << "setups, furthest from conclusive first:\n";
  for (std::size_t i = 0; i < plan.setups.size(); ++i) {
    const v::SetupPlan& sp = plan.setups[i];
    std::cout << "  " << i + 1 << ". " << sp.setup.key() << ": " << sp.instances.size() << " of "
              << sp.instances_available << " instances available; " << sp.reason << '\n';
  }
  std::cout << "runs (setup strategy instance), in this order:\n";
  for (const v::PlannedRun& r : plan.runs)
    std::cout << "  " << r.setup.key() << ' ' << r.strategy << ' ' << r.instance_id << '\n';
  if (!plan.sim_runs.empty() && !plan.scopes.empty() && plan.scopes.size() > 1) {
    std::cout << "sim runs per cell (sim runs are cheap, robot runs are not): the lab runs per "
                 "cell needed (the scope that needs most), the overall chance after this "
                 "session:\n";
    for (const v::SimRunsOption& k : plan.sim_runs) {
      std::cout << "  " << k.sim_runs_per_cell << ": "
                << (k.runs_needed
                        ? "need ≈ " + std::to_string(*k.runs_needed) + " (" + k.deciding_scope + ")"
                    : k.beyond_reach ? "need more than " + std::to_string(plan.forecast_max_runs)
                                     : std::string("conclusive"))
                << ", " << percent(k.chance_after_session) << '\n';
    }
    std::cout << "recommended: " << plan.recommendation << '\n';
  }
  if (!sim_note_short.empty())
    std::cout << "sim runs: " << sim_note_short << '\n';
  for (const std::string& note : plan.notes)
    std::cout << "note: " << note << '\n';
  if (!plan.runs.empty()) {
    std::cout << "manifest: " << manifest_path << " (" << count_of(plan.runs.size(), "run")
              << "; replace every " << kPlaceholder << ": the RCX files, the date, the operator), "
              << count_of(planned_instances.size(), "instance file") << " in " << instances_dir
              << '\n';
  }
}

void run_plan(const PlanCommandOptions& o) {
  const PlanContext c = make_plan(o);
  write_plan_files(o, c);
  const v::SessionPlan& plan = c.plan;
  const double seconds = c.seconds;
  // ---- the output ----------------------------------------------------------------------------
  std::size_t strategies = 0;
  for (const v::SetupPlan& sp : plan.setups)
    strategies = std::max(strategies, sp.strategies.size());
  if (o.json)
    print_plan_json(o, c);
  else
    print_plan_text(o, c, strategies);
  notes_stream(o.quiet) << "plan: "
                        << count_of(static_cast<std::size_t>(plan.forecasts), "forecast") << " of "
                        << plan.forecast_replicates << " pseudo sessions in "
                        << core::rounded_text(seconds, 3) << " s\n";
  if (plan.runs.empty()) {
    throw CommandFailure(kExitInputRejected,
                         "nothing to plan: no instance of the setups planned has sim runs of "
                         "every strategy and no lab run (simulate new instances first, e.g. "
                         "`preylab simulate --first-run K` with the campaign's seed); nothing "
                         "written");
  }
}

}  // namespace

void add_plan_commands(CLI::App& app) {
  auto o = std::make_shared<PlanCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan the next lab session: every strategy on N instances per setup that have sim runs and "
      "no lab run yet (the blocking design), setups furthest from a conclusive verdict first, "
      "with the chance that each verdict and the overall verdict are conclusive after it and the "
      "lab runs per cell validate would say it needs - the same forecast from sim's own runs "
      "(docs/plan.md). Compares 1, 2, 4 and 8 sim runs per cell (sim runs are cheap, robot runs "
      "are not) and recommends the fewest within one session of the best. Writes DIR/session.toml, "
      "a manifest skeleton for `preylab import --manifest` with the RCX files left to fill in "
      "(FILL-IN), and the instances it names in DIR/instances/. Exit 2 when nothing can be "
      "planned (nothing written).");
  add_study_option(*cmd, o->study);
  cmd->add_option("--out", o->out,
                  "Output folder: new or empty (--force: write into it, replacing session.toml "
                  "and instance files of the same names, removing nothing)")
      ->required();
  cmd->add_option("--runs-per-cell", o->runs_per_cell,
                  "N: lab runs per strategy x setup cell in the session (default 5)")
      ->check(CLI::Range(1, 1000));
  add_setup_option(*cmd, o->setups,
                   "Setups of the session (default: every setup with lab runs; a study without "
                   "any: every setup with sim runs)");
  cmd->add_option("--replicates", o->replicates,
                  "Pseudo sessions per forecast (default 200, as validate)")
      ->check(CLI::Range(10, 100000));
  cmd->add_option("--seed", o->seed,
                  "Seed of the instance order and of the forecast (default 1, as validate)");
  cmd->add_option("--sim-runs-per-instance", o->sim_runs_per_instance,
                  "K: sim runs per cell to plan for, compared with 1, 2, 4 and 8 (default: the "
                  "recommended one)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--write-sim-design", o->write_sim_design,
                "Also write DIR/sim-design.toml for the K sim runs per planned instance - when a "
                "`simulate --design` file can express them; it cannot name instances, so the "
                "plan says so instead and the instance files are the input (docs/plan.md)");
  cmd->add_flag("--force", o->force, "Write into a --out folder that holds files already");
  cmd->add_option("--threads", o->threads,
                  "Worker threads for the forecasts (default: all cores); results do not depend "
                  "on it")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--json", o->json,
                "Print the plan as JSON to stdout (schema_version, setups[], runs[], forecast, "
                "sim_runs, files) instead of the text");
  add_quiet_flag(*cmd, o->quiet);
  cmd->callback([o] { run_plan(*o); });
}

}  // namespace preylab::app
