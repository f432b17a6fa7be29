#include "stats/friedman.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace preylab::stats {
namespace {

// Relative comparison at 1e-12 (tests/reference-values.md: "Relative tolerance 1e-12 unless
// stated").
void expect_rel(double actual, double expected, double tolerance = 1e-12) {
  EXPECT_NEAR(actual, expected, std::abs(expected) * tolerance) << "expected " << expected;
}

BlockMatrix from_rows(int k, const std::vector<double>& values) {
  const auto n = static_cast<Eigen::Index>(values.size()) / k;
  BlockMatrix m(n, k);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index c = 0; c < k; ++c)
      m(r, c) = values[static_cast<std::size_t>(r * k + c)];
  }
  return m;
}

// B1: RoundingTimes, Hollander & Wolfe; R ?friedman.test (tests/reference-values.md B1).
BlockMatrix rounding_times() {
  return from_rows(
      3, {5.40, 5.50, 5.55, 5.85, 5.70, 5.75, 5.20, 5.60, 5.50, 5.55, 5.50, 5.40, 5.90, 5.85,
          5.70, 5.45, 5.55, 5.60, 5.40, 5.40, 5.35, 5.45, 5.50, 5.35, 5.25, 5.15, 5.00, 5.85,
          5.80, 5.70, 5.25, 5.20, 5.10, 5.65, 5.55, 5.45, 5.60, 5.35, 5.45, 5.05, 5.00, 4.95,
          5.50, 5.50, 5.40, 5.45, 5.55, 5.50, 5.55, 5.55, 5.35, 5.45, 5.50, 5.55, 5.50, 5.45,
          5.25, 5.65, 5.60, 5.40, 5.70, 5.65, 5.55, 6.30, 6.30, 6.25});
}

TEST(Friedman, RoundingTimesMatchesRWithTieCorrection) {
  const auto r = friedman_test(rounding_times());
  ASSERT_EQ(r.status, Status::ok);
  expect_rel(r.statistic, 11.142857142857142);  // R friedman.test, tests/reference-values.md B1
  EXPECT_EQ(r.df, 2.0);
  expect_rel(r.p_value, 0.003805040775511363);  // R, B1
  EXPECT_EQ(r.n_blocks, 22);
  EXPECT_EQ(r.n_dropped, 0);
  EXPECT_TRUE(r.ties_corrected);
  EXPECT_EQ(r.tie_term, 24.0);      // B1: sum(t^3 - t) = 24
  EXPECT_EQ(r.rank_sums(0), 53.0);  // B1: rank sums 53, 47, 32
  EXPECT_EQ(r.rank_sums(1), 47.0);
  EXPECT_EQ(r.rank_sums(2), 32.0);
  EXPECT_EQ(r.method, "chi-square");
}

TEST(Friedman, TrapUncorrectedStatisticIsNotWhatWeReport) {
  const auto r = friedman_test(rounding_times());
  // B1 trap: 10.636363636363626 is the value without tie correction; it is exposed as such,
  // and the reported statistic differs from it.
  expect_rel(r.statistic_uncorrected, 10.636363636363626);
  EXPECT_GT(std::abs(r.statistic - 10.636363636363626), 0.5);
  EXPECT_GT(std::abs(r.p_value - 0.004901657733203375), 1e-4);
}

TEST(Friedman, RoundingTimesExactConditionalP) {
  FriedmanOptions options;
  options.method = FriedmanMethod::exact;
  const auto r = friedman_test(rounding_times(), options);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  EXPECT_EQ(r.method, "exact");
  expect_rel(r.p_value, 0.0031498272816088088);  // B1 exact conditional p
  expect_rel(r.p_chi_square, 0.003805040775511363);
}

