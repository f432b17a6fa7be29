#include "core/diagnostic.hpp"

#include <algorithm>

namespace preylab::core {

std::string Diagnostic::to_string() const {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    out += ':' + std::to_string(where.line);
    if (where.column > 0)
      out += ':' + std::to_string(where.column);
  }
  out += ": ";
  out += core::to_string(severity);
  out += ": ";
  out += message;
  if (!code.empty())
    out += " [" + code + "]";
  return out;
}

const char* to_string(Severity severity) {
  switch (severity) {
    case Severity::error:
      return "error";
    case Severity::warning:
      return "warning";
    case Severity::note:
      return "note";
  }
  return "error";
}

std::optional<Severity> severity_from_string(const std::string& text) {
  if (text == "error")
    return Severity::error;
  if (text == "warning")
    return Severity::warning;
  if (text == "note")
    return Severity::note;
  return std::nullopt;
}

bool has_errors(const std::vector<Diagnostic>& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::error; });
}

}  // namespace preylab::core
