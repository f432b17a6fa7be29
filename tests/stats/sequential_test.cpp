// Anytime-valid sequences (stats/sequential.hpp). Reference values are computed by hand from the
// definitions in the header (exact binary fractions, shown below), by a direct product formula,
// and by brute-force closed testing; the validity claims are checked by simulation under the
// null (coverage uniformly over looks, Ville's inequality).
#include "stats/sequential.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace preylab::stats {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kAlpha = 0.05;

struct TestUnit {
  std::vector<double> differences;
  double scale = 1.0;
};

ShiftSequence sequence_of(const std::vector<TestUnit>& units, std::vector<double> bets = {}) {
  ShiftSequence sequence(std::move(bets));
  for (const TestUnit& unit : units)
    EXPECT_TRUE(sequence.add_unit(unit.differences, unit.scale));
  return sequence;
}

// The definition, computed directly: mean_j Π_i (1 + sign λ_j Y_i), in linear space.
double direct_e(const std::vector<TestUnit>& units, std::span<const double> bets, double shift,
                double sign) {
  double total = 0.0;
  for (double bet : bets) {
    double product = 1.0;
    for (const TestUnit& unit : units) {
      double y = 0.0;
      for (double x : unit.differences)
        y += std::clamp((x - shift) / unit.scale, -1.0, 1.0);
      y /= static_cast<double>(unit.differences.size());
      product *= 1.0 + sign * bet * y;
    }
    total += product;
  }
  return total / static_cast<double>(bets.size());
}

// Three units, bets {1/2, 1/4}: unit 1 {1} scale 2, unit 2 {1/2, −3} scale 1, unit 3 {2} scale 4.
const std::vector<TestUnit> kHandUnits{{{1.0}, 2.0}, {{0.5, -3.0}, 1.0}, {{2.0}, 4.0}};
const std::vector<double> kHandBets{0.5, 0.25};

TEST(ShiftSequence, EValuesMatchTheDefinitionComputedByHand) {
  // Computed by hand from the definition in stats/sequential.hpp. At shift 1/2:
  //   Y1 = clip(1/4) = 1/4; Y2 = (clip(0) + clip(−7/2)) / 2 = −1/2; Y3 = clip(3/8) = 3/8.
  //   U = ((9/8)(3/4)(19/16) + (17/16)(7/8)(35/32)) / 2 = (1.001953125 + 1.016845703125) / 2
  //   D = ((7/8)(5/4)(13/16) + (15/16)(9/8)(29/32)) / 2 = (0.888671875 + 0.955810546875) / 2
  const ShiftSequence three = sequence_of(kHandUnits, kHandBets);
  EXPECT_EQ(three.units(), 3);
  EXPECT_NEAR(three.log_e_above(0.5), std::log(1.0093994140625), 1e-15);
  EXPECT_NEAR(three.log_e_below(0.5), std::log(0.9222412109375), 1e-15);
  EXPECT_NEAR(three.log_e_differs(0.5), std::log((1.0093994140625 + 0.9222412109375) / 2), 1e-15);
  // At shift −1: Y1 = clip(1) = 1, Y2 = (clip(3/2) + clip(−2)) / 2 = 0, Y3 = clip(3/4) = 3/4:
  //   D(−1) = ((1/2)(1)(5/8) + (3/4)(1)(13/16)) / 2 = 0.4609375,
  //   outside(−1, 1/2) = (U(1/2) + D(−1)) / 2 = 0.73516845703125.
  EXPECT_NEAR(three.log_e_below(-1.0), std::log(0.4609375), 1e-15);
  EXPECT_NEAR(three.log_e_outside(-1.0, 0.5), std::log(0.73516845703125), 1e-15);
  // The first two units at shift −1: U = ((3/2)(1) + (5/4)(1)) / 2, D = ((1/2)(1) + (3/4)(1)) / 2.
  const ShiftSequence two = sequence_of({kHandUnits[0], kHandUnits[1]}, kHandBets);
  EXPECT_NEAR(two.log_e_above(-1.0), std::log(1.375), 1e-15);
  EXPECT_NEAR(two.log_e_below(-1.0), std::log(0.625), 1e-15);
  // Estimate: mean of the unit means (1, −5/4, 2) = 7/12.
  EXPECT_NEAR(three.estimate(), 7.0 / 12.0, 1e-15);
}

