#pragma once
// Positioned diagnostics shared by parsers, the store and the CLI.
//
// The error rule — one channel; this comment is its one statement (grep "The error rule"):
//  1. Anything a user's input can get wrong (a file, an option's value, a study's contents) is
//     reported as a value: Expected<T>, or Status when there is no value, carrying Diagnostics
//     with file:line. Library code returns it; only app/ turns it into a message and an exit
//     code (2 for rejected input).
//  2. Exceptions are for what no input can cause: a broken contract (std::logic_error and its
//     kind: a caller passing what the callee's preconditions exclude), cancellation
//     (analysis::Cancelled, sim::JobArrayInterrupted), and the machine failing beneath us (the
//     file system refusing a write, SQLite or OpenSSL failing: std::runtime_error), which the app
//     reports as an internal error (exit 3).
//  3. stats/ depends on nothing of ours, so it cannot return a Diagnostic: its tests report
//     stats::Status (ok, undefined, invalid_input, infeasible) in their result, never a throw for
//     data. The caller that gave stats its matrix decides once, at that boundary: a user's table
//     that stats refuses becomes an input error (app/cli/stats_commands.cpp); an undefined test
//     on a study is a result the reports show as such (analysis/).
//  4. app/ is the boundary: it prints a failure's diagnostics and exits with the code; in app/cli
//     that exit is the CommandFailure exception (app/cli/commands.hpp), handled in main() only.
// No other channel: no {ok, error} structs, no empty-string-for-success, no exception for input
// (a std::invalid_argument is a logic_error: only for what the caller was bound to check first).
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace preylab::core {

struct SourcePosition {
  std::string file;  // path as given by the user
  int line = 0;      // 1-based; 0 = whole file
  int column = 0;    // 1-based; 0 = whole line
};

// A note is a labelled fact of a run (e.g. records lost in an RCX download): stored with the
// run and shown, never a reason to reject an import.
enum class Severity { warning, error, note };
[[nodiscard]] const char* to_string(Severity severity);  // "warning", "error", "note"
[[nodiscard]] std::optional<Severity> severity_from_string(const std::string& text);

struct Diagnostic {
  Severity severity = Severity::error;
  SourcePosition where;
  std::string code;     // stable machine id, e.g. "sequence-gap", "truncated"
  std::string message;  // what was found and what was expected

  // "file:line:column: error: message [code]"
  [[nodiscard]] std::string to_string() const;
};

[[nodiscard]] bool has_errors(const std::vector<Diagnostic>& diagnostics);

// The one result type of core, parsers and sim (modelled on PlotJuggler 4's Expected): a value
// with the warnings and notes found on the way, or no value and the diagnostics explaining why
// (at least one error, with any warnings, in file order). Exceptions stay for broken contracts:
// building a failure without an error, or a value with an error, throws std::logic_error.
template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value, std::vector<Diagnostic> warnings = {})  // NOLINT(google-explicit-constructor)
      : value_(std::move(value)), diagnostics_(std::move(warnings)) {
    if (has_errors(diagnostics_))
      throw std::logic_error("Expected: a value cannot come with errors");
  }
  Expected(std::vector<Diagnostic> diagnostics)  // NOLINT(google-explicit-constructor)
      : diagnostics_(std::move(diagnostics)) {
    if (!has_errors(diagnostics_))
      throw std::logic_error("Expected: a failure needs at least one error");
  }
  static Expected failure(Diagnostic error) {
    error.severity = Severity::error;
    return Expected(std::vector<Diagnostic>{std::move(error)});
  }

  [[nodiscard]] bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // The value; std::bad_optional_access on a failure (a broken contract).
  T& value() { return value_.value(); }
  const T& value() const { return value_.value(); }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  // Every diagnostic in file order: warnings and notes only when ok(), at least one error
  // otherwise.
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  [[nodiscard]] std::vector<Diagnostic> take_diagnostics() { return std::move(diagnostics_); }
  // The diagnostics of a failure (the same list as diagnostics(); empty when ok()).
  [[nodiscard]] const std::vector<Diagnostic>& errors() const {
    return ok() ? no_diagnostics() : diagnostics_;
  }

 private:
  static const std::vector<Diagnostic>& no_diagnostics() {
    static const std::vector<Diagnostic> none;
    return none;
  }
  std::optional<T> value_;
  std::vector<Diagnostic> diagnostics_;
};

// Expected without a value: success with its warnings, or the diagnostics of a failure.
struct Done {};
using Status = Expected<Done>;
[[nodiscard]] inline Status success(std::vector<Diagnostic> warnings = {}) {
  return Status(Done{}, std::move(warnings));
}

// An input error at `where` as a one-diagnostic failure, for `return input_error(...)`.
[[nodiscard]] inline std::vector<Diagnostic> input_error(SourcePosition where, std::string code,
                                                         std::string message) {
  return {Diagnostic{Severity::error, std::move(where), std::move(code), std::move(message)}};
}

}  // namespace preylab::core
