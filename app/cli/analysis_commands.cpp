// `preylab analyze`, `preylab validate`, `preylab histogram`: the thesis' analysis of a study,
// sim-vs-real validation and single histograms for papers. Computation: analysis;
// rendering: app/report (Qt, headless).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/results.hpp"
#include "analysis/validation.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "app/report/figures.hpp"
#include "app/report/histogram_export.hpp"
#include "app/report/html_report.hpp"
#include "app/report/report_builder.hpp"
#include "core/study_store.hpp"
#include "core/table.hpp"

namespace preylab::app {

namespace {

namespace v = analysis;

struct LoadedStudy {
  v::StudyData data;
  std::string content_hash;
};

LoadedStudy load_study(const std::string& path, bool quiet) {
  auto opened = core::StudyStore::open(path, core::StudyStore::OpenMode::existing_only);
  if (!opened.ok()) {
    for (const auto& d : opened.errors())
      std::cerr << d.to_string() << '\n';
    throw CommandFailure(kExitInputRejected, "cannot use the study " + path);
  }
  const auto& store = opened.value();
  LoadedStudy loaded{v::gather(store->load_runs(), store->load_instances()), store->content_hash()};
  for (const auto& note : loaded.data.notes)
    notes_stream(quiet) << "preylab: " << note << '\n';
  if (loaded.data.runs.empty())
    throw CommandFailure(kExitInputRejected, "the study " + path + " holds no valid run");
  return loaded;
}

// LOW HIGH of a --*-window option as a figure window; nullopt when not given.
std::optional<report::AxisWindow> axis_window(const std::vector<double>& values,
                                              const std::string& option) {
  if (values.empty())
    return std::nullopt;
  if (values.size() != 2 || !(values[1] > values[0]))
    throw CommandFailure(kExitUsage, option + " wants LOW HIGH with LOW < HIGH");
  return report::AxisWindow{values[0], values[1]};
}

// The part of each axis the figures draw (the desktop app's zoom, exported); bins, tests and
// tables are unchanged.
struct WindowFlags {
  std::vector<double> time_s;
  std::vector<double> efficiency;
  std::vector<double> captured_prey;
  void add_time_to(CLI::App* cmd) {
    cmd->add_option("--time-window", time_s,
                    "Draw only LOW HIGH (s) of the histograms' time axis, the y axis fitting "
                    "the bars drawn; bins and tables unchanged (default: the whole axis)")
        ->expected(2);
  }
  void add_values_to(CLI::App* cmd) {
    cmd->add_option("--efficiency-window", efficiency,
                    "Draw only LOW HIGH (prey per duty hour) of the efficiency box plots' axis "
                    "(default: every box and outlier)")
        ->expected(2);
    cmd->add_option("--captured-prey-window", captured_prey,
                    "Draw only LOW HIGH (prey per run) of the captured-prey box plots' axis "
                    "(default: every box and outlier)")
        ->expected(2);
  }
  [[nodiscard]] report::FigureWindows windows() const {
    return {axis_window(time_s, "--time-window"), axis_window(efficiency, "--efficiency-window"),
            axis_window(captured_prey, "--captured-prey-window")};
  }
  void apply(std::vector<report::ReportFigure>& figures) const {
    const report::FigureWindows w = windows();
    for (report::ReportFigure& f : figures)
      report::apply_windows(f.figure, w);
  }
};

struct HistogramFlags {
  double bin_width_s = 0.0;  // 0 = default
  double range_min_s = -1.0;
  double range_max_s = 0.0;
  void add_to(CLI::App* cmd) {
    cmd->add_option("--bin-width", bin_width_s, "Histogram bin width in seconds (default 20)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--range-min", range_min_s, "Histogram axis start in seconds (default 0)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--range-max", range_max_s,
                    "Histogram axis end in seconds (default: 700 s or the largest value, rounded "
                    "up to a bin)")
        ->check(CLI::PositiveNumber);
  }
  [[nodiscard]] v::HistogramOptions options() const {
    v::HistogramOptions o;
    if (bin_width_s > 0)
      o.bin_width_s = bin_width_s;
    if (range_min_s >= 0)
      o.low_s = range_min_s;
    if (range_max_s > 0)
      o.high_s = range_max_s;
    if (o.high_s && *o.high_s <= o.low_s.value_or(0.0)) {
      throw CommandFailure(kExitUsage, "--range-max must be larger than --range-min");
    }
    return o;
  }
};

// ---- analyze ---------------------------------------------------------------------------------

struct AnalyzeOptions {
  std::string study;
  std::string source = kDefaultSource;
  std::string out;
  std::uint64_t seed = 1;
  int resamples = 100000;
  int threads = 0;
  bool pdf = false;
  bool json = false;
  bool quiet = false;
  HistogramFlags histogram;
  WindowFlags windows;
};

// "report/index.html", whatever slashes --out ends with.
std::string index_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "index.html").lexically_normal().string();
}

