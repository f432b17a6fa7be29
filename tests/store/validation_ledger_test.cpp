// The study's validation ledger (schema 3): margins fixed at the first look, every look and the
// matched cells it added. Round trip, the look-number race between two validates, margins that
// cannot change, studies written by schemas 1 and 2 migrating to an empty ledger, and a validate
// SIGKILLed while it records a look.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "core/study_store.hpp"
#include "core/validation_ledger.hpp"
#include "tests/store/store_fixtures.hpp"

#ifndef PREYLAB_STORE_FIXTURES
#error "PREYLAB_STORE_FIXTURES must name tests/store/fixtures"
#endif

namespace preylab {
namespace {

namespace fs = std::filesystem;
using core::StudyStore;
using core::ValidationCellRecord;
using core::ValidationLedger;
using core::ValidationLookRecord;
using core::ValidationMarginRecord;

std::unique_ptr<StudyStore> open_store(const fs::path& path) {
  auto store = StudyStore::open(path.string(), StudyStore::OpenMode::create_or_open);
  if (!store.ok()) {
    ADD_FAILURE() << store.errors().front().to_string();
    return nullptr;
  }
  return std::move(store.value());
}

// One SQL query on a separate connection: the first column of the first row as text.
std::string query_text(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  std::string out;
  if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr)
    out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

void exec_sql(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
  sqlite3_close(db);
}

ValidationLedger ledger_of(const StudyStore& store) {
  auto ledger = store.load_validation_ledger();
  if (!ledger.ok()) {
    ADD_FAILURE() << ledger.errors().front().to_string();
    return {};
  }
  return std::move(ledger.value());
}

ValidationMarginRecord margin(const std::string& member, double value, int first_look) {
  return ValidationMarginRecord{member, value, 2.0 * value, 10.0 * value, "10%", first_look};
}

ValidationCellRecord cell(const std::string& setup, const std::string& strategy,
                          const std::string& instance, std::vector<std::string> lab,
                          std::vector<std::string> sim) {
  return ValidationCellRecord{setup, strategy, instance, std::move(lab), std::move(sim)};
}

ValidationLookRecord look(int number, const std::string& design = "anytime",
                          std::vector<ValidationCellRecord> cells = {}) {
  ValidationLookRecord out;
  out.look = number;
  out.design = design;
  out.lab_runs = 6 * number;
  out.lab_runs_per_cell = 1.5 * number;
  out.summary_json = R"({"look":)" + std::to_string(number) + R"(,"verdicts":[]})";
  out.cells = std::move(cells);
  return out;
}

void expect_same_margin(const ValidationMarginRecord& a, const ValidationMarginRecord& b) {
  EXPECT_EQ(a.member, b.member);
  EXPECT_EQ(a.margin, b.margin) << a.member;  // REAL round-trips a double exactly
  EXPECT_EQ(a.scale, b.scale) << a.member;
  EXPECT_EQ(a.sim_reference, b.sim_reference) << a.member;
  EXPECT_EQ(a.rule, b.rule) << a.member;
  EXPECT_EQ(a.first_look, b.first_look) << a.member;
}

void expect_same_cell(const ValidationCellRecord& a, const ValidationCellRecord& b) {
  EXPECT_EQ(a.setup, b.setup);
  EXPECT_EQ(a.strategy, b.strategy);
  EXPECT_EQ(a.instance_id, b.instance_id);
  EXPECT_EQ(a.lab_run_ids, b.lab_run_ids);
  EXPECT_EQ(a.sim_run_ids, b.sim_run_ids);
}

bool has_code(const std::vector<core::Diagnostic>& errors, const std::string& code) {
  for (const auto& e : errors) {
    if (e.code == code && e.severity == core::Severity::error)
      return true;
  }
  return false;
}

class ValidationLedgerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = store_test::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = dir_ / "study.db";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, path_;
};

TEST_F(ValidationLedgerTest, NewStudyHasSchemaThreeAndAnEmptyLedger) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  EXPECT_EQ(store->schema_version(), 3);
  EXPECT_EQ(query_text(path_, "SELECT description FROM schema_migrations WHERE version = 3"),
            "validation looks: margins fixed at the first look, each look and the matched cells "
            "it added");
  const ValidationLedger ledger = ledger_of(*store);
  EXPECT_TRUE(ledger.empty());
  EXPECT_TRUE(ledger.margins.empty());
}

