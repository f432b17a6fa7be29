// The study store: import, reopen, dedupe, conflicts, versions, schema checks, integrity.
#include "core/study_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/store/store_fixtures.hpp"

namespace preylab {
namespace {

using core::StudyStore;
using namespace store_test;

std::unique_ptr<StudyStore> open_store(const std::filesystem::path& path) {
  auto store = StudyStore::open(path.string(), StudyStore::OpenMode::create_or_open);
  if (!store.ok()) {
    ADD_FAILURE() << store.errors().front().to_string();
    return nullptr;
  }
  return std::move(store.value());
}

// Runs one SQL query on a separate connection and returns the first column of the first row.
std::string query_text(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  std::string out;
  if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr) {
    out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

void exec_sql(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
  sqlite3_close(db);
}

bool has_code(const std::vector<core::Diagnostic>& errors, const std::string& code) {
  for (const auto& e : errors) {
    if (e.code == code)
      return true;
  }
  return false;
}

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = dir_ / "study.db";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_, path_;
};

TEST_F(StoreTest, NewStudyHasTheLatestSchemaVersionInWalModeWithForeignKeys) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  EXPECT_EQ(store->schema_version(), 3);
  EXPECT_EQ(query_text(path_, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(query_text(path_, "SELECT count(*) FROM schema_migrations WHERE version = 1"), "1");
  EXPECT_EQ(query_text(path_, "PRAGMA application_id"), std::to_string(0x50524c42));
  // The store's own connection enforces foreign keys: a dangling event is refused.
  EXPECT_EQ(store->integrity_check(), "ok");
}

TEST_F(StoreTest, ImportThenReopenRebuildsRunsAndInstances) {
  const auto instance = make_instance("p0.01-s0001", 30, 1);
  auto run = make_run(instance, "labella", 11);
  // Events arrive out of order; the store sorts them by (t_ms, robot), keeping the logged order
  // of one robot's events at the same ms.
  std::reverse(run.events.begin(), run.events.end());
  run.warnings.push_back(core::Diagnostic{
      core::Severity::warning, {"a.log", 12, 3}, "late", "event later than expected"});
  auto batch = batch_of({instance}, {run});
  {
    auto store = open_store(path_);
    ASSERT_TRUE(store);
    auto report = store->import_batch(batch, {});
    ASSERT_TRUE(report.ok()) << report.errors().front().to_string();
    EXPECT_EQ(report->runs_added, 1);
    EXPECT_EQ(report->instances_added, 1);
    EXPECT_EQ(report->files_stored, 1);
    ASSERT_EQ(report->messages.size(), 1u);
    EXPECT_EQ(report->messages[0], "added " + core::run_key(run));
  }
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto loaded = store->load_run(core::run_key(run));
  ASSERT_TRUE(loaded.has_value());
  const core::Run& original = batch.runs[0];
  EXPECT_EQ(loaded->id, core::run_key(original));
  EXPECT_EQ(loaded->source, core::RunSource::sim);
  EXPECT_EQ(loaded->setup, original.setup);
  EXPECT_EQ(loaded->strategy, "labella");
  EXPECT_EQ(loaded->parameter_kind, core::ParameterKind::leave_probability_per_s);
  EXPECT_EQ(loaded->seed, std::optional<std::uint64_t>(11));
  EXPECT_EQ(loaded->run_index, original.run_index);
  EXPECT_EQ(loaded->duration_ms, 3'600'000);
  EXPECT_EQ(loaded->parameters, original.parameters);
  ASSERT_EQ(loaded->robots.size(), 4u);
  EXPECT_EQ(loaded->robots[2].label, "robot-3");
  ASSERT_EQ(loaded->events.size(), original.events.size());
  for (std::size_t i = 1; i < loaded->events.size(); ++i) {
    const auto& a = loaded->events[i - 1];
    const auto& b = loaded->events[i];
    ASSERT_TRUE(a.t_ms < b.t_ms || (a.t_ms == b.t_ms && a.robot <= b.robot)) << i;
  }
  // NaN values survive (stored as NULL).
  EXPECT_EQ(loaded->events.front().kind, core::EventKind::left_nest);
  EXPECT_TRUE(std::isnan(loaded->events.front().value));
  ASSERT_EQ(loaded->warnings.size(), 1u);
  EXPECT_EQ(loaded->warnings[0].where.line, 12);
  EXPECT_EQ(loaded->warnings[0].where.column, 3);
  EXPECT_EQ(loaded->warnings[0].code, "late");
  ASSERT_EQ(loaded->provenance.files.size(), 1u);
  EXPECT_EQ(loaded->provenance.files[0].sha256, batch.files[0].sha256);
  EXPECT_EQ(loaded->provenance.files[0].size_bytes,
            static_cast<std::int64_t>(batch.files[0].bytes.size()));
  EXPECT_EQ(loaded->provenance.importer_version, "preylab test");

  const auto stored_instance = store->load_instance("p0.01-s0001");
  ASSERT_TRUE(stored_instance.has_value());
  EXPECT_EQ(stored_instance->content_hash, instance.content_hash);
  EXPECT_EQ(stored_instance->seed, std::optional<std::uint64_t>(1));
  ASSERT_EQ(stored_instance->prey.size(), 30u);
  EXPECT_EQ(stored_instance->prey[29].appear_ms, instance.prey[29].appear_ms);
  EXPECT_DOUBLE_EQ(stored_instance->prey[29].x_cm, instance.prey[29].x_cm);
  EXPECT_DOUBLE_EQ(stored_instance->prey[29].y_cm, instance.prey[29].y_cm);

  const auto raw = store->raw_files();
  ASSERT_EQ(raw.size(), 1u);
  EXPECT_EQ(raw[0].bytes, batch.files[0].bytes);  // includes NUL, CRLF and 0xff bytes
  EXPECT_EQ(store->integrity_check(), "ok");
  EXPECT_EQ(query_text(path_, "PRAGMA foreign_key_check"), "");
}

TEST_F(StoreTest, IdenticalContentIsANoOpEvenFromAnotherPath) {
  const auto instance = make_instance("i1", 10, 1);
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->import_batch(batch_of({instance}, {make_run(instance, "li", 1)}), {}).ok());
  const std::string hash_before = store->content_hash();

  auto again = batch_of({instance}, {make_run(instance, "li", 1)});
  again.runs[0].provenance.files[0].path = "elsewhere/copy.log";
  again.files[0].path = "elsewhere/copy.log";
  auto report = store->import_batch(again, {});
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->runs_added, 0);
  EXPECT_EQ(report->runs_unchanged, 1);
  EXPECT_EQ(report->instances_unchanged, 1);
  EXPECT_EQ(report->files_stored, 0);  // same bytes: stored once
  EXPECT_EQ(store->content_hash(), hash_before);
  EXPECT_EQ(store->run_versions(core::run_key(again.runs[0])).size(), 1u);
  // A no-op leaves no trace, not even an import record.
  EXPECT_EQ(query_text(path_, "SELECT count(*) FROM imports"), "1");
}

TEST_F(StoreTest, DifferentContentForAnExistingKeyIsRefusedWithBothFiles) {
  const auto instance = make_instance("i1", 10, 1);
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->import_batch(batch_of({instance}, {make_run(instance, "li", 1)}), {}).ok());
  const std::string hash_before = store->content_hash();

