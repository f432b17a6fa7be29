// Crash-safe writes (core/files.hpp): concurrent writers of one file, as the tasks of a Slurm job
// array are when their shards share an instance file, all succeed and leave one whole file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <latch>
#include <string>
#include <thread>
#include <vector>

#include "core/files.hpp"

namespace preylab::sim {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("preylab-files-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  return names;
}

// With one shared "NAME.partial" the second writer's rename found the temporary renamed away by
// the first ("cannot rename: No such file or directory"): the exit 3 of a Slurm task.
TEST(Files, ConcurrentWritersOfOneFileAllSucceed) {
  const fs::path dir = fresh_dir("concurrent");
  const fs::path target = dir / "p0.01-s0001.instance";
  const std::string bytes(16 * 1024, 'x');  // large enough that writes overlap
  constexpr int kWriters = 4, kWritesEach = 60;
  std::latch start(kWriters);
  std::vector<int> failures(kWriters, 0);
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      start.arrive_and_wait();
      for (int i = 0; i < kWritesEach; ++i) {
        try {
          core::write_file_atomically(target, bytes);
        } catch (const std::exception&) {
          ++failures[w];
        }
      }
    });
  }
  for (std::thread& writer : writers)
    writer.join();
  for (int w = 0; w < kWriters; ++w)
    EXPECT_EQ(failures[w], 0) << "writer " << w;
  EXPECT_EQ(core::read_file(target), bytes);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{target.filename().string()});
  fs::remove_all(dir);
}

TEST(Files, AFailedWriteLeavesNoTemporaryBehind) {
  const fs::path dir = fresh_dir("failed");
  // A non-empty folder where the file must go: the rename fails.
  fs::create_directories(dir / "run-0001.simlog" / "blocker");
  EXPECT_THROW(core::write_file_atomically(dir / "run-0001.simlog", "log"), std::runtime_error);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"run-0001.simlog"});
  fs::remove_all(dir);
}

// What a writer killed mid-write leaves; another writer's file of a similar name is kept.
TEST(Files, LeftoverTemporariesAreRemovedAndNothingElse) {
  const fs::path dir = fresh_dir("leftovers");
  core::write_file_atomically(dir / "sim" / "a.instance", "a");
  core::write_file_atomically(dir / "sim" / "a.instance.partial-4242-7", "half");
  core::write_file_atomically(dir / "sim" / "deep" / "b.simlog.partial-1-0", "half");
  core::write_file_atomically(dir / "sim" / "c.partial", "kept");
  core::write_file_atomically(dir / "sim" / "d.partial-notes", "kept");
  EXPECT_EQ(core::remove_leftover_temporaries(dir / "sim"), 2u);
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "sim"))
    if (entry.is_regular_file())
      left.push_back(entry.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"a.instance", "c.partial", "d.partial-notes"}));
  EXPECT_EQ(core::remove_leftover_temporaries(dir / "missing"), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace preylab::sim