TEST_F(ValidationLedgerTest, MarginsLooksAndCellsRoundTrip) {
  // Given out of order; run id lists deliberately not sorted (they come back as stored).
  const std::vector<ValidationMarginRecord> margins = {
      ValidationMarginRecord{"all|efficiency|level|*", 0.1 + 0.2, 1.0 / 3.0, -0.0, "10%", 1},
      ValidationMarginRecord{"4x0.01|efficiency|effect|labella|li", 3.0, 6.5, 1e-300, "3", 1},
      ValidationMarginRecord{"4x0.01|efficiency|level|labella", 0.0042, 0.0084, 0.042, "10%", 1},
  };
  const std::vector<ValidationCellRecord> cells = {
      cell("4x0.02", "li", "p0.02-s0001", {"real:b", "real:a"}, {"sim:3", "sim:1", "sim:2"}),
      cell("4x0.01", "li", "p0.01-s0002", {"real:c"}, {}),
      cell("4x0.01", "labella", "p0.01-s0002", {"real:d"}, {"sim:4"}),
      cell("4x0.01", "labella", "p0.01-s0001", {}, {"sim:\"quoted\"\\", "sim:\xc3\xa9"}),
  };
  {
    auto store = open_store(path_);
    ASSERT_TRUE(store);
    ValidationLookRecord first = look(1, "anytime", cells);
    first.recorded_at = "1999-01-01T00:00:00.000Z";  // ignored: the store sets it
    auto recorded = store->record_validation_look(first, margins);
    ASSERT_TRUE(recorded.ok()) << recorded.errors().front().to_string();
    EXPECT_EQ(*recorded, 1);
    auto second = store->record_validation_look(look(2, "fixed"), {});
    ASSERT_TRUE(second.ok()) << second.errors().front().to_string();
    EXPECT_EQ(*second, 2);
  }
  auto store = open_store(path_);  // read back by a new connection
  ASSERT_TRUE(store);
  const ValidationLedger ledger = ledger_of(*store);
  ASSERT_EQ(ledger.margins.size(), 3u);
  expect_same_margin(ledger.margins[0], margins[1]);  // sorted by member
  expect_same_margin(ledger.margins[1], margins[2]);
  expect_same_margin(ledger.margins[2], margins[0]);
  // SQLite stores a whole REAL as an integer: -0 comes back as 0 (equal, so still "identical").
  EXPECT_FALSE(std::signbit(ledger.margins[2].sim_reference));

  ASSERT_EQ(ledger.looks.size(), 2u);
  const std::regex iso(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}\.\d{3}Z)");
  for (int i = 0; i < 2; ++i) {
    const ValidationLookRecord& stored = ledger.looks[static_cast<std::size_t>(i)];
    const ValidationLookRecord given = look(i + 1, i == 0 ? "anytime" : "fixed");
    EXPECT_EQ(stored.look, i + 1);
    EXPECT_EQ(stored.design, given.design);
    EXPECT_EQ(stored.lab_runs, given.lab_runs);
    EXPECT_EQ(stored.lab_runs_per_cell, given.lab_runs_per_cell);
    EXPECT_EQ(stored.summary_json, given.summary_json);
    EXPECT_TRUE(std::regex_match(stored.recorded_at, iso)) << stored.recorded_at;
    EXPECT_NE(stored.recorded_at, "1999-01-01T00:00:00.000Z");
  }
  EXPECT_LE(ledger.looks[0].recorded_at, ledger.looks[1].recorded_at);
  ASSERT_EQ(ledger.looks[0].cells.size(), 4u);
  expect_same_cell(ledger.looks[0].cells[0], cells[3]);  // by setup, strategy, instance
  expect_same_cell(ledger.looks[0].cells[1], cells[2]);
  expect_same_cell(ledger.looks[0].cells[2], cells[1]);
  expect_same_cell(ledger.looks[0].cells[3], cells[0]);
  EXPECT_TRUE(ledger.looks[1].cells.empty());

  // The version that wrote the look is the one imports record.
  EXPECT_EQ(query_text(path_, "SELECT preylab_version FROM validation_looks WHERE look = 1")
                .rfind("preylab ", 0),
            0u);
  EXPECT_EQ(query_text(path_,
                       "SELECT lab_run_ids FROM validation_look_cells WHERE look = 1 AND "
                       "setup = '4x0.02'"),
            R"(["real:b","real:a"])");
  EXPECT_EQ(store->integrity_check(), "ok");
}

