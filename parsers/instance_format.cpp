// Instance file: "# preylab-instance 1", key/value header, "prey", one "t_s x_cm y_cm" line per
// prey, "end". Grammar: docs/formats.md.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <set>

#include "core/sha256.hpp"
#include "parsers/formats.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

using detail::Field;
using detail::FieldCursor;
using detail::quote_text;

namespace {

constexpr std::string_view kMagic = "# preylab-instance";

std::string prey_line(const core::Prey& prey) {
  return detail::format_seconds(prey.appear_ms) + ' ' + detail::format_fixed1(prey.x_cm) + ' ' +
         detail::format_fixed1(prey.y_cm);
}

std::string canonical_text(const core::Instance& instance) {
  std::string text = "duration_s " + detail::format_seconds(instance.duration_ms) + '\n';
  for (const auto& prey : instance.prey)
    text += prey_line(prey) + '\n';
  return text;
}

}  // namespace

std::string instance_content_hash(const core::Instance& instance) {
  return core::sha256_hex(canonical_text(instance));
}

void write_instance(std::ostream& out, const core::Instance& instance) {
  out << kMagic << " 1\n";
  out << "id " << instance.id << '\n';
  out << "prey_probability " << detail::format_double(instance.prey_probability) << '\n';
  out << "duration_s " << detail::format_seconds(instance.duration_ms) << '\n';
  if (instance.seed)
    out << "seed " << *instance.seed << '\n';
  if (instance.arena_diameter_cm) {
    out << "arena_diameter_cm " << detail::format_double(*instance.arena_diameter_cm) << '\n';
  }
  if (instance.nest_radius_cm) {
    out << "nest_radius_cm " << detail::format_double(*instance.nest_radius_cm) << '\n';
  }
  out << "prey_count " << instance.prey.size() << '\n';
  out << "prey\n";
  for (const auto& prey : instance.prey)
    out << prey_line(prey) << '\n';
  out << "end\n";
}