  // The conflicting run comes with a new, unrelated run: neither may be written.
  auto changed = make_run(instance, "li", 1, 4, 5, /*variant=*/7);
  auto unrelated = make_run(instance, "alliance", 1);
  auto batch = batch_of({instance}, {unrelated, changed});
  auto report = store->import_batch(batch, {});
  ASSERT_FALSE(report.ok());
  ASSERT_TRUE(has_code(report.errors(), "run-conflict"));
  const std::string message = report.errors().front().message;
  EXPECT_NE(message.find(core::run_key(changed)), std::string::npos) << message;
  EXPECT_NE(message.find("logs/" + core::run_key(changed) + ".log"), std::string::npos);
  EXPECT_NE(message.find("--replace"), std::string::npos);
  EXPECT_EQ(store->content_hash(), hash_before);
  EXPECT_FALSE(store->load_run(core::run_key(unrelated)).has_value());
  EXPECT_EQ(store->list_runs().size(), 1u);
}

TEST_F(StoreTest, ReplaceMakesTheNewVersionCurrentAndKeepsTheOld) {
  const auto instance = make_instance("i1", 10, 1);
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto first = make_run(instance, "li", 1);
  ASSERT_TRUE(store->import_batch(batch_of({instance}, {first}), {}).ok());
  const auto second = make_run(instance, "li", 1, 4, 5, /*variant=*/7);
  core::ImportPolicy replace;
  replace.replace = true;
  auto report = store->import_batch(batch_of({instance}, {second}), replace);
  ASSERT_TRUE(report.ok()) << report.errors().front().to_string();
  EXPECT_EQ(report->runs_replaced, 1);
  EXPECT_EQ(report->runs_added, 0);

  const std::string key = core::run_key(first);
  const auto versions = store->run_versions(key);
  ASSERT_EQ(versions.size(), 2u);
  EXPECT_EQ(versions[0].version, 1);
  EXPECT_FALSE(versions[0].is_current);
  EXPECT_EQ(versions[1].version, 2);
  EXPECT_TRUE(versions[1].is_current);
  EXPECT_NE(versions[0].content_hash, versions[1].content_hash);
  const auto current = store->load_run(key);
  ASSERT_TRUE(current.has_value());
  EXPECT_EQ(current->events.front().t_ms, 1007);  // variant 7 shifts every event by 7 ms
  EXPECT_EQ(store->list_runs().size(), 1u);       // only current versions are listed
  EXPECT_EQ(query_text(path_, "SELECT count(*) FROM runs"), "2");
  EXPECT_EQ(store->raw_files().size(), 2u);  // both versions' bytes kept
}