void check_out_folder(const std::string& dir) {
  if (const std::string error = report::check_report_folder(dir); !error.empty())
    throw CommandFailure(kExitUsage, error);
}

void run_analyze(const AnalyzeOptions& o) {
  check_out_folder(o.out);
  (void)o.windows.windows();  // a malformed window is a usage error before any work
  LoadedStudy study = load_study(o.study, o.quiet);
  v::AnalysisOptions options;
  options.seed = o.seed;
  options.resamples = o.resamples;
  options.threads = o.threads;
  if (auto bar = std::make_shared<ProgressBar>("analyze", "tests", o.quiet); bar->shown()) {
    options.progress = [bar](int done, int total) {
      (*bar)(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
  }
  report::Report built;
  try {
    built = report::build_analysis_report(std::move(study.data), study.content_hash, options,
                                          o.source, o.histogram.options());
  } catch (const std::invalid_argument& e) {
    throw CommandFailure(kExitInputRejected, e.what());
  }
  o.windows.apply(built.figures);
  report::ensure_rendering();
  if (const std::string error = report::write_report(o.out, built, o.pdf); !error.empty())
    throw CommandFailure(kExitInputRejected, error);
  if (o.json) {
    std::cout << report::analysis_summary_json(built, index_path(o.out)).dump(2) << '\n';
    return;
  }
  for (const auto& r : built.analyses) {
    for (const auto& f : r.friedman) {
      if (f.scope != "all")
        continue;
      std::cout << report::source_label(f.source, built.data) << ' ' << v::metric_name(f.metric)
                << ": Friedman X2 = " << core::rounded_text(f.statistic) << ", df = " << f.df
                << ", p = " << core::rounded_text(f.p_value) << ", "
                << count_of(static_cast<std::size_t>(f.n_blocks), "block") << '\n';
    }
  }
  std::cout << "report: " << index_path(o.out) << '\n';
}

// ---- validate -------------------------------------------------------------------------------

struct ValidateOptions {
  std::string study;
  std::string out;
  std::uint64_t seed = 1;
  int resamples = 100000;
  int power_replicates = 200;
  int threads = 0;
  std::vector<std::string> margins;
  std::string fail_on;
  bool json = false;
  bool quiet = false;
  bool pdf = false;
  HistogramFlags histogram;
  WindowFlags windows;
};

void run_validate(const ValidateOptions& o) {
  v::ValidationOptions options;
  options.analysis.seed = o.seed;
  options.analysis.resamples = o.resamples;
  options.analysis.threads = o.threads;
  options.power_replicates = o.power_replicates;
  options.histogram = o.histogram.options();
  for (const std::string& m : o.margins) {
    const auto eq = m.find('=');
    const auto metric =
        eq == std::string::npos ? std::nullopt : v::metric_from_name(m.substr(0, eq));
    const auto margin =
        eq == std::string::npos ? std::nullopt : v::margin_from_text(m.substr(eq + 1));
    if (!metric || !margin) {
      throw CommandFailure(kExitUsage,
                           "--margin wants METRIC=VALUE or METRIC=PERCENT% with METRIC efficiency "
                           "or captured_prey and a number >= 0 (e.g. efficiency=3 or "
                           "captured_prey=10%), got '" +
                               m + "'");
    }
    options.margins[*metric] = *margin;
  }
  check_out_folder(o.out);
  (void)o.windows.windows();
  if (auto bar = std::make_shared<ProgressBar>("validate", "steps", o.quiet); bar->shown()) {
    options.progress = [bar](int done, int total) {
      (*bar)(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
  }
  LoadedStudy study = load_study(o.study, o.quiet);
  report::Report built =
      report::build_validation_report(std::move(study.data), study.content_hash, options);
  o.windows.apply(built.figures);
  report::ensure_rendering();
  if (const std::string error = report::write_report(o.out, built, o.pdf); !error.empty())
    throw CommandFailure(kExitInputRejected, error);
  const v::ValidationResult& result = *built.validation;
  if (o.json) {
    std::cout << report::verdict_summary_json(built, index_path(o.out)).dump(2) << '\n';
  } else {
    std::cout << report::verdict_summary_text(built.data, result);
    std::cout << "report: " << index_path(o.out) << '\n';
  }
  if (!o.fail_on.empty()) {
    const v::Verdict overall = result.verdicts.back().verdict;
    const bool fail = overall == v::Verdict::contradicted ||
                      (o.fail_on == "inconclusive" && overall == v::Verdict::inconclusive);
    if (fail) {
      throw CommandFailure(kExitVerdict, "the overall verdict is " + v::to_string(overall) +
                                             " (--fail-on " + o.fail_on + ")");
    }
  }
}

// ---- histogram ------------------------------------------------------------------------------

struct HistogramCommandOptions {
  std::string study;
  std::vector<std::string> setups;
  std::string source = kDefaultSource;
  std::vector<std::string> strategies;
  std::string format;
  std::string out;
  bool json = false;
  bool quiet = false;
  HistogramFlags histogram;
  WindowFlags windows;
};

// A figure for stdout is drawn into a temporary file first (the renderer writes files).
std::string figure_bytes(const report::HistogramFigure& figure, report::ImageFormat format,
                         const std::string& extension) {
  namespace fs = std::filesystem;
  const fs::path temporary = fs::temp_directory_path() /
                             ("preylab-figure-" + std::to_string(::getpid()) + "." + extension);
  const std::string error = report::write_figure(figure, temporary.string(), format);
  if (!error.empty())
    throw CommandFailure(kExitInternal, error);
  std::string bytes = read_input(temporary.string());
  std::error_code ec;
  fs::remove(temporary, ec);
  return bytes;
}

void run_histogram(const HistogramCommandOptions& o) {
  const std::string format = output_format(o.format, o.out, {"svg", "png", "pdf", "csv"});
  const report::FigureWindows windows = o.windows.windows();
  const LoadedStudy study = load_study(o.study, o.quiet);
  if (o.setups.size() != 1) {
    std::vector<std::string> keys;
    for (const auto& s : study.data.setups)
      keys.push_back(s.key());
    throw CommandFailure(kExitUsage,
                         "--setup: give exactly one setup (the study has " + joined(keys) + ")");
  }
  const core::Setup setup = parse_setups(o.setups, study.data.setups).front();
  require_known("--strategy", o.strategies, study.data.strategies);
  // The same figure and histograms as the desktop app's export (report::histogram_export).
  report::HistogramExport exported;
  try {
    exported =
        report::histogram_export(study.data, setup, o.source, o.strategies, o.histogram.options());
  } catch (const std::invalid_argument& e) {
    throw CommandFailure(kExitInputRejected, e.what());
  }
  report::Figure drawn = exported.figure;
  report::apply_windows(drawn, windows);
  const report::HistogramFigure& figure = std::get<report::HistogramFigure>(drawn);
  const std::vector<v::Histogram>& histograms = exported.histograms;
  const v::HistogramAxis& axis = figure.axis;
  // The figure's own table (report::figure_table), as the desktop app's CSV export writes it.
  const core::Table table = report::figure_table(drawn, study.data);
  if (format == "csv") {
    write_output(o.out, core::csv_text(table));
  } else {
    report::ensure_rendering();
    const auto image = format == "svg"   ? report::ImageFormat::svg
                       : format == "png" ? report::ImageFormat::png
                                         : report::ImageFormat::pdf;
    if (is_stdout(o.out)) {
      write_output(o.out, figure_bytes(figure, image, format));
    } else if (const std::string error = report::write_figure(figure, o.out, image);
               !error.empty()) {
      throw CommandFailure(kExitInputRejected, error);
    }
  }
  const std::string what = count_of(histograms.size(), "histogram") + ", " +
                           count_of(static_cast<std::size_t>(axis.bins()), "bin") + " of " +
                           core::number_text(axis.bin_width_s) + " s from " +
                           core::number_text(axis.low_s) + " to " + core::number_text(axis.high_s) +
                           " s";
  if (o.json) {
    if (is_stdout(o.out))
      throw CommandFailure(kExitUsage, "--json prints to stdout; give --out a file name");
    nlohmann::ordered_json out{{"schema_version", v::kResultsSchemaVersion},
                               {"command", "histogram"},
                               {"out", o.out},
                               {"format", format},
                               {"setup", setup.key()},
                               {"bin_width_s", axis.bin_width_s},
                               {"low_s", axis.low_s},
                               {"high_s", axis.high_s},
                               {"rows", core::rows_json(table)}};
    std::cout << out.dump(2) << '\n';
  } else {
    notes_stream(o.quiet) << "preylab: wrote " << (is_stdout(o.out) ? "stdout" : o.out) << " ("
                          << what << ")\n";
  }
}

}  // namespace

void add_analysis_commands(CLI::App& app) {
  {
    auto o = std::make_shared<AnalyzeOptions>();
    CLI::App* cmd = app.add_subcommand(
        "analyze",
        "The thesis' analysis of a study: efficiency and captured-prey box plots, "
        "capture-percentage "
        "tables, specialization histograms on one shared axis in seconds, Friedman over all blocks "
        "and "
        "per setup, then pairwise one-tailed permutation tests with Holm and each test's floor. "
        "Writes "
        "DIR/index.html (self-contained), DIR/figures/, DIR/tables/ and DIR/results.json.");
    add_study_option(*cmd, o->study);
    add_source_option(*cmd, o->source, "Runs to analyse");
    cmd->add_option("--out", o->out,
                    "Output folder (replaced as a whole when it holds an earlier report)")
        ->required();
    cmd->add_option("--seed", o->seed, "Seed of every Monte Carlo test (default 1)");
    cmd->add_option(
           "--resamples", o->resamples,
           "Monte Carlo resamples per pairwise test with more than 20 pairs (default 100000)")
        ->check(CLI::Range(100, 100000000));
    cmd->add_option("--threads", o->threads,
                    "Worker threads (default: all cores); results do not depend on it")
        ->check(CLI::Range(1, 1024));
    cmd->add_flag("--pdf", o->pdf, "Also write every figure as PDF");
    cmd->add_flag("--json", o->json,
                  "Print a JSON summary to stdout (schema_version, report, provenance, study, "
                  "friedman, pairwise) instead of the text lines");
    add_quiet_flag(*cmd, o->quiet);
    o->histogram.add_to(cmd);
    o->windows.add_time_to(cmd);
    o->windows.add_values_to(cmd);
    cmd->callback([o] { run_analyze(*o); });
  }
  {
    auto o = std::make_shared<ValidateOptions>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Sim-vs-real validation for every setup with real runs, matched on instances. The verdict "
        "per setup, pooled and overall comes from one family of checks on the same instances - "
        "the level of every metric (real minus sim) and the strategy x source effects, "
        "Holm-adjusted together so a simulator that matches reality is called contradicted in "
        "at most 5 % of studies - and from positive evidence: 'not invalidated' needs every "
        "strategy's level within its equivalence margin (--margin) and no opposite significant "
        "decisions; otherwise 'inconclusive at this N' with the lab runs per cell that would "
        "decide (docs/validation.md). Prints the verdicts in plain words (or --json), then writes "
        "the report folder as analyze does: decisions with design floors and power, levels, "
        "effect sizes with the interval sim predicts, rank agreement and histogram distances.");
    add_study_option(*cmd, o->study);
    cmd->add_option("--out", o->out,
                    "Output folder (replaced as a whole when it holds an earlier report)")
        ->required();
    cmd->add_option("--seed", o->seed, "Seed of every Monte Carlo step (default 1)");
    cmd->add_option("--resamples", o->resamples, "Monte Carlo resamples per test (default 100000)")
        ->check(CLI::Range(100, 100000000));
    cmd->add_option("--power-replicates", o->power_replicates,
                    "Pseudo-real experiments per candidate N in the power search (default 200)")
        ->check(CLI::Range(10, 100000));
    cmd->add_option("--margin", o->margins,
                    "Equivalence margin of a metric's level, METRIC=VALUE in the metric's unit "
                    "(efficiency: prey per duty hour, captured_prey: prey per run) or "
                    "METRIC=PERCENT% of sim's mean on the matched instances (default 10%; "
                    "docs/validation.md, Margins); repeatable");
    cmd->add_option("--threads", o->threads,
                    "Worker threads (default: all cores); results do not depend on it")
        ->check(CLI::Range(1, 1024));
    cmd->add_flag("--json", o->json,
                  "Print the verdict summary as JSON to stdout (schema_version, verdicts[] with "
                  "scope and verdict) instead of the plain-words text");
    cmd->add_option("--fail-on", o->fail_on,
                    "Exit 4 (after writing the report) when the overall verdict is at least this "
                    "bad: contradicted, or inconclusive (= inconclusive or contradicted)")
        ->check(CLI::IsMember({"contradicted", "inconclusive"}));
    add_quiet_flag(*cmd, o->quiet);
    cmd->add_flag("--pdf", o->pdf, "Also write every figure as PDF");
    o->histogram.add_to(cmd);
    o->windows.add_time_to(cmd);
    o->windows.add_values_to(cmd);
    cmd->callback([o] { run_validate(*o); });
  }
  {
    auto o = std::make_shared<HistogramCommandOptions>();
    CLI::App* cmd = app.add_subcommand(
        "histogram",
        "Export one specialization histogram (final 1/P_l, WINT, Task Time in seconds) or a "
        "side-by-side set for a paper. The axis is shared by every strategy and source of the "
        "setup.");
    add_study_option(*cmd, o->study);
    add_setup_option(*cmd, o->setups, "The setup drawn (one)")->required();
    add_source_option(*cmd, o->source, "Runs drawn (both = side by side)");
    add_strategy_option(*cmd, o->strategies, "Strategies to draw (default all)");
    cmd->add_option("--format", o->format,
                    "svg, png, pdf or csv (default: from --out's extension; must match it)")
        ->check(CLI::IsMember({"svg", "png", "pdf", "csv"}));
    cmd->add_option("--out", o->out, "Output file; - = stdout (then --format is needed)")
        ->required();
    cmd->add_flag("--json", o->json,
                  "Print the histogram rows as JSON to stdout (schema_version, axis, rows)");
    add_quiet_flag(*cmd, o->quiet);
    o->histogram.add_to(cmd);
    o->windows.add_time_to(cmd);
    cmd->callback([o] { run_histogram(*o); });
  }
}

}  // namespace preylab::app
