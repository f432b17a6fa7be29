#include "stats/permutation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stats/rng.hpp"
#include "tests/support/stats_sample.hpp"

namespace preylab::stats {
namespace {

using test_support::sample;

// C1: depression data, Hollander & Wolfe; coin docs (tests/reference-values.md C1).
const Sample kDepressionX = sample({1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30});
const Sample kDepressionY = sample({0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29});

// C2: serum antigen `sal`, exactRankTests docs; StatXact Table 8.1 (tests/reference-values.md C2).
const Sample kSal = sample(
    {149, -51, 0, -126, 106, 20, 0, 52, 292, 0, 103, 0, 84, 89, 159, 404, 500, 259, 14, 2600});

PermutationOptions with(PermutationMethod method, Alternative alternative) {
  PermutationOptions options;
  options.method = method;
  options.alternative = alternative;
  return options;
}

TEST(PairedPermutation, DepressionExactOneTailed) {
  for (auto method : {PermutationMethod::automatic, PermutationMethod::exact_enumeration,
                      PermutationMethod::exact_meet_in_middle}) {
    const auto r =
        paired_permutation_test(kDepressionX, kDepressionY, with(method, Alternative::greater));
    ASSERT_EQ(r.status, Status::ok);
    EXPECT_EQ(r.p_value, 7.0 / 512.0);  // C1: exact one-tailed 7/512 = 0.013671875
    EXPECT_EQ(r.count_extreme, 7U);
    EXPECT_EQ(r.method, "exact");
    EXPECT_NEAR(r.positive_sum, 4.114, 1e-12);  // C1: T = 4.114
    EXPECT_EQ(r.n_pairs, 9);
    EXPECT_EQ(r.floor_p, 1.0 / 512.0);  // C3: 1/2^N without zeros
  }
}

TEST(PairedPermutation, DepressionTwoSidedIsTwiceOneSided) {
  const auto r = paired_permutation_test(kDepressionX, kDepressionY,
                                         with(PermutationMethod::exact, Alternative::two_sided));
  EXPECT_EQ(r.p_value, 14.0 / 512.0);  // C1: two-sided 14/512
  EXPECT_EQ(r.floor_p, 2.0 / 512.0);
}

TEST(PairedPermutation, TrapPermTestRankMappingIsNotReproduced) {
  // C1 trap: exactRankTests::perm.test maps the reals to rank-like scores and prints 0.04297.
  const auto r = paired_permutation_test(kDepressionX, kDepressionY);
  EXPECT_GT(std::abs(r.p_value - 0.04297), 0.02);
  EXPECT_EQ(r.p_value, 0.013671875);
}

TEST(PairedPermutation, SerumAntigenWithZerosKept) {
  const Sample zeros = Sample::Zero(kSal.size());
  const auto greater = paired_permutation_test(kSal, zeros);
  ASSERT_EQ(greater.status, Status::ok);
  EXPECT_EQ(greater.n_pairs, 20);
  EXPECT_EQ(greater.n_zero, 4);
  EXPECT_EQ(greater.p_value, 1120.0 / 1048576.0);  // C2: 1120/2^20 = 0.001068115234375
  const auto two =
      paired_permutation_test(kSal, zeros, with(PermutationMethod::exact, Alternative::two_sided));
  EXPECT_EQ(two.p_value, 0.00213623046875);  // C2 two-sided
  const auto less =
      paired_permutation_test(kSal, zeros, with(PermutationMethod::exact, Alternative::less));
  EXPECT_EQ(less.p_value, 0.99896240234375);  // C2 less
  // C2: point probability 3.0517578125e-05 = P(S* = S) = P(>=) + P(<=) - 1.
  EXPECT_EQ(greater.p_value + less.p_value - 1.0, 3.0517578125e-05);
  // The 4 zeros give 2^4 sign vectors tied with the most extreme one.
  EXPECT_EQ(greater.floor_p, 16.0 / 1048576.0);
}

TEST(PairedPermutation, MeetInTheMiddleAgreesWithEnumerationOnSal) {
  const Sample zeros = Sample::Zero(kSal.size());
  for (auto alternative : {Alternative::greater, Alternative::less, Alternative::two_sided}) {
    const auto e = paired_permutation_test(kSal, zeros,
                                           with(PermutationMethod::exact_enumeration, alternative));
    const auto m = paired_permutation_test(
        kSal, zeros, with(PermutationMethod::exact_meet_in_middle, alternative));
    EXPECT_EQ(e.p_value, m.p_value);
    EXPECT_EQ(e.algorithm, "enumeration");
    EXPECT_EQ(m.algorithm, "meet-in-the-middle");
  }
}

TEST(PairedPermutation, MonteCarloWithinFourStandardErrorsOfExact) {
  const Sample zeros = Sample::Zero(kSal.size());
  PermutationOptions options = with(PermutationMethod::monte_carlo, Alternative::greater);
  options.resamples = 200'000;
  options.seed = 42;
  const auto mc = paired_permutation_test(kDepressionX, kDepressionY, options);
  const double exact = 7.0 / 512.0;  // C1
  const double se = std::sqrt(exact * (1 - exact) / 200'000.0);
  EXPECT_EQ(mc.method, "monte-carlo");
  EXPECT_NEAR(mc.p_value, exact, 4 * se);
  EXPECT_LE(mc.ci_low, mc.p_value);
  EXPECT_GE(mc.ci_high, mc.p_value);
  EXPECT_LT(mc.ci_low, exact);
  EXPECT_GT(mc.ci_high, exact);
  const auto mc_sal = paired_permutation_test(kSal, zeros, options);
  const double exact_sal = 1120.0 / 1048576.0;  // C2
  EXPECT_NEAR(mc_sal.p_value, exact_sal, 4 * std::sqrt(exact_sal * (1 - exact_sal) / 200'000.0));
}

TEST(PairedPermutation, MonteCarloIsIndependentOfThreadCount) {
  PermutationOptions options = with(PermutationMethod::monte_carlo, Alternative::two_sided);
  options.resamples = 300'001;  // several chunks and a ragged last one
  options.seed = 7;
  const auto one = paired_permutation_test(kDepressionX, kDepressionY, options);
  options.threads = 3;
  const auto three = paired_permutation_test(kDepressionX, kDepressionY, options);
  EXPECT_EQ(one.count_extreme, three.count_extreme);
  EXPECT_EQ(one.p_value, three.p_value);
  options.seed = 8;
  const auto other_seed = paired_permutation_test(kDepressionX, kDepressionY, options);
  EXPECT_NE(one.count_extreme, other_seed.count_extreme);
}

TEST(PairedPermutation, GoldenSeededMonteCarlo) {
  // Pins the seeded generator and the resampling order: the same counts in Debug and Release
  // and on every platform. Values produced by this implementation (xoshiro256**, seed 2005,
  // B = 100000) and frozen; a change here changes every published Monte Carlo p.
  PermutationOptions options = with(PermutationMethod::monte_carlo, Alternative::greater);
  options.resamples = 100'000;
  options.seed = 2005;
  const auto r = paired_permutation_test(kDepressionX, kDepressionY, options);
  EXPECT_EQ(r.count_extreme, std::uint64_t{1364});
  EXPECT_EQ(r.p_value, (1364.0 + 1.0) / 100'001.0);
  Xoshiro256 rng(2005);
  EXPECT_EQ(rng.next(), std::uint64_t{14344136264096163451ULL});
}

TEST(PairedPermutation, PropertyExactMethodsAndMonteCarloAgreeOnRandomData) {
  Xoshiro256 rng(123);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + static_cast<int>(rng.below(18));
    Sample d(n);
    for (Eigen::Index i = 0; i < n; ++i)
      d(i) = (rng.uniform() - 0.35) * 10.0;
    if (trial % 5 == 0)
      d(0) = 0.0;  // keep zeros in the mix
    const Sample zero = Sample::Zero(n);
    for (auto alternative : {Alternative::greater, Alternative::less, Alternative::two_sided}) {
      const auto e =
          paired_permutation_test(d, zero, with(PermutationMethod::exact_enumeration, alternative));
      const auto m = paired_permutation_test(
          d, zero, with(PermutationMethod::exact_meet_in_middle, alternative));
      ASSERT_EQ(e.p_value, m.p_value) << "n = " << n;
      EXPECT_EQ(e.floor_p, m.floor_p);
      PermutationOptions mc_options = with(PermutationMethod::monte_carlo, alternative);
      mc_options.resamples = 20'000;
      mc_options.seed = static_cast<std::uint64_t>(trial);
      const auto mc = paired_permutation_test(d, zero, mc_options);
      const double p = std::min(e.p_value, 1.0);
      // MC p = (b + 1)/(B + 1); for two-sided, twice a tail: scale the standard error.
      const double tail = alternative == Alternative::two_sided ? p / 2 : p;
      double se = std::sqrt(tail * (1 - tail) / 20'000.0);
      if (alternative == Alternative::two_sided)
        se *= 2;
      EXPECT_NEAR(mc.p_value, p, 4 * se + 2.0 / 20'001.0) << "n = " << n;
    }
  }
}

// n differences U(0, 1) - shift from the project's generator seeded with `seed`.
Sample shifted_uniform(std::uint64_t seed, Eigen::Index n, double shift) {
  Xoshiro256 rng(seed);
  Sample d(n);
  for (Eigen::Index i = 0; i < d.size(); ++i)
    d(i) = rng.uniform() - shift;
  return d;
}

TEST(PairedPermutation, AutomaticChoosesByN) {
  const Sample d = shifted_uniform(5, 30, 0.4);
  const Sample zero = Sample::Zero(30);
  const auto exact = paired_permutation_test(d, zero);
  EXPECT_EQ(exact.algorithm, "meet-in-the-middle");
  PermutationOptions options;
  options.max_exact_pairs = 25;
  const auto mc = paired_permutation_test(d, zero, options);
  EXPECT_EQ(mc.algorithm, "monte-carlo");
  EXPECT_EQ(mc.resamples, options.resamples);
  EXPECT_NEAR(mc.p_value, exact.p_value, 4 * std::sqrt(exact.p_value / 1e5) + 1e-5);
  options.method = PermutationMethod::exact;
  EXPECT_EQ(paired_permutation_test(d, zero, options).status, Status::infeasible);
}

TEST(PairedPermutation, ExactOnFortyRealValuedPairs) {
  // No published value exists at N = 40, so check structure: P(S* >= S) + P(S* <= S) - 1 is
  // the mass counted as tied with S: at least the observed vector (2^-40) and, with the
  // documented tolerance 1e-9 * sum |d|, only the few thousand of 2^40 sums that close to S.
  // Mirrored data swap the tails exactly.
  const Sample d = shifted_uniform(11, 40, 0.45);
  const Sample zero = Sample::Zero(40);
  const auto g =
      paired_permutation_test(d, zero, with(PermutationMethod::exact, Alternative::greater));
  const auto l =
      paired_permutation_test(d, zero, with(PermutationMethod::exact, Alternative::less));
  EXPECT_GE(g.p_value + l.p_value - 1.0, std::ldexp(1.0, -40));
  EXPECT_LT(g.p_value + l.p_value - 1.0, 1e-7);
  EXPECT_GT(g.p_value, 0.0);
  EXPECT_LT(g.p_value, 1.0);
  const auto mirrored =
      paired_permutation_test(zero, d, with(PermutationMethod::exact, Alternative::less));
  EXPECT_EQ(mirrored.p_value, g.p_value);
  EXPECT_EQ(g.floor_p, std::ldexp(1.0, -40));
}

TEST(SignFlip, ShiftedTestEqualsPairedTestOfShiftedDifferences) {
  // For TOST: sign_flip_test(d, shift) runs on d - shift.
  const Sample d = kDepressionX - kDepressionY;
  const auto shifted = sign_flip_test(d, 0.3);
  const auto manual = paired_permutation_test(d, Sample::Constant(d.size(), 0.3));
  EXPECT_EQ(shifted.p_value, manual.p_value);
  EXPECT_GT(shifted.p_value, sign_flip_test(d, 0.0).p_value);
}

TEST(PairedPermutation, InvalidInputs) {
  EXPECT_EQ(paired_permutation_test(sample({1, 2}), sample({1})).status, Status::invalid_input);
  EXPECT_EQ(paired_permutation_test(sample({1, std::nan("")}), sample({1, 2})).status,
            Status::invalid_input);
  EXPECT_EQ(paired_permutation_test(Sample(0), Sample(0)).status, Status::invalid_input);
}

}  // namespace
}  // namespace preylab::stats