// docs/method.md §2: a real run with a major hardware failure is discarded and re-run on the
// same instance. The valid re-run supersedes the discarded one without --replace; a second
// valid run with other content is still a conflict.
TEST_F(StoreTest, ValidRerunSupersedesADiscardedRunAndKeepsIt) {
  const auto instance = make_instance("i1", 10, 1);
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  auto discarded = make_run(instance, "li", 1);
  discarded.status = core::RunStatus::discarded;
  discarded.discard_reason = "gripper motor failed";
  ASSERT_TRUE(store->import_batch(batch_of({instance}, {discarded}), {}).ok());

  const auto rerun = make_run(instance, "li", 1, 4, 5, /*variant=*/7);
  auto report = store->import_batch(batch_of({instance}, {rerun}), {});
  ASSERT_TRUE(report.ok()) << report.errors().front().to_string();
  EXPECT_EQ(report->runs_replaced, 1);
  const std::string key = core::run_key(rerun);
  const auto versions = store->run_versions(key);
  ASSERT_EQ(versions.size(), 2u);
  EXPECT_FALSE(versions[0].is_current);
  const auto current = store->load_run(key);
  ASSERT_TRUE(current.has_value());
  EXPECT_EQ(current->status, core::RunStatus::valid);

  const auto another = make_run(instance, "li", 1, 4, 5, /*variant=*/9);
  auto refused = store->import_batch(batch_of({instance}, {another}), {});
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "run-conflict"));
}

TEST_F(StoreTest, InstanceWithSameIdAndSameHashIsUnchangedButDifferentHashIsRefused) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  ASSERT_TRUE(store->import_batch(batch_of({instance}, {}), {}).ok());
  auto same = store->import_batch(batch_of({instance}, {}), {});
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->instances_unchanged, 1);
  EXPECT_EQ(same->instances_added, 0);

  auto other = make_instance("i1", 12, 1);  // same id, other prey list
  ASSERT_NE(other.content_hash, instance.content_hash);
  auto refused = store->import_batch(batch_of({other}, {}), {});
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "instance-conflict"));
  EXPECT_EQ(store->load_instance("i1")->prey.size(), 10u);
}

TEST_F(StoreTest, RunWhoseInstanceIsNeitherInTheBatchNorStoredIsRefused) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  auto refused = store->import_batch(batch_of({}, {make_run(instance, "li", 1)}), {});
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "instance-missing"));
  EXPECT_TRUE(store->list_runs().empty());

  // Once the instance is stored, a later batch may carry the run alone.
  ASSERT_TRUE(store->import_batch(batch_of({instance}, {}), {}).ok());
  auto accepted = store->import_batch(batch_of({}, {make_run(instance, "li", 1)}), {});
  ASSERT_TRUE(accepted.ok());
  EXPECT_EQ(accepted->runs_added, 1);
}

TEST_F(StoreTest, RunNamingAnotherPreyListUnderTheSameInstanceIdIsRefused) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  auto run = make_run(instance, "li", 1);
  run.instance_hash = std::string(64, 'a');
  auto refused = store->import_batch(batch_of({instance}, {run}), {});
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "instance-hash-mismatch"));
  EXPECT_TRUE(store->load_instances().empty());  // the whole batch was rolled back
}

TEST_F(StoreTest, BatchWithParseErrorsIsRefused) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  auto batch = batch_of({instance}, {make_run(instance, "li", 1)});
  batch.diagnostics.push_back(
      core::Diagnostic{core::Severity::error, {"bad.log", 3, 1}, "truncated", "file ends early"});
  auto refused = store->import_batch(batch, {});
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "batch-has-errors"));
  EXPECT_TRUE(store->list_runs().empty());
}

TEST_F(StoreTest, BatchWarningsInARunsFileAreStoredWithTheRun) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  auto batch = batch_of({instance}, {make_run(instance, "li", 1), make_run(instance, "li", 2)});
  const std::string file = batch.runs[0].provenance.files[0].path;
  batch.diagnostics.push_back(
      core::Diagnostic{core::Severity::warning, {file, 7, 2}, "sequence-gap", "record 5 missing"});
  ASSERT_TRUE(store->import_batch(batch, {}).ok());
  const auto runs = store->list_runs();
  ASSERT_EQ(runs.size(), 2u);
  const auto& warned = runs[0].id == core::run_key(batch.runs[0]) ? runs[0] : runs[1];
  const auto& clean = runs[0].id == core::run_key(batch.runs[0]) ? runs[1] : runs[0];
  EXPECT_EQ(warned.warning_count, 1);
  EXPECT_EQ(clean.warning_count, 0);
}

