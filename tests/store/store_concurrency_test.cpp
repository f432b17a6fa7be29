// Two processes importing into one new study (issue: a refused first import used to delete the
// study file that a concurrent import had just committed). The store builds a new study in a
// temporary file and links it into place on commit, so no interleaving can lose committed data.
// The interleaving is forced: the parent's import sleeps inside its transaction (the progress
// callback) while the child commits.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "core/study_store.hpp"
#include "tests/store/store_fixtures.hpp"

namespace preylab {
namespace {

namespace fs = std::filesystem;
using store_test::batch_of;
using store_test::make_instance;
using store_test::make_run;

// Forks a child that waits `delay`, imports `batch` into `study` and exits 0 on success.
pid_t import_in_child(const std::string& study, const core::ImportBatch& batch,
                      std::chrono::milliseconds delay) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::this_thread::sleep_for(delay);
    auto result = core::StudyStore::import_into(study, batch, {});
    ::_exit(result.ok() ? 0 : 1);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int leftover_temporaries(const fs::path& dir) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    count += entry.path().filename().string().find(".new-") != std::string::npos;
  return count;
}

// The parent's import sleeps `hold` after writing its first run, inside its transaction.
core::ImportPolicy holding(std::chrono::milliseconds hold) {
  core::ImportPolicy policy;
  policy.progress = [hold](int done, int) {
    if (done == 1)
      std::this_thread::sleep_for(hold);
  };
  return policy;
}

TEST(StoreConcurrency, ARefusedFirstImportNeverRemovesAStudyAnotherProcessCommitted) {
  const auto instance = make_instance("p0.01-s0001", 30, 1);
  for (const int delay_ms : {100, 300, 500}) {
    const fs::path dir = store_test::temp_dir("concurrency-" + std::to_string(delay_ms));
    const std::string study = (dir / "study.db").string();
    const auto good = batch_of({instance}, {make_run(instance, "labella", 7)});
    // The same key twice with different content: refused by the store, after a delay.
    const auto refused =
        batch_of({instance}, {make_run(instance, "li", 9), make_run(instance, "li", 9, 4, 5, 1)});

    const pid_t child = import_in_child(study, good, std::chrono::milliseconds(delay_ms));
    auto result = core::StudyStore::import_into(study, refused, holding(std::chrono::seconds(1)));
    ASSERT_EQ(wait_for(child), 0) << "the child's import reported failure";
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.errors().front().code, "run-conflict");

    // The child's committed run is there, whatever the interleaving.
    ASSERT_TRUE(fs::exists(study)) << "delay " << delay_ms << " ms: the study was removed";
    auto opened = core::StudyStore::open(study, core::StudyStore::OpenMode::existing_only);
    ASSERT_TRUE(opened.ok());
    const auto runs = opened.value()->list_runs();
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].strategy, "labella");
    EXPECT_EQ(opened.value()->integrity_check(), "ok");
    EXPECT_EQ(leftover_temporaries(dir), 0);
    opened.value().reset();
    fs::remove_all(dir);
  }
}

TEST(StoreConcurrency, TwoFirstImportsBothLandInOneStudy) {
  const auto instance = make_instance("p0.01-s0001", 30, 1);
  const fs::path dir = store_test::temp_dir("concurrency-both");
  const std::string study = (dir / "study.db").string();
  const pid_t child =
      import_in_child(study, batch_of({instance}, {make_run(instance, "labella", 7)}),
                      std::chrono::milliseconds(100));
  auto result = core::StudyStore::import_into(
      study, batch_of({instance}, {make_run(instance, "li", 9), make_run(instance, "li", 10)}),
      holding(std::chrono::milliseconds(800)));
  ASSERT_EQ(wait_for(child), 0);
  ASSERT_TRUE(result.ok()) << result.errors().front().to_string();
  // The child created the study; the parent's link found it and imported into it.
  EXPECT_FALSE(result.value().created);
  EXPECT_EQ(result.value().report.runs_added, 2);
  EXPECT_EQ(result.value().store->list_runs().size(), 3u);
  EXPECT_EQ(leftover_temporaries(dir), 0);
  result.value().store.reset();
  fs::remove_all(dir);
}

TEST(StoreConcurrency, ARefusedFirstImportLeavesNoFile) {
  const auto instance = make_instance("p0.01-s0001", 30, 1);
  const fs::path dir = store_test::temp_dir("concurrency-refused");
  const std::string study = (dir / "study.db").string();
  auto result = core::StudyStore::import_into(
      study,
      batch_of({instance}, {make_run(instance, "li", 9), make_run(instance, "li", 9, 4, 5, 1)}),
      {});
  ASSERT_FALSE(result.ok());
  EXPECT_FALSE(fs::exists(study));
  EXPECT_TRUE(fs::is_empty(dir)) << "no -wal, -shm or temporary file is left";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace preylab