TEST(ShiftSequence, DefaultGridAndLongSequencesMatchTheDirectFormula) {
  const auto grid = default_bets();
  ASSERT_EQ(grid.size(), 14u);
  EXPECT_DOUBLE_EQ(grid[0], 0.95);
  EXPECT_DOUBLE_EQ(grid[13], 0.95 * std::pow(2.0, -6.5));
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.3, 1.2);
  std::vector<TestUnit> units;
  for (int i = 0; i < 150; ++i) {  // several blocks of products
    TestUnit unit;
    for (int k = 0; k <= i % 3; ++k)
      unit.differences.push_back(noise(random));
    unit.scale = 0.5 + 0.01 * i;
    units.push_back(unit);
  }
  std::vector<double> many_bets;  // more bets than log_mixture keeps on the stack
  for (int j = 1; j <= 40; ++j)
    many_bets.push_back(0.024 * j);
  for (std::size_t n :
       {std::size_t{1}, std::size_t{7}, std::size_t{16}, std::size_t{17}, std::size_t{150}}) {
    const std::vector<TestUnit> part(units.begin(), units.begin() + static_cast<long>(n));
    const ShiftSequence standard = sequence_of(part);
    const ShiftSequence custom = sequence_of(part, many_bets);
    for (double shift : {-2.0, 0.0, 0.3, 0.9, 4.0}) {
      EXPECT_NEAR(standard.log_e_above(shift), std::log(direct_e(part, grid, shift, 1.0)), 1e-12)
          << n << " " << shift;
      EXPECT_NEAR(standard.log_e_below(shift), std::log(direct_e(part, grid, shift, -1.0)), 1e-12)
          << n << " " << shift;
      EXPECT_NEAR(custom.log_e_above(shift), std::log(direct_e(part, many_bets, shift, 1.0)), 1e-12)
          << n << " " << shift;
    }
  }
}

TEST(ShiftSequence, EmptyAndInvalidInput) {
  ShiftSequence sequence;
  EXPECT_EQ(sequence.units(), 0);
  EXPECT_TRUE(std::isnan(sequence.estimate()));
  EXPECT_EQ(sequence.log_e_above(0.0), 0.0);
  EXPECT_EQ(sequence.log_e_below(0.0), 0.0);
  EXPECT_EQ(sequence.log_e_differs(0.0), 0.0);
  EXPECT_EQ(sequence.confidence_interval(kAlpha), std::make_pair(-kInf, kInf));
  const std::vector<double> empty, nan{1.0, std::nan("")}, infinite{kInf}, fine{1.0};
  EXPECT_FALSE(sequence.add_unit(empty, 1.0));
  EXPECT_FALSE(sequence.add_unit(nan, 1.0));
  EXPECT_FALSE(sequence.add_unit(infinite, 1.0));
  EXPECT_FALSE(sequence.add_unit(fine, 0.0));
  EXPECT_FALSE(sequence.add_unit(fine, -1.0));
  EXPECT_FALSE(sequence.add_unit(fine, kInf));
  EXPECT_FALSE(sequence.add_unit(fine, std::nan("")));
  EXPECT_EQ(sequence.units(), 0);
  EXPECT_TRUE(sequence.add_unit(fine, 1.0));
  EXPECT_EQ(sequence.units(), 1);
  const auto nan_interval = sequence.confidence_interval(1.0);
  EXPECT_TRUE(std::isnan(nan_interval.first) && std::isnan(nan_interval.second));
  // Bets outside (0, 1) are dropped; with none left the default grid is used.
  ShiftSequence fallback({1.0, -0.2, 0.0, std::nan("")});
  ShiftSequence kept({0.5, 1.5});
  ASSERT_TRUE(fallback.add_unit(fine, 1.0));
  ASSERT_TRUE(kept.add_unit(fine, 1.0));
  EXPECT_EQ(fallback.log_e_above(0.2), sequence.log_e_above(0.2));
  EXPECT_NEAR(kept.log_e_above(0.2), std::log(1.4), 1e-15);  // 1 + 0.5 · 0.8
}

