// stats/shift_tally.hpp keeps the e-values of stats/sequential.hpp at fixed shifts unit by unit:
// they must equal ShiftSequence's at the same shifts on the same units (the forecast of
// analysis/anytime_validation.cpp relies on it), for units of several pair differences and
// scales, and refuse what ShiftSequence refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "stats/sequential.hpp"
#include "stats/shift_tally.hpp"

namespace preylab::stats {
namespace {

TEST(ShiftTally, EqualsShiftSequenceAtItsShifts) {
  std::mt19937_64 random(5);
  std::normal_distribution<double> noise(0.3, 1.2);
  const std::vector<double> shifts{-0.8, 0.0, 0.8, 1.7};
  ShiftTally tally(shifts);
  ShiftSequence sequence;
  for (int unit = 0; unit < 60; ++unit) {
    std::vector<double> x(1 + unit % 4);
    for (double& v : x)
      v = noise(random);
    const double scale = 0.5 + 0.1 * (unit % 7);
    ASSERT_TRUE(tally.add_unit(x, scale));
    ASSERT_TRUE(sequence.add_unit(x, scale));
    for (std::size_t i = 0; i < shifts.size(); ++i) {
      EXPECT_NEAR(tally.log_e_above(i), sequence.log_e_above(shifts[i]), 1e-9);
      EXPECT_NEAR(tally.log_e_below(i), sequence.log_e_below(shifts[i]), 1e-9);
    }
    EXPECT_NEAR(tally.log_e_outside(0, 2), sequence.log_e_outside(-0.8, 0.8), 1e-9);
  }
  EXPECT_EQ(tally.units(), 60);
}

TEST(ShiftTally, RefusesInvalidUnits) {
  ShiftTally tally({0.0});
  const std::vector<double> empty;
  const std::vector<double> nan{std::numeric_limits<double>::quiet_NaN()};
  const std::vector<double> fine{1.0};
  EXPECT_FALSE(tally.add_unit(empty, 1.0));
  EXPECT_FALSE(tally.add_unit(nan, 1.0));
  EXPECT_FALSE(tally.add_unit(fine, 0.0));
  EXPECT_EQ(tally.units(), 0);
  EXPECT_DOUBLE_EQ(tally.log_e_above(0), 0.0);  // no unit: e = 1
}

}  // namespace
}  // namespace preylab::stats
