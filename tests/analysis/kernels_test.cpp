// Reference values: /work/shared/spec/reference-values.md (R 4.2.2, coin 1.4-2, SciPy 1.10.1).
#include "analysis/kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace k = preylab::analysis::kernels;

namespace {

std::vector<std::vector<double>> rows_of(const std::vector<double>& flat, std::size_t width) {
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < flat.size(); i += width)
    rows.emplace_back(flat.begin() + static_cast<long>(i),
                      flat.begin() + static_cast<long>(i + width));
  return rows;
}

TEST(Kernels, FriedmanRoundingTimesMatchesRWithTieCorrection) {
  // reference-values.md B1 (Hollander & Wolfe RoundingTimes, R ?friedman.test).
  const std::vector<double> flat{5.40, 5.50, 5.55, 5.85, 5.70, 5.75, 5.20, 5.60, 5.50, 5.55, 5.50,
                                 5.40, 5.90, 5.85, 5.70, 5.45, 5.55, 5.60, 5.40, 5.40, 5.35, 5.45,
                                 5.50, 5.35, 5.25, 5.15, 5.00, 5.85, 5.80, 5.70, 5.25, 5.20, 5.10,
                                 5.65, 5.55, 5.45, 5.60, 5.35, 5.45, 5.05, 5.00, 4.95, 5.50, 5.50,
                                 5.40, 5.45, 5.55, 5.50, 5.55, 5.55, 5.35, 5.45, 5.50, 5.55, 5.50,
                                 5.45, 5.25, 5.65, 5.60, 5.40, 5.70, 5.65, 5.55, 6.30, 6.30, 6.25};
  const k::FriedmanResult r = k::friedman(rows_of(flat, 3));
  EXPECT_EQ(r.n_blocks, 22);
  EXPECT_EQ(r.df, 2);
  EXPECT_NEAR(r.statistic, 11.142857142857142, 1e-12 * 11.14);  // R: 11.142857142857142
  EXPECT_NEAR(r.p_value, 0.003805040775511363, 1e-12);          // R: 0.003805040775511363
}

TEST(Kernels, FriedmanPulseRatesAndDroppedIncompleteRow) {
  // reference-values.md B2 (SciPy tutorial): statistic 10.571428571428571, p 0.0050634141717574932.
  const std::vector<double> before{72, 96, 88, 92, 74, 76, 82},
      after{120, 120, 132, 120, 101, 96, 112}, later{76, 95, 104, 96, 84, 72, 76};
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < before.size(); ++i)
    rows.push_back({before[i], after[i], later[i]});
  rows.push_back({std::nan(""), 1.0, 2.0});  // dropped, as R drops incomplete blocks
  const k::FriedmanResult r = k::friedman(rows);
  EXPECT_EQ(r.n_blocks, 7);
  EXPECT_NEAR(r.statistic, 10.571428571428571, 1e-11);
  EXPECT_NEAR(r.p_value, 0.0050634141717574932, 1e-12);
}

TEST(Kernels, FriedmanFullyTiedIsUndefined) {
  // reference-values.md B6: all rows fully tied -> statistic NaN.
  const k::FriedmanResult r = k::friedman({{1, 1, 1}, {2, 2, 2}});
  EXPECT_TRUE(std::isnan(r.statistic));
  EXPECT_TRUE(std::isnan(r.p_value));
}

TEST(Kernels, FriedmanExactFloorForFiveBlocksOfThree) {
  // guide/validation.md item 1: k = 3, b = 5 exact floor ≈ 0.00077 = (3!)^-4 = 1/1296.
  EXPECT_NEAR(k::friedman_exact_floor(3, 5), 1.0 / 1296.0, 1e-15);
}

TEST(Kernels, SignFlipExactDepressionData) {
  // reference-values.md C1: exact one-tailed (x > y) p = 7/512 on the raw differences.
  const std::vector<double> x{1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y{0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i)
    d.push_back(x[i] - y[i]);
  k::Random random(1);
  const k::SignFlipResult r = k::sign_flip_test(d, k::Tail::greater, 20, 1000, random);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, 7.0 / 512.0);
  EXPECT_DOUBLE_EQ(r.floor_p, 1.0 / 512.0);
}

TEST(Kernels, SignFlipExactSerumAntigenWithZeros) {
  // reference-values.md C2: exact greater 1120/2^20, less 0.99896240234375.
  const std::vector<double> d{149, -51, 0,  -126, 106, 20,  0,   52,  292, 0,
                              103, 0,   84, 89,   159, 404, 500, 259, 14,  2600};
  k::Random random(1);
  EXPECT_DOUBLE_EQ(k::sign_flip_test(d, k::Tail::greater, 20, 0, random).p_value,
                   1120.0 / 1048576.0);
  EXPECT_DOUBLE_EQ(k::sign_flip_test(d, k::Tail::less, 20, 0, random).p_value, 0.99896240234375);
  // 4 zeros: the most extreme pattern has 2^4 equal copies, floor = 2^-16.
  EXPECT_DOUBLE_EQ(k::sign_flip_test(d, k::Tail::greater, 20, 0, random).floor_p,
                   std::ldexp(1.0, -16));
}

