// Simulator log: "# preylab-simlog 1", key/value header, "events", "<t_ms> <robot> <code>
// [value]" lines, "end <event_count>". The hot path of imports: lines are views into the
// reader's buffer and numbers go through std::from_chars. Grammar: docs/formats.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <set>

#include "parsers/formats.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

using detail::Field;
using detail::FieldCursor;
using detail::quote_text;

namespace {

constexpr std::string_view kMagic = "# preylab-simlog";
constexpr std::string_view kSimulatorKey = "simulator";  // stored in Run::parameters
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t kShortestEventLineBytes = 6;  // "0 1 L" and its line end

constexpr char kCodes[] = {'L', 'G', 'D', 'F', 'B', 'P'};  // EventKind order

std::optional<core::EventKind> kind_from_code(std::string_view code) {
  if (code.size() != 1)
    return std::nullopt;
  for (int i = 0; i < 6; ++i) {
    if (code[0] == kCodes[i])
      return static_cast<core::EventKind>(i);
  }
  return std::nullopt;
}

bool is_hex_sha256(std::string_view text) {
  return text.size() == 64 && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// A prey index written as an integer when it is one.
std::string format_event_value(double value) {
  if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return detail::format_double(value);
}

}  // namespace

void write_simlog(std::ostream& out, const core::Run& run) {
  std::string text;
  text.reserve(64 + run.events.size() * 16);
  text += std::string(kMagic) + " 1\n";
  if (auto it = run.parameters.find(std::string(kSimulatorKey)); it != run.parameters.end()) {
    text += "simulator " + it->second + '\n';
  }
  text += "strategy " + run.strategy + '\n';
  text += "parameter_kind " + core::to_string(run.parameter_kind) + '\n';
  text += "colony_size " + std::to_string(run.setup.colony_size) + '\n';
  text += "prey_probability " + detail::format_double(run.setup.prey_probability) + '\n';
  text += "instance_id " + run.instance_id + '\n';
  text += "instance_hash " + run.instance_hash + '\n';
  if (run.seed)
    text += "seed " + std::to_string(*run.seed) + '\n';
  if (run.run_index)
    text += "run_index " + std::to_string(*run.run_index) + '\n';
  text += "duration_s " + detail::format_seconds(run.duration_ms) + '\n';
  text += "status " + core::to_string(run.status) + '\n';
  if (run.status == core::RunStatus::discarded)
    text += "discard_reason " + run.discard_reason + '\n';
  for (const auto& [key, value] : run.parameters) {
    if (key != kSimulatorKey)
      text.append("param ").append(key).append(" ").append(value).append("\n");
  }
  text += "events\n";
  char buffer[32];  // an int64 needs at most 20 characters
  const auto append_integer = [&](auto number) {
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, number);
    text.append(buffer, ec == std::errc() ? end : buffer);
  };
  for (const auto& event : run.events) {
    append_integer(event.t_ms);
    text += ' ';
    append_integer(event.robot);
    text += ' ';
    text += kCodes[static_cast<int>(event.kind)];
    if (!std::isnan(event.value) && event.kind != core::EventKind::left_nest &&
        event.kind != core::EventKind::gave_up && event.kind != core::EventKind::back_in_nest) {
      text += ' ';
      text += event.kind == core::EventKind::parameter ? detail::format_double(event.value)
                                                       : format_event_value(event.value);
    }
    text += '\n';
    if (text.size() > (1u << 20)) {
      out << text;
      text.clear();
    }
  }
  text += "end " + std::to_string(run.events.size()) + '\n';
  out << text;
}

