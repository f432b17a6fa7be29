// The allocation-free fast path of stats/ (spans + workspaces, used by the power search) gives
// the same numbers as the full-result functions the reports print, for every method.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "stats/adjust.hpp"
#include "stats/agreement.hpp"
#include "stats/effect_size.hpp"
#include "stats/friedman.hpp"
#include "stats/permutation.hpp"
#include "stats/rng.hpp"

namespace {
using namespace preylab::stats;

std::vector<double> draws(std::size_t n, std::uint64_t seed) {
  Xoshiro256 rng(seed);
  std::vector<double> d(n);
  for (double& v : d)
    v = std::floor(rng.uniform() * 21.0) - 8.0;  // integers in [-8, 12]: ties and zeros
  return d;
}

TEST(FastPath, SignFlipPValueEqualsTheFullTestForEveryMethod) {
  SignFlipWorkspace workspace;
  for (std::size_t n : {3U, 9U, 16U, 19U, 30U}) {
    const std::vector<double> d = draws(n, 11 + n);
    const Sample sample = Eigen::Map<const Eigen::VectorXd>(d.data(), Eigen::Index(n));
    for (auto alternative : {Alternative::greater, Alternative::less, Alternative::two_sided}) {
      PermutationOptions options;
      options.alternative = alternative;
      options.max_exact_pairs = 20;  // 19 pairs: meet in the middle; 30: Monte Carlo
      options.resamples = 5000;
      options.seed = 7;
      const PermutationResult full = sign_flip_test(sample, 0.0, options);
      ASSERT_EQ(full.status, Status::ok);
      EXPECT_EQ(sign_flip_p_value(d, options, workspace), full.p_value) << n;
    }
  }
  EXPECT_TRUE(std::isnan(sign_flip_p_value({}, PermutationOptions{}, workspace)));
}

TEST(FastPath, HolmEqualsAdjustPValuesAndSkipsNaN) {
  // R 4.2.2: p.adjust(c(0.01, NA, 0.04, 0.03), "holm") = 0.03 NA 0.06 0.06
  const std::vector<double> p{0.01, std::nan(""), 0.04, 0.03};
  std::vector<double> fast(p.size());
  std::vector<std::size_t> order(p.size());
  holm_adjust(p, fast, order);
  const std::vector<double> full = adjust_p_values(p, AdjustMethod::holm);
  EXPECT_DOUBLE_EQ(fast[0], 0.03);
  EXPECT_TRUE(std::isnan(fast[1]));
  EXPECT_DOUBLE_EQ(fast[2], 0.06);
  EXPECT_DOUBLE_EQ(fast[3], 0.06);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isnan(full[i])) {
      EXPECT_EQ(fast[i], full[i]);
    }
  }
}

TEST(FastPath, RankBiserialOfAllZeroDifferencesIsNaN) {
  RankWorkspace workspace;
  EXPECT_TRUE(std::isnan(rank_biserial_paired(std::vector<double>{0.0, 0.0, 0.0}, workspace)));
  // Kerby 2014: ranks of |d| = {1, 2, 3.5, 3.5}; T+ = 1 + 3.5 + 3.5 = 8, T- = 2: r = 0.6.
  const std::vector<double> d{1.0, -2.0, 3.0, 3.0, 0.0};
  EXPECT_DOUBLE_EQ(rank_biserial_paired(d, workspace), 0.6);
  EXPECT_EQ(rank_biserial_paired(d, workspace),
            rank_biserial_paired(Eigen::Map<const Eigen::VectorXd>(d.data(), 5)));
}

TEST(FastPath, FriedmanStatisticEqualsFriedmanTest) {
  const std::vector<double> d = draws(30, 5);  // 10 blocks x 3 treatments, with ties
  BlockMatrix m(10, 3);
  for (int b = 0; b < 10; ++b) {
    for (int j = 0; j < 3; ++j)
      m(b, j) = d[static_cast<std::size_t>(b * 3 + j)];
  }
  FriedmanWorkspace workspace;
  const FriedmanStatistic fast = friedman_statistic(d, 3, workspace);
  const FriedmanResult full = friedman_test(m);
  EXPECT_EQ(fast.statistic, full.statistic);
  EXPECT_EQ(fast.p_value, full.p_value);
  const std::vector<double> tied{1, 1, 1, 2, 2, 2};
  EXPECT_TRUE(std::isnan(friedman_statistic(tied, 3, workspace).statistic));
}

