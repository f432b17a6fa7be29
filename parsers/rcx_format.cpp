// RCX download: what the PC-side downloader writes from a BrickOS datalog of one robot.
// "RCXLOG 1", ROBOT/PROGRAM/SCALE header, "<seq> <t_ms> <code> <value>" records,
// "END <record_count> OK|FULL". Integers only. Grammar: docs/formats.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <set>

#include "parsers/formats.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

using detail::FieldCursor;
using detail::quote_text;

namespace {

constexpr std::string_view kMagic = "RCXLOG";
constexpr int kParameterCode = 6;

// "record 3 is missing", "records 3-7 (5 records) are missing".
std::string missing_range(std::int64_t first, std::int64_t last) {
  if (first == last)
    return "record " + std::to_string(first) + " is missing";
  return "records " + std::to_string(first) + "-" + std::to_string(last) + " (" +
         std::to_string(last - first + 1) + " records) are missing";
}

}  // namespace

bool RcxDownload::records_lost() const {
  std::int64_t expected = 1;
  for (const auto& record : records) {
    if (record.sequence != expected)
      return true;
    expected = record.sequence + 1;
  }
  return logged_count.has_value() && *logged_count > expected - 1;
}

std::vector<core::Event> RcxDownload::events() const {
  std::vector<core::Event> events;
  events.reserve(records.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& record : records) {
    if (record.code < 1 || record.code > 6)
      continue;
    core::Event event;
    event.t_ms = record.t_ms;
    event.robot = robot;
    event.kind = static_cast<core::EventKind>(record.code - 1);
    // Real robots do not know prey indices: only the parameter carries a value.
    event.value = record.code == kParameterCode && parameter_scale != 0
                      ? static_cast<double>(record.value) / static_cast<double>(parameter_scale)
                      : nan;
    events.push_back(event);
  }
  return events;
}

void write_rcx(std::ostream& out, const RcxDownload& download) {
  std::string text = "RCXLOG 1\n";
  text += "ROBOT " + std::to_string(download.robot) + '\n';
  text += "PROGRAM " + download.program + '\n';
  text += "SCALE " + std::to_string(download.parameter_scale) + '\n';
  for (const auto& record : download.records) {
    text += std::to_string(record.sequence) + ' ' + std::to_string(record.t_ms) + ' ' +
            std::to_string(record.code) + ' ' + std::to_string(record.value) + '\n';
  }
  const std::int64_t count = download.logged_count.value_or(
      download.records.empty() ? 0 : download.records.back().sequence);
  text += "END " + std::to_string(count) + (download.log_full ? " FULL\n" : " OK\n");
  out << text;
}

