// `preylab import` and `preylab check`: inputs into a study file, or checked without one.
// Diagnostics and logs go to stderr, the summary to stdout.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "core/run_checks.hpp"
#include "core/study_store.hpp"
#include "core/version.hpp"
#include "parsers/load_inputs.hpp"
#include "usecases/check_inputs.hpp"
#include "usecases/import_inputs.hpp"

namespace preylab::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

using core::kJsonSchemaVersion;

ordered_json provenance_json(const std::string& study, const core::StudyStore& store) {
  return ordered_json{{"tool", core::tool_version()},
                      {"study", study},
                      {"study_content_hash", store.content_hash()},
                      {"study_schema_version", store.schema_version()}};
}

void print_diagnostics(const std::vector<core::Diagnostic>& diagnostics) {
  for (const core::Diagnostic& d : diagnostics)
    std::cerr << d.to_string() << '\n';
}

// ---- import ---------------------------------------------------------------------------------

struct ImportOptions {
  std::string study;
  std::vector<std::string> manifests;
  std::vector<std::string> paths;
  std::string stdin_name = parsers::kStdinName;
  bool stdin_name_given = false;
  bool strict = false;
  bool lenient = false;
  bool replace = false;
  bool json = false;
  bool verbose = false;
  bool quiet = false;
  int max_warnings = 20;
};

std::size_t count_severity(const std::vector<core::Diagnostic>& diagnostics,
                           core::Severity severity) {
  return static_cast<std::size_t>(
      std::count_if(diagnostics.begin(), diagnostics.end(),
                    [severity](const core::Diagnostic& d) { return d.severity == severity; }));
}

// Errors (at most kMaxErrorsListed) and warnings (at most `max_warnings`), each followed by a
// summary per rule and the files with the most when there are more; notes (labelled facts of
// the runs) only as a count per rule.
void print_import_diagnostics(const std::vector<core::Diagnostic>& diagnostics, int max_warnings,
                              bool quiet) {
  constexpr int kMaxErrorsListed = 100;
  int errors_shown = 0;
  int warnings_shown = 0;
  for (const core::Diagnostic& d : diagnostics) {
    if (d.severity == core::Severity::error) {
      if (errors_shown++ < kMaxErrorsListed)
        std::cerr << d.to_string() << '\n';
    } else if (d.severity == core::Severity::warning && warnings_shown < max_warnings) {
      std::cerr << d.to_string() << '\n';
      ++warnings_shown;
    }
  }
  if (errors_shown > kMaxErrorsListed) {
    std::cerr << "errors: " << errors_shown << " (" << kMaxErrorsListed
              << " listed), per rule and worst files:\n";
    for (const auto& line : core::summarize_diagnostics(diagnostics, core::Severity::error, 5))
      std::cerr << "  " << line << '\n';
  }
  const std::size_t warnings = count_severity(diagnostics, core::Severity::warning);
  if (warnings > static_cast<std::size_t>(warnings_shown)) {
    std::cerr << "warnings: " << warnings << " (" << warnings_shown
              << " listed; --max-warnings N lists more), per rule and worst files:\n";
    for (const auto& line : core::summarize_diagnostics(diagnostics, core::Severity::warning, 5))
      std::cerr << "  " << line << '\n';
  }
  const std::size_t notes = count_severity(diagnostics, core::Severity::note);
  if (notes > 0) {
    std::ostream& out = notes_stream(quiet);
    out << "notes recorded with the runs (facts, not problems): " << notes << '\n';
    for (const auto& line : core::summarize_diagnostics(diagnostics, core::Severity::note, 0))
      out << "  " << line << '\n';
  }
}

// Bytes of the files named (folders walked), for the progress bar's total; files a manifest
// names are read too, so the bar may reach its end early.
std::uint64_t input_bytes(const ImportOptions& o) {
  std::uint64_t total = 0;
  std::error_code ec;
  std::vector<std::string> roots = o.paths;
  roots.insert(roots.end(), o.manifests.begin(), o.manifests.end());
  for (const auto& root : roots) {
    if (root == parsers::kStdinPath)
      continue;  // counted by the caller
    if (fs::is_regular_file(root, ec)) {
      total += fs::file_size(root, ec);
      continue;
    }
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec))
        total += it->file_size(ec);
    }
  }
  return total;
}

