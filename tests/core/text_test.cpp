// core/text.hpp: the one number formatter and p-value text.
#include "core/text.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace preylab::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Text, NumberTextIsTheShortestRoundTrip) {
  EXPECT_EQ(number_text(0.05), "0.05");
  EXPECT_EQ(number_text(1e-7), "1e-07");
  EXPECT_EQ(number_text(kNaN), "NA");
  EXPECT_EQ(number_text(kInf), "Inf");
  EXPECT_EQ(number_text(-kInf), "-Inf");
}

TEST(Text, RoundedTextIsSignificantDigits) {
  EXPECT_EQ(rounded_text(7.672400669812757), "7.672");
  EXPECT_EQ(rounded_text(7.672400669812757, 2), "7.7");
  EXPECT_EQ(rounded_text(123456.0, 3), "1.23e+05");
  EXPECT_EQ(rounded_text(kNaN), "NA");
  EXPECT_EQ(rounded_text(-kInf), "-Inf");
  EXPECT_EQ(finite_text(-kInf), "NA");
  EXPECT_EQ(finite_text(0.123456, 3), "0.123");
}

TEST(Text, PeopleNumberUsesARealMinusAndInfinity) {
  EXPECT_EQ(people_number(-0.25), "−0.25");
  EXPECT_EQ(people_number(kInf), "∞");
  EXPECT_EQ(people_number(-kInf), "−∞");
  EXPECT_EQ(people_number(3e-9), "0");
  EXPECT_EQ(people_number(kNaN), "NA");
}

TEST(Text, PValueTextAsRsFormatPval) {
  EXPECT_EQ(p_value_text(0.0123456), "0.01235");
  EXPECT_EQ(p_value_text(1e-20), "< 2.2e-16");
  EXPECT_EQ(p_value_text(0.0), "< 2.2e-16");
  EXPECT_EQ(p_value_text(kNaN), "NaN");
  EXPECT_EQ(p_value_text(1.0), "1");
}

TEST(Text, CountsAndEscapes) {
  EXPECT_EQ(count_of(1, "warning"), "1 warning");
  EXPECT_EQ(count_of(2, "warning"), "2 warnings");
  EXPECT_EQ(count_of(2, "family", "families"), "2 families");
  EXPECT_EQ(html_escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
}

}  // namespace
}  // namespace preylab::core
