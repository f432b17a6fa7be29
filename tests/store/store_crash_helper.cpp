// Helper of store_crash_test: imports batch A (committed), then a large batch B, and is
// SIGKILLed by the test while B's transaction is open.
//   store_crash_helper STUDY pause  — stops inside B's transaction (after half its runs are
//                                    written) and waits to be killed: a deterministic mid-import
//                                    kill.
//   store_crash_helper STUDY run    — imports B at full speed; the test kills it at some point
//                                    during the import (or just after the commit).
// Protocol on stdout, one line each: "committed-a", "importing-b", "halfway-b", "committed-b".
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "core/study_store.hpp"
#include "tests/store/store_fixtures.hpp"

using namespace preylab;

namespace {
void say(const char* line) {
  std::fputs(line, stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: store_crash_helper STUDY pause|run\n");
    return 1;
  }
  const bool pause_midway = std::strcmp(argv[2], "pause") == 0;
  auto opened = core::StudyStore::open(argv[1], core::StudyStore::OpenMode::create_or_open);
  if (!opened.ok()) {
    std::fprintf(stderr, "%s\n", opened.errors().front().to_string().c_str());
    return 2;
  }
  auto& store = *opened.value();
  const auto instance_a = store_test::make_instance("crash-a", 36, 1);
  std::vector<core::Run> runs_a;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    runs_a.push_back(store_test::make_run(instance_a, "labella", seed));
  }
  if (!store.import_batch(store_test::batch_of({instance_a}, runs_a), {}).ok())
    return 3;
  say("committed-a");

  // B: 400 runs of 4 robots x 40 trials (about 180 events each).
  const auto instance_b = store_test::make_instance("crash-b", 36, 2);
  std::vector<core::Run> runs_b;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    runs_b.push_back(store_test::make_run(instance_b, "li", seed, 4, 40));
  }
  const auto batch_b = store_test::batch_of({instance_b}, runs_b);
  core::ImportPolicy policy;
  policy.progress = [pause_midway](int done, int total) {
    if (done == total / 2) {
      say("halfway-b");
      if (pause_midway) {
        for (;;)
          ::pause();  // the transaction stays open until the test kills us
      }
    }
  };
  say("importing-b");
  if (!store.import_batch(batch_b, policy).ok())
    return 3;
  say("committed-b");
  return 0;
}
