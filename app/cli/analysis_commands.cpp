// `preylab analyze`, `preylab validate`, `preylab histogram`: the thesis' analysis of a study,
// sim-vs-real validation and single histograms for papers. Computation: analysis;
// rendering: app/report (Qt, headless).
#include <CLI/CLI.hpp>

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
#include "usecases/analyze.hpp"
#include "usecases/histogram.hpp"
#include "usecases/run_selection.hpp"
#include "usecases/study.hpp"
#include "usecases/validate.hpp"

namespace preylab::app {

namespace {

namespace v = analysis;

// The runs of the study `store` (opened from `path`), its notes printed; exit 2 without a valid
// run.
usecases::StudyInput load_study(const core::StudyStore& store, const std::string& path,
                                bool quiet) {
  usecases::StudyInput loaded = accepted(usecases::load_study(store, path));
  for (const auto& note : loaded.data.notes)
    notes_stream(quiet) << "preylab: " << note << '\n';
  return loaded;
}

usecases::StudyInput load_study(const std::string& path, bool quiet) {
  return load_study(*open_existing(path), path, quiet);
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
  usecases::StudyInput study = load_study(o.study, o.quiet);
  const v::HistogramOptions histogram = o.histogram.options();
  v::AnalysisOptions options;
  options.seed = o.seed;
  options.resamples = o.resamples;
  options.threads = o.threads;
  if (auto bar = std::make_shared<ProgressBar>("analyze", "tests", o.quiet); bar->shown()) {
    options.progress = [bar](int done, int total) {
      (*bar)(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
  }
  const usecases::AnalyzeRequest request{*usecases::source_choice(o.source), options};
  report::Report built =
      report::analysis_report(accepted(usecases::analyze(std::move(study), request)), histogram);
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
  std::string design = "anytime";
  std::vector<std::string> margins;
  std::vector<std::string> effect_margins;
  std::string fail_on;
  bool json = false;
  bool quiet = false;
  bool pdf = false;
  HistogramFlags histogram;
  WindowFlags windows;
};

// --margin / --effect-margin METRIC=V|V%: the margins by metric, and the text each was given as.
struct MarginFlags {
  std::map<v::Metric, v::Margin> margins;
  std::map<v::Metric, std::string> given;  // "efficiency=5%", for messages
};

MarginFlags parse_margins(const std::vector<std::string>& values, const std::string& option) {
  MarginFlags out;
  for (const std::string& m : values) {
    const auto eq = m.find('=');
    const auto metric =
        eq == std::string::npos ? std::nullopt : v::metric_from_name(m.substr(0, eq));
    const auto margin =
        eq == std::string::npos ? std::nullopt : v::margin_from_text(m.substr(eq + 1));
    if (!metric || !margin) {
      throw CommandFailure(kExitUsage,
                           option +
                               " wants METRIC=VALUE or METRIC=PERCENT% with METRIC efficiency "
                               "or captured_prey and a number >= 0 (e.g. efficiency=3 or "
                               "captured_prey=10%), got '" +
                               m + "'");
    }
    out.margins[*metric] = *margin;
    out.given[*metric] = m;
  }
  return out;
}

// The validation asked for on the command line (the study's rules are added by the use case).
usecases::ValidateRequest validate_request(const ValidateOptions& o) {
  usecases::ValidateRequest request;
  v::ValidationOptions& options = request.options;
  options.analysis.seed = o.seed;
  options.analysis.resamples = o.resamples;
  options.analysis.threads = o.threads;
  options.power_replicates = o.power_replicates;
  options.histogram = o.histogram.options();
  MarginFlags margins = parse_margins(o.margins, "--margin");
  MarginFlags effect_margins = parse_margins(o.effect_margins, "--effect-margin");
  options.margins = std::move(margins.margins);
  options.effect_margins = std::move(effect_margins.margins);
  request.margins_given = std::move(margins.given);
  request.effect_margins_given = std::move(effect_margins.given);
  require_known("--design", {o.design}, {"anytime", "fixed"});
  options.design = *v::design_from_name(o.design);
  return request;
}

void run_validate(const ValidateOptions& o) {
  usecases::ValidateRequest request = validate_request(o);
  check_out_folder(o.out);
  (void)o.windows.windows();
  if (auto bar = std::make_shared<ProgressBar>("validate", "steps", o.quiet); bar->shown()) {
    request.options.progress = [bar](int done, int total) {
      (*bar)(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
  }
  // The study is opened for writing: after the report, this validation's look is recorded.
  std::unique_ptr<core::StudyStore> store = open_existing(o.study);
  usecases::StudyInput study = load_study(*store, o.study, o.quiet);
  v::ValidationOptions options =
      accepted(usecases::validation_options(*store, o.study, std::move(request)));
  report::Report built =
      report::validation_report(usecases::validate(std::move(study), std::move(options)));
  const v::ValidationResult& result = *built.validation;
  o.windows.apply(built.figures);
  report::ensure_rendering();
  if (const std::string error = report::write_report(o.out, built, o.pdf); !error.empty())
    throw CommandFailure(kExitInputRejected, error);
  // The look, once the report is written.
  const usecases::LookRecording recording =
      accepted(usecases::record_look(*store, result, built.looks, index_path(o.out)));
  if (o.json) {
    std::cout << report::verdict_summary_json(built, index_path(o.out), recording).dump(2) << '\n';
  } else {
    std::cout << report::verdict_summary_text(built, recording);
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

// Draws a figure to --out (a file, or "-" = stdout, straight to the stream) in `format` (svg,
// png or pdf).
void write_image(const report::Figure& figure, const std::string& out, const std::string& format) {
  report::ensure_rendering();
  const auto image = format == "svg"   ? report::ImageFormat::svg
                     : format == "png" ? report::ImageFormat::png
                                       : report::ImageFormat::pdf;
  if (is_stdout(out)) {
    const std::string error = report::write_figure(figure, std::cout, image);
    std::cout.flush();
    if (!error.empty() || !std::cout)
      throw CommandFailure(kExitInternal, "writing to stdout failed");
  } else if (const std::string error = report::write_figure(figure, out, image); !error.empty()) {
    throw CommandFailure(kExitInputRejected, error);
  }
}

void run_histogram(const HistogramCommandOptions& o) {
  const std::string format = output_format(o.format, o.out, {"svg", "png", "pdf", "csv"});
  const report::FigureWindows windows = o.windows.windows();
  const usecases::StudyInput study = load_study(o.study, o.quiet);
  if (o.setups.size() != 1) {
    std::vector<std::string> keys;
    for (const auto& s : study.data.setups)
      keys.push_back(s.key());
    throw CommandFailure(kExitUsage,
                         "--setup: give exactly one setup (the study has " + joined(keys) + ")");
  }
  const core::Setup setup = parse_setups(o.setups, study.data.setups).front();
  require_known("--strategy", o.strategies, study.data.strategies);
  // The same histograms and figure as the desktop app's export.
  usecases::HistogramRequest request{setup, *usecases::source_choice(o.source), o.strategies,
                                     o.histogram.options()};
  const usecases::HistogramResult result = accepted(usecases::histogram(study.data, request));
  report::Figure drawn = report::histogram_figure(result, study.data);
  report::apply_windows(drawn, windows);
  const report::HistogramFigure& figure = std::get<report::HistogramFigure>(drawn);
  const std::vector<v::Histogram>& histograms = result.histograms;
  const v::HistogramAxis& axis = figure.axis;
  // The figure's own table (report::figure_table), as the desktop app's CSV export writes it.
  const core::Table table = report::figure_table(drawn, study.data);
  if (format == "csv") {
    write_output(o.out, core::csv_text(table));
  } else {
    write_image(drawn, o.out, format);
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

// ---- timeline --------------------------------------------------------------------------------

struct TimelineOptions {
  std::string study;
  std::string run;
  std::string format;
  std::string out;
  std::vector<int> robots;  // empty = every robot
  std::vector<double> time_s;
  bool quiet = false;
};

void run_timeline(const TimelineOptions& o) {
  const std::string format = output_format(o.format, o.out, {"svg", "png", "pdf", "csv"});
  const std::optional<report::AxisWindow> window = axis_window(o.time_s, "--time-window");
  auto store = open_existing(o.study);
  const core::Run run = find_run(*store, o.run);
  // The figure the desktop app's Run dock shows and exports (report::run_timeline).
  report::TimelineFigure figure = report::run_timeline(run);
  const double run_s = static_cast<double>(figure.duration_ms) / 1000.0;
  if (window && (window->low < 0.0 || window->high > run_s)) {
    throw CommandFailure(kExitUsage, "--time-window: give LOW HIGH within the run, 0 to " +
                                         core::number_text(run_s) + " s");
  }
  figure.time_window = window;
  if (!o.robots.empty()) {
    std::vector<std::string> asked;
    std::vector<std::string> valid;
    for (int robot : o.robots)
      asked.push_back(std::to_string(robot));
    for (const report::RobotTimeline& robot : figure.robots)
      valid.push_back(std::to_string(robot.robot));
    require_known("--robot", asked, valid);
    for (std::size_t i = 0; i < figure.robots.size(); ++i) {
      figure.shown[i] =
          std::find(o.robots.begin(), o.robots.end(), figure.robots[i].robot) != o.robots.end();
    }
  }
  const report::Figure drawn = figure;
  const core::Table table = report::figure_table(drawn, analysis::StudyData{});
  if (format == "csv") {
    write_output(o.out, core::csv_text(table));
  } else {
    write_image(drawn, o.out, format);
  }
  const auto shown = std::count(figure.shown.begin(), figure.shown.end(), true);
  notes_stream(o.quiet) << "preylab: wrote " << (is_stdout(o.out) ? "stdout" : o.out) << " (run "
                        << run.id << ", " << count_of(static_cast<std::size_t>(shown), "robot")
                        << ", "
                        << (window ? core::number_text(window->low) + " to " +
                                         core::number_text(window->high) + " s"
                                   : "0 to " + core::number_text(run_s) + " s")
                        << ")\n";
}

// `preylab analyze`.
void add_analyze_command(CLI::App& app) {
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

// `preylab validate`.
void add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Sim-vs-lab validation for every setup with lab runs, matched on instances, safe to re-run "
      "after every lab session: the study remembers its looks. Per setup, pooled and overall, "
      "every level (each strategy's and all strategies' pooled lab minus sim, per metric) and "
      "every strategy effect ends inside its margin, beyond it, differing, or undecided; "
      "'contradicted' when a member is beyond its margin or an effect has the opposite sign, "
      "'not invalidated' when every level is inside its margin (--margin), else 'inconclusive "
      "at this N' with the lab runs per cell that would decide (docs/validation.md). The "
      "default anytime design decides from confidence sequences and e-values accumulated over "
      "the study's looks, so validating again after each session keeps its error rates; each "
      "validation with new lab runs is recorded as a look (a validation without new lab runs "
      "records nothing), and margins are fixed at a member's first look. --design fixed is "
      "the exact fixed-N test, valid once, before any look. Prints the verdicts in plain words "
      "(or --json), then writes the report folder as analyze does: the looks, confidence "
      "sequences against the margin, members, decisions with design floors and power, levels, "
      "effect sizes, rank agreement and histogram distances.");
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
                  "docs/validation.md, Margins); repeatable. After the first look a margin "
                  "must be the one the study fixed then (else exit 2)");
  cmd->add_option("--effect-margin", o->effect_margins,
                  "Margin of a metric's strategy effects (the lab's a - b minus sim's), "
                  "METRIC=VALUE or METRIC=PERCENT% as --margin (default: the level's rule, of "
                  "the mean of the pair's two sim levels); repeatable; fixed at the first look "
                  "like --margin");
  cmd->add_option("--design", o->design,
                  "Which design decides: anytime (default; valid however often you validate, "
                  "each validation with new lab runs is recorded as a look) or fixed (exact "
                  "fixed-N tests, valid for one look: only on a study that recorded no look, "
                  "and recorded so that it is not used again)")
      ->type_name("{anytime,fixed}");
  cmd->add_option("--threads", o->threads,
                  "Worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--json", o->json,
                "Print the verdict summary as JSON to stdout (schema_version, design, looks[], "
                "members[], verdicts[] with scope and verdict, recorded_look) instead of the "
                "plain-words text");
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

// `preylab histogram`.
void add_histogram_command(CLI::App& app) {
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
  add_figure_output_options(*cmd, o->format, o->out);
  cmd->add_flag("--json", o->json,
                "Print the histogram rows as JSON to stdout (schema_version, axis, rows)");
  add_quiet_flag(*cmd, o->quiet);
  o->histogram.add_to(cmd);
  o->windows.add_time_to(cmd);
  cmd->callback([o] { run_histogram(*o); });
}

// `preylab timeline`.
void add_timeline_command(CLI::App& app) {
  auto o = std::make_shared<TimelineOptions>();
  CLI::App* cmd = app.add_subcommand(
      "timeline",
      "Draw one run over time: a strip of controller states per robot (rest, search, retrieve, "
      "give up) and every robot's parameter trajectory as its rest equivalent in seconds, on "
      "one time axis in minutes - the figure the desktop app's Run dock shows and exports. CSV: "
      "one row per state interval and per parameter interval (docs/formats.md).");
  add_study_option(*cmd, o->study);
  add_run_argument(*cmd, o->run);
  add_figure_output_options(*cmd, o->format, o->out);
  cmd->add_option("--robot,--robots", o->robots,
                  "Robots drawn, by id (repeatable or comma-separated, e.g. 1,3; default all); "
                  "the others keep their strip label and a struck-through key entry")
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--time-window", o->time_s,
                  "Draw only LOW HIGH (s of run time, within the run) of the time axis; the "
                  "table is unchanged (default: the whole run)")
      ->expected(2);
  add_quiet_flag(*cmd, o->quiet);
  cmd->callback([o] { run_timeline(*o); });
}

}  // namespace

void add_analysis_commands(CLI::App& app) {
  add_analyze_command(app);
  add_validate_command(app);
  add_histogram_command(app);
  add_timeline_command(app);
}

}  // namespace preylab::app
