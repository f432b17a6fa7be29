// `preylab analyze`, `preylab validate`, `preylab histogram`: the thesis' analysis of a study,
// sim-vs-real validation and single histograms for papers. Computation: analysis;
// rendering: app/report (Qt, headless).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/results.hpp"
#include "analysis/validation.hpp"
#include "app/cli/commands.hpp"
#include "app/report/figures.hpp"
#include "app/report/html_report.hpp"
#include "core/study_store.hpp"

namespace preylab::app {

namespace {

namespace v = analysis;

struct LoadedStudy {
  v::StudyData data;
  std::string content_hash;
};

LoadedStudy load_study(const std::string& path) {
  auto opened = core::StudyStore::open(path, core::StudyStore::OpenMode::existing_only);
  if (!opened.ok()) {
    for (const auto& d : opened.errors())
      std::cerr << d.to_string() << '\n';
    throw CommandFailure(kExitInputRejected, "cannot use the study " + path);
  }
  const auto& store = opened.value();
  LoadedStudy loaded{v::gather(store->load_runs(), store->load_instances()), store->content_hash()};
  for (const auto& note : loaded.data.notes)
    std::cerr << "preylab: " << note << '\n';
  if (loaded.data.runs.empty())
    throw CommandFailure(kExitInputRejected, "the study " + path + " holds no valid run");
  return loaded;
}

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

// ---- analyze --------------------------------------------------------------------------------

struct AnalyzeOptions {
  std::string study;
  std::string source = "both";
  std::string out;
  std::uint64_t seed = 1;
  int resamples = 100000;
  bool pdf = false;
  HistogramFlags histogram;
};

void run_analyze(const AnalyzeOptions& o) {
  const LoadedStudy study = load_study(o.study);
  v::AnalysisOptions options;
  options.seed = o.seed;
  options.resamples = o.resamples;
  std::vector<v::AnalysisResult> results;
  for (auto source : {core::RunSource::sim, core::RunSource::real}) {
    if (o.source != "both" && o.source != core::to_string(source))
      continue;
    if (v::setups_of(study.data, source).empty())
      continue;
    results.push_back(v::analyze(study.data, source, options));
  }
  if (results.empty())
    throw CommandFailure(kExitInputRejected, "the study holds no valid " + o.source + " run");
  std::vector<const v::AnalysisResult*> analyses;
  for (const auto& r : results)
    analyses.push_back(&r);
  const v::ResultsProvenance provenance{"analyze", study.content_hash, o.seed, o.resamples,
                                        o.source};
  report::ensure_rendering();
  const auto figures = report::analysis_figures(analyses, o.histogram.options());
  const std::string html = report::analysis_html(study.data, analyses, figures, provenance);
  const std::string error =
      report::write_report(o.out, html, figures, v::analysis_tables(study.data, analyses),
                           v::analysis_results_json(study.data, analyses, provenance), o.pdf);
  if (!error.empty())
    throw CommandFailure(kExitInputRejected, error);
  for (const auto& r : results) {
    for (const auto& f : r.friedman) {
      if (f.scope != "all")
        continue;
      std::cout << core::to_string(f.source) << ' ' << v::metric_name(f.metric)
                << ": Friedman X2 = " << f.statistic << ", df = " << f.df << ", p = " << f.p_value
                << ", " << f.n_blocks << " blocks\n";
    }
  }
  std::cout << "report: " << o.out << "/index.html\n";
}

// ---- validate -------------------------------------------------------------------------------

struct ValidateOptions {
  std::string study;
  std::string out;
  std::uint64_t seed = 1;
  int resamples = 100000;
  int power_replicates = 200;
  std::vector<std::string> margins;
  bool pdf = false;
  HistogramFlags histogram;
};

void run_validate(const ValidateOptions& o) {
  v::ValidationOptions options;
  options.analysis.seed = o.seed;
  options.analysis.resamples = o.resamples;
  options.power_replicates = o.power_replicates;
  options.histogram = o.histogram.options();
  for (const std::string& m : o.margins) {
    const auto eq = m.find('=');
    const auto metric =
        eq == std::string::npos ? std::nullopt : v::metric_from_name(m.substr(0, eq));
    double value = 0.0;
    try {
      value = eq == std::string::npos ? 0.0 : std::stod(m.substr(eq + 1));
    } catch (const std::exception&) {
      value = -1.0;
    }
    if (!metric || !(value > 0.0)) {
      throw CommandFailure(
          kExitUsage,
          "--margin wants METRIC=VALUE with METRIC efficiency or captured_prey and "
          "VALUE > 0, got '" +
              m + "'");
    }
    options.margins[*metric] = value;
  }
  const LoadedStudy study = load_study(o.study);
  const v::ValidationResult result = v::validate(study.data, options);
  const v::ResultsProvenance provenance{"validate", study.content_hash, o.seed, o.resamples,
                                        "both"};
  report::ensure_rendering();
  const auto figures = report::validation_figures(result, options.histogram);
  const std::string html = report::validation_html(study.data, result, figures, provenance);
  const std::string error =
      report::write_report(o.out, html, figures, v::validation_tables(study.data, result),
                           v::validation_results_json(study.data, result, provenance), o.pdf);
  if (!error.empty())
    throw CommandFailure(kExitInputRejected, error);
  for (const auto& s : result.verdicts) {
    std::cout << s.scope << ": " << s.verdict_text << '\n';
    if (s.scope == "overall")
      continue;
    for (const auto& reason : s.reasons)
      std::cout << "  - " << reason << '\n';
  }
  std::cout << "report: " << o.out << "/index.html\n";
}

// ---- histogram ------------------------------------------------------------------------------

struct HistogramCommandOptions {
  std::string study;
  std::string setup;
  std::string source = "sim";
  std::vector<std::string> strategies;
  std::string format;
  std::string out;
  HistogramFlags histogram;
};

void run_histogram(const HistogramCommandOptions& o) {
  const auto setup = core::Setup::from_key(o.setup);
  if (!setup)
    throw CommandFailure(kExitUsage,
                         "--setup wants SIZExPROBABILITY such as 4x0.01, got '" + o.setup + "'");
  std::string format = o.format;
  if (format.empty()) {
    const auto dot = o.out.rfind('.');
    format = dot == std::string::npos ? "" : o.out.substr(dot + 1);
  }
  if (format != "svg" && format != "png" && format != "pdf" && format != "csv") {
    throw CommandFailure(kExitUsage, "--format must be svg, png, pdf or csv");
  }
  const LoadedStudy study = load_study(o.study);
  std::vector<core::RunSource> sources;
  if (o.source == "sim" || o.source == "both")
    sources.push_back(core::RunSource::sim);
  if (o.source == "real" || o.source == "both")
    sources.push_back(core::RunSource::real);
  std::set<std::string> wanted(o.strategies.begin(), o.strategies.end());
  for (const auto& s : wanted) {
    if (std::find(study.data.strategies.begin(), study.data.strategies.end(), s) ==
        study.data.strategies.end()) {
      throw CommandFailure(kExitInputRejected, "the study has no strategy '" + s + "'");
    }
  }
  // The axis is shared by every strategy and source of the setup, whatever is drawn.
  std::vector<std::vector<double>> all;
  std::map<std::pair<core::RunSource, std::string>, std::pair<std::vector<double>, int>> cells;
  for (const auto& run : study.data.runs) {
    if (run.setup != *setup)
      continue;
    all.push_back(run.rest_equivalents_s);
    if (std::find(sources.begin(), sources.end(), run.source) == sources.end())
      continue;
    if (!wanted.empty() && !wanted.contains(run.strategy))
      continue;
    auto& cell = cells[{run.source, run.strategy}];
    cell.first.insert(cell.first.end(), run.rest_equivalents_s.begin(),
                      run.rest_equivalents_s.end());
    ++cell.second;
  }
  if (cells.empty()) {
    throw CommandFailure(kExitInputRejected,
                         "no valid " + o.source + " run of setup " + setup->key() +
                             (wanted.empty() ? "" : " for the strategies asked"));
  }
  const v::HistogramAxis axis = v::shared_axis(all, o.histogram.options());
  std::vector<v::Histogram> histograms;
  std::map<std::string, int> series;
  for (const auto& s : study.data.strategies)
    series.try_emplace(s, static_cast<int>(series.size()));
  report::HistogramFigure figure;
  figure.axis = axis;
  figure.relative = sources.size() > 1;
  std::set<std::string> strategies_drawn;
  for (const auto& [key, cell] : cells)
    strategies_drawn.insert(key.second);
  // Side by side: sources in columns when both, else the strategies in one row.
  figure.columns = sources.size() > 1 ? 2 : static_cast<int>(strategies_drawn.size());
  figure.title =
      "Specialization, setup " + setup->key() +
      (sources.size() > 1 ? ", sim vs real (fraction of robots)" : " (" + o.source + ")");
  for (const auto& strategy : strategies_drawn) {
    for (auto source : sources) {
      const auto it = cells.find({source, strategy});
      v::Histogram h =
          v::bin_values(it == cells.end() ? std::vector<double>{} : it->second.first, axis);
      h.source = source;
      h.setup = *setup;
      h.strategy = strategy;
      h.runs = it == cells.end() ? 0 : it->second.second;
      figure.panels.push_back(report::HistogramPanel{
          strategy + (sources.size() > 1 ? " " + core::to_string(source) : ""), h.counts, h.robots,
          h.runs, series[strategy]});
      histograms.push_back(std::move(h));
    }
  }
  if (format == "csv") {
    std::ofstream out(o.out, std::ios::binary);
    v::write_histogram_csv(out, histograms);
    if (!out)
      throw CommandFailure(kExitInputRejected, "cannot write " + o.out);
  } else {
    report::ensure_rendering();
    const auto image = format == "svg"   ? report::ImageFormat::svg
                       : format == "png" ? report::ImageFormat::png
                                         : report::ImageFormat::pdf;
    const std::string error = report::write_figure(figure, o.out, image);
    if (!error.empty())
      throw CommandFailure(kExitInputRejected, error);
  }
  std::cerr << "preylab: wrote " << o.out << " (" << histograms.size() << " histograms, "
            << axis.bins() << " bins of " << axis.bin_width_s << " s from " << axis.low_s << " to "
            << axis.high_s << " s)\n";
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
    cmd->add_option("--study", o->study, "Study file")->required();
    cmd->add_option("--source", o->source, "Runs to analyse: sim, real or both (default both)")
        ->check(CLI::IsMember({"sim", "real", "both"}));
    cmd->add_option("--out", o->out, "Output folder")->required();
    cmd->add_option("--seed", o->seed, "Seed of every Monte Carlo test (default 1)");
    cmd->add_option(
           "--resamples", o->resamples,
           "Monte Carlo resamples per pairwise test with more than 20 pairs (default 100000)")
        ->check(CLI::Range(100, 100000000));
    cmd->add_flag("--pdf", o->pdf, "Also write every figure as PDF");
    o->histogram.add_to(cmd);
    cmd->callback([o] { run_analyze(*o); });
  }
  {
    auto o = std::make_shared<ValidateOptions>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Sim-vs-real validation for every setup with real runs, matched on instances: decision "
        "agreement with design floors, matched-instance discrepancy with equivalence margins, "
        "effect "
        "sizes, rank agreement, histogram distances (permuting whole experiments) and the real "
        "runs "
        "needed for 80 % power. Prints a verdict per setup and overall (not invalidated, "
        "contradicted, or inconclusive at this N) and writes the report folder as analyze does.");
    cmd->add_option("--study", o->study, "Study file")->required();
    cmd->add_option("--out", o->out, "Output folder")->required();
    cmd->add_option("--seed", o->seed, "Seed of every Monte Carlo step (default 1)");
    cmd->add_option("--resamples", o->resamples, "Monte Carlo resamples per test (default 100000)")
        ->check(CLI::Range(100, 100000000));
    cmd->add_option("--power-replicates", o->power_replicates,
                    "Pseudo-real experiments per candidate N in the power search (default 200)")
        ->check(CLI::Range(10, 100000));
    cmd->add_option("--margin", o->margins,
                    "Equivalence margin to test, METRIC=VALUE (efficiency in prey per duty hour, "
                    "captured_prey in prey per run); repeatable");
    cmd->add_flag("--pdf", o->pdf, "Also write every figure as PDF");
    o->histogram.add_to(cmd);
    cmd->callback([o] { run_validate(*o); });
  }
  {
    auto o = std::make_shared<HistogramCommandOptions>();
    CLI::App* cmd = app.add_subcommand(
        "histogram",
        "Export one specialization histogram (final 1/P_l, WINT, Task Time in seconds) or a "
        "side-by-side set for a paper. The axis is shared by every strategy and source of the "
        "setup.");
    cmd->add_option("--study", o->study, "Study file")->required();
    cmd->add_option("--setup", o->setup, "Setup, e.g. 4x0.01")->required();
    cmd->add_option("--source", o->source, "sim, real or both (side by side; default sim)")
        ->check(CLI::IsMember({"sim", "real", "both"}));
    cmd->add_option("--strategy", o->strategies, "Strategies to draw (repeatable; default all)");
    cmd->add_option("--format", o->format, "svg, png, pdf or csv (default: from --out's extension)")
        ->check(CLI::IsMember({"svg", "png", "pdf", "csv"}));
    cmd->add_option("--out", o->out, "Output file")->required();
    o->histogram.add_to(cmd);
    cmd->callback([o] { run_histogram(*o); });
  }
}

}  // namespace preylab::app
