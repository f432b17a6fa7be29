// Exchange tests (stats/exchange.hpp). Reference values: tests/reference-values.md §C (copied
// from the project's reference values; sources named there) and brute-force enumeration here.
#include "stats/exchange.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stats/effect_size.hpp"
#include "stats/permutation.hpp"
#include "stats/rng.hpp"

namespace preylab::stats {
namespace {

// §C1 Depression data (Hollander & Wolfe; coin docs): exact one-tailed p (x > y) = 7/512.
const std::vector<double> kDepressionX{1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
const std::vector<double> kDepressionY{0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};

std::vector<ExchangeUnit> paired_units(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<ExchangeUnit> units;
  for (std::size_t i = 0; i < x.size(); ++i)
    units.push_back({{x[i]}, {y[i]}, 0});
  return units;
}

TEST(ExchangeLevelTest, OneRunPerSourceIsTheExactSignFlipTest) {
  const ExchangeLevelTest test(paired_units(kDepressionX, kDepressionY));
  ASSERT_EQ(test.status(), Status::ok);
  EXPECT_TRUE(test.exact());
  EXPECT_EQ(test.relabellings(), 512u);
  EXPECT_DOUBLE_EQ(test.p_greater(), 7.0 / 512.0);  // §C1
  EXPECT_DOUBLE_EQ(test.p_two_sided(), 14.0 / 512.0);
  EXPECT_DOUBLE_EQ(test.floor_p_two_sided(), 2.0 / 512.0);
  double mean = 0.0;
  for (std::size_t i = 0; i < kDepressionX.size(); ++i)
    mean += (kDepressionX[i] - kDepressionY[i]) / 9.0;
  EXPECT_NEAR(test.estimate(), mean, 1e-15);
}

TEST(ExchangeLevelTest, ShiftedPValuesAgreeWithTheSignFlipTestOfStats) {
  std::vector<double> d;
  for (std::size_t i = 0; i < kDepressionX.size(); ++i)
    d.push_back(kDepressionX[i] - kDepressionY[i]);
  const ExchangeLevelTest test = ExchangeLevelTest::paired(d);
  Sample sample(static_cast<Eigen::Index>(d.size()));
  for (std::size_t i = 0; i < d.size(); ++i)
    sample[static_cast<Eigen::Index>(i)] = d[i];
  for (double shift : {-0.5, -0.1, 0.0, 0.2, 0.43, 0.9}) {
    PermutationOptions greater;
    greater.method = PermutationMethod::exact_enumeration;
    PermutationOptions less = greater;
    less.alternative = Alternative::less;
    EXPECT_DOUBLE_EQ(test.p_greater(shift), sign_flip_test(sample, shift, greater).p_value)
        << shift;
    EXPECT_DOUBLE_EQ(test.p_less(shift), sign_flip_test(sample, shift, less).p_value) << shift;
  }
}

TEST(ExchangeLevelTest, IntervalByInversionMatchesTheSignFlipIntervalOfStats) {
  std::vector<double> d;
  Sample sample(9);
  for (std::size_t i = 0; i < kDepressionX.size(); ++i) {
    d.push_back(kDepressionX[i] - kDepressionY[i]);
    sample[static_cast<Eigen::Index>(i)] = d.back();
  }
  const auto [low, high] = ExchangeLevelTest::paired(d).confidence_interval(0.95);
  const MedianDifferenceResult reference = median_difference(sample);
  ASSERT_EQ(reference.method, "sign-flip-inversion");
  EXPECT_NEAR(low, reference.ci_low, 1e-8);
  EXPECT_NEAR(high, reference.ci_high, 1e-8);
  EXPECT_LT(low, 0.43);
  EXPECT_GT(high, 0.43);
}

TEST(ExchangeLevelTest, FivePairsCannotBoundTheIntervalButTostPassesBeyondTheLargestDifference) {
  // n = 5: the smallest two-sided p is 2/32 > 0.05, so no shift is rejected (interval
  // unbounded); TOST at alpha = 0.05 passes once every |d_i| < margin (p = 1/32), as the
  // validation guide states for N = 5.
  const std::vector<double> d{1.5, -0.5, 2.0, 0.25, -1.0};
  const ExchangeLevelTest test = ExchangeLevelTest::paired(d);
  const auto [low, high] = test.confidence_interval(0.95);
  EXPECT_TRUE(std::isinf(low) && low < 0);
  EXPECT_TRUE(std::isinf(high) && high > 0);
  EXPECT_NEAR(test.smallest_equivalence_margin(0.05), 2.0, 1e-8);
  EXPECT_DOUBLE_EQ(test.tost_p(2.01), 1.0 / 32.0);
  EXPECT_GT(test.tost_p(1.99), 0.05);
}

// Brute force for units of 1 real and 2 sim runs: each unit has 3 equally likely relabellings.
TEST(ExchangeLevelTest, SeveralSimRunsPerCellEnumerateEveryRelabelling) {
  const std::vector<ExchangeUnit> units{
      {{5.0}, {3.0, 4.0}, 0}, {{7.0}, {6.5, 2.0}, 0}, {{1.0}, {0.0, 0.5}, 0}};
  const ExchangeLevelTest test(units);
  ASSERT_TRUE(test.exact());
  EXPECT_EQ(test.relabellings(), 27u);
  auto discrepancy = [](const std::vector<double>& v, int first) {
    double others = 0.0;
    for (int i = 0; i < 3; ++i)
      others += i == first ? 0.0 : v[static_cast<std::size_t>(i)];
    return v[static_cast<std::size_t>(first)] - others / 2.0;
  };
  const std::vector<std::vector<double>> pooled{{5, 3, 4}, {7, 6.5, 2}, {1, 0, 0.5}};
  const double observed =
      discrepancy(pooled[0], 0) + discrepancy(pooled[1], 0) + discrepancy(pooled[2], 0);
  int greater = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        greater +=
            discrepancy(pooled[0], a) + discrepancy(pooled[1], b) + discrepancy(pooled[2], c) >=
                    observed - 1e-12
                ? 1
                : 0;
  EXPECT_DOUBLE_EQ(test.p_greater(), greater / 27.0);
  EXPECT_NEAR(test.estimate(), observed / 3.0, 1e-15);
}

TEST(ExchangeLevelTest, MonteCarloIsSeededAndCloseToExact) {
  std::vector<double> d;
  Xoshiro256 random(7);
  for (int i = 0; i < 30; ++i)
    d.push_back(random.uniform() - 0.35);
  ExchangeOptions options;
  options.resamples = 40'000;
  options.seed = 11;
  const ExchangeLevelTest mc = ExchangeLevelTest::paired(d, options);
  EXPECT_FALSE(mc.exact());
  EXPECT_EQ(mc.p_greater(), ExchangeLevelTest::paired(d, options).p_greater());
  Sample sample(30);
  for (int i = 0; i < 30; ++i)
    sample[i] = d[static_cast<std::size_t>(i)];
  PermutationOptions exact;
  exact.method = PermutationMethod::exact;
  const double reference = sign_flip_test(sample, 0.0, exact).p_value;  // meet-in-the-middle
  EXPECT_NEAR(mc.p_greater(), reference, 4.0 * std::sqrt(reference / 40'000.0) + 1e-4);
}

// Monte Carlo sign flips (one run per source) against a plain reference: one bit per unit from
// the seed's stream, every relabelling summed in unit order and counted against the observed
// statistic at the shift, exactly as documented in stats/exchange.hpp.
TEST(ExchangeLevelTest, MonteCarloSignFlipTailsEqualAPlainCount) {
  Xoshiro256 data(17);
  std::vector<double> d(150);
  for (double& v : d)
    v = std::floor(data.uniform() * 13.0) - 5.0;  // ties and zeros
  ExchangeOptions options;
  options.resamples = 3001;  // not a multiple of the four patterns summed side by side
  options.seed = 99;
  const ExchangeLevelTest test = ExchangeLevelTest::paired(d, options);
  ASSERT_FALSE(test.exact());
  Xoshiro256 random(options.seed);
  std::vector<double> intercept, slope;
  std::uint64_t bits = 0;
  int left = 0;
  for (std::uint64_t b = 0; b < options.resamples; ++b) {
    double a = 0.0, c = 0.0;
    for (double v : d) {
      if (left == 0) {
        bits = random.next();
        left = 64;
      }
      const bool swapped = (bits & 1U) != 0;
      bits >>= 1;
      --left;
      a += swapped ? -v : v;
      c += swapped ? -1.0 : 1.0;
    }
    intercept.push_back(a);
    slope.push_back(c);
  }
  double observed = 0.0, magnitude = 0.0;
  for (double v : d) {
    observed += v;
    magnitude += std::abs(v);
  }
  const double n = static_cast<double>(d.size());
  for (double shift : {-1.0, -0.25, 0.0, 0.1, 0.5, 2.0}) {
    const double at = observed - shift * n;
    const double tol =
        kRelativeTieTolerance * magnitude + kRelativeTieTolerance * std::abs(shift) * n;
    std::uint64_t greater = 0, less = 0;
    for (std::size_t b = 0; b < intercept.size(); ++b) {
      const double value = intercept[b] - shift * slope[b];
      greater += value >= at - tol ? 1 : 0;
      less += value <= at + tol ? 1 : 0;
    }
    const double total = static_cast<double>(intercept.size()) + 1.0;
    EXPECT_EQ(test.p_greater(shift), (1.0 + static_cast<double>(greater)) / total) << shift;
    EXPECT_EQ(test.p_less(shift), (1.0 + static_cast<double>(less)) / total) << shift;
  }
}

TEST(ExchangeLevelTest, RejectsEmptyAndNonFiniteInput) {
  EXPECT_EQ(ExchangeLevelTest(std::vector<ExchangeUnit>{}).status(), Status::invalid_input);
  const std::vector<ExchangeUnit> bad{{{1.0}, {NAN}, 0}};
  EXPECT_EQ(ExchangeLevelTest(bad).status(), Status::invalid_input);
  EXPECT_EQ(exchange_interaction_test(bad).status, Status::invalid_input);
}

// Three groups of n cells; real = sim + noise + per-group offsets.
std::vector<ExchangeUnit> grouped(int n, const std::vector<double>& offsets, std::uint64_t seed) {
  Xoshiro256 random(seed);
  std::vector<ExchangeUnit> units;
  for (int g = 0; g < static_cast<int>(offsets.size()); ++g) {
    for (int i = 0; i < n; ++i) {
      const double cell = 10.0 * random.uniform();  // instance effect, shared by both sources
      const double sim = cell + random.uniform() - 0.5;
      const double real = cell + random.uniform() - 0.5 + offsets[static_cast<std::size_t>(g)];
      units.push_back({{real}, {sim}, g});
    }
  }
  return units;
}

TEST(ExchangeInteractionTest, ACommonShiftIsNotAnInteractionButARelabelledGroupIs) {
  ExchangeOptions options;
  options.seed = 3;
  const auto common = exchange_interaction_test(grouped(10, {0.8, 0.8, 0.8}, 1), options);
  ASSERT_EQ(common.status, Status::ok);
  EXPECT_EQ(common.groups, 3);
  EXPECT_GT(common.p_value, 0.05);
  EXPECT_LT(ExchangeLevelTest(grouped(10, {0.8, 0.8, 0.8}, 1)).p_two_sided(), 0.001);
  const auto swapped = exchange_interaction_test(grouped(10, {1.0, -1.0, 0.0}, 1), options);
  EXPECT_LT(swapped.p_value, 0.001);
  EXPECT_FALSE(swapped.exact);  // 2^30 patterns: Monte Carlo
  const auto small = exchange_interaction_test(grouped(5, {1.0, -1.0, 0.0}, 2), options);
  EXPECT_TRUE(small.exact);  // 2^15 patterns
  EXPECT_LT(small.p_value, 0.01);
}

// A verdict is a test: under exchangeability both tests reject at 0.05 about 5 % of the time.
// The Monte Carlo interaction test (one run per source, four patterns summed side by side)
// against a plain reference: one bit per unit from the seed's stream, group sums in unit order,
// Q as documented in stats/exchange.hpp.
TEST(ExchangeInteractionTest, MonteCarloSignFlipCountEqualsAPlainCount) {
  Xoshiro256 data(23);
  std::vector<ExchangeUnit> units;
  for (int g = 0; g < 3; ++g) {
    for (int i = 0; i < 25; ++i) {
      const double sim = std::floor(data.uniform() * 30.0);
      units.push_back({{sim + std::floor(data.uniform() * 7.0) - 3.0 + g}, {sim}, g});
    }
  }
  ExchangeOptions options;
  options.resamples = 2003;  // not a multiple of four
  options.seed = 5;
  const ExchangeInteractionResult result = exchange_interaction_test(units, options);
  ASSERT_EQ(result.status, Status::ok);
  ASSERT_FALSE(result.exact);
  // One run per source: relabelling variance of a unit (x, y) as the test computes it.
  std::vector<double> weight(3, 0.0), observed(3, 0.0);
  double magnitude = 0.0;
  for (const ExchangeUnit& u : units) {
    const double x = u.first[0], y = u.second[0];
    const double centre = (x + y) / 2.0;
    weight[static_cast<std::size_t>(u.group)] +=
        ((x - centre) * (x - centre) + (y - centre) * (y - centre)) / 1.0 * (1.0 / 1.0 + 1.0 / 1.0);
    observed[static_cast<std::size_t>(u.group)] += x / 1.0 - y / 1.0;
    magnitude += std::abs(x / 1.0 - y / 1.0);
  }
  const double total_weight = weight[0] + weight[1] + weight[2];
  auto q_of = [&](const std::vector<double>& sums) {
    double chi = 0.0, level = 0.0;
    for (std::size_t g = 0; g < 3; ++g) {
      chi += sums[g] * sums[g] / weight[g];
      level += sums[g];
    }
    return std::max(0.0, chi - level * level / total_weight);
  };
  const double statistic = q_of(observed);
  EXPECT_EQ(result.statistic, statistic);
  const double tol = kRelativeTieTolerance * (statistic + magnitude);
  Xoshiro256 random(options.seed);
  std::uint64_t bits = 0, count = 0;
  int left = 0;
  for (std::uint64_t b = 0; b < options.resamples; ++b) {
    std::vector<double> sums(3, 0.0);
    for (const ExchangeUnit& u : units) {
      if (left == 0) {
        bits = random.next();
        left = 64;
      }
      const bool swapped = (bits & 1U) != 0;
      bits >>= 1;
      --left;
      const double x = u.first[0], y = u.second[0];
      // First mean minus second mean of the labelling, as the test forms it (total − first).
      sums[static_cast<std::size_t>(u.group)] +=
          swapped ? y / 1.0 - ((x + y) - y) / 1.0 : x / 1.0 - ((x + y) - x) / 1.0;
    }
    count += q_of(sums) >= statistic - tol ? 1 : 0;
  }
  EXPECT_EQ(result.p_value,
            (1.0 + static_cast<double>(count)) / (static_cast<double>(options.resamples) + 1.0));
}

TEST(ExchangeTests, FalseAlarmRateUnderTheNullIsAtMostAlpha) {
  int level_rejections = 0, interaction_rejections = 0;
  const int replicates = 400;
  ExchangeOptions options;
  options.resamples = 2'000;
  for (int r = 0; r < replicates; ++r) {
    options.seed = 100 + static_cast<std::uint64_t>(r);
    const auto units = grouped(5, {0.0, 0.0, 0.0}, 1000 + static_cast<std::uint64_t>(r));
    level_rejections += ExchangeLevelTest(units, options).p_two_sided() <= 0.05 ? 1 : 0;
    interaction_rejections += exchange_interaction_test(units, options).p_value <= 0.05 ? 1 : 0;
  }
  // Binomial(400, 0.05): mean 20, sd 4.4; the bounds are about ±2.7 sd.
  EXPECT_LE(level_rejections, 32);
  EXPECT_GE(level_rejections, 8);
  EXPECT_LE(interaction_rejections, 32);
  EXPECT_GE(interaction_rejections, 8);
}

}  // namespace
}  // namespace preylab::stats