core::Expected<RcxDownload> parse_rcx(std::istream& in, const std::string& file_name,
                                      const Progress& progress) {
  std::vector<core::Diagnostic> diagnostics;
  detail::DiagnosticSink sink(diagnostics, file_name);
  detail::LineReader reader(in, progress, &sink);
  RcxDownload download;
  download.file_name = file_name;
  std::string_view line;

  if (!detail::read_magic_line(reader, kMagic, "RCX download", sink)) {
    sink.finish();
    return diagnostics;
  }

  std::set<std::string, std::less<>> seen;
  bool header_checked = false;
  bool ended = false;
  int end_line = 0;
  std::int64_t declared_count = 0;
  std::int64_t last_sequence = 0;
  std::int64_t previous_t = std::numeric_limits<std::int64_t>::min();
  const auto check_header = [&](int line_number) {
    header_checked = true;
    for (std::string_view required : {"ROBOT", "PROGRAM", "SCALE"}) {
      if (seen.find(required) == seen.end()) {
        sink.error(line_number, 1, "missing-key",
                   "expected a header line \"" + std::string(required) +
                       " <value>\" before the first record");
      }
    }
  };

  {
    // Reserve once from the lines left (see parse_simlog).
    const std::uint64_t estimate = reader.remaining_lines(14);
    download.records.reserve(
        static_cast<std::size_t>(std::min<std::uint64_t>(estimate, 50'000'000)));
  }
  while (!ended && !sink.saturated() && reader.next(line)) {
    const int line_number = reader.line_number();
    FieldCursor cursor(line);
    auto first = cursor.next();
    if (!first)
      continue;
    const std::string_view word = first->text;
    if (word == "ROBOT" || word == "PROGRAM" || word == "SCALE") {
      if (header_checked) {
        sink.error(line_number, first->column, "garbled-line",
                   "header line " + quote_text(word) + " after the first record");
        continue;
      }
      if (seen.count(word) != 0) {
        sink.error(line_number, first->column, "duplicate-key",
                   "header " + quote_text(word) + " given twice");
        continue;
      }
      seen.emplace(word);
      auto value = cursor.next();
      const auto bad = [&](const std::string& what) {
        sink.error(line_number, value ? value->column : cursor.column(),
                   value ? "bad-number" : "missing-value",
                   "expected " + what + " after " + std::string(word) + ", found " +
                       (value ? quote_text(value->text) : std::string("end of line")));
      };
      if (word == "ROBOT") {
        download.robot_line = line_number;
        if (!value || !detail::parse_integer(value->text, download.robot) || download.robot < 1) {
          bad("a robot id (integer >= 1)");
          continue;
        }
      } else if (word == "PROGRAM") {
        download.program_line = line_number;
        if (!value) {
          bad("the program name");
          continue;
        }
        download.program = std::string(value->text);
      } else {
        if (!value || !detail::parse_integer(value->text, download.parameter_scale) ||
            download.parameter_scale < 1) {
          bad("a parameter scale (integer >= 1)");
          continue;
        }
      }
      if (!cursor.at_end()) {
        sink.error(line_number, cursor.column(), "garbled-line",
                   "expected end of line after " + std::string(word) + " <value>, found " +
                       quote_text(cursor.rest().text));
      }
      continue;
    }
    if (!header_checked)
      check_header(line_number);
    if (word == "END") {
      end_line = line_number;
      ended = true;
      auto count = cursor.next();
      if (!count || !detail::parse_integer(count->text, declared_count) || declared_count < 0) {
        sink.error(line_number, count ? count->column : cursor.column(), "bad-number",
                   "expected \"END <record_count> OK|FULL\", found " +
                       (count ? quote_text(count->text) : std::string("end of line")));
        break;
      }
      auto state = cursor.next();
      if (!state || (state->text != "OK" && state->text != "FULL")) {
        sink.error(line_number, state ? state->column : cursor.column(), "garbled-line",
                   "expected OK or FULL after the record count, found " +
                       (state ? quote_text(state->text) : std::string("end of line")));
        break;
      }
      if (!cursor.at_end()) {
        sink.error(line_number, cursor.column(), "garbled-line",
                   "expected end of line after " + std::string(state->text) + ", found " +
                       quote_text(cursor.rest().text));
        break;
      }
      if (state->text == "FULL") {
        download.log_full = true;
        sink.note(line_number, state->column, "log-full",
                  previous_t < 0 ? std::string("the brick's log memory was full")
                                 : "the brick's log memory was full: events after " +
                                       std::to_string(previous_t) + " ms were not recorded");
      }
      download.logged_count = declared_count;
      break;
    }

    // A record: four integers.
    RcxRecord record;
    record.line = line_number;
    std::optional<detail::Field> fields[4] = {first, cursor.next(), std::nullopt, std::nullopt};
    fields[2] = fields[1] ? cursor.next() : std::nullopt;
    fields[3] = fields[2] ? cursor.next() : std::nullopt;
    static constexpr const char* kWhat[4] = {"an integer sequence number", "an integer time in ms",
                                             "an integer event code", "an integer value"};
    bool good = true;
    for (int i = 0; i < 4 && good; ++i) {
      const auto& field = fields[i];
      bool parsed = false;
      if (field) {
        switch (i) {
          case 0:
            parsed = detail::parse_integer(field->text, record.sequence) && record.sequence >= 1;
            break;
          case 1:
            parsed = detail::parse_integer(field->text, record.t_ms) && record.t_ms >= 0;
            break;
          case 2:
            parsed = detail::parse_integer(field->text, record.code);
            break;
          default:
            parsed = detail::parse_integer(field->text, record.value);
            break;
        }
      }
      if (!parsed) {
        sink.error(line_number, field ? field->column : cursor.column(), "bad-number",
                   "expected " + std::string(kWhat[i]) + ", found " +
                       (field ? quote_text(field->text) : std::string("end of line")));
        good = false;
      }
    }
    if (!good) {
      // Keep the sequence of a garbled record so that it is not also reported as a gap.
      if (record.sequence > last_sequence)
        last_sequence = record.sequence;
      continue;
    }
    if (!cursor.at_end()) {
      sink.error(line_number, cursor.column(), "garbled-line",
                 "expected end of line after \"<seq> <t_ms> <code> <value>\", found " +
                     quote_text(cursor.rest().text));
      continue;
    }
    if (record.sequence <= last_sequence) {
      sink.error(line_number, fields[0]->column, "bad-sequence",
                 "expected a sequence number after " + std::to_string(last_sequence) + ", found " +
                     std::to_string(record.sequence));
      continue;
    }
    if (record.sequence != last_sequence + 1) {
      sink.note(line_number, fields[0]->column, "sequence-gap",
                missing_range(last_sequence + 1, record.sequence - 1) +
                    " (lost in the infrared download; the sequence numbers skip)");
    }
    last_sequence = record.sequence;
    if (record.code < 1 || record.code > 6) {
      sink.warning(
          line_number, fields[2]->column, "unknown-event-code",
          "unknown event code " + std::to_string(record.code) + " (expected 1..6); record skipped");
      continue;
    }
    if (record.t_ms < previous_t) {
      sink.warning(line_number, fields[1]->column, "non-monotonic-time",
                   "time " + std::to_string(record.t_ms) + " ms is before the previous record's " +
                       std::to_string(previous_t) + " ms");
    }
    previous_t = std::max(previous_t, record.t_ms);
    download.records.push_back(record);
  }

  if (reader.cancelled()) {
    sink.error(reader.line_number(), 0, "cancelled", "parse cancelled");
  } else if (!ended && !sink.saturated()) {
    if (!header_checked)
      check_header(reader.line_number());
    sink.error(
        reader.line_number(), reader.last_line_length() + 1, "truncated",
        "expected \"END <record_count> OK|FULL\", found end of file (the download is truncated)");
  } else if (ended && !sink.has_error()) {
    if (declared_count < last_sequence) {
      sink.error(end_line, 5, "count-mismatch",
                 "END says the brick logged " + std::to_string(declared_count) +
                     " records but the file has sequence numbers up to " +
                     std::to_string(last_sequence));
    } else if (declared_count > last_sequence) {
      sink.note(end_line, 5, "sequence-gap",
                missing_range(last_sequence + 1, declared_count) +
                    " at the end (lost in the infrared download; END counts " +
                    std::to_string(declared_count) + ")");
    }
    while (reader.next(line)) {
      if (!detail::is_blank(line)) {
        sink.error(reader.line_number(), 1, "trailing-data",
                   "expected nothing after END, found " + quote_text(line));
        break;
      }
    }
  }
  sink.finish();
  if (sink.has_error())
    return diagnostics;
  return {std::move(download), std::move(diagnostics)};
}

}  // namespace preylab::parsers
