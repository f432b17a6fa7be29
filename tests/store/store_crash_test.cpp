// Crash safety: an importer SIGKILLed in the middle of an import leaves a sound study holding
// all or nothing of that import (SQLite's WAL rolls back the uncommitted frames on reopen).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "core/study_store.hpp"
#include "tests/store/store_fixtures.hpp"

#ifndef PREYLAB_STORE_CRASH_HELPER
#error "PREYLAB_STORE_CRASH_HELPER must name the helper executable"
#endif

namespace preylab {
namespace {

struct Child {
  pid_t pid = -1;
  FILE* out = nullptr;  // the helper's stdout
};

Child start_helper(const std::string& study, const char* mode) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0)
    return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    ::execl(PREYLAB_STORE_CRASH_HELPER, PREYLAB_STORE_CRASH_HELPER, study.c_str(), mode,
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  return Child{pid, ::fdopen(pipe_fds[0], "r")};
}

// Reads lines until `wanted` (true) or end of output (false).
bool wait_for_line(FILE* out, const std::string& wanted) {
  char line[256];
  while (std::fgets(line, sizeof line, out) != nullptr) {
    std::string text(line);
    if (!text.empty() && text.back() == '\n')
      text.pop_back();
    if (text == wanted)
      return true;
  }
  return false;
}

void kill_and_reap(Child& child) {
  ASSERT_EQ(::kill(child.pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child.pid, &status, 0), child.pid);
  EXPECT_TRUE(WIFSIGNALED(status) || WIFEXITED(status));
  std::fclose(child.out);
}

class StoreCrashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = store_test::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = (dir_ / "study.db").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Opens the study after the crash and checks it is sound; returns the number of B runs.
  std::size_t check_after_crash() {
    auto opened = core::StudyStore::open(path_, core::StudyStore::OpenMode::existing_only);
    EXPECT_TRUE(opened.ok());
    if (!opened.ok())
      return 0;
    auto& store = *opened.value();
    EXPECT_EQ(store.integrity_check(), "ok");
    core::RunFilter labella;
    labella.strategy = "labella";
    EXPECT_EQ(store.list_runs(labella).size(), 10u);  // batch A, committed before the crash
    core::RunFilter li;
    li.strategy = "li";
    const std::size_t b_runs = store.list_runs(li).size();
    EXPECT_TRUE(b_runs == 0 || b_runs == 400) << "partial import: " << b_runs << " runs of B";
    EXPECT_EQ(store.load_instance("crash-b").has_value(), b_runs == 400);
    // The store accepts a new import after the crash.
    const auto instance = store_test::make_instance("after", 5, 3);
    EXPECT_TRUE(
        store
            .import_batch(
                store_test::batch_of({instance}, {store_test::make_run(instance, "fixed", 1)}), {})
            .ok());
    return b_runs;
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(StoreCrashTest, KilledInsideTheTransactionKeepsNothingOfThatImport) {
  Child child = start_helper(path_, "pause");
  ASSERT_GT(child.pid, 0);
  ASSERT_TRUE(wait_for_line(child.out, "committed-a"));
  // The helper blocks inside B's open transaction after writing half of B's runs.
  ASSERT_TRUE(wait_for_line(child.out, "halfway-b"));
  kill_and_reap(child);
  EXPECT_EQ(check_after_crash(), 0u);
}

TEST_F(StoreCrashTest, KilledAtFullSpeedKeepsAllOrNothing) {
  // Kill points spread over the import (a delay here only picks where the kill lands; the
  // assertion is all-or-nothing whichever it is).
  for (int delay_ms : {0, 20, 80}) {
    SCOPED_TRACE("delay " + std::to_string(delay_ms) + " ms");
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    Child child = start_helper(path_, "run");
    ASSERT_GT(child.pid, 0);
    ASSERT_TRUE(wait_for_line(child.out, "importing-b"));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill_and_reap(child);
    check_after_crash();
  }
}

}  // namespace
}  // namespace preylab
