#include "analysis/validation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic_study.hpp"

namespace v = preylab::analysis;
using namespace preylab::testing;  // synthetic runs and instances, RunSource, Setup

namespace {

const Setup kSetup{4, 0.01};

// 20 sim blocks where alliance always retrieves most; real runs on the first `real_blocks`
// instances with the given alliance/labella/li retrieval offsets.
struct Study {
  std::vector<preylab::core::Run> runs;
  std::vector<preylab::core::Instance> instances;
  explicit Study(int real_blocks, bool real_reversed = false,
                 std::vector<double> real_rest = {100.0, 200.0}) {
    for (int b = 0; b < 20; ++b) {
      const std::string id = "i" + std::to_string(b);
      instances.push_back(synthetic_instance(id, 60));
      runs.push_back(synthetic_run(RunSource::sim, kSetup, "alliance", id, 7, 40 + b % 4, 3600));
      runs.push_back(synthetic_run(RunSource::sim, kSetup, "labella", id, 7, 20 + (b % 3), 3600));
      runs.push_back(synthetic_run(RunSource::sim, kSetup, "li", id, 7, 20 + ((b + 1) % 3), 3600));
    }
    for (int b = 0; b < real_blocks; ++b) {
      const std::string id = "i" + std::to_string(b);
      const int alliance = 40 + b % 4 + (b + 1);  // real − sim = b + 1 on every instance
      const int labella = 20 + (b % 3);
      runs.push_back(synthetic_run(RunSource::real, kSetup, "alliance", id, 0,
                                   real_reversed ? 10 : alliance, 3600, real_rest));
      runs.push_back(
          synthetic_run(RunSource::real, kSetup, "labella", id, 0, labella, 3600, real_rest));
      runs.push_back(
          synthetic_run(RunSource::real, kSetup, "li", id, 0, 20 + ((b + 1) % 3), 3600, real_rest));
    }
  }
};

v::ValidationOptions quick_options() {
  v::ValidationOptions options;
  options.power_replicates = 40;
  options.bootstrap = 200;
  options.histogram_permutations = 400;
  options.power_max_n = 24;
  options.analysis.resamples = 5000;
  options.analysis.exact_max_pairs = 12;  // keeps the Debug test fast; real N stays exact
  return options;
}

const v::DecisionRow& row_of(const v::ValidationResult& r, const std::string& metric,
                             const std::string& a, const std::string& b) {
  for (const auto& row : r.decisions) {
    if (v::metric_name(row.metric) == metric && row.a == a && row.b == b)
      return row;
  }
  throw std::runtime_error("no decision row " + a + " " + b);
}

TEST(Validation, FiveRealPairsCannotReachAlphaSoTheVerdictIsInconclusive) {
  Study s(5);
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), quick_options());
  ASSERT_EQ(r.real_setups.size(), 1u);
  const v::DecisionRow& row = row_of(r, "efficiency", "alliance", "labella");
  EXPECT_EQ(row.sim_decision, v::Decision::a_greater);
  EXPECT_EQ(row.real_decision, v::Decision::not_significant);
  EXPECT_EQ(row.real_n, 5);
  // docs/method.md §7 / tests/reference-values.md C3: 1/32 × 3 (Holm) = 0.09375; N >= 6 needed.
  EXPECT_DOUBLE_EQ(row.floor_p, 3.0 / 32.0);
  EXPECT_FALSE(row.real_can_reach_alpha);
  EXPECT_EQ(row.n_for_alpha, 6);  // stats::min_pairs_for_alpha
  // alliance tops every sim block, so every pseudo-real experiment of 6 blocks confirms it.
  ASSERT_TRUE(row.n_needed.has_value());
  EXPECT_EQ(*row.n_needed, 6);
  ASSERT_TRUE(row.power_at_real_n.has_value());
  EXPECT_DOUBLE_EQ(*row.power_at_real_n, 0.0);
  EXPECT_EQ(row.agreement, v::DecisionAgreement::sim_only);
  EXPECT_NE(row.reason.find("cannot reach alpha"), std::string::npos);
  const v::DecisionRow& same = row_of(r, "efficiency", "labella", "li");
  EXPECT_EQ(same.sim_decision, v::Decision::not_significant);
  EXPECT_EQ(same.agreement, v::DecisionAgreement::neither);
  EXPECT_FALSE(same.n_needed.has_value());
  ASSERT_FALSE(r.verdicts.empty());
  EXPECT_EQ(r.verdicts.back().scope, "overall");
  EXPECT_EQ(r.verdicts.back().verdict, v::Verdict::inconclusive);
  // The verdict rule (analysis/verdict.hpp): the levels are not yet shown within their margins
  // and alliance's decisions need 6 blocks; nothing of the family is rejected at N = 5.
  EXPECT_EQ(r.verdicts.back().verdict_text.rfind("inconclusive at this N", 0), 0u)
      << r.verdicts.back().verdict_text;
}

TEST(Validation, EightRealPairsConfirmTheSimDecisionButCannotPlaceALevelNearItsMargin) {
  Study s(8);
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), quick_options());
  const v::DecisionRow& row = row_of(r, "efficiency", "alliance", "li");
  EXPECT_EQ(row.real_decision, v::Decision::a_greater);
  EXPECT_EQ(row.agreement, v::DecisionAgreement::same);
  // Lab alliance captures b + 1 more prey than sim on instance b (mean 4.5, about one margin of
  // 10 % of sim's 41.5): the decisions agree, and 8 cells can neither show that level within
  // its margin nor beyond it (an anytime sequence of 8 units stays unbounded), so the verdict
  // is inconclusive — never "not invalidated" on agreeing decisions alone.
  EXPECT_EQ(r.design, v::ValidationDesign::anytime);
  EXPECT_EQ(r.verdicts.back().verdict, v::Verdict::inconclusive);
}

