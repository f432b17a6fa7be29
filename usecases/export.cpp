#include "usecases/export.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <utility>

namespace preylab::usecases {

using core::Cell;
using core::Table;

namespace {

std::string files_text(const core::Run& run) {
  std::string out;
  for (const auto& file : run.provenance.files)
    out += (out.empty() ? "" : ";") + file.path;
  return out;
}

// The columns that say which run a row belongs to, first in every table of `export` (one set
// of names: docs/formats.md, "Tidy tables"), then the table's own.
Table run_table(std::vector<std::string> own_columns) {
  std::vector<std::string> columns = {
      "run_id",   "source",         "emulated",    "setup", "colony_size", "prey_probability_per_s",
      "strategy", "parameter_kind", "instance_id", "seed"};
  columns.insert(columns.end(), own_columns.begin(), own_columns.end());
  return Table(std::move(columns));
}

void add_run_row(Table& table, const core::Run& run, std::vector<Cell> own_cells) {
  std::vector<Cell> row = {Cell::of(run.id),
                           Cell::of(core::to_string(run.source)),
                           Cell::of_bool(run.emulated),
                           Cell::of(run.setup.key()),
                           Cell::of_int(run.setup.colony_size),
                           Cell::of(run.setup.prey_probability),
                           Cell::of(run.strategy),
                           Cell::of(core::to_string(run.parameter_kind)),
                           Cell::of(run.instance_id),
                           Cell::of_optional(run.seed)};
  row.insert(row.end(), std::make_move_iterator(own_cells.begin()),
             std::make_move_iterator(own_cells.end()));
  table.add(std::move(row));
}

}  // namespace

Table runs_table(const std::vector<core::Run>& runs,
                 const std::map<std::string, core::Instance>& instances) {
  Table t =
      run_table({"run_index", "duration_s", "status", "discard_reason", "session_date", "operator",
                 "robots", "retrieved_prey", "appeared_prey", "colony_duty_time_s",
                 "efficiency_prey_per_duty_h", "capture_ratio", "warnings", "source_files"});
  for (const auto& run : runs) {
    auto it = instances.find(run.instance_id);
    const auto m =
        it != instances.end() ? core::compute_run_metrics(run, it->second) : core::RunMetrics{};
    add_run_row(
        t, run,
        {Cell::of_optional(run.run_index), Cell::of(static_cast<double>(run.duration_ms) / 1000.0),
         Cell::of(core::to_string(run.status)), Cell::of_text_or_missing(run.discard_reason),
         Cell::of_text_or_missing(run.session_date), Cell::of_text_or_missing(run.operator_name),
         Cell::of_int(static_cast<std::int64_t>(run.robots.size())), Cell::of_int(m.retrieved_prey),
         it != instances.end() ? Cell::of_int(m.appeared_prey) : Cell::missing(),
         Cell::of(m.colony_duty_time_s), Cell::of(m.efficiency_prey_per_duty_h),
         it != instances.end() ? Cell::of(m.capture_ratio) : Cell::missing(),
         // Warnings only: notes are facts (lost RCX records), not problems.
         Cell::of_int(static_cast<std::int64_t>(
             std::count_if(run.warnings.begin(), run.warnings.end(),
                           [](const auto& w) { return w.severity != core::Severity::note; }))),
         Cell::of(files_text(run))});
  }
  return t;
}

Table robots_table(const std::vector<core::Run>& runs) {
  Table t = run_table({"status", "robot", "label", "trials", "successes", "failures",
                       "leave_probability_per_s", "rest_time_s", "rest_equivalent_s"});
  for (const auto& run : runs) {
    const auto finals = core::final_parameters(run);
    for (std::size_t i = 0; i < finals.size(); ++i) {
      const auto& f = finals[i];
      add_run_row(t, run,
                  {Cell::of(core::to_string(run.status)), Cell::of_int(f.robot),
                   Cell::of_text_or_missing(run.robots[i].label), Cell::of_int(f.trials),
                   Cell::of_int(f.successes), Cell::of_int(f.failures),
                   final_parameter_of_kind(run, f, core::ParameterKind::leave_probability_per_s),
                   final_parameter_of_kind(run, f, core::ParameterKind::rest_time_s),
                   Cell::of_optional(f.rest_equivalent_s)});
    }
  }
  return t;
}

// `value`: a prey index for gripped/deposited, the learned parameter (in the unit
// `parameter_kind` names) for parameter events, NA otherwise.
Table events_table(const std::vector<core::Run>& runs) {
  Table t = run_table({"t_s", "robot", "kind", "value"});
  for (const auto& run : runs) {
    for (const auto& e : run.events) {
      add_run_row(t, run,
                  {Cell::of(static_cast<double>(e.t_ms) / 1000.0), Cell::of_int(e.robot),
                   Cell::of(core::to_string(e.kind)), Cell::of(e.value)});
    }
  }
  return t;
}

std::optional<ExportTable> export_table_from_name(const std::string& name) {
  if (name == "runs")
    return ExportTable::runs;
  if (name == "robots")
    return ExportTable::robots;
  if (name == "events")
    return ExportTable::events;
  return std::nullopt;
}

Table export_table(const core::StudyStore& store, const ExportRequest& request) {
  const std::vector<core::Run> runs = select_runs(store, request.selection);
  switch (request.table) {
    case ExportTable::runs: {
      std::map<std::string, core::Instance> instances;
      for (auto& instance : store.load_instances())
        instances.emplace(instance.id, instance);
      return runs_table(runs, instances);
    }
    case ExportTable::robots:
      return robots_table(runs);
    case ExportTable::events:
      return events_table(runs);
  }
  return runs_table(runs, {});
}

// The learned parameter in the column of its unit: a probability per second or seconds, never
// both in one column; NA in the other.
Cell final_parameter_of_kind(const core::Run& run, const core::RobotFinalParameter& f,
                             core::ParameterKind kind) {
  return run.parameter_kind == kind ? Cell::of_optional(f.final_parameter) : Cell::missing();
}

}  // namespace preylab::usecases
