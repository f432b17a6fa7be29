#pragma once
// The self-contained HTML report of `analyze` and `validate`: figures inline as SVG, no network
// resource (a Content-Security-Policy forbids any), every string that comes from user files
// escaped. Also writes the report folder: figures/, tables/, results.json.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/results.hpp"
#include "app/report/figures.hpp"

namespace preylab::report {

// Escapes & < > " ' for HTML text and attribute values.
[[nodiscard]] std::string html_escape(const std::string& text);

struct ReportFigure {
  std::string name;     // file stem under figures/, e.g. "efficiency_sim"
  std::string caption;  // plain text (escaped when written)
  Figure figure;
  std::string csv;  // figure_table's CSV, written as figures/<name>.csv
};

[[nodiscard]] std::string analysis_html(
    const analysis::StudyData& data, const std::vector<const analysis::AnalysisResult*>& analyses,
    const std::vector<ReportFigure>& figures, const analysis::ResultsProvenance& provenance);
// `looks`: analysis::validation_looks (the Looks table, which look this validation is).
[[nodiscard]] std::string validation_html(const analysis::StudyData& data,
                                          const analysis::ValidationResult& result,
                                          const std::vector<ReportFigure>& figures,
                                          const analysis::ResultsProvenance& provenance,
                                          const std::vector<analysis::LookSummary>& looks = {});

// The design in words: "anytime: valid however often you validate" or "fixed-N: valid for one
// look".
[[nodiscard]] std::string design_text(analysis::ValidationDesign design);
// Which look a validation is: "look 3 of this study, 15 lab runs per cell", or "no new look: no
// lab run is new since look 2 (10 lab runs per cell), so the verdicts are those of look 2".
[[nodiscard]] std::string look_text(const std::vector<analysis::LookSummary>& looks);

// Figure file stems and captions name emulated runs "emulated" (source_label).
// The figures `analyze` draws: box plots per metric and source, a specialization grid per
// strategy and source, and the strategies side by side per setup.
[[nodiscard]] std::vector<ReportFigure> analysis_figures(
    const analysis::StudyData& data, const std::vector<const analysis::AnalysisResult*>& analyses,
    const analysis::HistogramOptions& histogram);
// `validate`: per scope the confidence sequences against the margin (sequences_<scope>; the
// fixed design's one interval per member), the analysis figures of sim and real, and sim vs
// real histograms per real setup (file stems keep the machine-readable "real"; captions say
// "lab" or "emulated").
[[nodiscard]] std::vector<ReportFigure> validation_figures(
    const analysis::StudyData& data, const analysis::ValidationResult& result,
    const analysis::HistogramOptions& histogram,
    const std::vector<analysis::LookSummary>& looks = {});

// Empty when `dir` can take a report: a new folder, or one holding an earlier report
// (index.html and results.json), which is replaced as a whole. Else what is wrong: an --out
// that looks like a file (report.html) or names one, or a folder of other files.
[[nodiscard]] std::string check_report_folder(const std::string& dir);
// Writes DIR/index.html, DIR/figures/<name>.svg and .png (and .pdf when `pdf`), DIR/tables/*.csv
// and DIR/results.json. Returns an error message, empty on success. The figures are drawn on
// `threads` threads (each figure into its own files, so the files do not depend on it).
// Everything is written into a temporary folder beside `dir`, which is then renamed into place,
// so a re-run never leaves stale files and a failure leaves the earlier report untouched.
[[nodiscard]] std::string write_report(const std::string& dir, const std::string& html,
                                       const std::vector<ReportFigure>& figures,
                                       const std::map<std::string, std::string>& tables,
                                       const nlohmann::json& results, bool pdf, int threads = 1);

}  // namespace preylab::report
