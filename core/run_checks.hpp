#pragma once
// The semantic layer of an import, between parsing and the store, the same for every format:
// each run is checked against itself and its instance (rule table: docs/formats.md, "Semantic
// rules"), and one rule decides whether a checked import may be written (used by `preylab
// import` and the GUI's import wizard alike).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/model.hpp"

namespace preylab::core {

// One semantic rule: its stable id (the Diagnostic::code it reports), its severity and what it
// checks. A `note` is a labelled fact of the run (stored with it, shown by `ls` and `show`),
// never a reason to reject.
struct SemanticRule {
  std::string_view id;
  Severity severity;
  std::string_view message;
};
[[nodiscard]] const std::vector<SemanticRule>& semantic_rules();
[[nodiscard]] const SemanticRule* find_semantic_rule(std::string_view id);

// Where a run's findings are reported.
struct RunCheckContext {
  const Instance* instance = nullptr;  // the run's instance; nullptr when none was found
  SourcePosition where;                // where the run is declared (whole-run findings)
  // Position of events[index] in its file (file:line); optional. Called only for findings.
  std::function<SourcePosition(std::size_t event_index)> locate_event;
};

// At most this many findings of one rule are reported per run; the rest are counted in one
// summary diagnostic, so a pathological input cannot produce megabytes of messages.
inline constexpr int kMaxFindingsPerRule = 10;

// Every semantic finding of one run (errors, warnings and notes), in rule order.
[[nodiscard]] std::vector<Diagnostic> check_run(const Run& run, const RunCheckContext& context);

// Findings of an instance on its own (prey after the end, outside the arena, in the nest),
// reported at `locate(prey index)` when given, else at `where`.
[[nodiscard]] std::vector<Diagnostic> check_instance(
    const Instance& instance, const SourcePosition& where,
    const std::function<SourcePosition(std::size_t prey_index)>& locate = {});

// A calendar date "YYYY-MM-DD", optionally followed by "THH:MM[:SS[.fff]]" and "Z" or
// "+HH:MM"/"-HH:MM" (the ISO 8601 forms a lab writes).
[[nodiscard]] bool is_iso8601_date(std::string_view text);

// Valid UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF); `bad_offset` receives
// the offset of the first invalid byte.
[[nodiscard]] bool is_valid_utf8(std::string_view text, std::size_t* bad_offset = nullptr);

// ---- the import-acceptance rule ------------------------------------------------------------

struct ImportAcceptance {
  int errors = 0;
  int warnings = 0;
  int notes = 0;
  std::optional<std::string> refusal;  // why the import is refused; nullopt when accepted
  [[nodiscard]] bool accepted() const { return !refusal.has_value(); }
};
// Errors always reject; warnings reject unless `lenient` (then they are stored with the runs);
// notes never reject.
[[nodiscard]] ImportAcceptance accept_import(const std::vector<Diagnostic>& diagnostics,
                                             bool lenient);

// A short summary of the warnings (or errors) of an import: a line per rule with its count,
// then the files with the most findings (at most `max_files` of them).
[[nodiscard]] std::vector<std::string> summarize_diagnostics(
    const std::vector<Diagnostic>& diagnostics, Severity severity, std::size_t max_files);

}  // namespace preylab::core
