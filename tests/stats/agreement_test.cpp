#include "stats/agreement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/stats_sample.hpp"

namespace preylab::stats {
namespace {

using test_support::sample;

TEST(Kendall, NoTiesMatchesRExactTest) {
  // R 4.2.2: cor.test(1:8, c(3,1,2,5,4,8,6,7), method = "kendall", exact = TRUE)
  // -> tau 0.6428571428571429, p 0.03115079365079354; alternative "greater" p 0.01557539682539677.
  const auto x = sample({1, 2, 3, 4, 5, 6, 7, 8});
  const auto y = sample({3, 1, 2, 5, 4, 8, 6, 7});
  const auto r = kendall_tau_b(x, y);
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.tau_b, 0.6428571428571429, 1e-15);
  EXPECT_NEAR(r.p_value, 0.03115079365079354, 1e-12);
  EXPECT_EQ(r.orderings, 40320);
  KendallOptions greater;
  greater.alternative = Alternative::greater;
  EXPECT_NEAR(kendall_tau_b(x, y, greater).p_value, 0.01557539682539677, 1e-12);
}

TEST(Kendall, TiesUseTauB) {
  // tau-b: R cor(c(1,2,3,4,5,6), c(1,3,2,3,5,6), method = "kendall") = 0.82807867121082501;
  // exact p over the 6! orderings: 20/720 (SciPy 1.10 kendalltau over itertools.permutations).
  const auto r = kendall_tau_b(sample({1, 2, 3, 4, 5, 6}), sample({1, 3, 2, 3, 5, 6}));
  EXPECT_NEAR(r.tau_b, 0.82807867121082501, 1e-14);
  EXPECT_NEAR(r.p_value, 20.0 / 720.0, 1e-15);
}

TEST(Kendall, ConstantIsUndefinedAndLargeIsInfeasible) {
  EXPECT_EQ(kendall_tau_b(sample({1, 2, 3}), sample({4, 4, 4})).status, Status::undefined);
  KendallOptions options;
  options.max_exact_items = 4;
  const auto r = kendall_tau_b(sample({1, 2, 3, 4, 5}), sample({1, 2, 3, 5, 4}), options);
  EXPECT_EQ(r.status, Status::infeasible);
  EXPECT_NEAR(r.tau_b, 0.8, 1e-15);  // (9 - 1) / 10
}

TEST(Distances, MatchSciPy) {
  // SciPy 1.10.1: wasserstein_distance([0.5,1.5,2.0,3.25,4.0], [1.0,2.5,2.5,6.0]) =
  // 1.0250000000000001; ks_2samp(...).statistic = 0.35.
  const auto x = sample({0.5, 1.5, 2.0, 3.25, 4.0});
  const auto y = sample({1.0, 2.5, 2.5, 6.0});
  EXPECT_NEAR(wasserstein1_distance(x, y), 1.025, 1e-12);
  EXPECT_NEAR(ks_distance(x, y), 0.35, 1e-12);
  EXPECT_EQ(wasserstein1_distance(x, x), 0.0);
  EXPECT_EQ(ks_distance(x, x), 0.0);
  // A pure shift by 2 moves every unit of mass by 2.
  EXPECT_NEAR(wasserstein1_distance(x, (x.array() + 2.0).matrix()), 2.0, 1e-12);
}

}  // namespace
}  // namespace preylab::stats