core::Expected<core::Run> parse_simlog(std::istream& in, const std::string& file_name,
                                       const Progress& progress) {
  std::vector<core::Diagnostic> diagnostics;
  detail::DiagnosticSink sink(diagnostics, file_name);
  detail::LineReader reader(in, progress, &sink);
  core::Run run;
  run.source = core::RunSource::sim;
  std::string_view line;

  if (!detail::read_magic_line(reader, kMagic, "preylab simulator log", sink)) {
    sink.finish();
    return diagnostics;
  }

  // ---- Header -----------------------------------------------------------------------------
  std::set<std::string, std::less<>> seen;
  std::optional<core::ParameterKind> parameter_kind;
  int header_end_line = 0;
  bool in_events = false;
  while (!in_events && !sink.saturated() && reader.next(line)) {
    const int line_number = reader.line_number();
    FieldCursor cursor(line);
    auto first = cursor.next();
    if (!first || first->text.front() == '#')
      continue;
    const std::string_view key = first->text;
    if (key == "events") {
      if (!cursor.at_end()) {
        sink.error(
            line_number, cursor.column(), "garbled-line",
            "expected end of line after \"events\", found " + quote_text(cursor.rest().text));
      }
      in_events = true;
      header_end_line = line_number;
      break;
    }
    if (key == "param") {
      auto name = cursor.next();
      if (!name) {
        sink.error(line_number, cursor.column(), "missing-value",
                   "expected \"param <key> <value>\", found end of line");
        continue;
      }
      const Field value = cursor.rest();
      if (name->text == kSimulatorKey || run.parameters.count(std::string(name->text)) != 0) {
        sink.error(line_number, name->column, "duplicate-key",
                   "parameter " + quote_text(name->text) + " given twice");
        continue;
      }
      run.parameters.emplace(std::string(name->text), std::string(value.text));
      continue;
    }
    if (!detail::first_header_key(seen, key, line_number, first->column, sink))
      continue;
    const Field value = cursor.rest();
    const auto bad = [&](const std::string& what) {
      detail::bad_header_value(sink, line_number, value, key, what, "bad-value");
    };
    const bool single_token = detail::is_identifier(value.text);
    if (key == kSimulatorKey) {
      if (value.text.empty()) {
        bad("the simulator's name and version");
      } else {
        run.parameters.emplace(std::string(kSimulatorKey), std::string(value.text));
      }
    } else if (key == "strategy") {
      single_token ? void(run.strategy = std::string(value.text))
                   : bad("a strategy id without blanks");
    } else if (key == "parameter_kind") {
      parameter_kind = core::parameter_kind_from_string(std::string(value.text));
      if (!parameter_kind)
        bad("leave_probability_per_s or rest_time_s");
    } else if (key == "colony_size") {
      if (!detail::parse_integer(value.text, run.setup.colony_size) || run.setup.colony_size < 1 ||
          run.setup.colony_size > 10000) {
        bad("a colony size from 1 to 10000 robots");
      }
    } else if (key == "prey_probability") {
      double p = 0;
      if (!detail::parse_finite_double(value.text, p) || !(p > 0.0 && p <= 1.0)) {
        bad("a probability per second in (0, 1]");
      } else {
        run.setup.prey_probability = p;
      }
    } else if (key == "instance_id") {
      single_token ? void(run.instance_id = std::string(value.text))
                   : bad("an instance id without blanks");
    } else if (key == "instance_hash") {
      is_hex_sha256(value.text) ? void(run.instance_hash = std::string(value.text))
                                : bad("64 lower-case hex digits (SHA-256)");
    } else if (key == "seed") {
      std::uint64_t seed = 0;
      detail::parse_integer(value.text, seed) ? void(run.seed = seed)
                                              : bad("an unsigned integer seed");
    } else if (key == "run_index") {
      int index = 0;
      detail::parse_integer(value.text, index) && index >= 0 ? void(run.run_index = index)
                                                             : bad("a non-negative run index");
    } else if (key == "duration_s") {
      if (!detail::parse_seconds_ms(value.text, run.duration_ms) || run.duration_ms <= 0) {
        bad("a positive duration in seconds (at most 3 decimals)");
      }
    } else if (key == "status") {
      auto status = core::run_status_from_string(std::string(value.text));
      status ? void(run.status = *status) : bad("valid or discarded");
    } else if (key == "discard_reason") {
      run.discard_reason = std::string(value.text);
    } else {
      sink.warning(line_number, first->column, "unknown-key",
                   "unknown header key " + quote_text(key) + " ignored");
    }
  }

  if (in_events) {
    for (std::string_view required : {"strategy", "colony_size", "prey_probability", "instance_id",
                                      "instance_hash", "duration_s"}) {
      if (seen.find(required) == seen.end()) {
        sink.error(
            header_end_line, 1, "missing-key",
            "expected a header line \"" + std::string(required) + " <value>\" before \"events\"");
      }
    }
    if (seen.find(kSimulatorKey) == seen.end()) {
      sink.warning(header_end_line, 1, "missing-key",
                   "no \"simulator <name version>\" header line: the log's origin is unknown");
    }
    if (parameter_kind) {
      run.parameter_kind = *parameter_kind;
    } else if (auto fallback = default_parameter_kind(run.strategy)) {
      run.parameter_kind = *fallback;
    } else if (!run.strategy.empty()) {
      sink.error(header_end_line, 1, "missing-key",
                 "strategy " + quote_text(run.strategy) +
                     " is not built in: expected a \"parameter_kind\" header line");
    }
    if (run.status == core::RunStatus::discarded && run.discard_reason.empty()) {
      sink.error(header_end_line, 1, "missing-key",
                 "a discarded run needs a \"discard_reason\" line");
    }
    if (run.status == core::RunStatus::valid && !run.discard_reason.empty()) {
      sink.error(header_end_line, 1, "bad-value", "\"discard_reason\" given for a valid run");
    }
  }

  // ---- Events (hot path) --------------------------------------------------------------------
  bool ended = false;
  std::int64_t declared_count = -1;
  int end_line = 0;
  core::Millis previous_t = std::numeric_limits<core::Millis>::min();
  const int colony_size = run.setup.colony_size;
  // Reserve once from the lines left (exact for in-memory input; an upper bound for a file read
  // in pieces, from the shortest event line "0 1 L"): growing a vector of millions of events
  // costs time and doubles the peak memory, while reserved pages never written cost nothing.
  if (in_events) {
    const std::uint64_t estimate = reader.remaining_lines(kShortestEventLineBytes);
    run.events.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(estimate, 50'000'000)));
  }
  while (in_events && !ended && !sink.saturated() && reader.next(line)) {
    const int line_number = reader.line_number();
    FieldCursor cursor(line);
    auto t_field = cursor.next();
    if (!t_field || t_field->text.front() == '#')
      continue;
    if (t_field->text == "end") {
      end_line = line_number;
      auto count = cursor.next();
      if (!count || !detail::parse_integer(count->text, declared_count) || declared_count < 0) {
        sink.error(line_number, count ? count->column : cursor.column(), "bad-number",
                   "expected \"end <event_count>\", found " +
                       (count ? quote_text(count->text) : std::string("end of line")));
      } else if (!cursor.at_end()) {
        sink.error(
            line_number, cursor.column(), "garbled-line",
            "expected end of line after the event count, found " + quote_text(cursor.rest().text));
      }
      ended = true;
      break;
    }
    core::Event event;
    if (!detail::parse_integer(t_field->text, event.t_ms) || event.t_ms < 0) {
      sink.error(line_number, t_field->column, "bad-number",
                 "expected an integer time in ms, found " + quote_text(t_field->text));
      continue;
    }
    auto robot = cursor.next();
    if (!robot || !detail::parse_integer(robot->text, event.robot)) {
      sink.error(line_number, robot ? robot->column : cursor.column(), "bad-number",
                 "expected a robot number, found " +
                     (robot ? quote_text(robot->text) : std::string("end of line")));
      continue;
    }
    if (event.robot < 1 || event.robot > colony_size) {
      sink.error(line_number, robot->column, "bad-robot",
                 "expected a robot number from 1 to colony_size " + std::to_string(colony_size) +
                     ", found " + quote_text(robot->text));
      continue;
    }
    auto code = cursor.next();
    std::optional<core::EventKind> kind = code ? kind_from_code(code->text) : std::nullopt;
    if (!kind) {
      sink.error(line_number, code ? code->column : cursor.column(), "bad-event-code",
                 "expected an event code L, G, D, F, B or P, found " +
                     (code ? quote_text(code->text) : std::string("end of line")));
      continue;
    }
    event.kind = *kind;
    auto value = cursor.next();
    event.value = kNaN;
    switch (event.kind) {
      case core::EventKind::parameter:
        if (!value || !detail::parse_finite_double(value->text, event.value)) {
          sink.error(line_number, value ? value->column : cursor.column(), "bad-number",
                     "expected the parameter value after P, found " +
                         (value ? quote_text(value->text) : std::string("end of line")));
          continue;
        }
        break;
      case core::EventKind::prey_gripped:
      case core::EventKind::prey_deposited:
        if (value && value->text != "NA") {
          std::int64_t index = 0;
          if (!detail::parse_integer(value->text, index) || index < 0) {
            sink.error(
                line_number, value->column, "bad-number",
                "expected a prey index (integer >= 0) or NA, found " + quote_text(value->text));
            continue;
          }
          event.value = static_cast<double>(index);
        }
        break;
      default:
        if (value) {
          sink.error(line_number, value->column, "garbled-line",
                     "event " + std::string(code->text) + " carries no value, found " +
                         quote_text(value->text));
          continue;
        }
    }
    if (!cursor.at_end()) {
      sink.error(line_number, cursor.column(), "garbled-line",
                 "expected end of line after the event, found " + quote_text(cursor.rest().text));
      continue;
    }
    if (event.t_ms < previous_t) {
      sink.warning(line_number, t_field->column, "non-monotonic-time",
                   "time " + std::string(t_field->text) + " ms is before the previous event's " +
                       std::to_string(previous_t) + " ms");
    }
    previous_t = std::max(previous_t, event.t_ms);
    run.events.push_back(event);
  }

  if (reader.cancelled()) {
    sink.error(reader.line_number(), 0, "cancelled", "parse cancelled");
  } else if (!sink.saturated()) {
    if (!in_events) {
      sink.error(reader.line_number(), reader.last_line_length() + 1, "truncated",
                 "expected \"events\", found end of file (the file is truncated)");
    } else if (!ended) {
      sink.error(reader.line_number(), reader.last_line_length() + 1, "truncated",
                 "expected \"end <event_count>\", found end of file (the file is truncated)");
    } else {
      if (declared_count >= 0 && static_cast<std::uint64_t>(declared_count) != run.events.size() &&
          !sink.has_error()) {
        sink.error(end_line, 5, "count-mismatch",
                   "end says " + std::to_string(declared_count) + " events but the file has " +
                       std::to_string(run.events.size()));
      }
      while (reader.next(line)) {
        if (!detail::is_blank(line)) {
          sink.error(reader.line_number(), 1, "trailing-data",
                     "expected nothing after \"end\", found " + quote_text(line));
          break;
        }
      }
    }
  }
  sink.finish();
  if (sink.has_error())
    return diagnostics;

  for (int id = 1; id <= run.setup.colony_size; ++id)
    run.robots.push_back(core::Robot{id, {}});
  detail::sort_events(run.events);
  run.warnings = sink.warnings();
  run.id = core::run_key(run);
  return {std::move(run), std::move(diagnostics)};
}

namespace detail {

int find_simlog_event_line(std::string_view bytes, const core::Event& event, int occurrence) {
  const char code = kCodes[static_cast<int>(event.kind)];
  return find_row_after(bytes, "events", [&](FieldCursor& cursor) {
    auto first = cursor.next();
    auto robot = cursor.next();
    auto kind = cursor.next();
    core::Millis t = 0;
    int id = 0;
    return first && robot && kind && kind->text.size() == 1 && kind->text[0] == code &&
           parse_integer(first->text, t) && t == event.t_ms && parse_integer(robot->text, id) &&
           id == event.robot && occurrence-- == 0;
  });
}

}  // namespace detail

}  // namespace preylab::parsers