TEST_F(ValidationLedgerTest, LookNumberRaceIsRefusedWithoutWriting) {
  auto first = open_store(path_);
  auto second = open_store(path_);  // another validate on the same study
  ASSERT_TRUE(first && second);
  // Both read the empty ledger and plan look 1.
  ASSERT_TRUE(ledger_of(*first).empty());
  ASSERT_TRUE(ledger_of(*second).empty());
  auto won = first->record_validation_look(
      look(1, "anytime", {cell("4x0.01", "li", "i1", {"real:1"}, {"sim:1"})}),
      {margin("all|efficiency|level|*", 0.5, 1)});
  ASSERT_TRUE(won.ok()) << won.errors().front().to_string();

  auto lost = second->record_validation_look(
      look(1, "anytime", {cell("4x0.01", "labella", "i2", {"real:2"}, {"sim:2"})}),
      {margin("all|efficiency|level|*", 0.5, 1), margin("all|time|level|*", 7.0, 1)});
  ASSERT_FALSE(lost.ok());
  ASSERT_TRUE(has_code(lost.errors(), "validation-look-race"));
  const std::string& message = lost.errors().front().message;
  EXPECT_NE(message.find("another validate recorded look 1 meanwhile"), std::string::npos)
      << message;
  EXPECT_NE(message.find("run validate again"), std::string::npos) << message;

  // Nothing of the refused look was written: the ledger is the winner's.
  for (const StudyStore* store : {first.get(), second.get()}) {
    const ValidationLedger ledger = ledger_of(*store);
    ASSERT_EQ(ledger.looks.size(), 1u);
    ASSERT_EQ(ledger.looks[0].cells.size(), 1u);
    EXPECT_EQ(ledger.looks[0].cells[0].strategy, "li");
    ASSERT_EQ(ledger.margins.size(), 1u);
    EXPECT_EQ(ledger.margins[0].member, "all|efficiency|level|*");
  }
  EXPECT_EQ(query_text(path_, "SELECT count(*) FROM validation_look_cells"), "1");

  // A number that skips one is refused too (with its own code); the next look is accepted.
  auto skipped = second->record_validation_look(look(3), {});
  ASSERT_FALSE(skipped.ok());
  EXPECT_TRUE(has_code(skipped.errors(), "validation-look-number"));
  auto again = second->record_validation_look(look(2), {margin("all|time|level|*", 7.0, 2)});
  ASSERT_TRUE(again.ok()) << again.errors().front().to_string();
  EXPECT_EQ(*again, 2);
  EXPECT_EQ(ledger_of(*first).looks.size(), 2u);
}

TEST_F(ValidationLedgerTest, AConflictingMarginIsRefusedWithoutWriting) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const ValidationMarginRecord fixed = margin("4x0.01|efficiency|level|li", 0.25, 1);
  ASSERT_TRUE(store->record_validation_look(look(1), {fixed}).ok());

  // Each field of a stored margin is fixed; a change of any is refused and nothing is written.
  std::vector<ValidationMarginRecord> changes(5, fixed);
  changes[0].margin = 0.26;
  changes[1].scale = 0.51;
  changes[2].sim_reference = 2.4;
  changes[3].rule = "0.25";
  changes[4].first_look = 2;
  for (const ValidationMarginRecord& changed : changes) {
    auto refused = store->record_validation_look(
        look(2, "anytime", {cell("4x0.01", "li", "i1", {"real:1"}, {"sim:1"})}),
        {margin("4x0.01|time|level|li", 9.0, 2), changed});
    ASSERT_FALSE(refused.ok());
    EXPECT_TRUE(has_code(refused.errors(), "validation-margin-conflict"));
    EXPECT_NE(refused.errors().front().message.find("4x0.01|efficiency|level|li"),
              std::string::npos);
  }
  // The same member twice in one call with different values is refused as well.
  auto twice = store->record_validation_look(
      look(2), {margin("4x0.01|time|level|li", 9.0, 2), margin("4x0.01|time|level|li", 9.5, 2)});
  ASSERT_FALSE(twice.ok());
  EXPECT_TRUE(has_code(twice.errors(), "validation-margin-conflict"));

  const ValidationLedger ledger = ledger_of(*store);
  ASSERT_EQ(ledger.looks.size(), 1u);
  ASSERT_EQ(ledger.margins.size(), 1u);
  expect_same_margin(ledger.margins[0], fixed);
  EXPECT_EQ(query_text(path_, "SELECT count(*) FROM validation_look_cells"), "0");
}

