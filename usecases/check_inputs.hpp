#pragma once
// `preylab check` and the import wizard's preview: every import rule on the inputs (formats,
// lab sessions, the semantic rules of docs/formats.md, and, against a study, conflicts with
// what it holds), without writing anything.
#include <optional>
#include <string>
#include <vector>

#include "core/import_batch.hpp"
#include "core/run_checks.hpp"
#include "parsers/load_inputs.hpp"

namespace preylab::core {
class StudyStore;
}

namespace preylab::usecases {

// What an import would do with a run of the batch, given the study.
enum class RunState {
  new_run,    // not in the study
  unchanged,  // the study holds the same content (a no-op)
  changed,    // the study holds other content under the key (refused unless replaced)
  repeated,   // a second run with this key among the inputs
};

struct CheckResult {
  core::ImportBatch batch;           // the runs that passed, every file read, every diagnostic
  std::vector<RunState> run_states;  // one per batch.runs (empty unless policy.conflicts)
  core::ImportAcceptance acceptance;
  int conflicts = 0;  // runs and instances the study holds with other content (not replaced)
};

// The lab sessions given in memory become manifests named "session.toml", "session-2.toml",
// ... (absolute paths inside them are used as they are).
void add_memory_sessions(parsers::LoadOptions& load,
                         const std::vector<parsers::LabSession>& sessions);

struct CheckPolicy {
  bool lenient = false;   // warnings do not refuse
  bool replace = false;   // other content under an existing key is no conflict
  bool conflicts = true;  // report conflicts (an import leaves them to the store's refusal)
};

// Checks the inputs; `study` (may be null) supplies the stored instances and the runs to
// compare with. Conflicts are added to batch.diagnostics as errors ("run-conflict",
// "instance-conflict"), the codes the store refuses with.
[[nodiscard]] CheckResult check_inputs(parsers::LoadOptions load, const core::StudyStore* study,
                                       const CheckPolicy& policy);

// The store's notion of "the same run" (the fields core/study_store.cpp hashes; paths,
// importer version and warnings do not count). Events are compared by time then robot; NaN
// values equal each other.
[[nodiscard]] bool same_run_content(const core::Run& a, const core::Run& b);

// The state of each run of `batch` against `study` (null: every run is new unless repeated).
[[nodiscard]] std::vector<RunState> run_states(const core::ImportBatch& batch,
                                               const core::StudyStore* study);

}  // namespace preylab::usecases