TEST(ShiftSequence, EValuesAreMonotoneAndTheIntervalEndsAreTheCrossings) {
  std::mt19937_64 random(5);
  std::normal_distribution<double> noise(0.4, 1.0);
  std::vector<TestUnit> units;
  for (int i = 0; i < 25; ++i)
    units.push_back({{noise(random), noise(random)}, i % 2 == 0 ? 1.0 : 2.0});
  const ShiftSequence sequence = sequence_of(units);
  double previous_above = kInf, previous_below = -kInf;
  for (int step = -600; step <= 600; ++step) {
    const double shift = 0.01 * step;
    const double above = sequence.log_e_above(shift), below = sequence.log_e_below(shift);
    EXPECT_LE(above, previous_above + 1e-13) << shift;  // U nonincreasing
    EXPECT_GE(below, previous_below - 1e-13) << shift;  // D nondecreasing
    previous_above = above;
    previous_below = below;
  }
  const double max_scale = 2.0;
  for (double alpha : {0.01, 0.05, 0.2}) {
    const double threshold = std::log(2.0 / alpha);
    const auto [low, high] = sequence.confidence_interval(alpha);
    ASSERT_TRUE(std::isfinite(low) && std::isfinite(high)) << alpha;
    EXPECT_LT(low, sequence.estimate());
    EXPECT_GT(high, sequence.estimate());
    EXPECT_GE(sequence.log_e_above(low), threshold) << alpha;
    EXPECT_GE(sequence.log_e_above(low - 1e-3), threshold) << alpha;
    EXPECT_LT(sequence.log_e_above(low + 2e-10 * max_scale), threshold) << alpha;
    EXPECT_GE(sequence.log_e_below(high), threshold) << alpha;
    EXPECT_GE(sequence.log_e_below(high + 1e-3), threshold) << alpha;
    EXPECT_LT(sequence.log_e_below(high - 2e-10 * max_scale), threshold) << alpha;
    // Inside, neither side reaches 2/alpha.
    for (int i = 1; i < 10; ++i) {
      const double inside = low + (high - low) * i / 10.0;
      EXPECT_LT(sequence.log_e_above(inside), threshold);
      EXPECT_LT(sequence.log_e_below(inside), threshold);
    }
  }
  // A smaller alpha gives a wider interval.
  const auto wide = sequence.confidence_interval(0.01);
  const auto narrow = sequence.confidence_interval(0.2);
  EXPECT_LT(wide.first, narrow.first);
  EXPECT_GT(wide.second, narrow.second);
}

TEST(ShiftSequence, ShortSequencesAreUnboundedEvenWhenEveryDifferenceHasOneSign) {
  // Every Y = +1 far below the data: U = mean_j (1 + λ_j)^n, 4.84 at n = 5 and 23.1 at n = 8
  // for the default grid (< 2/0.05 = 40); 41.4 at n = 9 and 262.3 at n = 12.
  ShiftSequence sequence;
  const auto grid = default_bets();
  for (int n = 1; n <= 12; ++n) {
    const std::vector<double> unit{10.0 + n, 11.0 + n};
    ASSERT_TRUE(sequence.add_unit(unit, 1.0));
    double sup = 0.0;
    for (double bet : grid)
      sup += std::pow(1.0 + bet, n) / static_cast<double>(grid.size());
    EXPECT_NEAR(sequence.log_e_above(-100.0), std::log(sup), 1e-12);
    EXPECT_NEAR(sequence.log_e_below(100.0), std::log(sup), 1e-12);
    const auto [low, high] = sequence.confidence_interval(kAlpha);
    if (n <= 8) {
      EXPECT_EQ(low, -kInf) << n;
      EXPECT_EQ(high, kInf) << n;
    } else {
      EXPECT_TRUE(std::isfinite(low) && std::isfinite(high)) << n;
      EXPECT_GT(low, 0.0) << n;  // differences 11 .. 23: zero excluded
    }
    if (n == 5) {
      EXPECT_NEAR(sup, 4.840898487371382, 1e-12);
    }
  }
}

// ---- Simulation under the null ---------------------------------------------------------------

enum class NullKind { normal, student_t3, exponential_difference, mixed_cells };

std::string name_of(NullKind kind) {
  switch (kind) {
    case NullKind::normal:
      return "normal";
    case NullKind::student_t3:
      return "t3";
    case NullKind::exponential_difference:
      return "exp_difference";
    case NullKind::mixed_cells:
      return "mixed_cells";
  }
  return "";
}

