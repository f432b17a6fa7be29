#pragma once
// The study as every analysing use case reads it: its valid runs reduced to records, and the
// content hash its reports carry (no Qt).
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "core/diagnostic.hpp"
#include "core/study_store.hpp"

namespace preylab::usecases {

struct StudyInput {
  analysis::StudyData data;  // data.notes: runs left out and why, for the caller to show
  std::string content_hash;
};

// The study `store` (opened from `path`, the name messages use). Fails when it holds no valid
// run.
[[nodiscard]] core::Expected<StudyInput> load_study(const core::StudyStore& store,
                                                    const std::string& path);

// A failure of a use case: its causes (file:line diagnostics) and, last, the summary a person
// reads first (no position). With no causes, the summary alone.
[[nodiscard]] std::vector<core::Diagnostic> failure(std::vector<core::Diagnostic> causes,
                                                    const std::string& code,
                                                    const std::string& summary);

}  // namespace preylab::usecases