// The inputs named on the command line (stdin read here: parsers never touch it), with a
// progress bar over their bytes.
parsers::LoadOptions load_options(const ImportOptions& o, const std::string& command) {
  if (o.manifests.empty() && o.paths.empty()) {
    throw CommandFailure(kExitUsage, command + ": name at least one file, folder or --manifest");
  }
  if (o.max_warnings < 0)
    throw CommandFailure(kExitUsage, "--max-warnings: expected a count >= 0");
  parsers::LoadOptions load;
  load.manifests = o.manifests;
  load.paths = o.paths;
  const auto is_stdin = [](const std::string& path) { return path == parsers::kStdinPath; };
  if (std::any_of(o.paths.begin(), o.paths.end(), is_stdin) ||
      std::any_of(o.manifests.begin(), o.manifests.end(), is_stdin)) {
    if (o.stdin_name.empty())
      throw CommandFailure(kExitUsage, "--stdin-name: expected a file name, got nothing");
    if (isatty(STDIN_FILENO) != 0) {
      notes_stream(o.quiet) << "preylab: reading the input - from the terminal; end it with "
                               "Ctrl-D\n";
    }
    load.stdin_bytes = read_input("-");
    load.stdin_name = o.stdin_name;
  } else if (o.stdin_name_given) {
    throw CommandFailure(kExitUsage, "--stdin-name names the input given as -, but no - was given");
  }
  if (auto bar = std::make_shared<ProgressBar>(command, "KiB read", o.quiet); bar->shown()) {
    const std::uint64_t stdin_size = load.stdin_bytes ? load.stdin_bytes->size() : 0;
    const std::uint64_t total_kib =
        std::max<std::uint64_t>(1, (input_bytes(o) + stdin_size) / 1024);
    load.progress = [bar, total_kib](std::uint64_t bytes_done) {
      (*bar)(std::min(bytes_done / 1024, total_kib), total_kib);
      return true;
    };
  }
  return load;
}

void run_import(const ImportOptions& o) {
  usecases::ImportOptions options;
  options.study = o.study;
  options.load = load_options(o, "import");
  options.lenient = o.lenient;
  options.replace = o.replace;
  auto outcome = usecases::import_inputs(std::move(options));
  if (!outcome.ok())
    reject(outcome.errors(), "cannot use the study " + o.study);
  const core::ImportBatch& batch = outcome->check.batch;
  const core::ImportAcceptance& acceptance = outcome->check.acceptance;
  print_import_diagnostics(batch.diagnostics, o.max_warnings, o.quiet);
  if (!acceptance.accepted()) {
    throw CommandFailure(kExitInputRejected,
                         "import rejected: " + *acceptance.refusal + "; nothing was written");
  }
  const auto warnings = static_cast<std::size_t>(acceptance.warnings);
  const auto notes = static_cast<std::size_t>(acceptance.notes);
  if (batch.runs.empty() && batch.instances.empty()) {
    throw CommandFailure(kExitInputRejected, "import: the inputs hold no run and no instance");
  }
  const auto& imported = *outcome->stored;
  const double load_s = outcome->read_and_parse_s;
  const double store_s = outcome->store_s;
  if (!imported.ok()) {
    const bool internal = std::any_of(imported.errors().begin(), imported.errors().end(),
                                      [](const auto& d) { return d.code == "store-failure"; });
    print_diagnostics(imported.errors());
    throw CommandFailure(internal ? kExitInternal : kExitInputRejected,
                         "import refused: " + count_of(imported.errors().size(), "problem") +
                             "; nothing was written");
  }
  const core::ImportReport& r = imported.value();
  const core::StudyStore& store = *outcome->store;
  if (o.json) {
    ordered_json out{{"schema_version", kJsonSchemaVersion},
                     {"study", o.study},
                     {"runs_added", r.runs_added},
                     {"runs_unchanged", r.runs_unchanged},
                     {"runs_replaced", r.runs_replaced},
                     {"instances_added", r.instances_added},
                     {"instances_unchanged", r.instances_unchanged},
                     {"files_stored", r.files_stored},
                     {"warnings", warnings},
                     {"notes", notes},
                     {"runs", r.messages},
                     {"timing_s", {{"read_and_parse", load_s}, {"store", store_s}}},
                     {"provenance", provenance_json(o.study, store)}};
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    return;
  }
  if (o.verbose) {
    for (const auto& line : r.messages)
      std::cout << line << '\n';
    std::cerr << "read and parse " << load_s << " s, store " << store_s << " s\n";
  }
  std::cout << o.study << ": " << count_of(static_cast<std::size_t>(r.runs_added), "run")
            << " added, " << r.runs_unchanged << " unchanged, " << r.runs_replaced << " replaced; "
            << count_of(static_cast<std::size_t>(r.instances_added), "instance") << " added, "
            << r.instances_unchanged << " unchanged; "
            << count_of(static_cast<std::size_t>(r.files_stored), "raw file") << " stored";
  if (warnings > 0)
    std::cout << "; " << count_of(warnings, "warning") << " recorded";
  if (notes > 0)
    std::cout << "; " << count_of(notes, "note") << " recorded";
  std::cout << '\n';
}