// One unit of pair differences whose distribution, after the shift, is symmetric about 0.
TestUnit draw_unit(NullKind kind, double shift, std::mt19937_64& random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::student_t_distribution<double> t3(3.0);
  std::exponential_distribution<double> exponential(1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  TestUnit unit;
  switch (kind) {
    case NullKind::normal:
      unit = {{shift + normal(random)}, 1.0};
      break;
    case NullKind::student_t3:
      unit = {{shift + t3(random)}, 2.0};
      break;
    case NullKind::exponential_difference:  // lab and sim each exponential: a − b symmetric
      unit = {{shift + exponential(random) - exponential(random)}, 1.0};
      break;
    case NullKind::mixed_cells: {  // 1–4 independent pairs, cell noise 0.3–3, scale set apart
      const int pairs = 1 + static_cast<int>(uniform(random) * 4.0);
      const double spread = 0.3 + 2.7 * uniform(random);
      const bool heavy = uniform(random) < 0.5;
      for (int k = 0; k < pairs; ++k) {
        const double noise = heavy ? exponential(random) - exponential(random) : normal(random);
        unit.differences.push_back(shift + spread * noise);
      }
      unit.scale = 0.5 + 2.0 * uniform(random);
      break;
    }
  }
  return unit;
}

double allowance(double alpha, int streams) {
  return alpha + 3.0 * std::sqrt(alpha * (1.0 - alpha) / streams);
}

struct NullCounts {
  int interval_misses = 0;  // the running interval excluded the truth at some look
  int differs_crossings = 0;
  int outside_crossings = 0;
  int empty_intervals = 0;  // the running interval at the end (only when it missed)
  int empty_looks = 0;      // a look's own set (never: see the header)
};

NullCounts simulate_null(NullKind kind, int streams, int units, std::uint64_t seed) {
  constexpr double kTruth = 0.7;
  const double threshold = std::log(1.0 / kAlpha);
  std::mt19937_64 random(seed);
  NullCounts counts;
  for (int stream = 0; stream < streams; ++stream) {
    ShiftSequence sequence;
    RunningInterval running;
    bool missed = false, differs = false, outside = false;
    for (int i = 0; i < units; ++i) {
      const TestUnit unit = draw_unit(kind, kTruth, random);
      EXPECT_TRUE(sequence.add_unit(unit.differences, unit.scale));
      const auto interval = sequence.confidence_interval(kAlpha);
      counts.empty_looks += interval.first < interval.second ? 0 : 1;
      running.intersect(interval);
      missed = missed || kTruth < running.low || kTruth > running.high;
      differs = differs || sequence.log_e_differs(kTruth) >= threshold;
      outside = outside || sequence.log_e_outside(kTruth - 0.3, kTruth + 0.2) >= threshold;
    }
    counts.interval_misses += missed ? 1 : 0;
    counts.differs_crossings += differs ? 1 : 0;
    counts.outside_crossings += outside ? 1 : 0;
    counts.empty_intervals += running.empty() ? 1 : 0;
  }
  return counts;
}

class NullCoverage : public ::testing::TestWithParam<NullKind> {};

TEST_P(NullCoverage, HoldsUniformlyOverLooks) {
  constexpr int kStreams = 1000, kUnits = 60;
  const NullKind kind = GetParam();
  const NullCounts counts =
      simulate_null(kind, kStreams, kUnits, 20240601 + static_cast<std::uint64_t>(kind));
  const double miss = static_cast<double>(counts.interval_misses) / kStreams;
  const double differs = static_cast<double>(counts.differs_crossings) / kStreams;
  const double outside = static_cast<double>(counts.outside_crossings) / kStreams;
  RecordProperty("ever_miss_share", std::to_string(miss));
  RecordProperty("differs_crossing_share", std::to_string(differs));
  RecordProperty("outside_crossing_share", std::to_string(outside));
  std::cout << "[ null " << name_of(kind) << " ] " << kStreams << " streams x " << kUnits
            << " looks: interval ever missed " << miss << ", e_differs crossed " << differs
            << ", e_outside crossed " << outside << "\n";
  const double limit = allowance(kAlpha, kStreams);
  EXPECT_LE(miss, limit);
  EXPECT_LE(differs, limit);
  EXPECT_LE(outside, limit);
  EXPECT_LE(counts.empty_intervals, counts.interval_misses);
  EXPECT_EQ(counts.empty_looks, 0);
}

INSTANTIATE_TEST_SUITE_P(ShiftSequence, NullCoverage,
                         ::testing::Values(NullKind::normal, NullKind::student_t3,
                                           NullKind::exponential_difference, NullKind::mixed_cells),
                         [](const ::testing::TestParamInfo<NullKind>& param_info) {
                           return name_of(param_info.param);
                         });

TEST(ShiftSequence, PowerAtAShiftOfOneStandardDeviation) {
  constexpr int kStreams = 400, kUnits = 60;
  std::mt19937_64 random(77);
  std::normal_distribution<double> lab(1.0, 1.0);
  int excludes_zero = 0, covers_truth = 0;
  std::vector<double> width_20, width_60;
  for (int stream = 0; stream < kStreams; ++stream) {
    ShiftSequence sequence;
    RunningInterval running;
    for (int i = 1; i <= kUnits; ++i) {
      const std::vector<double> unit{lab(random)};
      ASSERT_TRUE(sequence.add_unit(unit, 1.0));
      running.intersect(sequence.confidence_interval(kAlpha));
      if (i == 20)
        width_20.push_back(running.high - running.low);
    }
    width_60.push_back(running.high - running.low);
    excludes_zero += running.low > 0.0 ? 1 : 0;
    covers_truth += running.low <= 1.0 && 1.0 <= running.high ? 1 : 0;
  }
  std::sort(width_20.begin(), width_20.end());
  std::sort(width_60.begin(), width_60.end());
  const double median_20 = width_20[kStreams / 2], median_60 = width_60[kStreams / 2];
  const double power = static_cast<double>(excludes_zero) / kStreams;
  RecordProperty("power", std::to_string(power));
  std::cout << "[ power ] shift 1 sd, 60 units: share of streams excluding zero " << power
            << "; median width " << median_20 << " at 20 units, " << median_60 << " at 60\n";
  EXPECT_GT(power, 0.8);
  EXPECT_GE(covers_truth, kStreams * 9 / 10);
  EXPECT_TRUE(std::isfinite(median_20));
  EXPECT_LT(median_60, 0.75 * median_20);
}

// ---- e-Holm ----------------------------------------------------------------------------------

// log(Σ exp(v)) over a set, ±infinity exact.
double log_sum(const std::vector<double>& values) {
  double largest = -kInf;
  for (double v : values)
    largest = std::max(largest, v);
  if (largest == -kInf || largest == kInf)
    return largest;
  double total = 0.0;
  for (double v : values)
    total += std::exp(v - largest);
  return largest + std::log(total);
}

// Closed testing by brute force: for each j, min over every subset I ∋ j of log(mean_I e).
std::vector<double> brute_force_holm(const std::vector<double>& log_e) {
  const std::size_t k = log_e.size();
  std::vector<double> out(k, kInf);
  for (std::uint32_t mask = 1; mask < (1u << k); ++mask) {
    std::vector<double> members;
    for (std::size_t i = 0; i < k; ++i)
      if (mask & (1u << i))
        members.push_back(log_e[i]);
    const double log_mean = log_sum(members) - std::log(static_cast<double>(members.size()));
    for (std::size_t i = 0; i < k; ++i)
      if (mask & (1u << i))
        out[i] = std::min(out[i], log_mean);
  }
  return out;
}

TEST(EHolm, HandExample) {
  // e = (100, 30, 1/2), K = 3. e1: min(100, 65, 50.25, 43.5) = 43.5 >= 20: rejected at 0.05;
  // e2: min(30, 65, 15.25, 43.5) = 15.25: not rejected; e3: 1/2. e-Bonferroni needs 60.
  const std::vector<double> log_e{std::log(100.0), std::log(30.0), std::log(0.5)};
  const std::vector<double> adjusted = e_holm_adjusted(log_e);
  ASSERT_EQ(adjusted.size(), 3u);
  EXPECT_NEAR(adjusted[0], std::log(43.5), 1e-14);
  EXPECT_NEAR(adjusted[1], std::log(15.25), 1e-14);
  EXPECT_NEAR(adjusted[2], std::log(0.5), 1e-14);
  EXPECT_TRUE(e_holm_adjusted(std::vector<double>{}).empty());
  // Infinities: e = +inf is rejected at every alpha; e = 0 never; NaN gets NaN and counts as 0.
  const std::vector<double> special{kInf, -kInf, std::nan(""), std::log(100.0)};
  const std::vector<double> out = e_holm_adjusted(special);
  EXPECT_EQ(out[0], kInf);
  EXPECT_EQ(out[1], -kInf);
  EXPECT_TRUE(std::isnan(out[2]));
  EXPECT_NEAR(out[3], std::log(100.0 / 3.0), 1e-14);  // {100, 0, 0}: the +inf one never helps
}

TEST(EHolm, EqualsBruteForceClosedTestingAndDominatesEBonferroni) {
  std::mt19937_64 random(2021);
  std::normal_distribution<double> spread(1.0, 2.5);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double reject = std::log(1.0 / kAlpha);
  int rejections = 0, bonferroni_rejections = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t k = 1 + static_cast<std::size_t>(trial % 8);
    std::vector<double> log_e(k);
    for (double& v : log_e) {
      const double u = uniform(random);
      v = u < 0.04 ? kInf : u < 0.08 ? -kInf : u < 0.15 ? std::log(20.0) : spread(random);
    }
    const std::vector<double> adjusted = e_holm_adjusted(log_e);
    const std::vector<double> reference = brute_force_holm(log_e);
    ASSERT_EQ(adjusted.size(), k);
    for (std::size_t j = 0; j < k; ++j) {
      if (std::isinf(reference[j])) {
        EXPECT_EQ(adjusted[j], reference[j]) << trial << " " << j;
      } else {
        EXPECT_NEAR(adjusted[j], reference[j], 1e-12) << trial << " " << j;
      }
      if (std::abs(reference[j] - reject) > 1e-12) {  // the same rejections at alpha
        EXPECT_EQ(adjusted[j] >= reject, reference[j] >= reject) << trial << " " << j;
      }
      EXPECT_LE(adjusted[j], log_e[j]);
      const bool bonferroni = log_e[j] >= std::log(static_cast<double>(k) / kAlpha);
      if (bonferroni) {
        EXPECT_GE(adjusted[j], reject) << trial << " " << j;
      }
      rejections += adjusted[j] >= reject ? 1 : 0;
      bonferroni_rejections += bonferroni ? 1 : 0;
    }
  }
  EXPECT_GT(rejections, bonferroni_rejections);  // strictly more powerful somewhere
}