TEST_F(StoreTest, ListRunsFiltersBySourceSetupStrategyAndStatus) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  auto discarded = make_run(instance, "alliance", 3, 2);
  discarded.status = core::RunStatus::discarded;
  discarded.discard_reason = "simulator crash";
  ASSERT_TRUE(
      store
          ->import_batch(batch_of({instance}, {make_run(instance, "li", 1),
                                               make_run(instance, "labella", 2), discarded}),
                         {})
          .ok());
  core::RunFilter li;
  li.strategy = "li";
  EXPECT_EQ(store->list_runs(li).size(), 1u);
  core::RunFilter four;
  four.setup = core::Setup{4, 0.01};
  EXPECT_EQ(store->list_runs(four).size(), 2u);
  core::RunFilter valid_only;
  valid_only.include_discarded = false;
  EXPECT_EQ(store->load_runs(valid_only).size(), 2u);
  core::RunFilter real;
  real.source = core::RunSource::real;
  EXPECT_TRUE(store->list_runs(real).empty());
  core::RunFilter two;
  two.setup = core::Setup{2, 0.01};
  const auto runs = store->list_runs(two);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, core::RunStatus::discarded);
  EXPECT_EQ(runs[0].discard_reason, "simulator crash");
}

TEST_F(StoreTest, ContentHashChangesWithTheDataAndIsStableAcrossReopen) {
  const auto instance = make_instance("i1", 10, 1);
  std::string empty_hash, one_run_hash;
  {
    auto store = open_store(path_);
    ASSERT_TRUE(store);
    empty_hash = store->content_hash();
    ASSERT_TRUE(store->import_batch(batch_of({instance}, {make_run(instance, "li", 1)}), {}).ok());
    one_run_hash = store->content_hash();
  }
  EXPECT_NE(empty_hash, one_run_hash);
  EXPECT_EQ(one_run_hash.size(), 64u);
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  EXPECT_EQ(store->content_hash(), one_run_hash);
}

TEST_F(StoreTest, ExistingOnlyDoesNotCreateAMissingStudy) {
  auto store = StudyStore::open(path_.string(), StudyStore::OpenMode::existing_only);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.errors().front().code, "study-missing");
  EXPECT_FALSE(std::filesystem::exists(path_));
}

TEST_F(StoreTest, NewerSchemaVersionIsRefusedWithAClearError) {
  { ASSERT_TRUE(open_store(path_)); }
  exec_sql(path_, "PRAGMA user_version = 99");
  auto store = StudyStore::open(path_.string(), StudyStore::OpenMode::existing_only);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.errors().front().code, "study-too-new");
  EXPECT_NE(store.errors().front().message.find("99"), std::string::npos);
}

TEST_F(StoreTest, ForeignSqliteFileAndNonSqliteFileAreRefused) {
  exec_sql(path_, "CREATE TABLE t (x INTEGER)");
  auto foreign = StudyStore::open(path_.string(), StudyStore::OpenMode::existing_only);
  ASSERT_FALSE(foreign.ok());
  EXPECT_EQ(foreign.errors().front().code, "study-foreign");

  const auto text = dir_ / "notes.txt";
  std::ofstream(text) << "this is not a database, just some text that is long enough\n";
  auto not_sqlite = StudyStore::open(text.string(), StudyStore::OpenMode::existing_only);
  ASSERT_FALSE(not_sqlite.ok());
  EXPECT_EQ(not_sqlite.errors().front().code, "study-open");
}

TEST_F(StoreTest, TwoFilesWithDifferentContentForOneKeyInOneBatchAreRefused) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  auto batch = batch_of(
      {instance}, {make_run(instance, "li", 1), make_run(instance, "li", 1, 4, 5, /*variant=*/3)});
  core::ImportPolicy replace;
  replace.replace = true;
  auto refused = store->import_batch(batch, replace);
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "run-conflict"));
  EXPECT_TRUE(store->list_runs().empty());
}

TEST_F(StoreTest, ProgressIsReportedForEveryWrittenRun) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const auto instance = make_instance("i1", 10, 1);
  std::vector<core::Run> runs;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    runs.push_back(make_run(instance, "li", seed));
  core::ImportPolicy policy;
  std::vector<int> seen;
  policy.progress = [&](int done, int total) {
    EXPECT_EQ(total, 5);
    seen.push_back(done);
  };
  ASSERT_TRUE(store->import_batch(batch_of({instance}, runs), policy).ok());
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 5}));
}

}  // namespace
}  // namespace preylab
