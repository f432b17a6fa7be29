// Lab-session manifest (TOML, read with toml++ which gives every node's source position).
// Grammar: docs/formats.md.
#include <toml++/toml.h>
#include <cmath>
#include <ostream>
#include <set>
#include <sstream>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

using detail::quote_text;

namespace {

constexpr std::string_view kFormatName = "preylab-lab-session";
constexpr std::uint64_t kMaxManifestBytes = 16u << 20;  // a session lists tens of runs, not MBs

// TOML basic string with the escapes TOML requires. Written by hand (not toml++'s formatter)
// so the manifest keeps a readable key order: toml++ tables print keys sorted.
std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (byte < 0x20 || byte == 0x7F) {
          constexpr char kHex[] = "0123456789ABCDEF";
          out += "\\u00";
          out += kHex[byte >> 4];
          out += kHex[byte & 0xF];
        } else {
          out += c;
        }
    }
  }
  return out + '"';
}

// A TOML float always needs a '.' or an exponent.
std::string toml_float(double value) {
  std::string text = detail::format_double(value);
  if (text.find_first_of(".eEn") == std::string::npos)
    text += ".0";
  return text;
}

std::string toml_seconds(core::Millis ms) {
  return ms % 1000 == 0 ? std::to_string(ms / 1000) : toml_float(static_cast<double>(ms) / 1000.0);
}

class ManifestReader {
 public:
  ManifestReader(detail::DiagnosticSink& sink) : sink_(sink) {}

  void error(const toml::node& node, std::string code, std::string message) {
    const auto& begin = node.source().begin;
    sink_.error(static_cast<int>(begin.line), static_cast<int>(begin.column), std::move(code),
                std::move(message));
  }
  void error_at(const toml::table& table, std::string code, std::string message) {
    error(table, std::move(code), std::move(message));
  }

  // Warns about keys that are not in `known`.
  void check_keys(const toml::table& table, std::initializer_list<std::string_view> known,
                  std::string_view where) {
    for (const auto& [key, node] : table) {
      bool found = false;
      for (auto k : known)
        found = found || key.str() == k;
      if (!found) {
        const auto& begin = key.source().begin;
        sink_.warning(
            static_cast<int>(begin.line), static_cast<int>(begin.column), "unknown-key",
            "unknown key " + quote_text(key.str()) + " in " + std::string(where) + " ignored");
      }
    }
  }

  std::optional<std::string> string(const toml::table& table, std::string_view key, bool required,
                                    std::string_view where) {
    const toml::node* node = table.get(key);
    if (node == nullptr) {
      if (required) {
        error(table, "missing-key",
              "expected a string \"" + std::string(key) + "\" in " + std::string(where));
      }
      return std::nullopt;
    }
    if (auto value = node->value<std::string>())
      return *value;
    error(*node, "bad-value", "expected \"" + std::string(key) + "\" to be a string");
    return std::nullopt;
  }

  std::optional<std::int64_t> integer(const toml::table& table, std::string_view key, bool required,
                                      std::string_view where, std::int64_t minimum,
                                      std::int64_t maximum) {
    const toml::node* node = table.get(key);
    if (node == nullptr) {
      if (required) {
        error(table, "missing-key",
              "expected an integer \"" + std::string(key) + "\" in " + std::string(where));
      }
      return std::nullopt;
    }
    if (const auto* value = node->as_integer(); value != nullptr) {
      if (value->get() >= minimum && value->get() <= maximum)
        return value->get();
    }
    error(*node, "bad-value",
          "expected \"" + std::string(key) + "\" to be an integer from " + std::to_string(minimum) +
              " to " + std::to_string(maximum));
    return std::nullopt;
  }

  // Integers are accepted where a float is expected ("duration_s = 3600").
  std::optional<double> number(const toml::table& table, std::string_view key, bool required,
                               std::string_view where) {
    const toml::node* node = table.get(key);
    if (node == nullptr) {
      if (required) {
        error(table, "missing-key",
              "expected a number \"" + std::string(key) + "\" in " + std::string(where));
      }
      return std::nullopt;
    }
    if (const auto* f = node->as_floating_point(); f != nullptr && std::isfinite(f->get()))
      return f->get();
    if (const auto* i = node->as_integer(); i != nullptr)
      return static_cast<double>(i->get());
    error(*node, "bad-value", "expected \"" + std::string(key) + "\" to be a finite number");
    return std::nullopt;
  }

 private:
  detail::DiagnosticSink& sink_;
};

std::string iso_date(const toml::node& node) {
  if (auto text = node.value<std::string>())
    return *text;
  std::ostringstream out;
  if (const auto* date = node.as_date(); date != nullptr) {
    out << *date;
  } else if (const auto* date_time = node.as_date_time(); date_time != nullptr) {
    out << *date_time;
  }
  return out.str();
}

}  // namespace