core::Expected<core::Instance> parse_instance(std::istream& in, const std::string& file_name,
                                              const Progress& progress) {
  std::vector<core::Diagnostic> diagnostics;
  detail::DiagnosticSink sink(diagnostics, file_name);
  detail::LineReader reader(in, progress, &sink);
  core::Instance instance;
  std::string_view line;

  if (!detail::read_magic_line(reader, kMagic, "preylab instance", sink)) {
    sink.finish();
    return diagnostics;
  }

  // Header.
  std::set<std::string, std::less<>> seen;
  std::optional<std::int64_t> prey_count;
  int prey_count_line = 0;
  bool in_prey = false;
  bool ended = false;
  core::Millis previous_t = -1;
  bool sorted = true;
  while (!ended && !sink.saturated() && reader.next(line)) {
    const int line_number = reader.line_number();
    FieldCursor cursor(line);
    auto first = cursor.next();
    if (!first || first->text.front() == '#')
      continue;  // blank or comment line
    if (!in_prey) {
      const std::string_view key = first->text;
      if (key == "prey") {
        if (!cursor.at_end()) {
          sink.error(
              line_number, cursor.column(), "garbled-line",
              "expected end of line after \"prey\", found " + quote_text(cursor.rest().text));
        }
        in_prey = true;
        for (std::string_view required : {"id", "prey_probability", "duration_s", "prey_count"}) {
          if (seen.find(required) == seen.end()) {
            sink.error(
                line_number, 1, "missing-key",
                "expected a header line \"" + std::string(required) + " <value>\" before \"prey\"");
          }
        }
        continue;
      }
      if (key == "end") {
        sink.error(line_number, 1, "garbled-line", "expected \"prey\" before \"end\"");
        ended = true;
        continue;
      }
      if (!detail::first_header_key(seen, key, line_number, first->column, sink))
        continue;
      const Field value = cursor.rest();
      const auto bad = [&](const std::string& what) {
        detail::bad_header_value(sink, line_number, value, key, what, "bad-number");
      };
      if (key == "id") {
        if (!detail::is_identifier(value.text)) {
          sink.error(line_number, value.column, "bad-value",
                     "expected an instance id without blanks, found " + quote_text(value.text));
        } else {
          instance.id = std::string(value.text);
        }
      } else if (key == "prey_probability") {
        double p = 0;
        if (!detail::parse_finite_double(value.text, p) || !(p > 0.0 && p <= 1.0)) {
          bad("a probability per second in (0, 1]");
        } else {
          instance.prey_probability = p;
        }
      } else if (key == "duration_s") {
        if (!detail::parse_seconds_ms(value.text, instance.duration_ms) ||
            instance.duration_ms <= 0) {
          bad("a positive duration in seconds (at most 3 decimals)");
        }
      } else if (key == "seed") {
        std::uint64_t seed = 0;
        if (!detail::parse_integer(value.text, seed)) {
          bad("an unsigned integer seed");
        } else {
          instance.seed = seed;
        }
      } else if (key == "arena_diameter_cm" || key == "nest_radius_cm") {
        double cm = 0;
        if (!detail::parse_finite_double(value.text, cm) || cm <= 0) {
          bad("a positive length in cm");
        } else {
          (key == "arena_diameter_cm" ? instance.arena_diameter_cm : instance.nest_radius_cm) = cm;
        }
      } else if (key == "prey_count") {
        std::int64_t count = 0;
        if (!detail::parse_integer(value.text, count) || count < 0) {
          bad("a non-negative prey count");
        } else {
          prey_count = count;
          prey_count_line = line_number;
        }
      } else {
        sink.warning(line_number, first->column, "unknown-key",
                     "unknown header key " + quote_text(key) + " ignored");
      }
      continue;
    }

    // Prey lines.
    if (first->text == "end") {
      if (!cursor.at_end()) {
        sink.error(line_number, cursor.column(), "garbled-line",
                   "expected end of line after \"end\", found " + quote_text(cursor.rest().text));
      }
      ended = true;
      continue;
    }
    core::Prey prey;
    if (!detail::parse_seconds_ms(first->text, prey.appear_ms)) {
      sink.error(line_number, first->column, "bad-number",
                 "expected an appearance time in seconds, found " + quote_text(first->text));
      continue;
    }
    auto x = cursor.next();
    auto y = x ? cursor.next() : std::nullopt;
    if (!x || !detail::parse_finite_double(x->text, prey.x_cm)) {
      sink.error(line_number, x ? x->column : cursor.column(), "bad-number",
                 "expected an x position in cm, found " +
                     (x ? quote_text(x->text) : std::string("end of line")));
      continue;
    }
    if (!y || !detail::parse_finite_double(y->text, prey.y_cm)) {
      sink.error(line_number, y ? y->column : cursor.column(), "bad-number",
                 "expected a y position in cm, found " +
                     (y ? quote_text(y->text) : std::string("end of line")));
      continue;
    }
    if (!cursor.at_end()) {
      sink.error(
          line_number, cursor.column(), "garbled-line",
          "expected end of line after \"t_s x_cm y_cm\", found " + quote_text(cursor.rest().text));
      continue;
    }
    if (prey.appear_ms < previous_t) {
      sorted = false;
      sink.warning(line_number, first->column, "non-monotonic-time",
                   "prey at " + std::string(first->text) +
                       " s appears before the previous prey; prey are sorted by time on import");
    }
    previous_t = prey.appear_ms;
    // Positions against the arena and the nest: core::check_instance (semantic rules).
    instance.prey.push_back(prey);
  }

  if (reader.cancelled()) {
    sink.error(reader.line_number(), 0, "cancelled", "parse cancelled");
  } else if (!ended && !sink.saturated()) {
    sink.error(reader.line_number(), reader.last_line_length() + 1, "truncated",
               std::string("expected ") + (in_prey ? "\"end\"" : "\"prey\"") +
                   ", found end of file (the file is truncated)");
  } else if (ended) {
    while (reader.next(line)) {
      if (!detail::is_blank(line)) {
        sink.error(reader.line_number(), 1, "trailing-data",
                   "expected nothing after \"end\", found " + quote_text(line));
        break;
      }
    }
  }
  if (ended && prey_count && static_cast<std::uint64_t>(*prey_count) != instance.prey.size() &&
      !sink.has_error()) {
    sink.error(prey_count_line, 1, "count-mismatch",
               "prey_count says " + std::to_string(*prey_count) + " but the file lists " +
                   std::to_string(instance.prey.size()) + " prey");
  }
  sink.finish();
  if (sink.has_error())
    return diagnostics;
  if (!sorted) {
    std::stable_sort(
        instance.prey.begin(), instance.prey.end(),
        [](const core::Prey& a, const core::Prey& b) { return a.appear_ms < b.appear_ms; });
  }
  instance.content_hash = instance_content_hash(instance);
  return {std::move(instance), std::move(diagnostics)};
}

namespace detail {

int find_instance_prey_line(std::string_view bytes, const core::Prey& prey, int occurrence) {
  return find_row_after(bytes, "prey", [&](FieldCursor& cursor) {
    auto t = cursor.next();
    auto x = cursor.next();
    auto y = cursor.next();
    core::Millis t_ms = 0;
    double x_cm = 0.0;
    double y_cm = 0.0;
    return t && x && y && parse_seconds_ms(t->text, t_ms) && t_ms == prey.appear_ms &&
           parse_finite_double(x->text, x_cm) && x_cm == prey.x_cm &&
           parse_finite_double(y->text, y_cm) && y_cm == prey.y_cm && occurrence-- == 0;
  });
}

}  // namespace detail

}  // namespace preylab::parsers