// B2: pulse rates, SciPy tutorial (tests/reference-values.md B2).
BlockMatrix pulse_rates() {
  const std::vector<double> before{72, 96, 88, 92, 74, 76, 82};
  const std::vector<double> after{120, 120, 132, 120, 101, 96, 112};
  const std::vector<double> five{76, 95, 104, 96, 84, 72, 76};
  BlockMatrix m(7, 3);
  for (Eigen::Index i = 0; i < 7; ++i) {
    const auto u = static_cast<std::size_t>(i);
    m(i, 0) = before[u];
    m(i, 1) = after[u];
    m(i, 2) = five[u];
  }
  return m;
}

TEST(Friedman, PulseRatesAsymptoticAndExact) {
  const auto r = friedman_test(pulse_rates());
  expect_rel(r.statistic, 10.571428571428571);   // B2
  expect_rel(r.p_value, 0.0050634141717574932);  // B2
  EXPECT_FALSE(r.ties_corrected);
  FriedmanOptions options;
  options.method = FriedmanMethod::exact;
  const auto exact = friedman_test(pulse_rates(), options);
  expect_rel(exact.p_value, 762.0 / 279936.0);  // B2: exact p = 762/279936
}

TEST(Friedman, QuadeDataAsymptoticAndExact) {
  // B3: coin docs (tests/reference-values.md B3).
  const auto m = from_rows(
      3, {52, 45, 38, 63, 79, 50, 45, 57, 39, 53, 51, 43, 47, 50, 56, 62, 72, 49, 49, 52, 40});
  const auto r = friedman_test(m);
  expect_rel(r.statistic, 6.0);
  expect_rel(r.p_value, 0.049787068367863944);  // B3: e^-3
  FriedmanOptions options;
  options.method = FriedmanMethod::exact;
  expect_rel(friedman_test(m, options).p_value, 14412.0 / 279936.0);  // B3 exact
}

BlockMatrix garcia_herrera() {
  // B4: García & Herrera 2008, Table 2 (tests/reference-values.md B4).
  return from_rows(
      5, {0.219, 0.202, 0.249, 0.165, 0.261, 0.803, 0.75,  0.813, 0.692, 0.798, 0.859, 0.814, 0.845,
          0.542, 0.816, 0.809, 0.774, 0.673, 0.275, 0.785, 0.768, 0.79,  0.727, 0.872, 0.706, 0.759,
          0.654, 0.734, 0.703, 0.714, 0.693, 0.611, 0.572, 0.689, 0.572, 0.544, 0.531, 0.558, 0.439,
          0.541, 0.945, 0.954, 0.978, 0.541, 0.858, 0.725, 0.705, 0.739, 0.625, 0.717, 0.674, 0.736,
          0.721, 0.356, 0.704, 0.801, 0.357, 0.52,  0.309, 0.52,  0.785, 0.77,  0.841, 0.659, 0.759,
          0.71,  0.402, 0.728, 0.12,  0.674, 0.691, 0.827, 0.667, 0.527, 0.638, 0.743, 0.739, 0.83,
          0.549, 0.746, 0.99,  0.482, 0.941, 0.857, 0.99,  0.867, 0.098, 0.915, 0.986, 0.784, 0.821,
          0.872, 0.815, 0.885, 0.778, 0.893, 0.824, 0.902, 0.739, 0.885, 0.799, 0.655, 0.925, 0.517,
          0.755, 0.845, 0.731, 0.693, 0.653, 0.704, 0.741, 0.701, 0.591, 0.663, 0.619, 0.799, 0.994,
          0.603, 0.269, 0.621, 0.949, 0.955, 0.989, 0.77,  0.954, 0.555, 0.505, 0.569, 0.312, 0.556,
          0.928, 0.928, 0.945, 0.419, 0.897, 0.915, 0.857, 0.86,  0.7,   0.777, 0.855, 0.796, 0.857,
          0.607, 0.809, 0.906, 0.359, 0.895, 0.641, 0.918});
}