// ---- check ----------------------------------------------------------------------------------

const char* state_text(usecases::RunState state) {
  switch (state) {
    case usecases::RunState::new_run:
      return "new";
    case usecases::RunState::unchanged:
      return "unchanged";
    case usecases::RunState::changed:
      return "changed";
    case usecases::RunState::repeated:
      return "repeated";
  }
  return "";
}

ordered_json diagnostic_json(const core::Diagnostic& d) {
  return ordered_json{{"file", d.where.file},     {"line", d.where.line},
                      {"column", d.where.column}, {"severity", core::to_string(d.severity)},
                      {"code", d.code},           {"message", d.message}};
}

// Every rule of an import, nothing written: exit 0 when `import` would accept the inputs,
// else 2 with the diagnostics.
void run_check(const ImportOptions& o) {
  parsers::LoadOptions load = load_options(o, "check");
  std::unique_ptr<core::StudyStore> study;
  if (!o.study.empty())
    study = open_existing(o.study);
  usecases::CheckPolicy policy;
  policy.lenient = o.lenient;
  policy.replace = o.replace;
  const usecases::CheckResult result = usecases::check_inputs(std::move(load), study.get(), policy);
  const core::ImportBatch& batch = result.batch;
  const core::ImportAcceptance& acceptance = result.acceptance;
  const bool empty = batch.runs.empty() && batch.instances.empty();
  const bool accepted = acceptance.accepted() && !empty;
  std::size_t counts[4] = {0, 0, 0, 0};
  for (const usecases::RunState state : result.run_states)
    ++counts[static_cast<int>(state)];
  if (o.json) {
    ordered_json diagnostics = ordered_json::array();
    for (const core::Diagnostic& d : batch.diagnostics)
      diagnostics.push_back(diagnostic_json(d));
    ordered_json runs = ordered_json::array();
    for (std::size_t i = 0; i < batch.runs.size(); ++i) {
      const core::Run& run = batch.runs[i];
      runs.push_back({{"run", run.id.empty() ? core::run_key(run) : run.id},
                      {"state", state_text(result.run_states[i])}});
    }
    ordered_json out{{"schema_version", kJsonSchemaVersion},
                     {"accepted", accepted},
                     {"study", o.study.empty() ? ordered_json(nullptr) : ordered_json(o.study)},
                     {"files_read", batch.files.size()},
                     {"runs", batch.runs.size()},
                     {"instances", batch.instances.size()},
                     {"errors", acceptance.errors},
                     {"warnings", acceptance.warnings},
                     {"notes", acceptance.notes},
                     {"conflicts", result.conflicts},
                     {"run_states", std::move(runs)},
                     {"diagnostics", std::move(diagnostics)}};
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  } else {
    print_import_diagnostics(batch.diagnostics, o.max_warnings, o.quiet);
    std::cout << "check: " << count_of(batch.files.size(), "file") << " read; "
              << count_of(batch.runs.size(), "run") << " passed the rules";
    if (study) {
      std::cout << " (" << counts[0] << " new, " << counts[1] << " unchanged, " << counts[2]
                << " changed, " << counts[3] << " repeated)";
    }
    std::cout << ", " << count_of(batch.instances.size(), "instance") << "; "
              << count_of(static_cast<std::size_t>(acceptance.errors), "error") << ", "
              << count_of(static_cast<std::size_t>(acceptance.warnings), "warning") << ", "
              << count_of(static_cast<std::size_t>(acceptance.notes), "note") << '\n';
  }
  if (!acceptance.accepted()) {
    throw CommandFailure(kExitInputRejected,
                         "check: import would be refused: " + *acceptance.refusal);
  }
  if (empty)
    throw CommandFailure(kExitInputRejected, "check: the inputs hold no run and no instance");
  notes_stream(o.quiet) << "check: import would accept these inputs (nothing was written)\n";
}

}  // namespace

