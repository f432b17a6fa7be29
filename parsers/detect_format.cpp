// Format detection by content and the small shared lookups of formats.hpp.
#include "parsers/formats.hpp"

#include "core/strategy_kinds.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

std::string to_string(FileFormat format) {
  switch (format) {
    case FileFormat::instance:
      return "instance";
    case FileFormat::simlog:
      return "simlog";
    case FileFormat::rcx:
      return "rcx";
    case FileFormat::manifest:
      return "manifest";
    case FileFormat::events_csv:
      return "events-csv";
    case FileFormat::unknown:
      break;
  }
  return "unknown";
}

std::optional<core::ParameterKind> default_parameter_kind(const core::StrategyId& id) {
  return core::builtin_parameter_kind(id);
}

namespace {

bool starts_with_word(std::string_view line, std::string_view word) {
  if (line.substr(0, word.size()) != word)
    return false;
  return line.size() == word.size() || line[word.size()] == ' ' || line[word.size()] == '\t';
}

// `format = "preylab-lab-session"` with any blanks around '=' and either quote kind.
bool is_manifest_format_line(std::string_view line) {
  line = detail::trim(line);
  if (line.substr(0, 6) != "format")
    return false;
  line = detail::trim(line.substr(6));
  if (line.empty() || line.front() != '=')
    return false;
  line = detail::trim(line.substr(1));
  const auto hash = line.find('#');  // a trailing TOML comment
  if (hash != std::string_view::npos)
    line = detail::trim(line.substr(0, hash));
  return line == "\"preylab-lab-session\"" || line == "'preylab-lab-session'";
}

}  // namespace

FileFormat detect_format(std::string_view head) {
  if (head.substr(0, 3) == "\xEF\xBB\xBF")
    head.remove_prefix(3);
  bool toml_comments_seen = false;
  while (!head.empty()) {
    const auto newline = head.find('\n');
    std::string_view line = head.substr(0, newline);
    head = newline == std::string_view::npos ? std::string_view() : head.substr(newline + 1);
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    if (detail::is_blank(line))
      continue;
    line = detail::trim(line);
    if (toml_comments_seen) {
      // Only a manifest may start with ordinary comment lines.
      if (line.front() == '#')
        continue;
      return is_manifest_format_line(line) ? FileFormat::manifest : FileFormat::unknown;
    }
    if (starts_with_word(line, "# preylab-instance"))
      return FileFormat::instance;
    if (starts_with_word(line, "# preylab-simlog"))
      return FileFormat::simlog;
    if (starts_with_word(line, "RCXLOG"))
      return FileFormat::rcx;
    if (line.substr(0, 14) == "run_id,source,")
      return FileFormat::events_csv;
    if (is_manifest_format_line(line))
      return FileFormat::manifest;
    if (line.front() == '#') {
      toml_comments_seen = true;
      continue;
    }
    return FileFormat::unknown;
  }
  return FileFormat::unknown;
}

}  // namespace preylab::parsers
