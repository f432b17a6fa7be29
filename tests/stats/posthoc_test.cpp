#include "stats/posthoc.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace preylab::stats {
namespace {

TEST(Posthoc, AllPairsAdjustedWithHolmByDefault) {
  // C1 depression data as two columns plus a third column = y + 0.5 (tests/reference-values.md C1).
  const double x[] = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const double y[] = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  BlockMatrix m(10, 3);
  for (int i = 0; i < 9; ++i) {
    m(i, 0) = x[i];
    m(i, 1) = y[i];
    m(i, 2) = y[i] + 0.5;
  }
  m(9, 0) = 1.0;
  m(9, 1) = std::nan("");  // an incomplete block, dropped
  m(9, 2) = 2.0;
  const auto r = pairwise_permutation_tests(m);
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.adjust, AdjustMethod::holm);
  EXPECT_EQ(r.n_blocks, 9);
  EXPECT_EQ(r.n_dropped, 1);
  EXPECT_EQ(r.message, "1 incomplete block dropped");  // a count, never "block(s)"
  ASSERT_EQ(r.comparisons.size(), 3U);
  EXPECT_EQ(r.comparisons[0].a, 0);
  EXPECT_EQ(r.comparisons[0].b, 1);
  EXPECT_EQ(r.comparisons[0].test.p_value, 7.0 / 512.0);  // C1
  EXPECT_EQ(r.comparisons[1].b, 2);
  EXPECT_EQ(r.comparisons[2].a, 1);
  // Column 1 - column 2 = -0.5 in every block: the greater-tail p is 1.
  EXPECT_EQ(r.comparisons[2].test.p_value, 1.0);
  std::vector<double> raw;
  for (const auto& c : r.comparisons)
    raw.push_back(c.test.p_value);
  const auto holm = adjust_p_values(raw, AdjustMethod::holm);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(r.comparisons[i].p_adjusted, holm[i]);
  EXPECT_GE(r.comparisons[0].p_adjusted, 3 * 7.0 / 512.0 - 1e-18);
}

}  // namespace
}  // namespace preylab::stats
