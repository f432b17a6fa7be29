#pragma once
// Helpers of the parser tests: parse from a string, look for a diagnostic code.
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "core/diagnostic.hpp"
#include "parsers/formats.hpp"

namespace preylab::parsers::testing {

inline bool has_diagnostic(const std::vector<core::Diagnostic>& diagnostics,
                           const std::string& code, core::Severity severity) {
  return std::any_of(diagnostics.begin(), diagnostics.end(), [&](const core::Diagnostic& d) {
    return d.code == code && d.severity == severity;
  });
}
inline bool has_error(const std::vector<core::Diagnostic>& d, const std::string& code) {
  return has_diagnostic(d, code, core::Severity::error);
}
inline bool has_warning(const std::vector<core::Diagnostic>& d, const std::string& code) {
  return has_diagnostic(d, code, core::Severity::warning);
}
inline bool has_note(const std::vector<core::Diagnostic>& d, const std::string& code) {
  return has_diagnostic(d, code, core::Severity::note);
}
inline const core::Diagnostic* find_diagnostic(const std::vector<core::Diagnostic>& diagnostics,
                                               const std::string& code) {
  for (const auto& d : diagnostics) {
    if (d.code == code)
      return &d;
  }
  return nullptr;
}
inline std::string all_messages(const std::vector<core::Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics)
    text += d.to_string() + "\n";
  return text;
}

inline core::Expected<core::Instance> instance_from(const std::string& text,
                                                    const std::string& name = "t.instance") {
  std::istringstream in(text);
  return parse_instance(in, name);
}
inline core::Expected<core::Run> simlog_from(const std::string& text,
                                             const std::string& name = "t.simlog") {
  std::istringstream in(text);
  return parse_simlog(in, name);
}
inline core::Expected<RcxDownload> rcx_from(const std::string& text,
                                            const std::string& name = "robot3.rcx") {
  std::istringstream in(text);
  return parse_rcx(in, name);
}
inline core::Expected<LabSession> manifest_from(const std::string& text,
                                                const std::string& name = "session.toml") {
  std::istringstream in(text);
  return parse_manifest(in, name);
}
inline core::Expected<std::vector<core::Run>> csv_from(const std::string& text,
                                                       const std::string& name = "t.csv") {
  std::istringstream in(text);
  return parse_events_csv(in, name);
}

// A valid simulator log with two robots and the given event lines.
inline std::string simlog_with_events(const std::string& events, const std::string& end) {
  return "# preylab-simlog 1\n"
         "simulator preylab-sim 0.1.0\n"
         "strategy labella\n"
         "colony_size 2\n"
         "prey_probability 0.01\n"
         "instance_id p0.01-s0001\n"
         "instance_hash " +
         std::string(64, 'a') +
         "\n"
         "seed 42\n"
         "duration_s 3600\n"
         "status valid\n"
         "events\n" +
         events + end;
}

inline std::string rcx_with_records(const std::string& records, const std::string& end) {
  return "RCXLOG 1\nROBOT 3\nPROGRAM labella\nSCALE 10000\n" + records + end;
}

}  // namespace preylab::parsers::testing
