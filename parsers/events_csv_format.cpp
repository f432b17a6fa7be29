// Generic event CSV: one row per event, rows grouped by run_id, run metadata repeated on every
// row. For other simulators' logs. Grammar: docs/formats.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <set>

#include "core/table.hpp"
#include "parsers/formats.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

using detail::quote_text;

namespace {

constexpr std::string_view kHeader =
    "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,seed,"
    "duration_s,t_ms,robot,event,value";
constexpr int kColumns = 13;
constexpr const char* kColumnNames[kColumns] = {
    "run_id",         "source",      "colony_size", "prey_probability", "strategy",
    "parameter_kind", "instance_id", "seed",        "duration_s",       "t_ms",
    "robot",          "event",       "value"};
constexpr std::string_view kSourceRunIdKey = "source_run_id";  // Run::parameters key

struct CsvField {
  std::string text;
  int column = 0;
};

// RFC 4180 fields of one line (quoted fields may contain commas and doubled quotes, not line
// breaks). Returns false with the column of the problem on a malformed quote.
bool split_csv(std::string_view line, std::vector<CsvField>& fields, int& bad_column) {
  fields.clear();
  std::size_t i = 0;
  for (;;) {
    CsvField field;
    field.column = static_cast<int>(i) + 1;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) {
          bad_column = field.column;
          return false;
        }
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field.text += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field.text += line[i++];
      }
      if (i < line.size() && line[i] != ',') {
        bad_column = static_cast<int>(i) + 1;
        return false;
      }
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      field.text = std::string(detail::trim(line.substr(i, end - i)));
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= line.size())
      return true;
    ++i;                       // the comma
    if (fields.size() > 64) {  // far more than the 13 columns: stop early on junk
      bad_column = static_cast<int>(i);
      return false;
    }
  }
}

// core's quoter; line breaks become blanks first because the events CSV reader is line-based.
std::string csv_field(const std::string& text) {
  std::string one_line = text;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  std::replace(one_line.begin(), one_line.end(), '\r', ' ');
  return core::csv_field(one_line);
}

bool is_missing(const std::string& text) {
  return text.empty() || text == "NA";
}

struct RunMeta {
  core::RunSource source = core::RunSource::sim;
  core::Setup setup;
  std::string strategy;
  std::optional<core::ParameterKind> parameter_kind;
  std::string instance_id;
  std::optional<std::uint64_t> seed;
  core::Millis duration_ms = 0;
  friend bool operator==(const RunMeta&, const RunMeta&) = default;
};

}  // namespace

void write_events_csv(std::ostream& out, const std::vector<core::Run>& runs) {
  std::string text(kHeader);
  text += '\n';
  // Runs are told apart by run_id alone, and two runs may share a key (e.g. the same
  // setup/strategy/instance/seed with other durations): keep each written run_id unique.
  std::set<std::string> used_ids;
  for (const auto& run : runs) {
    const auto source_id = run.parameters.find(std::string(kSourceRunIdKey));
    std::string run_id = source_id != run.parameters.end() ? source_id->second
                         : run.id.empty()                  ? core::run_key(run)
                                                           : run.id;
    if (run_id.empty())
      run_id = core::run_key(run);
    for (int n = 2; used_ids.count(run_id) != 0; ++n) {
      run_id = (source_id != run.parameters.end() ? source_id->second : run.id) + "#" +
               std::to_string(n);
    }
    used_ids.insert(run_id);
    const std::string prefix = csv_field(run_id) + ',' + core::to_string(run.source) + ',' +
                               std::to_string(run.setup.colony_size) + ',' +
                               detail::format_double(run.setup.prey_probability) + ',' +
                               csv_field(run.strategy) + ',' + core::to_string(run.parameter_kind) +
                               ',' + csv_field(run.instance_id) + ',' +
                               (run.seed ? std::to_string(*run.seed) : std::string("NA")) + ',' +
                               detail::format_seconds(run.duration_ms) + ',';
    for (const auto& event : run.events) {
      text += prefix;
      text += std::to_string(event.t_ms) + ',' + std::to_string(event.robot) + ',' +
              core::to_string(event.kind) + ',';
      text += std::isnan(event.value) ? std::string("NA") : detail::format_double(event.value);
      text += '\n';
    }
    if (text.size() > (1u << 20)) {
      out << text;
      text.clear();
    }
  }
  out << text;
}