TEST(FastPath, KendallMonteCarloAgreesWithExactAndPearson) {
  const std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<double> y{2, 1, 4, 3, 6, 5, 8, 7};
  const Sample sx = Eigen::Map<const Eigen::VectorXd>(x.data(), 8);
  const Sample sy = Eigen::Map<const Eigen::VectorXd>(y.data(), 8);
  KendallOptions exact;
  exact.alternative = Alternative::greater;
  const KendallResult e = kendall_tau_b(sx, sy, exact);
  KendallOptions mc = exact;
  mc.max_exact_items = 4;
  mc.resamples = 200000;
  const KendallResult m = kendall_tau_b(sx, sy, mc);
  EXPECT_EQ(m.method, "monte-carlo-permutation");
  EXPECT_DOUBLE_EQ(m.tau_b, e.tau_b);
  EXPECT_NEAR(m.p_value, e.p_value, 0.003);  // MC standard error ~ 2e-4 at p ~ 0.01
  EXPECT_NEAR(pearson_correlation(x, x), 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(pearson_correlation(x, std::vector<double>(8, 1.0))));
}

// The power search asks only whether p <= alpha: with stop_above the Monte Carlo may stop early,
// but a p <= stop_above is returned exactly and a larger one stays above stop_above.
TEST(FastPath, SignFlipStopAboveKeepsEveryDecision) {
  SignFlipWorkspace workspace;
  int below = 0, above = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::vector<double> d = draws(30, 100 + seed);
    for (double& v : d)
      v += static_cast<double>(seed % 5) * 0.8;  // from no shift (p ~ 0.5) to p ~ 1e-4
    for (auto alternative : {Alternative::greater, Alternative::two_sided}) {
      PermutationOptions options;
      options.alternative = alternative;
      options.method = PermutationMethod::monte_carlo;
      options.resamples = 2000;
      options.seed = seed;
      const double full = sign_flip_p_value(d, options, workspace);
      const double stopped = sign_flip_p_value(d, options, workspace, 0.05);
      if (full <= 0.05) {
        EXPECT_EQ(stopped, full) << seed;
        ++below;
      } else {
        EXPECT_GT(stopped, 0.05) << seed;
        EXPECT_LE(stopped, full) << seed;
        ++above;
      }
    }
  }
  EXPECT_GT(below, 10);  // both branches are exercised
  EXPECT_GT(above, 10);
}

// Bootstrap resamples scored from tie-group counts give rank_biserial_paired of the resample.
TEST(FastPath, RankBiserialResamplerEqualsRankBiserialOfTheResample) {
  const std::vector<double> d = draws(37, 5);  // ties, zeros, both signs
  std::vector<double> magnitudes;
  for (double v : d)
    magnitudes.push_back(std::abs(v));
  const RankBiserialResampler resampler(magnitudes);
  RankWorkspace workspace;
  Xoshiro256 rng(3);
  std::vector<std::uint32_t> positive(resampler.groups()), negative(resampler.groups());
  std::vector<double> sample(d.size());
  for (int r = 0; r < 500; ++r) {
    std::fill(positive.begin(), positive.end(), 0U);
    std::fill(negative.begin(), negative.end(), 0U);
    const std::size_t n = 1 + rng.below(d.size());
    sample.resize(n);
    for (double& v : sample) {
      const std::size_t at = rng.below(d.size());
      const bool flip = rng.uniform() < 0.3;
      v = flip ? -d[at] : d[at];
      const int group = resampler.group_of(at);
      if (group >= 0)
        ++(v > 0.0 ? positive : negative)[static_cast<std::size_t>(group)];
    }
    const double expected = rank_biserial_paired(sample, workspace);
    const double counted = resampler(positive, negative);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(counted));
    } else {
      EXPECT_EQ(counted, expected) << r;
    }
  }
  const std::vector<double> zeros{0.0, 0.0};
  const RankBiserialResampler none(zeros);
  EXPECT_EQ(none.groups(), 0U);
  EXPECT_TRUE(std::isnan(none({}, {})));
}

// Whole-group splits scored in one pass give wasserstein1_distance and ks_distance of the split.
TEST(FastPath, SplitDistancesEqualTheDistancesOfTheSplit) {
  Xoshiro256 rng(8);
  std::vector<std::vector<double>> groups(12);
  for (auto& group : groups) {
    group.resize(1 + rng.below(6));
    for (double& v : group)
      v = std::floor(rng.uniform() * 40.0) * 20.0;  // a 20-s grid: ties within and across groups
  }
  std::vector<std::span<const double>> spans(groups.begin(), groups.end());
  SplitDistances split(spans);
  std::vector<std::uint8_t> in_y(groups.size());
  for (int r = 0; r < 300; ++r) {
    std::vector<double> x, y;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      in_y[g] = rng.uniform() < 0.4 ? 1 : 0;
      auto& target = in_y[g] ? y : x;
      target.insert(target.end(), groups[g].begin(), groups[g].end());
    }
    const SplitDistances::Distances d = split(in_y);
    if (x.empty() || y.empty()) {
      EXPECT_TRUE(std::isnan(d.wasserstein1));
      continue;
    }
    const Sample sx = Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size()));
    const Sample sy = Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size()));
    EXPECT_EQ(d.wasserstein1, wasserstein1_distance(sx, sy)) << r;
    EXPECT_EQ(d.ks, ks_distance(sx, sy)) << r;
  }
}

}  // namespace
