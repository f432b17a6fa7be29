#include "stats/adjust.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace preylab::stats {
namespace {

void expect_all_rel(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], std::abs(expected[i]) * 1e-12) << "index " << i;
  }
}

// D1 (tests/reference-values.md D1; R p.adjust).
const std::vector<double> kD1{0.001, 0.002, 0.003, 0.004, 0.005, 0.05, 0.06, 0.07, 0.08, 0.09};

TEST(Adjust, HolmMatchesR) {
  expect_all_rel(adjust_p_values(kD1, AdjustMethod::holm),
                 {0.01, 0.018, 0.024, 0.028, 0.03, 0.25, 0.25, 0.25, 0.25, 0.25});  // D1
}

TEST(Adjust, HochbergMatchesR) {
  expect_all_rel(adjust_p_values(kD1, AdjustMethod::hochberg),
                 {0.01, 0.018, 0.024, 0.028, 0.03, 0.09, 0.09, 0.09, 0.09, 0.09});  // D1
}

TEST(Adjust, BonferroniCapsAtOne) {
  expect_all_rel(
      adjust_p_values(kD1, AdjustMethod::bonferroni),
      {0.01, 0.02, 0.03, 0.04, 0.05, 0.5, 0.6, 0.7, 0.8, 0.9});  // R p.adjust "bonferroni"
  EXPECT_EQ(adjust_p_values({0.3, 0.6}, AdjustMethod::bonferroni)[1], 1.0);
}

TEST(Adjust, DefaultIsHolmNotHolmSidak) {
  const auto by_default = adjust_p_values(kD1);
  EXPECT_EQ(by_default, adjust_p_values(kD1, AdjustMethod::holm));
  // D1 trap: statsmodels' default multipletests (Holm-Sidak) gives 0.00995511979025179.
  EXPECT_NE(by_default[0], 0.00995511979025179);
  EXPECT_NEAR(adjust_p_values(kD1, AdjustMethod::holm_sidak)[0], 0.00995511979025179, 1e-15);
}

TEST(Adjust, HolmUnsortedInputOrder) {
  // D2 (tests/reference-values.md D2): Holm in input order.
  const std::vector<double> raw{
      0.838541367553, 0.642193923795,    0.680845947633,  0.967833824309,   0.71626938238,
      0.177096952723, 5.23656777208e-05, 0.0202732688798, 0.00028140506198, 0.0149877310796};
  expect_all_rel(adjust_p_values(raw, AdjustMethod::holm),
                 {1, 1, 1, 1, 1, 1, 5.2365677720800005e-04, 1.4191288215860001e-01,
                  2.5326455578199999e-03, 1.1990184863680001e-01});
}

TEST(Adjust, NaNStaysAndDoesNotCount) {
  // R: p.adjust(c(0.01, NA, 0.02), "holm") -> 0.02 NA 0.02
  const auto adjusted = adjust_p_values({0.01, std::nan(""), 0.02}, AdjustMethod::holm);
  EXPECT_DOUBLE_EQ(adjusted[0], 0.02);
  EXPECT_TRUE(std::isnan(adjusted[1]));
  EXPECT_DOUBLE_EQ(adjusted[2], 0.02);
}

TEST(Adjust, MethodNames) {
  EXPECT_EQ(adjust_method_from_string("hochberg"), AdjustMethod::hochberg);
  EXPECT_EQ(adjust_method_from_string("sidak"), std::nullopt);
  EXPECT_EQ(to_string(AdjustMethod::holm), "holm");
}

}  // namespace
}  // namespace preylab::stats