void write_manifest(std::ostream& out, const LabSession& session) {
  std::string text;
  text += "format = " + toml_string(kFormatName) + "\n";
  text += "version = 1\n";
  text += "date = " + toml_string(session.date) + "\n";
  text += "operator = " + toml_string(session.operator_name) + "\n";
  text += "notes = " + toml_string(session.notes) + "\n";
  text += std::string("emulated = ") + (session.emulated ? "true" : "false") + "\n";
  for (const auto& run : session.runs) {
    text += "\n[[runs]]\n";
    text += "colony_size = " + std::to_string(run.setup.colony_size) + "\n";
    text += "prey_probability = " + toml_float(run.setup.prey_probability) + "\n";
    text += "strategy = " + toml_string(run.strategy) + "\n";
    if (run.parameter_kind) {
      text += "parameter_kind = " + toml_string(core::to_string(*run.parameter_kind)) + "\n";
    }
    text += "instance = " + toml_string(run.instance_file) + "\n";
    text += "duration_s = " + toml_seconds(run.duration_ms) + "\n";
    if (run.run_index)
      text += "run_index = " + std::to_string(*run.run_index) + "\n";
    text += "status = " + toml_string(core::to_string(run.status)) + "\n";
    if (!run.discard_reason.empty())
      text += "discard_reason = " + toml_string(run.discard_reason) + "\n";
    if (!run.notes.empty())
      text += "notes = " + toml_string(run.notes) + "\n";
    for (const auto& robot : run.robots) {
      text += "\n[[runs.robots]]\nid = " + std::to_string(robot.robot) +
              "\nfile = " + toml_string(robot.file) + "\n";
    }
  }
  out << text;
}