TEST_F(ValidationLedgerTest, AnIdenticalMarginIsANoOp) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  const ValidationMarginRecord fixed = margin("all|efficiency|effect|labella|li", 0.125, 1);
  ASSERT_TRUE(store->record_validation_look(look(1), {fixed}).ok());
  // Look 2 repeats the stored margin (twice) and fixes a new one.
  const ValidationMarginRecord added = margin("all|efficiency|effect|labella|fixed", 0.5, 2);
  auto recorded = store->record_validation_look(look(2), {fixed, added, fixed});
  ASSERT_TRUE(recorded.ok()) << recorded.errors().front().to_string();
  EXPECT_EQ(*recorded, 2);
  const ValidationLedger ledger = ledger_of(*store);
  ASSERT_EQ(ledger.looks.size(), 2u);
  ASSERT_EQ(ledger.margins.size(), 2u);
  expect_same_margin(ledger.margins[0], added);
  expect_same_margin(ledger.margins[1], fixed);  // still fixed at look 1
}

TEST_F(ValidationLedgerTest, ANewMarginMustBeFixedByThisLook) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->record_validation_look(look(1), {}).ok());
  auto refused = store->record_validation_look(look(2), {margin("all|time|level|*", 4.0, 1)});
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(has_code(refused.errors(), "validation-margin-look"));
  EXPECT_EQ(ledger_of(*store).looks.size(), 1u);
  EXPECT_TRUE(ledger_of(*store).margins.empty());
}

TEST_F(ValidationLedgerTest, AnInvalidLookIsRefusedWithoutWriting) {
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  std::vector<std::pair<ValidationLookRecord, std::vector<ValidationMarginRecord>>> invalid;
  invalid.emplace_back(look(1, "bayesian"), std::vector<ValidationMarginRecord>{});
  invalid.emplace_back(look(1), std::vector<ValidationMarginRecord>{});
  invalid.back().first.summary_json = "{not json";
  invalid.emplace_back(look(1), std::vector<ValidationMarginRecord>{});
  invalid.back().first.lab_runs = -1;
  invalid.emplace_back(look(1), std::vector<ValidationMarginRecord>{});
  invalid.back().first.lab_runs_per_cell = std::numeric_limits<double>::infinity();
  invalid.emplace_back(look(0), std::vector<ValidationMarginRecord>{});
  invalid.emplace_back(look(1, "anytime",
                            {cell("4x0.01", "li", "i1", {"real:1"}, {"sim:1"}),
                             cell("4x0.01", "li", "i1", {"real:2"}, {"sim:2"})}),
                       std::vector<ValidationMarginRecord>{});
  invalid.emplace_back(look(1), std::vector<ValidationMarginRecord>{margin("", 1.0, 1)});
  invalid.emplace_back(
      look(1), std::vector<ValidationMarginRecord>{
                   margin("all|time|level|*", std::numeric_limits<double>::quiet_NaN(), 1)});
  for (const auto& [bad, margins] : invalid) {
    auto refused = store->record_validation_look(bad, margins);
    ASSERT_FALSE(refused.ok());
    EXPECT_TRUE(has_code(refused.errors(), "validation-look-invalid"))
        << refused.errors().front().to_string();
  }
  const ValidationLedger ledger = ledger_of(*store);
  EXPECT_TRUE(ledger.empty());
  EXPECT_TRUE(ledger.margins.empty());
  EXPECT_EQ(query_text(path_, "SELECT count(*) FROM validation_look_cells"), "0");
}

