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
#include "core/validation_ledger.hpp"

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
// `validate`: everything analysis_results_json has for sim and real, plus the validation arrays,
// the design, the study's looks (validation_looks with `ledger`, what the study recorded before
// this validation) and the members of the design that decided.
[[nodiscard]] nlohmann::json validation_results_json(
    const StudyData& data, const ValidationResult& result, const ResultsProvenance& provenance,
    const core::ValidationLedger& ledger = core::ValidationLedger{});
// The same from the looks validation_looks gave (so a caller that has them does not rebuild them).
[[nodiscard]] nlohmann::json validation_results_json(const StudyData& data,
                                                     const ValidationResult& result,
                                                     const ResultsProvenance& provenance,
                                                     const std::vector<LookSummary>& looks);

// The study's looks as this validation sees them (docs/results-json.md, "looks[]"): every look
// the study recorded, then this validation's own when it adds one (is_new, recorded_at empty:
// the store sets the time when the look is recorded, after the report is written). The anytime
// design lists its replay's looks; the fixed design the ledger's looks, then its own one look
// (a fixed validation is always a look of its own). A look without verdicts of its own (one that
// formed no unit) takes them from its record's summary_json.
[[nodiscard]] std::vector<LookSummary> validation_looks(const StudyData& data,
                                                        const ValidationResult& result,
                                                        const core::ValidationLedger& ledger);
// This validation's own look among `looks` (is_new), or nullptr when it adds none.
[[nodiscard]] const LookSummary* new_look_of(const std::vector<LookSummary>& looks);
// A look as results.json's looks[] has it; `with_time` adds recorded_at and is_new (a look
// record's summary_json has neither: the store keeps the time, and a record is never new).
[[nodiscard]] nlohmann::json look_json(const LookSummary& look, bool with_time = true);
// The record of a fixed-design validation's look (design "fixed", no cells, its verdicts as
// summary_json); nullopt when `looks` has no new fixed look.
[[nodiscard]] std::optional<core::ValidationLookRecord> fixed_look_record(
    const std::vector<LookSummary>& looks);
// A fixed-design member at its one look: this validation's new look (look 1, no lab runs per cell
// when there is none), its cells and its interval.
[[nodiscard]] SequencePoint fixed_member_point(const MemberEvidence& member,
                                               const std::vector<LookSummary>& looks);
// The members of the design that decided (docs/results-json.md, "members"): the anytime
// design's with their confidence-sequence paths, the fixed design's with their one interval.
[[nodiscard]] nlohmann::json members_json(const ValidationResult& result,
                                          const std::vector<LookSummary>& looks);

// The `emulated` column of a row: TRUE when a run behind it is emulated (the simulator's lab
// profile), so the row is never presented as real. `setup` / `strategy` narrow the runs to the
// row's cell when given.
[[nodiscard]] bool emulated_in(const StudyData& data, core::RunSource source,
                               const std::optional<core::Setup>& setup = std::nullopt,
                               const std::optional<std::string>& strategy = std::nullopt);

// Tidy tables by file name ("friedman.csv", ...): written as CSV (core::csv_text: header row, "NA"
// for missing values), shown as they are by the desktop app.
[[nodiscard]] std::map<std::string, core::Table> analysis_tables(
    const StudyData& data, const std::vector<const AnalysisResult*>& analyses);
// histograms.csv: one row per bin, with source, emulated and setup columns as every table.
[[nodiscard]] core::Table histogram_table(const StudyData& data,
                                          const std::vector<Histogram>& histograms);
// run_metrics.csv: one row per valid run of the analysed sources.
[[nodiscard]] core::Table run_metrics_table(const StudyData& data);
// Also looks.csv (one row per look and scope) and members.csv (one row per member and look of
// its path).
[[nodiscard]] std::map<std::string, core::Table> validation_tables(
    const StudyData& data, const ValidationResult& result,
    const std::vector<LookSummary>& looks = {});

}  // namespace preylab::analysis
