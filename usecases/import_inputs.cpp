#include "usecases/import_inputs.hpp"

#include <chrono>
#include <filesystem>

namespace preylab::usecases {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

core::Expected<ImportOutcome> import_inputs(ImportOptions options) {
  ImportOutcome outcome;
  std::error_code ec;
  // Runs whose instance is already in the study are checked against the stored instance.
  if (std::filesystem::exists(options.study, ec)) {
    auto opened = core::StudyStore::open(options.study, core::StudyStore::OpenMode::existing_only);
    if (!opened.ok())
      return opened.errors();
    outcome.store = std::move(opened.value());
  }
  add_memory_sessions(options.load, options.sessions);
  const auto load_start = std::chrono::steady_clock::now();
  CheckPolicy policy;
  policy.lenient = options.lenient;
  policy.conflicts = false;  // the store refuses them in its transaction, as it always has
  outcome.check = check_inputs(std::move(options.load), outcome.store.get(), policy);
  outcome.read_and_parse_s = seconds_since(load_start);
  const core::ImportBatch& batch = outcome.check.batch;
  if (!outcome.check.acceptance.accepted() || (batch.runs.empty() && batch.instances.empty()))
    return outcome;
  core::ImportPolicy store_policy;
  store_policy.replace = options.replace;
  const auto store_start = std::chrono::steady_clock::now();
  if (outcome.store) {
    outcome.stored = outcome.store->import_batch(batch, store_policy);
  } else {
    // A new study is created atomically; the store never removes a file on failure.
    auto imported = core::StudyStore::import_into(options.study, batch, store_policy);
    if (imported.ok()) {
      outcome.store = std::move(imported.value().store);
      outcome.stored = core::Expected<core::ImportReport>(imported.value().report);
    } else {
      outcome.stored = core::Expected<core::ImportReport>(imported.errors());
    }
  }
  outcome.store_s = seconds_since(store_start);
  return outcome;
}

}  // namespace preylab::usecases