TEST_F(ValidationLedgerTest, ASchemaOneStudyMigratesToAnEmptyLedgerWithEveryRun) {
  fs::copy_file(PREYLAB_STORE_FIXTURES "/study-schema-v1.db", path_);
  ASSERT_EQ(query_text(path_, "PRAGMA user_version"), "1");
  {
    auto opened = StudyStore::open(path_.string(), StudyStore::OpenMode::existing_only);
    ASSERT_TRUE(opened.ok()) << opened.errors().front().to_string();
    auto& store = *opened.value();
    EXPECT_EQ(store.schema_version(), 3);
    EXPECT_EQ(store.integrity_check(), "ok");
    const ValidationLedger ledger = ledger_of(store);
    EXPECT_TRUE(ledger.empty());
    EXPECT_TRUE(ledger.margins.empty());
    EXPECT_EQ(store.content_hash(), store_test::kV1ContentHash);
    const auto runs = store.load_runs();
    ASSERT_EQ(runs.size(), store_test::kV1Runs);
    EXPECT_EQ(store_test::event_count(runs), store_test::kV1Events);
    // The migrated study takes a first look.
    auto recorded = store.record_validation_look(look(1), {margin("all|time|level|*", 1.0, 1)});
    ASSERT_TRUE(recorded.ok()) << recorded.errors().front().to_string();
  }
  EXPECT_EQ(query_text(path_, "SELECT group_concat(version) FROM schema_migrations"), "1,2,3");
  auto reopened = open_store(path_);
  ASSERT_TRUE(reopened);
  EXPECT_EQ(ledger_of(*reopened).looks.size(), 1u);
  EXPECT_EQ(reopened->content_hash(),
            store_test::kV1ContentHash);  // a look is not part of the data
}

TEST_F(ValidationLedgerTest, ASchemaTwoStudyMigratesToAnEmptyLedgerWithEveryRun) {
  const auto instance = store_test::make_instance("p0.01-s0001", 20, 1);
  std::string content_hash;
  {
    auto store = open_store(path_);
    ASSERT_TRUE(store);
    auto imported = store->import_batch(
        store_test::batch_of({instance}, {store_test::make_run(instance, "labella", 1),
                                          store_test::make_run(instance, "li", 2)}),
        {});
    ASSERT_TRUE(imported.ok()) << imported.errors().front().to_string();
    content_hash = store->content_hash();
  }
  // Back to what schema 2 wrote: no ledger tables, user_version 2.
  exec_sql(path_,
           "BEGIN; DROP TABLE validation_look_cells; DROP TABLE validation_looks; "
           "DROP TABLE validation_margins; DELETE FROM schema_migrations WHERE version = 3; "
           "PRAGMA user_version = 2; COMMIT;");
  ASSERT_EQ(query_text(path_, "PRAGMA user_version"), "2");
  auto store = open_store(path_);
  ASSERT_TRUE(store);
  EXPECT_EQ(store->schema_version(), 3);
  EXPECT_TRUE(ledger_of(*store).empty());
  EXPECT_EQ(store->list_runs().size(), 2u);
  EXPECT_EQ(store->content_hash(), content_hash);
  EXPECT_EQ(store->integrity_check(), "ok");
}

// ---- a validate SIGKILLed while it records a look -------------------------------------------

constexpr int kCrashCells = 20'000;

ValidationLookRecord big_look(int number) {
  std::vector<ValidationCellRecord> cells;
  cells.reserve(kCrashCells);
  for (int i = 0; i < kCrashCells; ++i) {
    const std::string n = std::to_string(i);
    cells.push_back(cell("4x0.01", i % 2 == 0 ? "labella" : "li", "instance-" + n,
                         {"real:4x0.01:" + n + ":a", "real:4x0.01:" + n + ":b"},
                         {"sim:4x0.01:" + n + ":1", "sim:4x0.01:" + n + ":2",
                          "sim:4x0.01:" + n + ":3", "sim:4x0.01:" + n + ":4"}));
  }
  return look(number, "anytime", std::move(cells));
}

std::vector<ValidationMarginRecord> big_margins(int first_look) {
  std::vector<ValidationMarginRecord> margins;
  for (int i = 0; i < 200; ++i)
    margins.push_back(
        margin("4x0.01|metric" + std::to_string(i) + "|level|*", 1.0 + i, first_look));
  return margins;
}

