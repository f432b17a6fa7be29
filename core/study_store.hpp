#pragma once
// The study: one SQLite file (WAL, versioned schema with migrations) holding instances, runs,
// robots, events and the raw bytes of every imported file with its SHA-256, and the ledger of
// its validation looks (core/validation_ledger.hpp).
// An import, like a recorded look, is one transaction: all or nothing.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/import_batch.hpp"
#include "core/model.hpp"
#include "core/validation_ledger.hpp"

struct sqlite3;

namespace preylab::core {

struct ImportPolicy {
  bool replace = false;  // different content for an existing key replaces it (old version kept)
  // Called after each run is written inside the transaction (runs_done of runs_total); lets a
  // caller show progress. Nothing is visible to other connections before the commit.
  std::function<void(int runs_done, int runs_total)> progress;
};

struct ImportReport {
  int runs_added = 0;
  int runs_unchanged = 0;  // identical content already in the study (a no-op)
  int runs_replaced = 0;
  int instances_added = 0;
  int instances_unchanged = 0;
  int files_stored = 0;               // raw files newly stored
  std::vector<std::string> messages;  // one line per run: "added sim:4x0.01:labella:..."
};

struct RunSummary {
  std::string id;  // run_key()
  RunSource source = RunSource::sim;
  bool emulated = false;
  Setup setup;
  StrategyId strategy;
  std::string instance_id;
  std::optional<std::uint64_t> seed;
  RunStatus status = RunStatus::valid;
  std::string discard_reason;
  int warning_count = 0;  // warnings stored with --lenient
  int note_count = 0;     // labelled facts (lost RCX records, a full brick log, ...)
};

struct RunFilter {
  std::optional<RunSource> source;
  std::optional<Setup> setup;
  std::optional<StrategyId> strategy;
  bool include_discarded = true;
};

class StudyStore {
 public:
  enum class OpenMode { create_or_open, existing_only };
  [[nodiscard]] static Expected<std::unique_ptr<StudyStore>> open(const std::string& path,
                                                                  OpenMode mode);
  ~StudyStore();
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  [[nodiscard]] int schema_version() const;

  // Imports `batch` into the study at `path`, creating the study when there is none. A new
  // study is built in a temporary file next to `path` and linked into place (link(2), which
  // never replaces a file) only once the import has committed: a refused or failed import
  // leaves no file behind and never removes one that another process created meanwhile. When
  // another process creates the study first, the import goes into that study instead.
  struct ImportInto {
    ImportReport report;
    std::unique_ptr<StudyStore> store;  // the study, open
    bool created = false;               // this import created the study file
  };
  [[nodiscard]] static Expected<ImportInto> import_into(const std::string& path,
                                                        const ImportBatch& batch,
                                                        const ImportPolicy& policy);

  // One transaction. Refuses (error, nothing written) when a key exists with different content
  // and policy.replace is false, or when a run's instance is neither in the batch nor stored.
  [[nodiscard]] Expected<ImportReport> import_batch(const ImportBatch& batch,
                                                    const ImportPolicy& policy);

  [[nodiscard]] std::vector<RunSummary> list_runs(const RunFilter& filter = {}) const;
  [[nodiscard]] std::optional<Run> load_run(const std::string& run_id) const;  // current version
  [[nodiscard]] std::vector<Run> load_runs(const RunFilter& filter = {}) const;
  [[nodiscard]] std::optional<Instance> load_instance(const std::string& instance_id) const;
  [[nodiscard]] std::vector<Instance> load_instances() const;
  [[nodiscard]] std::vector<RawFile> raw_files() const;  // every stored raw file, all versions
  // SHA-256 over the current runs' and instances' content hashes: identifies the study's data
  // for provenance in reports.
  [[nodiscard]] std::string content_hash() const;
  // Result of SQLite's PRAGMA integrity_check: "ok" for a sound file.
  [[nodiscard]] std::string integrity_check() const;
  // Every stored version of a key, oldest first (current one last unless replaced).
  struct RunVersion {
    int version = 0;
    bool is_current = false;
    std::string content_hash;
    std::string imported_at;  // ISO 8601 UTC
  };
  [[nodiscard]] std::vector<RunVersion> run_versions(const std::string& run_id) const;

  // The study's validation ledger (docs/study-store.md, "Validation looks"), read in one
  // snapshot: margins sorted by member, looks ascending, each with the cells it added sorted by
  // (setup, strategy, instance_id) and their run id lists as stored. Empty for a study that was
  // never validated. Error `study-damaged` when a stored run id list is not a JSON array of
  // strings; `store-failure` when SQLite fails.
  [[nodiscard]] Expected<ValidationLedger> load_validation_ledger() const;

  // Records one look and the margins it fixed, in one transaction (BEGIN IMMEDIATE), and
  // returns the look's number. `look.recorded_at` is ignored: the store sets it (ISO 8601 UTC,
  // ms). Refused, with nothing written:
  //   validation-look-race      look.look is not above the largest stored look: another
  //                             validate recorded that look meanwhile (run validate again);
  //   validation-look-number    look.look skips numbers (it must be the largest stored + 1);
  //   validation-margin-conflict a member already stored (or given twice) with another margin,
  //                             scale, sim_reference, rule or first_look (an identical one is a
  //                             no-op);
  //   validation-margin-look    a new member whose first_look is not this look;
  //   validation-look-invalid   design not "anytime"/"fixed", summary_json not JSON, a
  //                             negative count, a non-finite number, an empty member, or the
  //                             same (setup, strategy, instance_id) cell twice.
  [[nodiscard]] Expected<int> record_validation_look(
      const ValidationLookRecord& look, const std::vector<ValidationMarginRecord>& new_margins);

 private:
  explicit StudyStore(sqlite3* db);
  Expected<ImportReport> import_batch_transaction(const ImportBatch& batch,
                                                  const ImportPolicy& policy);
  Expected<int> record_validation_look_transaction(
      const ValidationLookRecord& look, const std::vector<ValidationMarginRecord>& new_margins);
  sqlite3* db_;
};

}  // namespace preylab::core