void add_import_commands(CLI::App& app) {
  {
    auto o = std::make_shared<ImportOptions>();
    CLI::App* cmd = app.add_subcommand(
        "import",
        "Import instance files, simulator logs, event CSVs and lab sessions (a manifest and its "
        "RCX downloads) into a study file, in one transaction: all or nothing. Identical "
        "content already stored is a no-op; different content under an existing run key is "
        "refused unless --replace. Exit 2 when input is rejected (nothing written).");
    add_study_option(*cmd, o->study, "Study file (SQLite); created if missing");
    // One value per occurrence, so that `--manifest M.toml FOLDER` leaves FOLDER a path.
    cmd->add_option("--manifest", o->manifests,
                    "Lab-session manifest (TOML); its RCX downloads and instances are read "
                    "relative to it. One file per --manifest; repeatable; paths may come "
                    "before or after it; - reads it from stdin")
        ->allow_extra_args(false)
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("paths", o->paths,
                    "Files or folders (walked recursively) to import; - reads one file from "
                    "stdin (any input format, detected by content; a file named - is ./-)");
    cmd->add_option("--stdin-name", o->stdin_name,
                    "File name recorded for the input read from - (kept with the raw input, "
                    "named in errors as NAME:LINE; a manifest's relative paths are resolved "
                    "against its folder); default <stdin>")
        ->type_name("NAME")
        ->each([o](const std::string&) { o->stdin_name_given = true; });
    auto* strict = cmd->add_flag("--strict", o->strict,
                                 "Reject the whole import when any warning or error is found "
                                 "(default). Notes (labelled facts such as RCX records lost in "
                                 "the download) never reject; they are stored with the run");
    auto* lenient = cmd->add_flag("--lenient", o->lenient,
                                  "Import runs with warnings (the warnings are stored with "
                                  "them); errors still reject the import");
    strict->excludes(lenient);
    cmd->add_flag("--replace", o->replace,
                  "Different content for an existing run key becomes the current version; the "
                  "old version is kept");
    cmd->add_flag("--json", o->json, "Print the summary as JSON");
    cmd->add_option("--max-warnings", o->max_warnings,
                    "List at most N warnings (default 20); the rest are summarised per rule "
                    "with the files that have the most");
    auto* quiet = add_quiet_flag(*cmd, o->quiet);
    cmd->add_flag("--verbose,-v", o->verbose,
                  "List every run (added, unchanged or replaced) and print the read/parse and "
                  "store times to stderr")
        ->excludes(quiet);
    cmd->callback([o] { run_import(*o); });
  }
  {
    auto o = std::make_shared<ImportOptions>();
    CLI::App* cmd = app.add_subcommand(
        "check",
        "Right after downloading the bricks, check the inputs by every rule of `import` "
        "without a study and writing nothing (formats, lab sessions, each robot's trials and "
        "each prey's life against its instance: docs/formats.md, \"Semantic rules\"), while "
        "the robots are still there to download again. With --study, also against that study "
        "(conflicts, instances stored there). Exit 0 when `import` would accept the inputs, 2 "
        "with the diagnostics when not.");
    cmd->add_option("--study", o->study,
                    "Existing study to check against (its instances, and runs stored with other "
                    "content); read only")
        ->type_name("FILE");
    cmd->add_option("--manifest", o->manifests,
                    "Lab-session manifest (TOML), as for import; repeatable; - reads it from "
                    "stdin")
        ->allow_extra_args(false)
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("paths", o->paths,
                    "Files or folders (walked recursively) to check; - reads one file from stdin");
    cmd->add_option("--stdin-name", o->stdin_name,
                    "File name for the input read from - (named in diagnostics as NAME:LINE)")
        ->type_name("NAME")
        ->each([o](const std::string&) { o->stdin_name_given = true; });
    cmd->add_flag("--lenient", o->lenient,
                  "Accept warnings, as `import --lenient` would (errors still refuse)");
    cmd->add_flag("--replace", o->replace,
                  "With --study: other content under an existing run key is no conflict, as "
                  "`import --replace` would make it the current version");
    cmd->add_flag("--json", o->json,
                  "Print the result as JSON: accepted, counts, every diagnostic (file, line, "
                  "column, severity, code, message) and, with --study, each run's state");
    cmd->add_option("--max-warnings", o->max_warnings,
                    "List at most N warnings (default 20); the rest are summarised per rule");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_check(*o); });
  }
}

}  // namespace preylab::app
