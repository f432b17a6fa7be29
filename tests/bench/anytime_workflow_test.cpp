// The short fixed-seed version of bench/validation/anytime_bench.cpp (issue 19, item 7): the
// validator in the users' workflow, a look after every lab session (analysis::validate_anytime
// with the ledger of the earlier looks, each new look recorded). Six campaigns, each its own sim
// campaign: a lab world equal to the sim is never called contradicted at any look; rotated
// strategy labels are called contradicted by the last look in most campaigns. The full rates
// are in docs/benchmarks.md, "Validator across lab sessions (anytime design)".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "bench/validation/pseudo_reality.hpp"
#include "sim/instances.hpp"
#include "sim/params.hpp"

namespace preylab::bench {
namespace {

constexpr std::uint64_t kBenchSeed = 19;  // the benchmark's default --bench-seed
constexpr int kCampaigns = 6;
// Fewer than the benchmark's 40 sim runs and 8 sessions, to keep the test short.
constexpr int kSimRuns = 20;
constexpr int kSessions = 4;
constexpr int kSessionRuns = 5;

struct Campaign {
  SimSide sim;
  std::vector<std::vector<core::Run>> equal, rotated;  // per session
  std::map<std::string, int> position_of_instance;
  AnytimeCampaign equal_looks, rotated_looks;
};

class AnytimeWorkflow : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto world = load_world(std::string(PREYLAB_SOURCE_DIR) + "/sim/params/default.toml");
    ASSERT_TRUE(world);
    sim::WorldParams equal = *world;
    equal.lost_record_probability = 0.0;
    equal.discard_run_probability = 0.0;
    const PseudoCase same{"equal", "equal", equal, Relabel::none, true};
    const PseudoCase rotated{"rotated", "rotated", equal, Relabel::cyclic, false};
    analysis::AnytimeOptions options;
    options.forecast_replicates = 0;
    campaigns_ = new std::vector<Campaign>(kCampaigns);
    for (int c = 0; c < kCampaigns; ++c) {
      Campaign& campaign = (*campaigns_)[static_cast<std::size_t>(c)];
      Design design;
      design.sim_runs = kSimRuns;
      design.sim_seed = campaign_sim_seed(kBenchSeed, c);
      campaign.sim = simulate_sim_side(design, *world, 2);
      for (int s = 0; s < kSessions; ++s) {
        const std::vector<int> replicates =
            campaign_session_replicates(kBenchSeed, c, kSimRuns, s, kSessionRuns);
        for (std::size_t j = 0; j < replicates.size(); ++j) {
          for (double p : design.prey_probabilities)
            campaign.position_of_instance[sim::instance_id(p, replicates[j])] =
                s * kSessionRuns + static_cast<int>(j);
        }
        const SimulatedSession session = simulate_session(design, campaign.sim, equal, replicates,
                                                          session_lab_seed(kBenchSeed, c, s));
        campaign.equal.push_back(import_session(design, campaign.sim, session, same));
        campaign.rotated.push_back(import_session(design, campaign.sim, session, rotated));
      }
      campaign.equal_looks = validate_after_each_session(campaign.sim, campaign.equal, options);
      campaign.rotated_looks = validate_after_each_session(campaign.sim, campaign.rotated, options);
    }
  }
  static void TearDownTestSuite() { delete campaigns_; }

  static std::vector<Campaign>* campaigns_;
};

std::vector<Campaign>* AnytimeWorkflow::campaigns_ = nullptr;

TEST_F(AnytimeWorkflow, EqualWorldIsNeverContradicted) {
  for (int c = 0; c < kCampaigns; ++c) {
    const AnytimeCampaign& looks = (*campaigns_)[static_cast<std::size_t>(c)].equal_looks;
    ASSERT_EQ(looks.looks.size(), static_cast<std::size_t>(kSessions));
    for (const AnytimeLook& look : looks.looks) {
      EXPECT_NE(look.verdict, analysis::Verdict::contradicted)
          << "campaign " << c << ", after session " << look.sessions;
    }
  }
}

TEST_F(AnytimeWorkflow, RotatedLabelsAreContradictedByTheLastLook) {
  int contradicted = 0;
  for (const Campaign& campaign : *campaigns_) {
    contradicted +=
        campaign.rotated_looks.looks.back().verdict == analysis::Verdict::contradicted ? 1 : 0;
  }
  EXPECT_GE(contradicted, 4) << "of " << kCampaigns;
}

