// Campaign runner: outputs identical for any thread count, shard split and rerun (resume);
// emulated lab sessions labelled as such and loadable by the parsers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <latch>
#include <sstream>
#include <thread>

#include "core/files.hpp"
#include "core/sha256.hpp"
#include "parsers/load_inputs.hpp"
#include "sim/campaign.hpp"
#include "tests/support/campaign_design.hpp"
#include "tests/support/temp_files.hpp"

namespace preylab::sim {
namespace {

namespace fs = std::filesystem;

CampaignDesign small_design() {
  return test_support::small_campaign({0.01, 0.02}, 2, 900'000);  // 15 min a run
}

fs::path fresh_dir(const std::string& name) {
  return test_support::fresh_temp_dir("preylab-sim-test-" + name);
}

using test_support::tree_hash;

// SHA-256 over the simulated events only (independent of file formats and version strings).
std::string hash_events(const std::vector<core::Run>& runs) {
  std::string all;
  char line[128];
  for (const core::Run& run : runs) {
    all += run.id + '\n';
    for (const core::Event& e : run.events) {
      std::snprintf(line, sizeof line, "%lld %d %d %.17g\n", static_cast<long long>(e.t_ms),
                    e.robot, static_cast<int>(e.kind), e.value);
      all += line;
    }
  }
  return core::sha256_hex(all);
}

CampaignResult run(const fs::path& out, int threads, Emit emit, int shard = 1, int shards = 1) {
  CampaignOptions options;
  options.out_dir = out.string();
  options.threads = threads;
  options.emit = emit;
  options.shard_index = shard;
  options.shard_count = shards;
  options.lab.params = lab_profile_params();
  options.lab.profile = "lab";
  options.keep_runs = true;
  return run_campaign(small_design(), options);
}

TEST(Campaign, IdenticalForAnyThreadCountAndGolden) {
  const fs::path one = fresh_dir("t1"), three = fresh_dir("t3");
  const CampaignResult a = run(one, 1, Emit::both);
  const CampaignResult b = run(three, 3, Emit::both);
  EXPECT_EQ(a.rows.size(), 2u * 2 * 2 * 3 * 2);  // sim + lab row per task
  EXPECT_EQ(tree_hash(one), tree_hash(three));
  EXPECT_EQ(hash_events(a.runs), hash_events(b.runs));
  // Golden hash of the simulated events of this design with the default world. It changes only
  // when the world model, a default parameter or a strategy changes on purpose: then re-derive
  // it and say why in the commit. Re-derived for the nest crowding and default world version 2
  // (docs/calibration.md); the 1-vs-3-thread equality above is what shows determinism.
  EXPECT_EQ(hash_events(a.runs),
            "214789145feefb1fb90802d6b2559c2e9bca350c367c58bfa48b31cc34632d90");
  fs::remove_all(one);
  fs::remove_all(three);
}

TEST(Campaign, ShardsTogetherEqualTheWholeDesign) {
  const fs::path whole = fresh_dir("whole"), split = fresh_dir("split");
  (void)run(whole, 2, Emit::sim);
  const CampaignResult first = run(split, 1, Emit::sim, 1, 2);
  const CampaignResult second = run(split, 1, Emit::sim, 2, 2);
  EXPECT_GT(first.rows.size(), 0u);
  EXPECT_EQ(first.rows.size() + second.rows.size(), 2u * 2 * 2 * 3);
  EXPECT_EQ(tree_hash(whole), tree_hash(split));
  fs::remove_all(whole);
  fs::remove_all(split);
}

// The tasks of a Slurm job array (`simulate --executor slurm`) are shards running at once into
// one folder. Their blocks never overlap, but the instances do: one per probability and
// replicate, needed by the shards holding the other colony sizes. Writing those through a shared
// temporary made a task fail now and then with "cannot rename" (exit 3). Several rounds, since
// the clash needs two shards writing the same instance in the same microseconds.
TEST(Campaign, ConcurrentShardsIntoOneFolderEqualTheWholeDesign) {
  const fs::path whole = fresh_dir("whole-concurrent");
  (void)run(whole, 1, Emit::sim);
  const std::string expected = tree_hash(whole);
  constexpr int kShards = 3, kRounds = 4;
  for (int round = 0; round < kRounds; ++round) {
    const fs::path shared = fresh_dir("concurrent-shards");
    std::latch start(kShards);
    std::vector<std::string> errors(kShards);
    std::vector<std::thread> shards;
    for (int shard = 1; shard <= kShards; ++shard) {
      shards.emplace_back([&, shard] {
        start.arrive_and_wait();
        try {
          (void)run(shared, 1, Emit::sim, shard, kShards);
        } catch (const std::exception& e) {
          errors[shard - 1] = e.what();
        }
      });
    }
    for (std::thread& shard : shards)
      shard.join();
    for (int shard = 0; shard < kShards; ++shard)
      ASSERT_EQ(errors[shard], "") << "round " << round << ", shard " << shard + 1;
    ASSERT_EQ(tree_hash(shared), expected) << "round " << round;
    fs::remove_all(shared);
  }
  fs::remove_all(whole);
}

// A writer killed mid-write (a Slurm task at its time limit) leaves its own temporary; the next
// whole run clears it, so the folder equals an uninterrupted run's.
TEST(Campaign, WholeRunRemovesAKilledWritersTemporary) {
  const fs::path out = fresh_dir("leftover");
  (void)run(out, 1, Emit::sim);
  const std::string before = tree_hash(out);
  const fs::path leftover = out / "sim" / "instances" / "p0.01-s0000.instance.partial-4242-0";
  core::write_file_atomically(leftover, "# preylab-instance 1\n");
  (void)run(out, 1, Emit::sim, 2, 2);  // a shard leaves it: another shard may be writing it
  EXPECT_TRUE(fs::exists(leftover));
  (void)run(out, 1, Emit::sim);
  EXPECT_FALSE(fs::exists(leftover));
  EXPECT_EQ(tree_hash(out), before);
  fs::remove_all(out);
}

TEST(Campaign, ResumeSkipsValidOutputsAndRedoesBrokenOnes) {
  const fs::path out = fresh_dir("resume");
  const CampaignResult first = run(out, 2, Emit::both);
  const std::string before = tree_hash(out);
  const CampaignResult again = run(out, 2, Emit::both);
  for (const CampaignRow& row : again.rows)
    EXPECT_TRUE(row.skipped);
  EXPECT_EQ(again.robot_steps, 0u);
  EXPECT_EQ(tree_hash(out), before);
  // A truncated log is not valid: it is simulated again and comes out identical.
  const fs::path victim = out / "sim" / "4x0.02" / "li" / "run-0001.simlog";
  ASSERT_TRUE(fs::exists(victim));
  fs::resize_file(victim, fs::file_size(victim) / 2);
  const CampaignResult repaired = run(out, 2, Emit::sim);
  int simulated = 0;
  for (const CampaignRow& row : repaired.rows)
    simulated += row.skipped ? 0 : 1;
  EXPECT_EQ(simulated, 1);
  EXPECT_EQ(tree_hash(out), before);
  (void)first;
  fs::remove_all(out);
}

TEST(Campaign, EmulatedLabSessionIsLabelledAndLoads) {
  const fs::path out = fresh_dir("lab");
  (void)run(out, 2, Emit::rcx);
  EXPECT_FALSE(fs::exists(out / "sim"));
  const fs::path manifest = out / "lab" / "4x0.01" / "session.toml";
  ASSERT_TRUE(fs::exists(manifest));
  std::ifstream in(manifest);
  auto session = parsers::parse_manifest(in, manifest.string());
  ASSERT_TRUE(session.ok());
  EXPECT_TRUE(session->emulated);
  EXPECT_EQ(session->runs.size(), 2u * 3);
  for (const parsers::LabRun& lab_run : session->runs) {
    EXPECT_EQ(lab_run.robots.size(), 4u);
    EXPECT_NE(lab_run.notes.find("emulated"), std::string::npos);
  }
  parsers::LoadOptions load;
  load.paths = {(out / "lab").string()};
  const core::ImportBatch batch = parsers::load_inputs(load);
  for (const core::Diagnostic& d : batch.diagnostics) {
    EXPECT_NE(d.severity, core::Severity::error) << d.to_string();
  }
  EXPECT_EQ(batch.runs.size(), 2u * 2 * 2 * 3);
  for (const core::Run& r : batch.runs) {
    EXPECT_TRUE(r.emulated);
    EXPECT_EQ(r.source, core::RunSource::real);
  }
  fs::remove_all(out);
}

TEST(Campaign, SimLogsLoadBackWithTheirParameters) {
  const fs::path out = fresh_dir("simload");
  const CampaignResult result = run(out, 2, Emit::sim);
  parsers::LoadOptions load;
  load.paths = {(out / "sim").string()};
  const core::ImportBatch batch = parsers::load_inputs(load);
  for (const core::Diagnostic& d : batch.diagnostics) {
    EXPECT_NE(d.severity, core::Severity::error) << d.to_string();
  }
  ASSERT_EQ(batch.runs.size(), result.runs.size());
  EXPECT_EQ(batch.instances.size(), 2u * 2);
  for (const core::Run& r : batch.runs) {
    EXPECT_EQ(r.source, core::RunSource::sim);
    EXPECT_EQ(r.parameters.at("search_timeout_s"), "228");
    EXPECT_NE(r.parameters.at("simulator").find("preylab-sim"), std::string::npos);
  }
  fs::remove_all(out);
}

TEST(Campaign, EmulatedDownloadsAreIntegerRecordsWithGapsAndTruncation) {
  core::Run run;
  run.strategy = "labella";
  run.robots = {core::Robot{1, ""}, core::Robot{2, ""}};
  const double nan = std::nan("");
  for (int i = 0; i < 200; ++i) {
    const core::Millis t = 1000 * i;
    run.events.push_back(core::Event{t, 1 + i % 2, core::EventKind::left_nest, nan});
    run.events.push_back(core::Event{t, 1 + i % 2, core::EventKind::parameter, 0.03812345});
  }
  // No loss: every event of the robot, sequence 1..n, codes 1..6, value = parameter × 10000.
  const auto clean = emulate_downloads(run, 1'000'000, 0.0, 5);
  ASSERT_EQ(clean.size(), 2u);
  EXPECT_EQ(clean[0].robot, 1);
  EXPECT_EQ(clean[0].program, "labella");
  ASSERT_EQ(clean[0].records.size(), 200u);
  EXPECT_EQ(clean[0].records[0].sequence, 1);
  EXPECT_EQ(clean[0].records[0].code, 1);     // left nest
  EXPECT_EQ(clean[0].records[1].code, 6);     // parameter
  EXPECT_EQ(clean[0].records[1].value, 381);  // round(0.03812345 × 10000)
  EXPECT_EQ(clean[0].records.back().sequence, 200);
  // Lost records leave sequence gaps; the first record is always kept.
  const auto lossy = emulate_downloads(run, 1'000'000, 0.3, 5);
  EXPECT_LT(lossy[1].records.size(), 200u);
  EXPECT_GT(lossy[1].records.size(), 100u);
  EXPECT_EQ(lossy[1].records[0].sequence, 1);
  for (std::size_t i = 1; i < lossy[1].records.size(); ++i) {
    EXPECT_GT(lossy[1].records[i].sequence, lossy[1].records[i - 1].sequence);
  }
  // A halted run stops at end_ms.
  const auto halted = emulate_downloads(run, 49'000, 0.0, 5);
  EXPECT_EQ(halted[0].records.size(), 50u);  // events at 0, 2, ..., 48 s, two per time
  EXPECT_LE(halted[0].records.back().t_ms, 49'000);
}

TEST(Campaign, DesignChecksAndShardSplit) {
  CampaignDesign bad = small_design();
  bad.strategies.push_back("nope");
  bad.prey_probabilities.push_back(1.5);
  EXPECT_EQ(check_design(bad).size(), 2u);
  const auto tasks = expand_design(small_design());
  EXPECT_EQ(tasks.size(), 24u);
  const auto s1 = shard_tasks(tasks, 1, 3), s2 = shard_tasks(tasks, 2, 3),
             s3 = shard_tasks(tasks, 3, 3);
  EXPECT_EQ(s1.size() + s2.size() + s3.size(), tasks.size());
  // A block (setup × replicate) never straddles shards.
  for (const auto& task : s1) {
    for (const auto& other : s2) {
      EXPECT_FALSE(task.setup == other.setup && task.run_index == other.run_index);
    }
  }
}

}  // namespace
}  // namespace preylab::sim
