#pragma once
// `preylab validate` and the desktop app's validation view: sim against real on matched
// instances (docs/validation.md), with the study's looks. Three steps, because the look is
// recorded only once the report is written: validation_options (the study's rules for this
// validation), validate (the computation), record_look (what the study remembers). No Qt.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/anytime_validation.hpp"
#include "analysis/validation.hpp"
#include "core/diagnostic.hpp"
#include "core/study_store.hpp"
#include "usecases/study.hpp"

namespace preylab::usecases {

struct ValidateRequest {
  // Seed, resamples, threads, design, histogram options, progress, and the margins asked for
  // (options.margins, options.effect_margins); options.ledger is read from the study.
  analysis::ValidationOptions options;
  // The margins as the person gave them ("efficiency=5%"), for messages, by option.
  std::map<analysis::Metric, std::string> margins_given;         // --margin
  std::map<analysis::Metric, std::string> effect_margins_given;  // --effect-margin
};

// The options this validation of the study runs with: the study's looks, the margins it fixed
// at each member's first look (a metric not asked keeps the study's rule). Fails when the study's
// looks cannot be read, when --design fixed follows a recorded look, or when a margin asked
// differs from the one the study fixed.
[[nodiscard]] core::Expected<analysis::ValidationOptions> validation_options(
    const core::StudyStore& store, const std::string& path, ValidateRequest request);

struct Validation {
  StudyInput study;
  analysis::ValidationOptions options;
  analysis::ValidationResult result;
  // The study's looks as this validation sees them (analysis::validation_looks).
  std::vector<analysis::LookSummary> looks;
};
// Throws analysis::Cancelled when options.progress's caller cancels.
[[nodiscard]] Validation validate(StudyInput study, analysis::ValidationOptions options);

// What became of this validation's look in the study: `look` the number recorded, nullopt when
// nothing was (no new look).
struct LookRecording {
  std::optional<int> look;
  int cells = 0;    // matched cells the look added (anytime)
  int margins = 0;  // members whose margin it fixed (anytime)
};
// Records the look (anytime: its new cells and the margins it fixed; fixed: a look without cells,
// so that no later validation uses it again), from a validation's result and looks. `report`
// names what was written before, for the failure's message.
[[nodiscard]] core::Expected<LookRecording> record_look(
    core::StudyStore& store, const analysis::ValidationResult& result,
    const std::vector<analysis::LookSummary>& looks, const std::string& report);

}  // namespace preylab::usecases