TEST_F(AnytimeWorkflow, EveryLookIsRecordedAsTheStudyWouldRecordIt) {
  for (const Campaign& campaign : *campaigns_) {
    const core::ValidationLedger& ledger = campaign.equal_looks.ledger;
    ASSERT_EQ(ledger.looks.size(), static_cast<std::size_t>(kSessions));
    for (std::size_t i = 0; i < ledger.looks.size(); ++i) {
      EXPECT_EQ(ledger.looks[i].look, static_cast<int>(i) + 1);
      EXPECT_EQ(ledger.looks[i].design, "anytime");
      EXPECT_EQ(ledger.looks[i].recorded_at, kLookRecordedAt);
      // Each session's lab runs on fresh instances: 2 setups x 3 strategies x 5 new cells.
      EXPECT_EQ(ledger.looks[i].cells.size(), 2u * 3 * kSessionRuns);
      EXPECT_EQ(campaign.equal_looks.looks[i].look, static_cast<int>(i) + 1);
    }
    EXPECT_FALSE(ledger.margins.empty());
    EXPECT_TRUE(std::is_sorted(ledger.margins.begin(), ledger.margins.end(),
                               [](const auto& x, const auto& y) { return x.member < y.member; }));
    for (const auto& margin : ledger.margins)
      EXPECT_EQ(margin.first_look, 1) << margin.member;  // every member is seen at look 1
  }
  // Validating again without new lab runs records nothing and gives the same verdict.
  const Campaign& first = campaigns_->front();
  analysis::AnytimeOptions options;
  options.forecast_replicates = 0;
  const analysis::AnytimeResult again =
      analysis::validate_anytime(gather_sessions(first.sim, first.equal, first.equal.size()),
                                 first.equal_looks.ledger, options);
  EXPECT_FALSE(again.new_look.has_value());
  EXPECT_TRUE(again.new_margins.empty());
  ASSERT_FALSE(again.outcomes.empty());
  EXPECT_EQ(again.outcomes.back().verdict, first.equal_looks.looks.back().verdict);
}

TEST_F(AnytimeWorkflow, ShiftLevelMovesOneStrategyByItsMargin) {
  const Campaign& campaign = campaigns_->front();
  const analysis::StudyData plain =
      gather_sessions(campaign.sim, campaign.equal, campaign.equal.size());
  const analysis::StudyData shifted = gather_sessions(
      campaign.sim, campaign.equal, campaign.equal.size(), [&](analysis::StudyData& data) {
        shift_level(data, "labella", 1.0, campaign.position_of_instance);
      });
  ASSERT_EQ(plain.runs.size(), shifted.runs.size());
  for (const core::Setup& setup : plain.setups) {
    for (analysis::Metric metric : analysis::kMetrics) {
      double sim_sum = 0.0, moved = 0.0;
      int sim_n = 0, lab_n = 0;
      for (std::size_t i = 0; i < plain.runs.size(); ++i) {
        const analysis::RunRecord& run = plain.runs[i];
        if (run.setup != setup)
          continue;
        const double before = analysis::metric_value(run, metric);
        const double after = analysis::metric_value(shifted.runs[i], metric);
        if (run.strategy != "labella" || run.source == core::RunSource::sim) {
          EXPECT_TRUE(before == after || (std::isnan(before) && std::isnan(after))) << run.run_id;
          if (run.strategy == "labella" && std::isfinite(before)) {
            sim_sum += before;
            ++sim_n;
          }
          continue;
        }
        if (std::isfinite(before)) {
          moved += after - before;
          ++lab_n;
        }
      }
      ASSERT_GT(sim_n, 0);
      ASSERT_GT(lab_n, 0);
      const double margin = 0.10 * std::fabs(sim_sum / sim_n);  // the default level margin
      // Efficiency moves by the margin exactly; captured prey by it to within half a prey in all.
      EXPECT_NEAR(moved / lab_n, margin,
                  metric == analysis::Metric::efficiency ? 1e-9 : 0.5 / lab_n)
          << setup.key() << " " << analysis::metric_name(metric);
    }
  }
}

}  // namespace
}  // namespace preylab::bench
