// `preylab ls | show | export | export-raw`: the study file from the command line.
// Data go to stdout (or --out), diagnostics and logs to stderr.
#include <fcntl.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "core/metrics.hpp"
#include "core/run_checks.hpp"
#include "core/study_store.hpp"
#include "core/table.hpp"
#include "core/version.hpp"
#include "parsers/load_inputs.hpp"
#include "usecases/export.hpp"
#include "usecases/run_selection.hpp"

namespace preylab::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

using core::kJsonSchemaVersion;
using core::tool_version;

}  // namespace

std::unique_ptr<core::StudyStore> open_existing(const std::string& path) {
  auto opened = core::StudyStore::open(path, core::StudyStore::OpenMode::existing_only);
  if (!opened.ok())
    reject(opened.errors(), "cannot use the study " + path);
  return std::move(opened.value());
}

namespace {

// ---- tables ---------------------------------------------------------------------------------

using core::Cell;
using core::number_text;
using core::Table;

ordered_json number_json(double value) {
  return core::cell_json(Cell::of(value));
}

ordered_json provenance_json(const std::string& study, const core::StudyStore& store) {
  return ordered_json{{"tool", tool_version()},
                      {"study", study},
                      {"study_content_hash", store.content_hash()},
                      {"study_schema_version", store.schema_version()}};
}

void write_json(std::ostream& out, const Table& table, const std::string& name,
                ordered_json provenance) {
  ordered_json document{{"schema_version", kJsonSchemaVersion},
                        {"table", name},
                        {"provenance", std::move(provenance)},
                        {"rows", core::rows_json(table)}};
  out << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

// ---- ls -------------------------------------------------------------------------------------

struct LsOptions {
  std::string study;
  bool json = false;
  bool runs = false;
  bool quiet = false;  // one vocabulary: this command prints no notes to silence
};

void run_ls(const LsOptions& o) {
  auto store = open_existing(o.study);
  const auto runs = store->list_runs();
  struct Group {
    core::Setup setup;
    std::string strategy, source;
    int valid = 0, discarded = 0, with_warnings = 0, with_notes = 0, emulated = 0;
  };
  std::map<std::tuple<core::Setup, std::string, std::string>, Group> groups;
  int valid = 0, discarded = 0, with_warnings = 0, with_notes = 0, emulated = 0;
  for (const auto& run : runs) {
    const std::string source = core::to_string(run.source);
    Group& g = groups[{run.setup, run.strategy, source}];
    g.setup = run.setup;
    g.strategy = run.strategy;
    g.source = source;
    const bool is_valid = run.status == core::RunStatus::valid;
    g.valid += is_valid;
    g.discarded += !is_valid;
    g.with_warnings += run.warning_count > 0;
    g.with_notes += run.note_count > 0;
    g.emulated += run.emulated;
    valid += is_valid;
    discarded += !is_valid;
    with_warnings += run.warning_count > 0;
    with_notes += run.note_count > 0;
    emulated += run.emulated;
  }
  const auto instances = store->load_instances().size();
  if (o.json) {
    ordered_json list = ordered_json::array();
    for (const auto& [key, g] : groups) {
      list.push_back({{"setup", g.setup.key()},
                      {"colony_size", g.setup.colony_size},
                      {"prey_probability_per_s", g.setup.prey_probability},
                      {"strategy", g.strategy},
                      {"source", g.source},
                      {"valid_runs", g.valid},
                      {"discarded_runs", g.discarded},
                      {"runs_with_warnings", g.with_warnings},
                      {"runs_with_notes", g.with_notes},
                      {"emulated_runs", g.emulated}});
    }
    ordered_json out{{"schema_version", kJsonSchemaVersion},
                     {"groups", list},
                     {"totals",
                      {{"runs", runs.size()},
                       {"valid_runs", valid},
                       {"discarded_runs", discarded},
                       {"runs_with_warnings", with_warnings},
                       {"runs_with_notes", with_notes},
                       {"emulated_runs", emulated},
                       {"instances", instances}}},
                     {"provenance", provenance_json(o.study, *store)}};
    if (o.runs) {
      ordered_json keys = ordered_json::array();
      for (const auto& run : runs) {
        keys.push_back({{"run_id", run.id},
                        {"status", core::to_string(run.status)},
                        {"emulated", run.emulated},
                        {"discard_reason", run.discard_reason},
                        {"warnings", run.warning_count},
                        {"notes", run.note_count}});
      }
      out["runs"] = keys;
    }
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    return;
  }
  std::printf("%-10s %-12s %-8s %6s %10s %14s %11s %9s\n", "setup", "strategy", "source", "valid",
              "discarded", "with_warnings", "with_notes", "emulated");
  for (const auto& [key, g] : groups) {
    // Lab runs that are all emulated are never shown as "real" (the JSON keeps source + emulated).
    const bool all_emulated = g.emulated > 0 && g.emulated == g.valid + g.discarded;
    std::printf("%-10s %-12s %-8s %6d %10d %14d %11d %9d\n", g.setup.key().c_str(),
                g.strategy.c_str(), all_emulated ? "emulated" : g.source.c_str(), g.valid,
                g.discarded, g.with_warnings, g.with_notes, g.emulated);
  }
  std::printf(
      "total: %s: %d valid, %d discarded, %d with warnings, %d with notes, %d "
      "emulated; %s\n",
      count_of(runs.size(), "run").c_str(), valid, discarded, with_warnings, with_notes, emulated,
      count_of(instances, "instance").c_str());
  if (with_notes > 0) {
    std::printf(
        "notes = labelled facts of a run (e.g. RCX records lost in the download); `show` "
        "lists them\n");
  }
  if (emulated > 0) {
    std::printf(
        "emulated = real-format data generated by the simulator's lab profile, not "
        "measured on robots\n");
  }
  if (o.runs) {
    for (const auto& run : runs) {
      std::string line = run.id;
      if (run.status == core::RunStatus::discarded)
        line += "  [discarded: " + run.discard_reason + "]";
      if (run.emulated)
        line += "  [emulated]";
      if (run.warning_count > 0)
        line += "  [" + count_of(static_cast<std::size_t>(run.warning_count), "warning") + "]";
      if (run.note_count > 0)
        line += "  [" + count_of(static_cast<std::size_t>(run.note_count), "note") + "]";
      std::cout << line << '\n';
    }
  }
  std::cout << "study content hash: " << store->content_hash() << '\n';
}

// ---- show -----------------------------------------------------------------------------------

struct ShowOptions {
  std::string study;
  std::string run;
  bool json = false;
  bool events = false;
  bool quiet = false;  // one vocabulary: this command prints no notes to silence
};

}  // namespace

core::Run find_run(const core::StudyStore& store, const std::string& wanted) {
  if (auto run = store.load_run(wanted))
    return *run;
  std::vector<std::string> candidates;
  for (const auto& summary : store.list_runs()) {
    if (summary.id.find(wanted) != std::string::npos)
      candidates.push_back(summary.id);
  }
  if (candidates.size() == 1)
    return *store.load_run(candidates.front());
  std::string message =
      candidates.empty() ? "no run " + wanted + " in the study (list keys with `preylab ls --runs`)"
                         : "\"" + wanted + "\" matches " + std::to_string(candidates.size()) +
                               " runs; give the full key, e.g. " + candidates.front();
  throw CommandFailure(kExitInputRejected, message);
}

namespace {

// What `show` prints of a run, read once.
struct ShownRun {
  core::Run run;
  std::optional<core::Instance> instance;
  core::RunMetrics m;
  std::vector<core::RobotFinalParameter> finals;
  std::size_t versions = 0;
};

void show_json(const ShownRun& shown, bool all_events) {
  const core::Run& run = shown.run;
  const core::RunMetrics& m = shown.m;
  ordered_json robots = ordered_json::array();
  for (const auto& f : shown.finals) {
    robots.push_back(
        {{"robot", f.robot},
         {"trials", f.trials},
         {"successes", f.successes},
         {"failures", f.failures},
         {"leave_probability_per_s", core::cell_json(usecases::final_parameter_of_kind(
                                         run, f, core::ParameterKind::leave_probability_per_s))},
         {"rest_time_s", core::cell_json(usecases::final_parameter_of_kind(
                             run, f, core::ParameterKind::rest_time_s))},
         {"rest_equivalent_s", core::cell_json(Cell::of_optional(f.rest_equivalent_s))}});
  }
  ordered_json files = ordered_json::array();
  for (const auto& f : run.provenance.files) {
    files.push_back({{"path", f.path},
                     {"sha256", f.sha256},
                     {"size_bytes", f.size_bytes},
                     {"format", f.format}});
  }
  ordered_json warnings = ordered_json::array();
  ordered_json facts = ordered_json::array();
  for (const auto& w : run.warnings)
    (w.severity == core::Severity::note ? facts : warnings).push_back(w.to_string());
  ordered_json events = ordered_json::array();
  for (std::size_t i = 0; i < run.events.size() && (all_events || i < 20); ++i) {
    const auto& e = run.events[i];
    events.push_back({{"t_ms", e.t_ms},
                      {"robot", e.robot},
                      {"kind", core::to_string(e.kind)},
                      {"value", number_json(e.value)}});
  }
  ordered_json parameters = ordered_json::object();
  for (const auto& [k, v] : run.parameters)
    parameters[k] = v;
  ordered_json out{
      {"schema_version", kJsonSchemaVersion},
      {"run_id", run.id},
      {"source", core::to_string(run.source)},
      {"emulated", run.emulated},
      {"setup", run.setup.key()},
      {"strategy", run.strategy},
      {"parameter_kind", core::to_string(run.parameter_kind)},
      {"instance_id", run.instance_id},
      {"instance_hash", run.instance_hash},
      {"seed", run.seed ? ordered_json(*run.seed) : ordered_json(nullptr)},
      {"run_index", run.run_index ? ordered_json(*run.run_index) : ordered_json(nullptr)},
      {"duration_s", static_cast<double>(run.duration_ms) / 1000.0},
      {"status", core::to_string(run.status)},
      {"discard_reason", run.discard_reason},
      {"session_date", run.session_date},
      {"operator", run.operator_name},
      {"notes", run.notes},
      {"simulator_parameters", parameters},
      {"metrics",
       {{"retrieved_prey", m.retrieved_prey},
        {"appeared_prey", m.appeared_prey},
        {"colony_duty_time_s", m.colony_duty_time_s},
        {"efficiency_prey_per_duty_h", number_json(m.efficiency_prey_per_duty_h)},
        {"capture_ratio", number_json(m.capture_ratio)}}},
      {"robots", robots},
      {"provenance",
       {{"files", files},
        {"importer_version", run.provenance.importer_version},
        {"versions_stored", shown.versions}}},
      {"warnings", warnings},
      {"facts", facts},
      {"event_count", run.events.size()},
      {"events", events}};
  std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

// The run's metadata: source, setup, strategy, instance, seed, status, session.
void show_run_text(const core::Run& run) {
  std::cout << "run " << run.id << '\n';
  // An emulated lab run is never shown as "real" (tables keep source + emulated, as ls does).
  std::cout << "  source        "
            << (run.emulated ? std::string("emulated (lab format, generated by the simulator's "
                                           "lab profile)")
                             : core::to_string(run.source))
            << '\n';
  std::cout << "  setup         " << run.setup.key() << " (" << run.setup.colony_size
            << " robots, prey probability " << number_text(run.setup.prey_probability)
            << " per s)\n";
  std::cout << "  strategy      " << run.strategy
            << " (parameter: " << core::to_string(run.parameter_kind) << ")\n";
  std::cout << "  instance      " << run.instance_id << " sha256 " << run.instance_hash << '\n';
  if (run.seed)
    std::cout << "  seed          " << *run.seed << '\n';
  if (run.run_index)
    std::cout << "  run index     " << *run.run_index << '\n';
  std::cout << "  duration      " << number_text(static_cast<double>(run.duration_ms) / 1000.0)
            << " s\n";
  std::cout << "  status        " << core::to_string(run.status)
            << (run.discard_reason.empty() ? "" : " (" + run.discard_reason + ")") << '\n';
  if (!run.session_date.empty())
    std::cout << "  session date  " << run.session_date << '\n';
  if (!run.operator_name.empty())
    std::cout << "  operator      " << run.operator_name << '\n';
  if (!run.notes.empty())
    std::cout << "  notes         " << run.notes << '\n';
  for (const auto& [k, v] : run.parameters)
    std::cout << "  param " << k << " = " << v << '\n';
}

// Provenance, metrics, robots, warnings and notes, events.
void show_results_text(const ShownRun& shown, bool all_events) {
  const core::Run& run = shown.run;
  const core::RunMetrics& m = shown.m;
  std::cout << "provenance (" << count_of(shown.versions, "version") << " stored, importer "
            << run.provenance.importer_version << ")\n";
  for (const auto& f : run.provenance.files) {
    std::cout << "  " << f.format << "  " << f.path << "  " << f.size_bytes << " bytes  sha256 "
              << f.sha256 << '\n';
  }
  std::cout << "metrics\n";
  std::cout << "  retrieved prey              " << m.retrieved_prey << '\n';
  std::cout << "  appeared prey               " << m.appeared_prey
            << (shown.instance ? "" : " (instance not stored)") << '\n';
  std::cout << "  colony duty time            " << core::rounded_text(m.colony_duty_time_s, 6)
            << " s\n";
  std::cout << "  efficiency                  " << core::rounded_text(m.efficiency_prey_per_duty_h)
            << " prey per hour of duty time\n";
  std::cout << "  capture ratio               " << core::rounded_text(m.capture_ratio) << '\n';
  const bool probability = run.parameter_kind == core::ParameterKind::leave_probability_per_s;
  std::cout << "robots (robot trials successes failures "
            << (probability ? "leave_probability_per_s" : "rest_time_s") << " rest_equivalent_s)\n";
  for (const auto& f : shown.finals) {
    std::cout << "  " << f.robot << "  " << f.trials << "  " << f.successes << "  " << f.failures
              << "  " << (f.final_parameter ? core::rounded_text(*f.final_parameter) : "NA") << "  "
              << (f.rest_equivalent_s ? core::rounded_text(*f.rest_equivalent_s) : "NA") << '\n';
  }
  // Warnings (stored with --lenient) and notes (labelled facts such as lost RCX records).
  for (const core::Severity severity : {core::Severity::warning, core::Severity::note}) {
    const auto count = std::count_if(run.warnings.begin(), run.warnings.end(),
                                     [&](const auto& w) { return w.severity == severity; });
    std::cout << (severity == core::Severity::note ? "notes (" : "warnings (") << count << ")\n";
    for (const auto& w : run.warnings) {
      if (w.severity == severity)
        std::cout << "  " << w.to_string() << '\n';
    }
  }
  std::cout << "events (" << run.events.size() << "; t_s robot kind value)\n";
  const std::size_t listed =
      all_events ? run.events.size() : std::min<std::size_t>(20, run.events.size());
  for (std::size_t i = 0; i < listed; ++i) {
    const auto& e = run.events[i];
    std::cout << "  " << number_text(static_cast<double>(e.t_ms) / 1000.0) << "  " << e.robot
              << "  " << core::to_string(e.kind) << "  " << core::rounded_text(e.value) << '\n';
  }
  if (listed < run.events.size()) {
    std::cout << "  ... " << run.events.size() - listed << " more (--events lists them all)\n";
  }
}

void run_show(const ShowOptions& o) {
  auto store = open_existing(o.study);
  ShownRun shown;
  shown.run = find_run(*store, o.run);
  shown.instance = store->load_instance(shown.run.instance_id);
  if (shown.instance)
    shown.m = core::compute_run_metrics(shown.run, *shown.instance);
  shown.finals = core::final_parameters(shown.run);
  shown.versions = store->run_versions(shown.run.id).size();
  if (o.json) {
    show_json(shown, o.events);
    return;
  }
  show_run_text(shown.run);
  show_results_text(shown, o.events);
}

// ---- export ---------------------------------------------------------------------------------

struct ExportOptions {
  std::string study;
  std::string table = "runs";
  std::string format;
  std::string out;
  std::vector<std::string> strategies;
  std::vector<std::string> setups;
  std::string source = kDefaultSource;
  bool json = false;  // = --format json, the spelling of every other command
  bool quiet = false;
};

void run_export(const ExportOptions& o) {
  auto store = open_existing(o.study);
  // Strategies and setups are checked against the study, so a typo lists the valid values.
  const usecases::StudyValues known = usecases::study_values(*store);
  require_known("--strategy", o.strategies, known.strategies);
  usecases::ExportRequest request;
  request.table = *usecases::export_table_from_name(o.table);
  request.selection.source = *usecases::source_choice(o.source);
  request.selection.setups = parse_setups(o.setups, known.setups);
  request.selection.strategies = o.strategies;
  const Table table = usecases::export_table(*store, request);
  // csv unless --format (or --json) or --out's extension says json; they must agree.
  if (o.json && !o.format.empty() && o.format != "json")
    throw CommandFailure(kExitUsage, "--json and --format " + o.format + " contradict each other");
  const std::string asked = o.json ? "json" : o.format;
  const std::string extension =
      o.out.empty() || is_stdout(o.out) ? "" : fs::path(o.out).extension().string();
  const std::string format = asked.empty() && extension != ".json" && extension != ".csv"
                                 ? "csv"
                                 : output_format(asked, o.out, {"csv", "json"});
  std::ostringstream text;
  if (format == "csv") {
    write_csv(text, table);
  } else {
    write_json(text, table, o.table, provenance_json(o.study, *store));
  }
  write_output(o.out, text.str());
  if (!o.out.empty() && !is_stdout(o.out)) {
    notes_stream(o.quiet) << "wrote " << count_of(table.rows.size(), "row") << " of " << o.table
                          << " to " << o.out << '\n';
  }
}

// ---- export-raw -----------------------------------------------------------------------------

struct ExportRawOptions {
  std::string study;
  std::string out;
  bool force = false;
  bool json = false;
  bool quiet = false;  // one vocabulary: this command prints no notes to silence
};

// TSV cell with backslash escapes (\t \n \r \\), so that no name can break a row.
std::string tsv_field(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\\':
        out += "\\\\";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The part of a stored path used as the exported file name: never empty, ".", ".." or with a
// slash, so the file stays inside its folder.
std::string export_name(const std::string& stored_path) {
  if (stored_path == parsers::kStdinName)
    return "stdin";  // an unnamed input read from -: no angle brackets in a file name
  std::string name = fs::path(stored_path).filename().string();
  if (name.empty() || name == "." || name == "..")
    name = "file";
  return name;
}

// Writes `bytes` to `target` without following a symlink and without replacing an existing
// entry unless `force` (then the entry itself, link or file, is removed first: its target is
// never written).
void write_new_file(const fs::path& target, std::string_view bytes, bool force) {
  if (force) {
    std::error_code ec;
    const auto status = fs::symlink_status(target, ec);
    if (!ec && fs::exists(status)) {
      if (fs::is_directory(status))
        throw CommandFailure(kExitInputRejected, target.string() + " is a folder; not replaced");
      fs::remove(target, ec);
    }
  }
  const int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    if (error == EEXIST) {
      throw CommandFailure(kExitInputRejected,
                           target.string() + " already exists; pass --force to replace it");
    }
    throw CommandFailure(kExitInputRejected,
                         "cannot create " + target.string() + ": " + std::strerror(error));
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t wrote = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (wrote < 0 && errno == EINTR)
      continue;
    if (wrote <= 0) {
      ::close(fd);
      throw CommandFailure(kExitInternal, "writing " + target.string() + " failed");
    }
    done += static_cast<std::size_t>(wrote);
  }
  if (::close(fd) != 0)
    throw CommandFailure(kExitInternal, "writing " + target.string() + " failed");
}

// A folder of ours inside the output folder: created, or an existing real folder (a symlink
// planted there is refused, never followed).
void make_folder(const fs::path& folder) {
  std::error_code ec;
  const auto status = fs::symlink_status(folder, ec);
  if (!ec && fs::is_symlink(status)) {
    throw CommandFailure(kExitInputRejected,
                         folder.string() +
                             " is a symbolic link; export-raw never writes through "
                             "one (remove it or choose another --out)");
  }
  if (!ec && fs::exists(status) && !fs::is_directory(status))
    throw CommandFailure(kExitInputRejected, folder.string() + " exists and is not a folder");
  fs::create_directories(folder, ec);
  if (ec)
    throw CommandFailure(kExitInputRejected,
                         "cannot create " + folder.string() + ": " + ec.message());
}

void run_export_raw(const ExportRawOptions& o) {
  require_folder_out(o.out, "one file per stored input, index.json and index.tsv");
  auto store = open_existing(o.study);
  const auto files = store->raw_files();
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec)
    throw CommandFailure(kExitInputRejected, "cannot create " + o.out + ": " + ec.message());
  const fs::path out(o.out);
  // Everything that would be replaced is found before anything is written.
  if (!o.force) {
    std::vector<fs::path> targets = {out / "index.tsv", out / "index.json"};
    for (const auto& raw : files)
      targets.push_back(out / raw.sha256 / export_name(raw.path));
    for (const auto& target : targets) {
      const auto status = fs::symlink_status(target, ec);
      if (!ec && fs::exists(status)) {
        throw CommandFailure(kExitInputRejected, target.string() +
                                                     " already exists; nothing was written "
                                                     "(pass --force to replace existing files)");
      }
      if (fs::is_symlink(status)) {
        throw CommandFailure(kExitInputRejected,
                             target.string() + " is a symbolic link; nothing was written");
      }
    }
  }
  std::string tsv = "sha256\tformat\tsize_bytes\tfile\toriginal_path\n";
  ordered_json entries = ordered_json::array();
  for (const auto& raw : files) {
    // One folder per content: two files of the same name can never collide, and the original
    // file name is kept for readers that dispatch on it.
    const std::string name = export_name(raw.path);
    const fs::path folder = out / raw.sha256;
    make_folder(folder);
    write_new_file(folder / name, raw.bytes, o.force);
    const std::string relative = raw.sha256 + "/" + name;
    tsv += raw.sha256 + '\t' + tsv_field(raw.format) + '\t' + std::to_string(raw.bytes.size()) +
           '\t' + tsv_field(relative) + '\t' + tsv_field(raw.path) + '\n';
    entries.push_back({{"sha256", raw.sha256},
                       {"format", raw.format},
                       {"size_bytes", raw.bytes.size()},
                       {"file", relative},
                       {"original_path", raw.path}});
  }
  write_new_file(out / "index.tsv", tsv, o.force);
  const ordered_json index{{"schema_version", kJsonSchemaVersion},
                           {"provenance", provenance_json(o.study, *store)},
                           {"files", entries}};
  write_new_file(out / "index.json",
                 index.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
                 o.force);
  if (o.json) {
    const ordered_json written{{"schema_version", kJsonSchemaVersion},
                               {"out", o.out},
                               {"files", entries},
                               {"provenance", provenance_json(o.study, *store)}};
    std::cout << written.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    return;
  }
  std::cout << "wrote " << count_of(files.size(), "raw file") << " to " << o.out
            << " (one folder per SHA-256; index.json and index.tsv list the original paths)\n";
}

}  // namespace

void add_study_commands(CLI::App& app) {
  {
    auto o = std::make_shared<LsOptions>();
    CLI::App* cmd = app.add_subcommand(
        "ls",
        "Summarise a study: runs per setup x strategy x source (valid and discarded), runs "
        "with warnings, emulated runs.");
    add_study_option(*cmd, o->study);
    cmd->add_flag("--runs", o->runs, "Also list every run key");
    cmd->add_flag("--json", o->json, "Print as JSON");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_ls(*o); });
  }
  {
    auto o = std::make_shared<ShowOptions>();
    CLI::App* cmd = app.add_subcommand(
        "show",
        "Show one run: metadata, provenance (source files with SHA-256), metrics, per-robot "
        "trials and final parameters, warnings and events.");
    add_study_option(*cmd, o->study);
    add_run_argument(*cmd, o->run);
    cmd->add_flag("--events", o->events, "List every event (default: the first 20)");
    cmd->add_flag("--json", o->json, "Print as JSON");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_show(*o); });
  }
  {
    auto o = std::make_shared<ExportOptions>();
    CLI::App* cmd = app.add_subcommand(
        "export",
        "Export a tidy table of the current runs: one row per run, per robot or per event. "
        "CSV has a header row, '.' decimals, NA for missing values and units in column names "
        "(R read.csv and pandas.read_csv read it with no options); JSON carries "
        "schema_version and provenance.");
    add_study_option(*cmd, o->study);
    cmd->add_option("--table", o->table, "runs | robots | events")
        ->required()
        ->check(CLI::IsMember({"runs", "robots", "events"}));
    cmd->add_option("--format", o->format, "csv | json (default: from --out's extension, else csv)")
        ->check(CLI::IsMember({"csv", "json"}));
    cmd->add_option("--out", o->out, "Output file; - or none = stdout");
    cmd->add_flag("--json", o->json,
                  "The table as JSON (= --format json: schema_version, table, provenance, rows)");
    add_strategy_option(*cmd, o->strategies, "Only runs of these strategies");
    add_setup_option(*cmd, o->setups, "Only runs of these setups");
    add_source_option(*cmd, o->source, "Runs to export");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_export(*o); });
  }
  {
    auto o = std::make_shared<ExportRawOptions>();
    CLI::App* cmd = app.add_subcommand(
        "export-raw",
        "Write every raw file stored in the study back to disk, byte-identical: DIR/<sha256>/"
        "<original file name>, plus DIR/index.json and DIR/index.tsv (backslash-escaped) "
        "mapping each to its original path. Never writes through a symbolic link; refuses to "
        "replace existing files (nothing written) unless --force.");
    add_study_option(*cmd, o->study);
    cmd->add_option("--out", o->out, "Output folder (created if missing)")->required();
    cmd->add_flag("--force", o->force,
                  "Replace files that exist already (a symbolic link is removed, never "
                  "followed)");
    cmd->add_flag("--json", o->json,
                  "Print what was written as JSON (schema_version, out, files[] as index.json)");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_export_raw(*o); });
  }
}

}  // namespace preylab::app
