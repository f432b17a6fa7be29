#pragma once
// `preylab analyze` and the desktop app's analysis view: the thesis' analysis of a study's runs
// of one source or both (Friedman, pairwise permutation tests with Holm's correction, capture
// tables, specialization histograms). No Qt.
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "core/diagnostic.hpp"
#include "usecases/study.hpp"

namespace preylab::usecases {

struct AnalyzeRequest {
  // The runs of other sources are left out of everything (tables, counts, figures), not only of
  // the tests; none = both.
  std::optional<core::RunSource> source;
  analysis::AnalysisOptions options;  // progress counts over both sources' tests
};

struct Analysis {
  StudyInput study;    // restricted to the source asked
  std::string source;  // "sim", "real" or "both", as results.json's provenance names it
  analysis::AnalysisOptions options;
  std::vector<analysis::AnalysisResult> analyses;  // one per source analysed, sim first
  [[nodiscard]] std::vector<const analysis::AnalysisResult*> pointers() const;
};

// The analyses as the report writers take them (analysis_results_json, analysis_tables, ...).
[[nodiscard]] std::vector<const analysis::AnalysisResult*> pointers_of(
    const std::vector<analysis::AnalysisResult>& analyses);

// Fails when the study holds no valid run of the source asked. Throws analysis::Cancelled when
// options.cancel is set.
[[nodiscard]] core::Expected<Analysis> analyze(StudyInput study, const AnalyzeRequest& request);

}  // namespace preylab::usecases