core::Expected<std::vector<core::Run>> parse_events_csv(std::istream& in,
                                                        const std::string& file_name,
                                                        const Progress& progress) {
  std::vector<core::Diagnostic> diagnostics;
  detail::DiagnosticSink sink(diagnostics, file_name);
  detail::LineReader reader(in, progress, &sink);
  std::string_view line;

  bool have_header = false;
  while (reader.next(line)) {
    if (detail::is_blank(line))
      continue;
    const std::string_view header = detail::trim(line);
    if (header != kHeader) {
      sink.error(reader.line_number(), 1, "unknown-format",
                 "expected the event CSV header \"" + std::string(kHeader) + "\", found " +
                     quote_text(header));
    } else {
      have_header = true;
    }
    break;
  }
  if (!have_header) {
    if (reader.cancelled()) {
      sink.error(reader.line_number(), 0, "cancelled", "parse cancelled");
    } else if (!sink.has_error()) {
      sink.error(reader.line_number(), 0, "empty-file",
                 "expected an event CSV header, found an empty file");
    }
    sink.finish();
    return diagnostics;
  }

  std::vector<core::Run> runs;
  std::vector<RunMeta> metas;
  std::vector<std::string> run_ids;
  std::set<std::string> finished;
  std::vector<core::Millis> previous_t;
  std::vector<CsvField> fields;
  while (!sink.saturated() && reader.next(line)) {
    const int line_number = reader.line_number();
    if (detail::is_blank(line))
      continue;
    int bad_column = 0;
    if (!split_csv(line, fields, bad_column)) {
      sink.error(line_number, bad_column, "garbled-line",
                 "malformed CSV quoting or far too many columns");
      continue;
    }
    if (static_cast<int>(fields.size()) != kColumns) {
      sink.error(line_number, 1, "garbled-line",
                 "expected " + std::to_string(kColumns) + " columns, found " +
                     std::to_string(fields.size()));
      continue;
    }
    const auto bad = [&](int index, const std::string& what) {
      sink.error(line_number, fields[index].column, "bad-value",
                 "expected " + what + " in column " + kColumnNames[index] + ", found " +
                     quote_text(fields[index].text));
    };
    RunMeta meta;
    const std::string& run_id = fields[0].text;
    if (run_id.empty() || std::any_of(run_id.begin(), run_id.end(), [](char c) {
          return static_cast<unsigned char>(c) < 0x20 || c == 0x7F;
        })) {
      bad(0, "a run id without control characters");
      continue;
    }
    auto source = core::run_source_from_string(fields[1].text);
    if (!source) {
      bad(1, "sim or real");
      continue;
    }
    meta.source = *source;
    if (!detail::parse_integer(std::string_view(fields[2].text), meta.setup.colony_size) ||
        meta.setup.colony_size < 1 || meta.setup.colony_size > 10000) {
      bad(2, "a colony size from 1 to 10000");
      continue;
    }
    if (!detail::parse_finite_double(fields[3].text, meta.setup.prey_probability) ||
        !(meta.setup.prey_probability > 0.0 && meta.setup.prey_probability <= 1.0)) {
      bad(3, "a probability per second in (0, 1]");
      continue;
    }
    meta.strategy = fields[4].text;
    if (!detail::is_identifier(meta.strategy)) {
      bad(4, "a strategy id without blanks");
      continue;
    }
    if (!is_missing(fields[5].text)) {
      meta.parameter_kind = core::parameter_kind_from_string(fields[5].text);
      if (!meta.parameter_kind) {
        bad(5, "leave_probability_per_s, rest_time_s or NA");
        continue;
      }
    } else if (!default_parameter_kind(meta.strategy)) {
      bad(5, "a parameter kind for the strategy " + quote_text(meta.strategy) + " (not built in)");
      continue;
    }
    meta.instance_id = fields[6].text;
    if (!detail::is_identifier(meta.instance_id)) {
      bad(6, "an instance id without blanks");
      continue;
    }
    if (!is_missing(fields[7].text)) {
      std::uint64_t seed = 0;
      if (!detail::parse_integer(std::string_view(fields[7].text), seed)) {
        bad(7, "an unsigned integer seed or NA");
        continue;
      }
      meta.seed = seed;
    }
    if (!detail::parse_seconds_ms(fields[8].text, meta.duration_ms) || meta.duration_ms <= 0) {
      bad(8, "a positive duration in seconds (at most 3 decimals)");
      continue;
    }
    core::Event event;
    if (!detail::parse_integer(std::string_view(fields[9].text), event.t_ms) || event.t_ms < 0) {
      sink.error(line_number, fields[9].column, "bad-number",
                 "expected an integer time in ms, found " + quote_text(fields[9].text));
      continue;
    }
    if (!detail::parse_integer(std::string_view(fields[10].text), event.robot) || event.robot < 1 ||
        event.robot > meta.setup.colony_size) {
      sink.error(line_number, fields[10].column, "bad-robot",
                 "expected a robot number from 1 to colony_size " +
                     std::to_string(meta.setup.colony_size) + ", found " +
                     quote_text(fields[10].text));
      continue;
    }
    auto kind = core::event_kind_from_string(fields[11].text);
    if (!kind) {
      sink.error(line_number, fields[11].column, "bad-event-code",
                 "expected left_nest, prey_gripped, prey_deposited, gave_up, back_in_nest or "
                 "parameter, found " +
                     quote_text(fields[11].text));
      continue;
    }
    event.kind = *kind;
    event.value = std::numeric_limits<double>::quiet_NaN();
    const std::string& value = fields[12].text;
    if (event.kind == core::EventKind::parameter) {
      if (!detail::parse_finite_double(value, event.value)) {
        sink.error(line_number, fields[12].column, "bad-number",
                   "expected the parameter value, found " + quote_text(value));
        continue;
      }
    } else if (event.kind == core::EventKind::prey_gripped ||
               event.kind == core::EventKind::prey_deposited) {
      std::int64_t index = 0;
      if (!is_missing(value)) {
        if (!detail::parse_integer(std::string_view(value), index) || index < 0) {
          sink.error(line_number, fields[12].column, "bad-number",
                     "expected a prey index (integer >= 0) or NA, found " + quote_text(value));
          continue;
        }
        event.value = static_cast<double>(index);
      }
    } else if (!is_missing(value)) {
      sink.error(line_number, fields[12].column, "garbled-line",
                 "event " + fields[11].text + " carries no value, found " + quote_text(value));
      continue;
    }

    if (run_ids.empty() || run_ids.back() != run_id) {
      if (finished.count(run_id) != 0) {
        sink.error(line_number, 1, "run-not-grouped",
                   "rows of run " + quote_text(run_id) + " must be contiguous; it appeared before");
        continue;
      }
      if (!run_ids.empty())
        finished.insert(run_ids.back());
      run_ids.push_back(run_id);
      metas.push_back(meta);
      previous_t.push_back(std::numeric_limits<core::Millis>::min());
      core::Run run;
      run.source = meta.source;
      run.setup = meta.setup;
      run.strategy = meta.strategy;
      run.parameter_kind =
          meta.parameter_kind ? *meta.parameter_kind : *default_parameter_kind(meta.strategy);
      run.instance_id = meta.instance_id;
      run.seed = meta.seed;
      run.duration_ms = meta.duration_ms;
      for (int id = 1; id <= meta.setup.colony_size; ++id)
        run.robots.push_back(core::Robot{id, {}});
      runs.push_back(std::move(run));
    } else if (!(metas.back() == meta)) {
      sink.error(
          line_number, 1, "inconsistent-run",
          "run metadata (columns source..duration_s) differ from the run's first row for run " +
              quote_text(run_id));
      continue;
    }
    if (event.t_ms < previous_t.back()) {
      sink.warning(line_number, fields[9].column, "non-monotonic-time",
                   "time " + fields[9].text + " ms is before the previous event's " +
                       std::to_string(previous_t.back()) + " ms in run " + quote_text(run_id));
    }
    previous_t.back() = std::max(previous_t.back(), event.t_ms);
    runs.back().events.push_back(event);
  }
  if (reader.cancelled())
    sink.error(reader.line_number(), 0, "cancelled", "parse cancelled");
  sink.finish();
  if (sink.has_error())
    return diagnostics;

  const auto warnings = sink.warnings();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto& run = runs[i];
    detail::sort_events(run.events);
    run.id = core::run_key(run);
    if (run.id != run_ids[i])
      run.parameters.emplace(std::string(kSourceRunIdKey), run_ids[i]);
    for (const auto& w : warnings) {
      if (w.message.find("in run " + quote_text(run_ids[i])) != std::string::npos)
        run.warnings.push_back(w);
    }
  }
  return {std::move(runs), std::move(diagnostics)};
}

namespace detail {

int find_events_csv_line(std::string_view bytes, const core::Event& event, int occurrence) {
  const std::string kind = core::to_string(event.kind);
  int line_number = 0;
  std::size_t start = 0;
  while (start < bytes.size()) {
    std::size_t end = bytes.find('\n', start);
    if (end == std::string_view::npos)
      end = bytes.size();
    std::string_view line = bytes.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    // The last four columns (t_ms, robot, event, value) never hold a comma: split from the right.
    std::string_view fields[4];
    bool complete = true;
    for (int i = 3; i >= 0; --i) {
      const std::size_t comma = line.rfind(',');
      if (comma == std::string_view::npos) {
        complete = false;
        break;
      }
      fields[i] = line.substr(comma + 1);
      line = line.substr(0, comma);
    }
    core::Millis t = 0;
    int robot = 0;
    if (complete && fields[2] == kind && parse_integer(fields[0], t) && t == event.t_ms &&
        parse_integer(fields[1], robot) && robot == event.robot && occurrence-- == 0) {
      return line_number;
    }
  }
  return 0;
}

}  // namespace detail

}  // namespace preylab::parsers