TEST(Friedman, GarciaHerreraTieCorrectedAndImanDavenport) {
  const auto r = friedman_test(garcia_herrera());
  ASSERT_EQ(r.n_blocks, 30);
  expect_rel(r.statistic, 39.912751677852349);    // B4, R tie-corrected
  expect_rel(r.p_value, 4.5120330590249088e-08);  // B4
  EXPECT_EQ(r.df, 4.0);
  // B4 trap: scmamp/STAC print the uncorrected value.
  expect_rel(r.statistic_uncorrected, 39.646666666666619);
  // B4: Iman-Davenport from the uncorrected X^2.
  expect_rel(r.iman_davenport_f, 14.308719820791479);
  EXPECT_EQ(r.iman_davenport_df1, 4.0);
  EXPECT_EQ(r.iman_davenport_df2, 116.0);
  expect_rel(r.iman_davenport_p, 1.593159881564414e-09, 1e-10);
  // Kendall's W = X^2 / (n (k - 1)).
  expect_rel(r.kendall_w, 39.912751677852349 / 120.0);
}

TEST(Friedman, ExactTooLargeIsReportedNotSwitched) {
  FriedmanOptions options;
  options.method = FriedmanMethod::exact;
  options.max_exact_states = 1000;
  const auto r = friedman_test(garcia_herrera(), options);
  EXPECT_EQ(r.status, Status::infeasible);
  EXPECT_TRUE(std::isnan(r.p_value));
  EXPECT_EQ(r.method, "exact");
  expect_rel(r.p_chi_square, 4.5120330590249088e-08);
}

TEST(Friedman, IncompleteBlockDroppedAsR) {
  // B6: R drops row 3 -> statistic 2.6666667, p 0.2635971 (7 significant digits as printed).
  const double na = std::nan("");
  const auto m = from_rows(3, {1, 2, 3, 2, 1, 3, na, 2, 3, 1, 3, 2});
  const auto r = friedman_test(m);
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.n_blocks, 3);
  EXPECT_EQ(r.n_dropped, 1);
  EXPECT_NEAR(r.statistic, 2.6666667, 1e-7);
  EXPECT_NEAR(r.p_value, 0.2635971, 1e-7);
  EXPECT_FALSE(r.message.empty());
}

TEST(Friedman, AllTiedGivesUndefinedNotACrash) {
  // B6: all rows fully tied -> statistic NaN, reported clearly.
  const auto m = from_rows(3, {1, 1, 1, 2, 2, 2, 5, 5, 5});
  const auto r = friedman_test(m);
  EXPECT_EQ(r.status, Status::undefined);
  EXPECT_TRUE(std::isnan(r.statistic));
  EXPECT_TRUE(std::isnan(r.p_value));
  EXPECT_NE(r.message.find("tied"), std::string::npos);
}

TEST(Friedman, ThesisChiSquarePValues) {
  // B5: chi-square(2) upper tail of 7.6 = exp(-3.8) and of 12.4118 (thesis Table values).
  // A design where the statistic is 7.6: 5 blocks, k = 3 (the real-robot efficiency setup).
  // Rank sums 13, 5, 12: X^2 = 12 * 38 / 60 = 7.6.
  const auto m = from_rows(3, {3, 1, 2, 3, 1, 2, 3, 1, 2, 2, 1, 3, 2, 1, 3});
  const auto r = friedman_test(m);
  expect_rel(r.statistic, 7.6);
  expect_rel(r.p_value, std::exp(-3.8));
  EXPECT_NEAR(r.p_value, 0.02237077, 5e-9);  // B5, 7 significant digits
}

TEST(Friedman, TooFewBlocksIsInvalidInput) {
  const auto r = friedman_test(from_rows(3, {1, 2, 3}));
  EXPECT_EQ(r.status, Status::invalid_input);
}

TEST(Friedman, Midranks) {
  Eigen::VectorXd v(5);
  v << 3.0, 1.0, 3.0, 2.0, 3.0;
  const auto r = midranks(v);
  EXPECT_EQ(r(0), 4.0);
  EXPECT_EQ(r(1), 1.0);
  EXPECT_EQ(r(3), 2.0);
  EXPECT_EQ(r(4), 4.0);
}

}  // namespace
}  // namespace preylab::stats