TEST(EHolm, FamilyWiseErrorOverLooksWithSequenceEProcesses) {
  // Six true nulls (independent sequences at their true shifts) and two false ones (tested at a
  // shift 1.5 sd from the truth), e-Holm at every look over 40 looks: a true null rejected at
  // any look is a family-wise error.
  constexpr int kStreams = 2000, kLooks = 40, kNulls = 6, kFalse = 2;
  const double reject = std::log(1.0 / kAlpha);
  std::mt19937_64 random(1979);
  const NullKind kinds[] = {NullKind::normal, NullKind::student_t3,
                            NullKind::exponential_difference, NullKind::mixed_cells};
  int errors = 0, false_rejected = 0;
  for (int stream = 0; stream < kStreams; ++stream) {
    std::vector<ShiftSequence> sequences(kNulls + kFalse);
    bool error = false, found = false;
    for (int look = 0; look < kLooks; ++look) {
      std::vector<double> log_e;
      for (int h = 0; h < kNulls + kFalse; ++h) {
        const NullKind kind = kinds[h % 4];
        const double truth = 0.1 * h;
        const TestUnit unit = draw_unit(kind, truth, random);
        ASSERT_TRUE(sequences[h].add_unit(unit.differences, unit.scale));
        log_e.push_back(sequences[h].log_e_differs(h < kNulls ? truth : truth - 1.5));
      }
      const std::vector<double> adjusted = e_holm_adjusted(log_e);
      for (int h = 0; h < kNulls; ++h)
        error = error || adjusted[h] >= reject;
      for (int h = kNulls; h < kNulls + kFalse; ++h)
        found = found || adjusted[h] >= reject;
    }
    errors += error ? 1 : 0;
    false_rejected += found ? 1 : 0;
  }
  const double fwer = static_cast<double>(errors) / kStreams;
  RecordProperty("fwer", std::to_string(fwer));
  std::cout << "[ e-Holm ] " << kNulls << " true + " << kFalse << " false nulls, " << kLooks
            << " looks, " << kStreams << " streams: family-wise error " << fwer
            << ", some false null rejected in " << static_cast<double>(false_rejected) / kStreams
            << "\n";
  EXPECT_LE(fwer, allowance(kAlpha, kStreams));
  EXPECT_GT(false_rejected, kStreams / 2);
}

TEST(RunningInterval, IntersectsAndReportsEmptiness) {
  RunningInterval running;
  EXPECT_FALSE(running.empty());
  running.intersect({-kInf, 3.0});
  running.intersect({1.0, kInf});
  EXPECT_EQ(running.low, 1.0);
  EXPECT_EQ(running.high, 3.0);
  running.intersect({0.0, 4.0});  // a wider set never widens it
  EXPECT_EQ(running.low, 1.0);
  EXPECT_EQ(running.high, 3.0);
  running.intersect({2.0, 2.5});
  EXPECT_EQ(running.low, 2.0);
  EXPECT_EQ(running.high, 2.5);
  EXPECT_FALSE(running.empty());
  running.intersect({2.6, 5.0});
  EXPECT_TRUE(running.empty());
}

}  // namespace
}  // namespace preylab::stats
