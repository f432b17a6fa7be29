#include "stats/effect_size.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stats/permutation.hpp"
#include "tests/support/stats_sample.hpp"

namespace preylab::stats {
namespace {

using test_support::sample;

// C1 depression data (tests/reference-values.md C1), d = x - y.
const Sample kDepression = sample({1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30}) -
                           sample({0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29});

TEST(RankBiserial, MatchesWilcoxonV) {
  // R 4.2.2: wilcox.test(x, y, paired = TRUE)$statistic V = 40 with n = 9, so
  // r = (2 V - 45) / 45 = 0.77777777777777779.
  EXPECT_NEAR(rank_biserial_paired(kDepression), 0.77777777777777779, 1e-15);
  EXPECT_EQ(rank_biserial_paired(sample({1, 2, 3})), 1.0);
  EXPECT_TRUE(std::isnan(rank_biserial_paired(sample({0, 0}))));
}

TEST(CliffsDelta, CountsDominance) {
  // x = {1, 2, 3}, y = {2, 4}: pairs x>y: (3,2) = 1; ties: (2,2) = 1; x<y: 4 -> delta (1-4)/6.
  const auto r = cliffs_delta(sample({1, 2, 3}), sample({2, 4}));
  EXPECT_EQ(r.greater, 1);
  EXPECT_EQ(r.ties, 1);
  EXPECT_EQ(r.less, 4);
  EXPECT_NEAR(r.cliffs_delta, -0.5, 1e-15);
  EXPECT_NEAR(r.a12, 0.25, 1e-15);  // (1 + 0.5) / 6 = (delta + 1) / 2
}

TEST(MedianDifference, ExactInversionBracketsTheMedianAndMatchesTheTest) {
  const auto r = median_difference(kDepression);
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.method, "sign-flip-inversion");
  EXPECT_NEAR(r.median, 0.49, 1e-12);  // sorted d: median is 1.83 - 1.29... = 0.49
  EXPECT_LT(r.ci_low, r.median);
  EXPECT_GT(r.ci_high, r.median);
  // At the bounds the one-sided exact p crosses 0.025: just inside accepted, outside rejected.
  PermutationOptions greater;
  greater.method = PermutationMethod::exact;
  EXPECT_GT(sign_flip_test(kDepression, r.ci_low + 1e-9, greater).p_value, 0.025);
  EXPECT_LE(sign_flip_test(kDepression, r.ci_low - 1e-6, greater).p_value, 0.025);
  PermutationOptions less = greater;
  less.alternative = Alternative::less;
  EXPECT_GT(sign_flip_test(kDepression, r.ci_high - 1e-9, less).p_value, 0.025);
  EXPECT_LE(sign_flip_test(kDepression, r.ci_high + 1e-6, less).p_value, 0.025);
  // The one-sided p at 0 is 7/512 < 0.025: the interval excludes 0.
  EXPECT_GT(r.ci_low, 0.0);
}

TEST(MedianDifference, TinyDesignIsUnbounded) {
  // 1/2^5 = 0.03125 > 0.025: no 95 % interval can be bounded with 5 pairs (docs/method.md §7).
  const auto r = median_difference(sample({1, 2, 3, 4, 5}));
  EXPECT_TRUE(std::isinf(r.ci_low));
  EXPECT_TRUE(std::isinf(r.ci_high));
}

TEST(MedianDifference, BootstrapForLargeNIsSeededAndCoversTheMedian) {
  std::vector<double> values;
  for (int i = 0; i < 101; ++i)
    values.push_back(static_cast<double>((i * 37) % 101) / 10.0);
  MedianDifferenceOptions options;
  options.bootstrap_resamples = 4000;
  const auto a = median_difference(sample(values), options);
  const auto b = median_difference(sample(values), options);
  EXPECT_EQ(a.method, "bootstrap-percentile");
  EXPECT_EQ(a.median, 5.0);  // values are 0.0, 0.1, ..., 10.0
  EXPECT_EQ(a.ci_low, b.ci_low);
  EXPECT_EQ(a.ci_high, b.ci_high);
  EXPECT_LT(a.ci_low, 5.0);
  EXPECT_GT(a.ci_high, 5.0);
  EXPECT_GT(a.ci_low, 3.0);
  EXPECT_LT(a.ci_high, 7.0);
}

}  // namespace
}  // namespace preylab::stats
