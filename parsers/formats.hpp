#pragma once
// Readers and writers of preylab's file formats (grammar and examples: docs/formats.md).
// Every reader is a pure function over a stream: it never throws on bad input, never hangs,
// accepts LF and CRLF and a UTF-8 BOM, parses numbers locale-independently, and reports every
// problem as a Diagnostic naming file:line:column and what was expected. Each returns a
// core::Expected: the value with its warnings, or the errors (and warnings) in file order.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/model.hpp"

namespace preylab::parsers {

enum class FileFormat { unknown, instance, simlog, rcx, manifest, events_csv };
[[nodiscard]] std::string to_string(FileFormat format);  // "instance", "simlog", ...
// Detects the format from the first bytes of a file's content (never from its name).
[[nodiscard]] FileFormat detect_format(std::string_view head);

// Called with the bytes consumed so far; returning false cancels the parse (an error
// "cancelled" is reported).
using Progress = std::function<bool(std::uint64_t bytes_done)>;

// ---- Instance file --------------------------------------------------------------------
[[nodiscard]] core::Expected<core::Instance> parse_instance(std::istream& in,
                                                            const std::string& file_name,
                                                            const Progress& progress = {});
void write_instance(std::ostream& out, const core::Instance& instance);
// SHA-256 of the canonical prey list (duration and prey lines as write_instance prints them).
[[nodiscard]] std::string instance_content_hash(const core::Instance& instance);

// ---- Simulator log: one file per run; returns a Run with source = sim ------------------
[[nodiscard]] core::Expected<core::Run> parse_simlog(std::istream& in, const std::string& file_name,
                                                     const Progress& progress = {});
void write_simlog(std::ostream& out, const core::Run& run);

// ---- RCX download: one file per robot, integers only ---------------------------------
struct RcxRecord {
  std::int64_t sequence = 0;  // brick's record counter, 1-based, +1 per record
  std::int64_t t_ms = 0;      // since the run button
  int code = 0;            // 1..6 = left nest, gripped, deposited, gave up, back in nest, parameter
  std::int64_t value = 0;  // parameter × parameter_scale for code 6, else 0
  int line = 0;            // where the record is in its file (set by parse_rcx; 0 = unknown)
};
struct RcxDownload {
  int robot = 0;                         // robot id stored on the brick
  std::string program;                   // BrickOS program name, e.g. "labella"
  std::int64_t parameter_scale = 10000;  // fixed-point scale of parameter values
  bool log_full = false;                 // the brick stopped logging because its memory was full
  std::vector<RcxRecord> records;
  // Records the brick says it logged (the END line); nullopt = the last record's sequence.
  // Larger than the last sequence when the tail of the log was lost.
  std::optional<std::int64_t> logged_count;
  // Where the download was read from (set by parse_rcx), for diagnostics naming file:line.
  std::string file_name;
  int robot_line = 0;    // line of the ROBOT header
  int program_line = 0;  // line of the PROGRAM header
  // True when records were lost: the sequence numbers skip, or END counts more records.
  [[nodiscard]] bool records_lost() const;
  // The records as model events (robot = `robot`, parameter = value / parameter_scale).
  [[nodiscard]] std::vector<core::Event> events() const;
};
[[nodiscard]] core::Expected<RcxDownload> parse_rcx(std::istream& in, const std::string& file_name,
                                                    const Progress& progress = {});
void write_rcx(std::ostream& out, const RcxDownload& download);

// ---- Lab-session manifest (TOML) -------------------------------------------------------
struct LabRobotFile {
  int robot = 0;
  std::string file;  // relative to the manifest's folder
  int line = 0;      // where the robot's table starts in the manifest, for diagnostics
};
struct LabRun {
  core::Setup setup;
  core::StrategyId strategy;
  std::optional<core::ParameterKind> parameter_kind;  // default from the strategy when known
  std::string instance_file;                          // relative to the manifest's folder
  core::Millis duration_ms = 3'600'000;
  std::optional<int> run_index;
  core::RunStatus status = core::RunStatus::valid;
  std::string discard_reason;
  std::string notes;
  std::vector<LabRobotFile> robots;
  int line = 0;  // where the run's table starts in the manifest, for diagnostics
};
struct LabSession {
  std::string date;  // ISO 8601
  std::string operator_name;
  std::string notes;
  bool emulated = false;  // stand-in data from the simulator's lab profile, never real robots
  std::vector<LabRun> runs;
};
[[nodiscard]] core::Expected<LabSession> parse_manifest(std::istream& in,
                                                        const std::string& file_name);
void write_manifest(std::ostream& out, const LabSession& session);

// ---- Generic event CSV (for other simulators' logs) ------------------------------------
[[nodiscard]] core::Expected<std::vector<core::Run>> parse_events_csv(
    std::istream& in, const std::string& file_name, const Progress& progress = {});
void write_events_csv(std::ostream& out, const std::vector<core::Run>& runs);

// Default parameter kind of the built-in strategies ("labella" → leave probability, others →
// rest time); nullopt for unknown strategies.
[[nodiscard]] std::optional<core::ParameterKind> default_parameter_kind(const core::StrategyId& id);

}  // namespace preylab::parsers