TEST(Validation, TwentyRealPairsShowALevelBeyondItsMargin) {
  Study s(20);  // lab alliance + (b + 1): mean 10.5 prey per run, 2.5 margins above sim
  for (const auto design : {v::ValidationDesign::anytime, v::ValidationDesign::fixed}) {
    v::ValidationOptions options = quick_options();
    options.design = design;
    const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), options);
    EXPECT_EQ(r.verdicts.back().verdict, v::Verdict::contradicted) << v::to_string(design);
    const auto& reasons = r.verdicts.front().reasons;
    ASSERT_FALSE(reasons.empty());
    EXPECT_NE(reasons.front().find("beyond the"), std::string::npos) << reasons.front();
  }
}

TEST(Validation, OppositeRealDecisionContradicts) {
  Study s(20, /*real_reversed=*/true);
  for (const auto design : {v::ValidationDesign::anytime, v::ValidationDesign::fixed}) {
    v::ValidationOptions options = quick_options();
    options.design = design;
    const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), options);
    const v::DecisionRow& row = row_of(r, "captured_prey", "alliance", "labella");
    EXPECT_EQ(row.sim_decision, v::Decision::a_greater);
    EXPECT_EQ(row.real_decision, v::Decision::a_less);
    EXPECT_EQ(row.agreement, v::DecisionAgreement::opposite);
    EXPECT_EQ(r.verdicts.back().verdict, v::Verdict::contradicted) << v::to_string(design);
  }
}

TEST(Validation, MatchedInstanceDiscrepancyAndEquivalenceMargin) {
  Study s(5);
  v::ValidationOptions options = quick_options();
  options.margins[v::Metric::captured_prey] = v::Margin{6.0, false};
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), options);
  bool found = false;
  for (const v::DiscrepancyRow& row : r.discrepancy) {
    if (row.strategy != "alliance" || row.metric != v::Metric::captured_prey)
      continue;
    found = true;
    EXPECT_EQ(row.differences, (std::vector<double>{1, 2, 3, 4, 5}));
    EXPECT_DOUBLE_EQ(row.mean_difference, 3.0);
    // docs/validation.md item 3, docs/method.md §8: at N = 5 the exact sign-flip TOST passes
    // only if all |d_i| < Δ, and no two-sided 95 % interval is bounded (2/32 > 0.05).
    ASSERT_TRUE(row.smallest_margin.has_value());
    EXPECT_NEAR(*row.smallest_margin, 5.0, 1e-6);
    EXPECT_FALSE(row.ci_low.has_value());
    EXPECT_FALSE(row.ci_high.has_value());
    ASSERT_TRUE(row.equivalent_at_margin.has_value());
    EXPECT_TRUE(*row.equivalent_at_margin);
  }
  EXPECT_TRUE(found);
}

TEST(Validation, SmallestNForAlphaComesFromStats) {
  // tests/reference-values.md C3: one-tailed exact floor 1/2^N, Holm over 3 pairs: N >= 6; 1
  // pair: 5.
  Study s(5);
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), quick_options());
  for (const auto& row : r.decisions)
    EXPECT_EQ(row.n_for_alpha, 6);
}

TEST(Validation, EffectSizesRankAgreementAndHistograms) {
  Study s(5);
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), quick_options());
  ASSERT_FALSE(r.effects.empty());
  for (const v::EffectRow& e : r.effects) {
    if (e.a == "alliance") {
      EXPECT_DOUBLE_EQ(e.sim_rank_biserial, 1.0);
      EXPECT_DOUBLE_EQ(e.real_rank_biserial, 1.0);
      EXPECT_TRUE(e.direction_agrees);
      EXPECT_TRUE(e.compatible);
    }
  }
  ASSERT_EQ(r.ranks.size(), 2u);
  EXPECT_EQ(r.ranks[0].cells, 3);
  // Same rest values in sim and real: distance 0, permutation p = 1.
  ASSERT_EQ(r.histogram_distances.size(), 3u);
  for (const auto& h : r.histogram_distances) {
    EXPECT_DOUBLE_EQ(h.wasserstein1_s, 0.0);
    EXPECT_DOUBLE_EQ(h.p_wasserstein, 1.0);
    EXPECT_EQ(h.effective_n, 5);
  }
  EXPECT_EQ(r.histograms.size(), 6u);  // sim and real for 3 strategies
  EXPECT_EQ(r.histograms[0].axis.high_s, r.histograms[5].axis.high_s);
}

TEST(Validation, DifferentSpecializationIsFlaggedNotAVerdict) {
  Study s(5, false, {600.0, 650.0});
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), quick_options());
  for (const auto& h : r.histogram_distances) {
    EXPECT_NEAR(h.wasserstein1_s, 475.0, 1e-9);  // mean of |600-100|, |650-200|
    // 5 of 25 runs carry every large value: permutation p ≈ 1/C(25,5); MC floor 1/401, Holm x3.
    EXPECT_LT(h.p_wasserstein_adjusted, 0.05);
  }
  const auto& notes = r.verdicts.front().notes;
  EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& x) {
    return x.find("specialization histograms of alliance differ") == 0;
  }));
  EXPECT_EQ(r.verdicts.back().verdict, v::Verdict::inconclusive);  // from the decisions only
}

TEST(Validation, NoRealRunsIsInconclusive) {
  Study s(0);
  const v::ValidationResult r = v::validate(v::gather(s.runs, s.instances), quick_options());
  ASSERT_EQ(r.verdicts.size(), 1u);
  EXPECT_EQ(r.verdicts[0].verdict, v::Verdict::inconclusive);
}

}  // namespace
