// The allocation-free fast path of stats/ (spans + workspaces, used by the power search) gives
// the same numbers as the full-result functions the reports print, for every method.
#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
