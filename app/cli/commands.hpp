#pragma once
// Each group of `preylab` subcommands registers itself here; main.cpp calls every add_*.
// A command reports failure by throwing CommandFailure; main() maps it to the exit code.
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/model.hpp"

namespace preylab::core {
class StudyStore;
}

namespace CLI {
class App;
}

namespace preylab::app {

// Documented exit codes (README, `preylab --help`).
// 4: `validate --fail-on` and the overall verdict is at least that bad (the report is written).
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,
  kExitInputRejected = 2,
  kExitInternal = 3,
  kExitVerdict = 4,
  kExitInterrupted = 128  // + the signal: 130 for Ctrl-C (SIGINT), 143 for SIGTERM, as shells
};

class CommandFailure : public std::runtime_error {
 public:
  CommandFailure(int exit_code, const std::string& message)
      : std::runtime_error(message), exit_code_(exit_code) {}
  [[nodiscard]] int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Prints every diagnostic (file:line: ...) to stderr, then fails with exit 2 (input rejected).
[[noreturn]] void reject(const std::vector<core::Diagnostic>& errors, const std::string& summary);
// A use case's failure (usecases/study.hpp, failure()): its causes (file:line) on stderr, then
// exit 2 with its summary, the last diagnostic.
[[noreturn]] void reject_failure(const std::vector<core::Diagnostic>& failure);
// The value of a use case, or its failure rejected (exit 2).
template <class T>
T accepted(core::Expected<T> result) {
  if (!result.ok())
    reject_failure(result.errors());
  return std::move(result.value());
}

// The study at `path`, which must exist (else exit 2 naming it).
[[nodiscard]] std::unique_ptr<core::StudyStore> open_existing(const std::string& path);
// The run with key `wanted`, else the one run whose key contains it (else exit 2).
[[nodiscard]] core::Run find_run(const core::StudyStore& store, const std::string& wanted);

void add_import_commands(CLI::App& app);     // import, check
void add_study_commands(CLI::App& app);      // ls, show, export, export-raw
void add_stats_commands(CLI::App& app);      // stats friedman|permutation|posthoc|adjust
void add_sim_commands(CLI::App& app);        // instances, strategies, simulate
void add_analysis_commands(CLI::App& app);   // analyze, validate, histogram, timeline
void add_plan_commands(CLI::App& app);       // plan
void add_calibrate_commands(CLI::App& app);  // calibrate

}  // namespace preylab::app
