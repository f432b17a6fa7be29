#pragma once
// results.json (docs/results-json.md) and the tidy CSV tables of `analyze` and `validate`.
// Nothing here depends on time or thread count: the same study and seed give the same bytes.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "analysis/validation.hpp"
#include "core/table.hpp"

namespace preylab::analysis {

inline constexpr int kResultsSchemaVersion = 1;

struct ResultsProvenance {
  std::string command;             // "analyze" or "validate"
  std::string study_content_hash;  // StudyStore::content_hash()
  std::uint64_t seed = 1;
  int resamples = 100000;
  std::string source;  // analyze: "sim", "real" or "both"
};

// Summary of the study's runs as the analysis saw them (counts, strategies, setups, lab sessions).
[[nodiscard]] nlohmann::json study_summary_json(const StudyData& data);

// `analyze`: the analyses of the given sources (one or two entries).
[[nodiscard]] nlohmann::json analysis_results_json(
    const StudyData& data, const std::vector<const AnalysisResult*>& analyses,
    const ResultsProvenance& provenance);
// `validate`: everything analysis_results_json has for sim and real, plus the validation arrays.
[[nodiscard]] nlohmann::json validation_results_json(const StudyData& data,
                                                     const ValidationResult& result,
                                                     const ResultsProvenance& provenance);

// The `emulated` column of a row: TRUE when a run behind it is emulated (the simulator's lab
// profile), so the row is never presented as real. `setup` / `strategy` narrow the runs to the
// row's cell when given.
[[nodiscard]] bool emulated_in(const StudyData& data, core::RunSource source,
                               const std::optional<core::Setup>& setup = std::nullopt,
                               const std::optional<std::string>& strategy = std::nullopt);

// Tidy CSV tables by file name ("friedman.csv", ...), header row, "NA" for missing values.
[[nodiscard]] std::map<std::string, std::string> analysis_tables(
    const StudyData& data, const std::vector<const AnalysisResult*>& analyses);
// histograms.csv: one row per bin, with source, emulated and setup columns as every table.
[[nodiscard]] core::Table histogram_table(const StudyData& data,
                                          const std::vector<Histogram>& histograms);
// run_metrics.csv: one row per valid run of the analysed sources.
[[nodiscard]] core::Table run_metrics_table(const StudyData& data);
[[nodiscard]] std::map<std::string, std::string> validation_tables(const StudyData& data,
                                                                   const ValidationResult& result);

}  // namespace preylab::analysis
