#pragma once
// The one report pipeline of `preylab analyze` / `preylab validate` and of the GUI's analysis and
// validation views: analyse or validate → figures → tables → results.json (→ HTML when written).
// The CLI writes the Report to disk; the GUI shows it and writes it on request.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/results.hpp"
#include "analysis/validation.hpp"
#include "app/report/html_report.hpp"
#include "core/table.hpp"
#include "usecases/analyze.hpp"
#include "usecases/validate.hpp"

namespace preylab::report {

struct Report {
  analysis::StudyData data;
  analysis::ResultsProvenance provenance;
  std::vector<analysis::AnalysisResult> analyses;        // analyze: one per source analysed
  std::optional<analysis::ValidationResult> validation;  // validate
  // validate: the study's looks as this validation sees them (analysis::validation_looks):
  // the recorded ones, then this validation's own when it adds one.
  std::vector<analysis::LookSummary> looks;
  std::vector<ReportFigure> figures;
  std::map<std::string, core::Table> tables;  // tables/*.csv
  nlohmann::json results;                     // results.json
  int threads = 0;  // threads for writing the figures (0: all cores), from the options
  [[nodiscard]] std::vector<const analysis::AnalysisResult*> analysis_pointers() const;
};

// The report of an analysis (usecases::analyze): figures, tables and results.json.
[[nodiscard]] Report analysis_report(usecases::Analysis analysis,
                                     const analysis::HistogramOptions& histogram);
// The report of a validation (usecases::validate): figures, tables and results.json.
[[nodiscard]] Report validation_report(usecases::Validation validation);

// The self-contained index.html of the report.
[[nodiscard]] std::string report_html(const Report& report);
// Writes DIR/index.html, figures/, tables/ and results.json; returns an error, empty on success.
// Needs ensure_rendering().
[[nodiscard]] std::string write_report(const std::string& dir, const Report& report, bool pdf);

// What became of this validation's look in the study (usecases::record_look, after the report
// is written).
using usecases::LookRecording;

// What a person reads of the validation verdicts (the `validate` terminal output): which design
// decided and which look this is, per scope the verdict headline, then its reasons in plain
// words, the overall verdict, and what was recorded in the study.
[[nodiscard]] std::string verdict_summary_text(const Report& report,
                                               const LookRecording& recording = {});
// `validate --json`: the verdict summary as JSON (schema_version, design, looks[], members[],
// verdicts[], recorded_look); `index` is the report's index.html.
[[nodiscard]] nlohmann::json verdict_summary_json(const Report& report, const std::string& index,
                                                  const LookRecording& recording = {});
// `analyze --json`: schema_version, report, provenance, study, friedman[] and pairwise[].
[[nodiscard]] nlohmann::json analysis_summary_json(const Report& report, const std::string& index);

}  // namespace preylab::report
