// A study written by schema version 1 (one SQLite row per event) opens under version 2 (a
// packed blob per run): every event, the study's content hash and the raw files survive.
// The fixture tests/store/fixtures/study-schema-v1.db was written by preylab with schema 1:
// `preylab import --study study-schema-v1.db --manifest sample_logs/lab/4x0.01/session.toml
// sample_logs/sim/4x0.01/labella/run-000{0,1}.simlog
// sample_logs/sim/instances/p0.01-s000[0-4].instance` (17 runs, 3,494 events), whose `preylab ls`
// printed the content hash checked below.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "core/model.hpp"
#include "core/study_store.hpp"
#include "parsers/load_inputs.hpp"
#include "tests/store/store_fixtures.hpp"

namespace preylab {
namespace {

namespace fs = std::filesystem;
using core::StudyStore;

int count_rows(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  int out = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    out = sqlite3_column_int(stmt, 0);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

#define ADD_FAILURE_IF_ERROR(d) EXPECT_NE((d).severity, core::Severity::error) << (d).to_string()

bool same_event(const core::Event& a, const core::Event& b) {
  return a.t_ms == b.t_ms && a.robot == b.robot && a.kind == b.kind &&
         (a.value == b.value || (std::isnan(a.value) && std::isnan(b.value)));
}

TEST(StoreMigration, VersionOneStudyKeepsEveryEventAndItsContentHash) {
  const fs::path dir =
      fs::temp_directory_path() / ("preylab-migration-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path study = dir / "study.db";
  fs::copy_file(PREYLAB_STORE_FIXTURES "/study-schema-v1.db", study);
  ASSERT_EQ(count_rows(study, "PRAGMA user_version"), 1);
  ASSERT_EQ(count_rows(study, "SELECT count(*) FROM events"), 3494);

  auto opened = StudyStore::open(study.string(), StudyStore::OpenMode::existing_only);
  ASSERT_TRUE(opened.ok()) << opened.errors().front().to_string();
  auto& store = *opened.value();
  EXPECT_EQ(store.schema_version(), 3);  // the latest: 1 -> 2 -> 3
  EXPECT_EQ(store.integrity_check(), "ok");
  EXPECT_EQ(store.content_hash(), store_test::kV1ContentHash);
  const auto runs = store.load_runs();
  ASSERT_EQ(runs.size(), store_test::kV1Runs);
  EXPECT_EQ(store_test::event_count(runs), store_test::kV1Events);

  // The raw files come back byte for byte; parsed again, they give the very events stored.
  // (A file is stored once per content, under the path it was first imported from; each run
  // names the paths it came from.)
  const fs::path inputs = dir / "inputs";
  std::map<std::string, std::string> bytes_by_sha;
  const auto write_input = [&](const std::string& path, const std::string& bytes) {
    const fs::path target = inputs / path;
    fs::create_directories(target.parent_path());
    std::ofstream(target, std::ios::binary) << bytes;
  };
  for (const auto& raw : store.raw_files()) {
    bytes_by_sha[raw.sha256] = raw.bytes;
    write_input(raw.path, raw.bytes);
  }
  for (const auto& run : runs) {
    for (const auto& file : run.provenance.files)
      write_input(file.path, bytes_by_sha.at(file.sha256));
  }
  parsers::LoadOptions options;
  options.paths = {inputs.string()};
  const core::ImportBatch batch = parsers::load_inputs(options);
  for (const auto& d : batch.diagnostics)
    ADD_FAILURE_IF_ERROR(d);
  ASSERT_EQ(batch.runs.size(), store_test::kV1Runs);
  for (const auto& parsed : batch.runs) {
    const auto stored = store.load_run(core::run_key(parsed));
    ASSERT_TRUE(stored.has_value()) << core::run_key(parsed);
    ASSERT_EQ(stored->events.size(), parsed.events.size()) << stored->id;
    for (std::size_t i = 0; i < parsed.events.size(); ++i)
      ASSERT_TRUE(same_event(stored->events[i], parsed.events[i])) << stored->id << " event " << i;
  }
  // Imported again into the migrated study: all unchanged (same content hashes), nothing new.
  auto again = store.import_batch(batch, core::ImportPolicy{});
  ASSERT_TRUE(again.ok()) << again.errors().front().to_string();
  EXPECT_EQ(again->runs_unchanged, 17);
  EXPECT_EQ(again->runs_added + again->runs_replaced, 0);
  EXPECT_EQ(store.content_hash(), store_test::kV1ContentHash);
  opened = StudyStore::open(study.string(), StudyStore::OpenMode::existing_only);  // closes it
  EXPECT_EQ(count_rows(study, "SELECT count(*) FROM sqlite_master WHERE name = 'events'"), 0);
  EXPECT_EQ(count_rows(study, "SELECT sum(event_count) FROM run_events"), 3494);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace preylab