core::Expected<LabSession> parse_manifest(std::istream& in, const std::string& file_name) {
  std::vector<core::Diagnostic> diagnostics;
  detail::DiagnosticSink sink(diagnostics, file_name);
  // toml++ parses a whole document: read it (bounded) into memory first.
  std::string text;
  {
    char buffer[1 << 14];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      text.append(buffer, static_cast<std::size_t>(in.gcount()));
      if (text.size() > kMaxManifestBytes) {
        sink.error(0, 0, "too-large", "a lab-session manifest is expected to be under 16 MiB");
        sink.finish();
        return diagnostics;
      }
    }
  }
  std::string_view body = text;
  if (body.substr(0, 3) == "\xEF\xBB\xBF")
    body.remove_prefix(3);
  if (detail::is_blank(body) || body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    sink.error(0, 0, "empty-file", "expected a lab-session manifest, found an empty file");
    sink.finish();
    return diagnostics;
  }

  toml::table root;
  try {
    root = toml::parse(body, file_name);
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    sink.error(static_cast<int>(begin.line), static_cast<int>(begin.column), "bad-toml",
               "expected TOML: " + std::string(error.description()));
    sink.finish();
    return diagnostics;
  }

  ManifestReader reader(sink);
  reader.check_keys(root, {"format", "version", "date", "operator", "notes", "emulated", "runs"},
                    "the session");
  const auto format = reader.string(root, "format", true, "the session");
  if (format && *format != kFormatName) {
    reader.error(*root.get("format"), "unknown-format",
                 "expected format = \"preylab-lab-session\", found " + quote_text(*format));
  }
  if (const auto version = reader.integer(root, "version", true, "the session", 0, 1'000'000)) {
    if (*version != 1) {
      reader.error(*root.get("version"), "unsupported-version",
                   "lab-session version " + std::to_string(*version) +
                       " is not supported; this preylab reads version 1");
    }
  }
  LabSession session;
  if (const toml::node* date = root.get("date"); date == nullptr) {
    reader.error(root, "missing-key", "expected the session \"date\" (ISO 8601)");
  } else {
    session.date = iso_date(*date);
    if (session.date.empty()) {
      reader.error(*date, "bad-value", "expected \"date\" to be an ISO 8601 date");
    } else if (!core::is_iso8601_date(session.date)) {
      reader.error(*date, "session-date-invalid",
                   "expected \"date\" to be an ISO 8601 calendar date such as \"2005-03-14\", "
                   "found " +
                       detail::quote_text(session.date));
    }
  }
  session.operator_name = reader.string(root, "operator", true, "the session").value_or("");
  session.notes = reader.string(root, "notes", false, "the session").value_or("");
  if (const toml::node* emulated = root.get("emulated"); emulated != nullptr) {
    if (auto flag = emulated->value<bool>()) {
      session.emulated = *flag;
    } else {
      reader.error(*emulated, "bad-value", "expected \"emulated\" to be true or false");
    }
  }

  const toml::node* runs_node = root.get("runs");
  const toml::array* runs = runs_node != nullptr ? runs_node->as_array() : nullptr;
  if (runs_node != nullptr && runs == nullptr) {
    reader.error(*runs_node, "bad-value", "expected [[runs]] tables");
  } else if (runs == nullptr || runs->empty()) {
    reader.error(root, "missing-key", "expected at least one [[runs]] table");
  } else {
    for (const toml::node& run_node : *runs) {
      const toml::table* table = run_node.as_table();
      if (table == nullptr) {
        reader.error(run_node, "bad-value", "expected [[runs]] entries to be tables");
        continue;
      }
      const std::string where = "the run at line " + std::to_string(table->source().begin.line);
      reader.check_keys(
          *table,
          {"colony_size", "prey_probability", "strategy", "parameter_kind", "instance",
           "duration_s", "run_index", "status", "discard_reason", "notes", "robots"},
          where);
      LabRun run;
      run.line = static_cast<int>(table->source().begin.line);
      run.setup.colony_size = static_cast<int>(
          reader.integer(*table, "colony_size", true, where, 1, 10000).value_or(0));
      if (auto p = reader.number(*table, "prey_probability", true, where)) {
        if (*p > 0.0 && *p <= 1.0) {
          run.setup.prey_probability = *p;
        } else {
          reader.error(*table->get("prey_probability"), "bad-value",
                       "expected \"prey_probability\" in (0, 1] per second");
        }
      }
      run.strategy = reader.string(*table, "strategy", true, where).value_or("");
      if (table->get("strategy") != nullptr && !detail::is_identifier(run.strategy)) {
        reader.error(*table->get("strategy"), "bad-value", "expected a strategy id without blanks");
      }
      if (auto kind = reader.string(*table, "parameter_kind", false, where)) {
        run.parameter_kind = core::parameter_kind_from_string(*kind);
        if (!run.parameter_kind) {
          reader.error(*table->get("parameter_kind"), "bad-value",
                       "expected parameter_kind \"leave_probability_per_s\" or \"rest_time_s\"");
        }
      }
      run.instance_file = reader.string(*table, "instance", true, where).value_or("");
      if (auto seconds = reader.number(*table, "duration_s", true, where)) {
        if (*seconds > 0 && *seconds < 1e12) {
          run.duration_ms = static_cast<core::Millis>(std::llround(*seconds * 1000.0));
        } else {
          reader.error(*table->get("duration_s"), "bad-value",
                       "expected a positive \"duration_s\"");
        }
      }
      if (auto index = reader.integer(*table, "run_index", false, where, 0, 1'000'000'000)) {
        run.run_index = static_cast<int>(*index);
      }
      if (auto status = reader.string(*table, "status", false, where)) {
        if (auto parsed = core::run_status_from_string(*status)) {
          run.status = *parsed;
        } else {
          reader.error(*table->get("status"), "bad-value",
                       "expected status \"valid\" or \"discarded\"");
        }
      }
      run.discard_reason = reader.string(*table, "discard_reason", false, where).value_or("");
      if (run.status == core::RunStatus::discarded && run.discard_reason.empty()) {
        reader.error(*table, "missing-key", "a discarded run needs a \"discard_reason\"");
      }
      if (run.status == core::RunStatus::valid && !run.discard_reason.empty()) {
        reader.error(*table->get("discard_reason"), "bad-value",
                     "\"discard_reason\" given for a valid run");
      }
      run.notes = reader.string(*table, "notes", false, where).value_or("");

      const toml::node* robots_node = table->get("robots");
      const toml::array* robots = robots_node != nullptr ? robots_node->as_array() : nullptr;
      if (robots == nullptr || robots->empty()) {
        reader.error(robots_node != nullptr ? *robots_node : static_cast<const toml::node&>(*table),
                     "missing-key", "expected [[runs.robots]] tables (id, file) in " + where);
      } else {
        std::set<std::int64_t> ids;
        for (const toml::node& robot_node : *robots) {
          const toml::table* robot_table = robot_node.as_table();
          if (robot_table == nullptr) {
            reader.error(robot_node, "bad-value", "expected [[runs.robots]] entries to be tables");
            continue;
          }
          const std::string robot_where =
              "the robot at line " + std::to_string(robot_table->source().begin.line);
          reader.check_keys(*robot_table, {"id", "file"}, robot_where);
          LabRobotFile robot;
          robot.line = static_cast<int>(robot_table->source().begin.line);
          if (auto id = reader.integer(*robot_table, "id", true, robot_where, 1, 1'000'000)) {
            robot.robot = static_cast<int>(*id);
            if (!ids.insert(*id).second) {
              reader.error(*robot_table->get("id"), "duplicate-key",
                           "robot id " + std::to_string(*id) + " listed twice in " + where);
            }
          }
          robot.file = reader.string(*robot_table, "file", true, robot_where).value_or("");
          run.robots.push_back(std::move(robot));
        }
      }
      session.runs.push_back(std::move(run));
    }
  }
  sink.finish();
  if (sink.has_error())
    return diagnostics;
  return {std::move(session), std::move(diagnostics)};
}

}  // namespace preylab::parsers
