#pragma once
// `preylab export`: the study's runs, robots or events as a tidy table for R and pandas
// (docs/formats.md, "Tidy tables"), of the runs a selection chooses. The CLI writes it as CSV or
// JSON. No Qt.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/metrics.hpp"
#include "core/model.hpp"
#include "core/study_store.hpp"
#include "core/table.hpp"
#include "usecases/run_selection.hpp"

namespace preylab::usecases {

enum class ExportTable { runs, robots, events };
// "runs", "robots" or "events"; nullopt for any other name.
[[nodiscard]] std::optional<ExportTable> export_table_from_name(const std::string& name);

struct ExportRequest {
  ExportTable table = ExportTable::runs;
  RunSelection selection;
};
[[nodiscard]] core::Table export_table(const core::StudyStore& store, const ExportRequest& request);

// The tables themselves: every row starts with the columns that say which run it belongs to.
[[nodiscard]] core::Table runs_table(const std::vector<core::Run>& runs,
                                     const std::map<std::string, core::Instance>& instances);
[[nodiscard]] core::Table robots_table(const std::vector<core::Run>& runs);
// `value`: a prey index for gripped/deposited, the learned parameter (in the unit
// `parameter_kind` names) for parameter events, NA otherwise.
[[nodiscard]] core::Table events_table(const std::vector<core::Run>& runs);

// The learned parameter in the column of its unit: a probability per second or seconds, never
// both in one column; NA in the other.
[[nodiscard]] core::Cell final_parameter_of_kind(const core::Run& run,
                                                 const core::RobotFinalParameter& f,
                                                 core::ParameterKind kind);

}  // namespace preylab::usecases
