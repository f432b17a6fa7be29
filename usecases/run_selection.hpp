#pragma once
// Run selection and counting: which runs a command or a view works on, chosen by source, setup
// and strategy. Every command and view selects through here (no Qt).
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "core/model.hpp"
#include "core/study_store.hpp"

namespace preylab::usecases {

// Empty lists mean "all"; no source means both.
struct RunSelection {
  std::optional<core::RunSource> source;
  std::vector<core::Setup> setups;
  std::vector<core::StrategyId> strategies;

  [[nodiscard]] bool contains(core::RunSource run_source, const core::Setup& setup,
                              const core::StrategyId& strategy) const;
};

// "sim", "real" or "both" (both: no source); nullopt for any other text.
[[nodiscard]] std::optional<std::optional<core::RunSource>> source_choice(const std::string& text);

// The values a study holds, sorted, over every stored run (discarded runs included): what a
// selection may name.
struct StudyValues {
  std::vector<core::StrategyId> strategies;
  std::vector<core::Setup> setups;
};
[[nodiscard]] StudyValues study_values(const std::vector<core::RunSummary>& runs);
[[nodiscard]] StudyValues study_values(const core::StudyStore& store);

// The selected runs, in the store's order.
[[nodiscard]] std::vector<core::Run> select_runs(const core::StudyStore& store,
                                                 const RunSelection& selection);
[[nodiscard]] std::vector<core::Run> select_runs(std::vector<core::Run> runs,
                                                 const RunSelection& selection);

// The study's records restricted to one source: runs, setups and strategies of that source, and
// its discarded runs counted from the study's totals (never recounted from runs).
[[nodiscard]] analysis::StudyData select_source(analysis::StudyData data, core::RunSource source);

}  // namespace preylab::usecases
