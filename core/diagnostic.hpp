#pragma once
// Positioned diagnostics shared by parsers, the store and the CLI.
// Recoverable problems travel as values (Diagnostic lists, Expected<T>); exceptions are kept
// for broken contracts and I/O failures that cannot be reported otherwise.
#include <optional>
#include <string>
#include <utility>
#include <variant>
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

// A value or the diagnostics explaining why there is none.
template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Expected(std::vector<Diagnostic> errors) : state_(std::move(errors)) {}  // NOLINT
  static Expected failure(Diagnostic error) {
    return Expected(std::vector<Diagnostic>{std::move(error)});
  }

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<T>(state_); }
  const T& value() const { return std::get<T>(state_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const std::vector<Diagnostic>& errors() const {
    return std::get<std::vector<Diagnostic>>(state_);
  }

 private:
  std::variant<T, std::vector<Diagnostic>> state_;
};

}  // namespace preylab::core
