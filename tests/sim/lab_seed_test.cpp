// Emulated lab runs draw their noise from the lab seed, independent of the sim runs' streams:
// with equal parameters they are new realisations on the same instances, the same lab seed
// gives byte-identical files, another lab seed other files, and the instances never change.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "parsers/load_inputs.hpp"
#include "sim/campaign.hpp"
#include "sim/world.hpp"
#include "tests/support/campaign_design.hpp"
#include "tests/support/temp_files.hpp"

namespace preylab::sim {
namespace {

namespace fs = std::filesystem;

CampaignDesign small_design() {
  return test_support::small_campaign({0.01}, 3, 600'000);  // 10 min a run
}

fs::path fresh_dir(const std::string& name) {
  return test_support::fresh_temp_dir("preylab-labseed-test-" + name);
}

using test_support::read_bytes;
using test_support::tree_bytes;

// Equal worlds: the lab profile is the default world with no lost records and no halts, so any
// difference between a sim run and an emulated run can only come from the random streams.
CampaignOptions equal_world_options(const fs::path& out, Emit emit,
                                    std::optional<std::uint64_t> lab_seed) {
  CampaignOptions options;
  options.out_dir = out.string();
  options.threads = 2;
  options.emit = emit;
  options.lab.params = WorldParams{};
  options.lab.profile = "lab";
  options.lab_seed = lab_seed;
  options.keep_runs = true;
  return options;
}

// What an RCX download keeps exactly of a run's events: times, robots and kinds (parameter
// values are rounded to 1e-4 there).
std::string event_shape(const core::Run& run) {
  std::ostringstream text;
  for (const core::Event& e : run.events)
    text << e.t_ms << ' ' << e.robot << ' ' << static_cast<int>(e.kind) << '\n';
  return text.str();
}

core::ImportBatch load_lab(const fs::path& out) {
  parsers::LoadOptions load;
  load.paths = {(out / "lab").string()};
  core::ImportBatch batch = parsers::load_inputs(load);
  for (const core::Diagnostic& d : batch.diagnostics)
    EXPECT_NE(d.severity, core::Severity::error) << d.to_string();
  return batch;
}

TEST(LabSeed, EqualParametersGiveNewRealisationsOnTheSameInstances) {
  const fs::path out = fresh_dir("equal");
  const CampaignResult result =
      run_campaign(small_design(), equal_world_options(out, Emit::both, std::nullopt));
  const core::ImportBatch lab = load_lab(out);
  ASSERT_EQ(lab.runs.size(), 2u * 3 * 3);
  ASSERT_EQ(result.runs.size(), lab.runs.size());
  int compared = 0;
  for (const core::Run& emulated : lab.runs) {
    const auto sim = std::find_if(result.runs.begin(), result.runs.end(), [&](const core::Run& r) {
      return r.setup == emulated.setup && r.strategy == emulated.strategy &&
             r.instance_id == emulated.instance_id;
    });
    ASSERT_NE(sim, result.runs.end()) << emulated.id;
    EXPECT_EQ(sim->instance_hash, emulated.instance_hash);
    EXPECT_NE(event_shape(*sim), event_shape(emulated)) << emulated.id << " copies the sim run";
    ++compared;
  }
  EXPECT_EQ(compared, 18);
  // The emulated session's instance files are the sim's, byte for byte.
  for (const auto& entry : fs::directory_iterator(out / "sim" / "instances")) {
    const std::string name = entry.path().filename().string();
    for (const char* setup : {"2x0.01", "4x0.01"}) {
      EXPECT_EQ(read_bytes(out / "lab" / setup / "instances" / name), read_bytes(entry.path()))
          << setup << '/' << name;
    }
  }
  // The manifest records the lab seed (here the default one derived from --seed).
  const std::string manifest = read_bytes(out / "lab" / "4x0.01" / "session.toml");
  EXPECT_NE(manifest.find("lab seed " + std::to_string(default_lab_seed(2005))), std::string::npos);
  fs::remove_all(out);
}

TEST(LabSeed, SameLabSeedIsByteIdenticalAndAnotherDiffers) {
  const fs::path a = fresh_dir("a"), b = fresh_dir("b"), c = fresh_dir("c");
  (void)run_campaign(small_design(), equal_world_options(a, Emit::rcx, 77));
  CampaignOptions one_thread = equal_world_options(b, Emit::rcx, 77);
  one_thread.threads = 1;
  (void)run_campaign(small_design(), one_thread);
  (void)run_campaign(small_design(), equal_world_options(c, Emit::rcx, 78));
  const auto files_a = tree_bytes(a), files_b = tree_bytes(b), files_c = tree_bytes(c);
  EXPECT_EQ(files_a, files_b);
  ASSERT_EQ(files_a.size(), files_c.size());
  int rcx_files = 0, rcx_differ = 0;
  for (const auto& [name, bytes] : files_a) {
    ASSERT_EQ(files_c.count(name), 1u) << name;
    if (name.ends_with(".instance")) {
      EXPECT_EQ(bytes, files_c.at(name)) << name;  // instances come from --seed only
    } else if (name.ends_with(".rcx")) {
      ++rcx_files;
      rcx_differ += bytes != files_c.at(name) ? 1 : 0;
    }
  }
  EXPECT_EQ(rcx_files, 3 * 3 * (2 + 4));
  EXPECT_EQ(rcx_differ, rcx_files);
  EXPECT_NE(files_a.at("lab/2x0.01/session.toml").find("lab seed 77"), std::string::npos);
  EXPECT_NE(files_c.at("lab/2x0.01/session.toml").find("lab seed 78"), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(c);
}

TEST(LabSeed, LabSeedEqualToTheCampaignSeedStillDiffersFromTheSimRuns) {
  const CampaignDesign design = small_design();
  EXPECT_NE(default_lab_seed(design.seed), design.seed);
  for (int k = 0; k < design.runs; ++k) {
    const core::Setup setup{4, 0.01};
    EXPECT_NE(lab_run_seed(design.seed, setup, k), run_seed(design.seed, setup, k));
  }
  const fs::path out = fresh_dir("same-number");
  const CampaignResult result =
      run_campaign(design, equal_world_options(out, Emit::both, design.seed));
  const core::ImportBatch lab = load_lab(out);
  int copies = 0;
  for (const core::Run& emulated : lab.runs) {
    for (const core::Run& sim : result.runs) {
      if (sim.setup == emulated.setup && sim.strategy == emulated.strategy &&
          sim.instance_id == emulated.instance_id && event_shape(sim) == event_shape(emulated))
        ++copies;
    }
  }
  EXPECT_EQ(copies, 0);
  fs::remove_all(out);
}

TEST(LabSeed, RerunWithAnotherLabSeedRedoesTheDownloads) {
  const fs::path resumed = fresh_dir("resumed"), fresh = fresh_dir("fresh");
  (void)run_campaign(small_design(), equal_world_options(resumed, Emit::rcx, 5));
  const CampaignResult same =
      run_campaign(small_design(), equal_world_options(resumed, Emit::rcx, 5));
  for (const CampaignRow& row : same.rows)
    EXPECT_TRUE(row.skipped);
  const CampaignResult other =
      run_campaign(small_design(), equal_world_options(resumed, Emit::rcx, 6));
  for (const CampaignRow& row : other.rows)
    EXPECT_FALSE(row.skipped);
  (void)run_campaign(small_design(), equal_world_options(fresh, Emit::rcx, 6));
  EXPECT_EQ(tree_bytes(resumed), tree_bytes(fresh));
  fs::remove_all(resumed);
  fs::remove_all(fresh);
}

TEST(LabSeed, WholeRunAfterShardsReusesTheShardsDownloads) {
  // The collect pass of `simulate --executor slurm` (and any rerun after --shard runs) finds
  // the runs in the shards' manifests and reuses their downloads.
  const fs::path out = fresh_dir("shards");
  for (int shard : {1, 2}) {
    CampaignOptions options = equal_world_options(out, Emit::rcx, 5);
    options.shard_index = shard;
    options.shard_count = 2;
    (void)run_campaign(small_design(), options);
  }
  const CampaignResult whole = run_campaign(small_design(), equal_world_options(out, Emit::rcx, 5));
  ASSERT_FALSE(whole.rows.empty());
  for (const CampaignRow& row : whole.rows)
    EXPECT_TRUE(row.skipped);
  fs::remove_all(out);
}

TEST(LabSeed, LabParamsAcceptEveryKeyOfTheParameterFiles) {
  // `--lab-params` loads over the built-in lab profile: every shipped file must load there.
  for (const char* name : {"default.toml", "lab.toml", "lab-sample.toml"}) {
    const auto loaded = load_params_toml(std::string(PREYLAB_SOURCE_DIR) + "/sim/params/" + name,
                                         lab_profile_params());
    EXPECT_TRUE(loaded.ok()) << name;
  }
}

}  // namespace
}  // namespace preylab::sim