TEST(Kernels, SignFlipMonteCarloIsSeededAndNearExact) {
  const std::vector<double> d{149, -51, 0,  -126, 106, 20,  0,   52,  292, 0,
                              103, 0,   84, 89,   159, 404, 500, 259, 14,  2600};
  k::Random a(42), b(42);
  const auto first = k::sign_flip_test(d, k::Tail::greater, 10, 200000, a);
  const auto second = k::sign_flip_test(d, k::Tail::greater, 10, 200000, b);
  EXPECT_FALSE(first.exact);
  EXPECT_EQ(first.p_value, second.p_value);
  // C2 exact value 0.001068; MC standard error at B = 2e5 is ≈ 7e-5.
  EXPECT_NEAR(first.p_value, 1120.0 / 1048576.0, 4e-4);
}

TEST(Kernels, HolmMatchesR) {
  // reference-values.md D1 and D2 (R p.adjust "holm").
  const auto d1 = k::holm({0.001, 0.002, 0.003, 0.004, 0.005, 0.05, 0.06, 0.07, 0.08, 0.09});
  const std::vector<double> want1{0.01, 0.018, 0.024, 0.028, 0.03, 0.25, 0.25, 0.25, 0.25, 0.25};
  for (std::size_t i = 0; i < want1.size(); ++i)
    EXPECT_NEAR(d1[i], want1[i], 1e-15);
  const auto d2 = k::holm({0.838541367553, 0.642193923795, 0.680845947633, 0.967833824309,
                           0.71626938238, 0.177096952723, 5.23656777208e-05, 0.0202732688798,
                           0.00028140506198, 0.0149877310796});
  EXPECT_NEAR(d2[6], 5.2365677720800005e-04, 1e-15);
  EXPECT_NEAR(d2[7], 1.4191288215860001e-01, 1e-14);
  EXPECT_NEAR(d2[8], 2.5326455578199999e-03, 1e-15);
  EXPECT_NEAR(d2[9], 1.1990184863680001e-01, 1e-14);
  EXPECT_EQ(d2[0], 1.0);
}

TEST(Kernels, EffectSizes) {
  // Hand-computed: d = (3, -1, 2): |d| ranks 3, 1, 2 -> T+ = 5, T- = 1, r = 4/6.
  EXPECT_NEAR(k::rank_biserial({3, -1, 2}), 4.0 / 6.0, 1e-15);
  EXPECT_EQ(k::rank_biserial({0, 0}), 0.0);
  // x = (1, 2), y = (2, 3): pairs >: 0, <: 3, =: 1 -> delta = -3/4.
  EXPECT_NEAR(k::cliffs_delta({1, 2}, {2, 3}), -0.75, 1e-15);
}

TEST(Kernels, KendallTauBAndExactPermutationP) {
  k::Random random(1);
  // A perfect match of 5 cells: tau = 1, exact one-sided p = 1/5! (guide item 5: 3 cells give 1/6).
  const auto five = k::rank_agreement({1, 2, 3, 4, 5}, {10, 20, 30, 40, 50}, 1000, random);
  EXPECT_DOUBLE_EQ(five.tau_b, 1.0);
  EXPECT_TRUE(five.exact);
  EXPECT_NEAR(five.p_greater, 1.0 / 120.0, 1e-15);
  EXPECT_NEAR(five.p_two_sided, 2.0 / 120.0, 1e-15);
  EXPECT_NEAR(five.pearson, 1.0, 1e-12);
  const auto three = k::rank_agreement({1, 2, 3}, {1, 2, 3}, 1000, random);
  EXPECT_NEAR(three.p_greater, 1.0 / 6.0, 1e-15);
  // Ties: x = (1, 1, 2), y = (1, 2, 3): concordant 2, tied-in-x 1 -> tau_b = 2 / sqrt(2 * 3).
  EXPECT_NEAR(k::kendall_tau_b({1, 1, 2}, {1, 2, 3}), 2.0 / std::sqrt(6.0), 1e-15);
}

TEST(Kernels, WassersteinAndKs) {
  // Hand-computed areas between empirical CDFs.
  EXPECT_DOUBLE_EQ(k::wasserstein1({0}, {1}), 1.0);
  EXPECT_DOUBLE_EQ(k::wasserstein1({0, 1}, {0, 2}), 0.5);
  EXPECT_DOUBLE_EQ(k::wasserstein1({100, 200, 300}, {100, 200, 300}), 0.0);
  // Shift by 50 s: W1 = 50.
  EXPECT_NEAR(k::wasserstein1({10, 20, 400}, {60, 70, 450}), 50.0, 1e-12);
  EXPECT_DOUBLE_EQ(k::ks_distance({0, 1}, {0, 2}), 0.5);
  EXPECT_DOUBLE_EQ(k::ks_distance({0, 1}, {5, 6}), 1.0);
}

TEST(Kernels, QuantileIsRType7) {
  // R: quantile(c(1, 2, 3, 4), 0.25) = 1.75 (type 7).
  EXPECT_DOUBLE_EQ(k::quantile({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(k::quantile({4, 1, 3, 2}, 0.5), 2.5);
}

TEST(Kernels, DerivedSeedsDependOnLabelOnly) {
  EXPECT_EQ(k::derive_seed(7, "x"), k::derive_seed(7, "x"));
  EXPECT_NE(k::derive_seed(7, "x"), k::derive_seed(7, "y"));
  EXPECT_NE(k::derive_seed(7, "x"), k::derive_seed(8, "x"));
}

}  // namespace
