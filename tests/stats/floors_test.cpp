#include "stats/floors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace preylab::stats {
namespace {

TEST(Floors, PermutationFloorsOfReferenceC3) {
  // C3: smallest one-tailed p = 1/2^N (N = 5: 0.03125; 6: 0.0156; 7: 0.0078).
  EXPECT_EQ(permutation_floor_p(5, Alternative::greater), 0.03125);
  EXPECT_EQ(permutation_floor_p(6, Alternative::less), 0.015625);
  EXPECT_EQ(permutation_floor_p(7, Alternative::greater), 0.0078125);
  EXPECT_EQ(permutation_floor_p(5, Alternative::two_sided), 0.0625);
}

TEST(Floors, HolmOverThreeComparisons) {
  // C3: Holm with 3 comparisons needs the smallest p <= 0.0167 -> N >= 6 one-tailed, N >= 7
  // two-sided.
  EXPECT_EQ(min_pairs_for_alpha(0.05, 3, Alternative::greater, AdjustMethod::holm), 6);
  EXPECT_EQ(min_pairs_for_alpha(0.05, 3, Alternative::two_sided, AdjustMethod::holm), 7);
  // docs/method.md §7: N = 5 with Holm over 3 -> floor 3/32 = 0.094 > 0.05.
  const auto design = design_floor(5, 3, 0.05, Alternative::greater, AdjustMethod::holm);
  EXPECT_EQ(design.m_comparisons, 3);
  EXPECT_EQ(design.permutation_adjusted_floor, 3.0 / 32.0);
  EXPECT_FALSE(design.pairwise_can_reach_alpha);
  EXPECT_EQ(design.min_pairs_pairwise, 6);
  // Friedman with 5 blocks x 3: max X^2 = 10, chi-square(2) tail exp(-5).
  EXPECT_NEAR(design.friedman_floor, std::exp(-5.0), 1e-15);
  EXPECT_TRUE(design.friedman_can_reach_alpha);
  EXPECT_NEAR(design.friedman_exact_floor, 1.0 / 1296.0, 1e-18);  // (3!)^-(5-1)
}

TEST(Floors, HochbergAndFriedmanMinimumBlocks) {
  EXPECT_EQ(adjusted_floor_p(0.01, 3, AdjustMethod::hochberg), 0.01);
  EXPECT_EQ(adjusted_floor_p(0.01, 3, AdjustMethod::bonferroni), 0.03);
  // k = 3: chi-square floor exp(-n) <= 0.05 first at n = 3 (exp(-3) = 0.0498).
  EXPECT_EQ(min_blocks_for_alpha(0.05, 3), 3);
  // Exact: (3!)^-(n-1) <= 0.05 first at n = 3 (1/36).
  EXPECT_EQ(min_blocks_for_alpha(0.05, 3, FriedmanMethod::exact), 3);
  EXPECT_EQ(min_blocks_for_alpha(0.01, 3, FriedmanMethod::exact), 4);  // 1/216
}

}  // namespace
}  // namespace preylab::stats