void copy_study(const fs::path& from, const fs::path& to) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    fs::remove(to.string() + suffix);
    if (fs::exists(from.string() + suffix))
      fs::copy_file(from.string() + suffix, to.string() + suffix);
  }
}

TEST_F(ValidationLedgerTest, KilledWhileRecordingALookKeepsTheWholeLookOrNone) {
  // A committed study: two runs and look 1.
  const fs::path pristine = dir_ / "pristine.db";
  {
    auto store = open_store(pristine);
    ASSERT_TRUE(store);
    const auto instance = store_test::make_instance("p0.01-s0001", 20, 1);
    ASSERT_TRUE(store
                    ->import_batch(store_test::batch_of(
                                       {instance}, {store_test::make_run(instance, "labella", 1),
                                                    store_test::make_run(instance, "li", 2)}),
                                   {})
                    .ok());
    ASSERT_TRUE(store->record_validation_look(look(1), {margin("all|time|level|*", 1.0, 1)}).ok());
  }
  const ValidationLookRecord second = big_look(2);
  const std::vector<ValidationMarginRecord> second_margins = big_margins(2);
  // How long recording look 2 takes here, so the kills land inside it.
  copy_study(pristine, path_);
  std::chrono::microseconds duration{};
  {
    auto store = open_store(path_);
    ASSERT_TRUE(store);
    const auto start = std::chrono::steady_clock::now();
    ASSERT_TRUE(store->record_validation_look(second, second_margins).ok());
    duration = std::chrono::duration_cast<std::chrono::microseconds>(
        std::chrono::steady_clock::now() - start);
  }

  int killed_before_commit = 0;
  for (const double fraction : {0.0, 0.25, 0.5, 0.9, 1.5}) {
    SCOPED_TRACE("kill at " + std::to_string(fraction) + " of the recording");
    copy_study(pristine, path_);
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(pipe_fds[0]);
      auto opened = StudyStore::open(path_.string(), StudyStore::OpenMode::existing_only);
      if (!opened.ok())
        ::_exit(2);
      if (::write(pipe_fds[1], "r", 1) != 1)
        ::_exit(3);
      const bool ok = opened.value()->record_validation_look(second, second_margins).ok();
      if (::write(pipe_fds[1], ok ? "c" : "f", 1) != 1)
        ::_exit(3);
      for (;;)
        ::pause();  // killed by the parent
    }
    ::close(pipe_fds[1]);
    char said = 0;
    ASSERT_EQ(::read(pipe_fds[0], &said, 1), 1);
    ASSERT_EQ(said, 'r');
    std::this_thread::sleep_for(std::chrono::microseconds(
        static_cast<std::int64_t>(fraction * static_cast<double>(duration.count()))));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ::close(pipe_fds[0]);

    auto opened = StudyStore::open(path_.string(), StudyStore::OpenMode::existing_only);
    ASSERT_TRUE(opened.ok()) << opened.errors().front().to_string();
    auto& store = *opened.value();
    EXPECT_EQ(store.integrity_check(), "ok");
    EXPECT_EQ(store.list_runs().size(), 2u);
    const ValidationLedger ledger = ledger_of(store);
    ASSERT_TRUE(ledger.looks.size() == 1u || ledger.looks.size() == 2u) << ledger.looks.size();
    EXPECT_EQ(ledger.looks[0].look, 1);
    const bool whole = ledger.looks.size() == 2u;
    killed_before_commit += whole ? 0 : 1;
    if (whole) {
      EXPECT_EQ(ledger.looks[1].cells.size(), static_cast<std::size_t>(kCrashCells));
    }
    EXPECT_EQ(ledger.margins.size(), whole ? 201u : 1u);
    // The study takes the next look after the crash.
    const int next = static_cast<int>(ledger.looks.size()) + 1;
    auto recorded = store.record_validation_look(look(next), {});
    EXPECT_TRUE(recorded.ok()) << recorded.errors().front().to_string();
  }
  // Which kills landed before the commit depends on timing; the assertion above holds either way.
  std::printf(
      "[ledger crash] %d of 5 kills left the study without look 2 (recording took %lld us)\n",
      killed_before_commit, static_cast<long long>(duration.count()));
}

}  // namespace
}  // namespace preylab
