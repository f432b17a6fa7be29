// core/table (number text, CSV quoting, Cell/Table writer, CSV reader) and the strategy kinds.
#include "core/table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/strategy_kinds.hpp"

namespace preylab::core {
namespace {

TEST(NumberText, ShortestRoundTripWithRMissingAndInfinity) {
  EXPECT_EQ(number_text(0.05), "0.05");
  EXPECT_EQ(number_text(1e-7), "1e-07");
  EXPECT_EQ(number_text(7.672400669812757), "7.672400669812757");
  EXPECT_EQ(number_text(std::nan("")), "NA");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "Inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-Inf");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(number_text(third)), third);
}

TEST(RoundedText, FourSignificantDigitsForPeople) {
  EXPECT_EQ(rounded_text(7.672400669812757), "7.672");
  EXPECT_EQ(rounded_text(0.000123456), "0.0001235");
  EXPECT_EQ(rounded_text(std::nan("")), "NA");
}

TEST(CountOf, SingularPluralAndIrregular) {
  EXPECT_EQ(count_of(1, "warning"), "1 warning");
  EXPECT_EQ(count_of(0, "warning"), "0 warnings");
  EXPECT_EQ(count_of(2, "more file"), "2 more files");
  EXPECT_EQ(count_of(3, "analysis", "analyses"), "3 analyses");
  EXPECT_EQ(count_of(1, "analysis", "analyses"), "1 analysis");
}

TEST(CsvField, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(csv_field("labella"), "labella");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field(" padded"), "\" padded\"");
  EXPECT_EQ(csv_field("NA"), "\"NA\"");  // the text NA, not a missing value
}

TEST(Table, WritesTidyCsvAndJsonRows) {
  Table t({"name", "seed", "x", "ok", "missing"});
  t.add({Cell::of("a,b"), Cell::of_unsigned(18222395079207195372ULL), Cell::of(0.5),
         Cell::of_bool(true), Cell::missing()});
  EXPECT_EQ(csv_text(t), "name,seed,x,ok,missing\n\"a,b\",18222395079207195372,0.5,TRUE,NA\n");
  const auto rows = rows_json(t);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["seed"].get<std::uint64_t>(), 18222395079207195372ULL);
  EXPECT_EQ(rows[0]["seed"].dump(), "18222395079207195372");  // unsigned in JSON too
  EXPECT_TRUE(rows[0]["missing"].is_null());
  EXPECT_THROW(t.add({Cell::of("short")}), std::logic_error);
}

TEST(ParseCsv, ReadsWhatWriteCsvWrites) {
  Table t({"id", "note"});
  t.add({Cell::of("r1"), Cell::of("with, comma and \"quote\"\nand a line break")});
  t.add({Cell::of("r2"), Cell::of("plain")});
  const auto read = parse_csv(csv_text(t));
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->header, (std::vector<std::string>{"id", "note"}));
  ASSERT_EQ(read->rows.size(), 2u);
  EXPECT_EQ(read->rows[0][1], "with, comma and \"quote\"\nand a line break");
  EXPECT_EQ(read->lines[1], 4);  // the second row starts after the two-line field
}

TEST(ParseCsv, NamesTheFileAndLineOfARaggedRow) {
  const auto read = parse_csv(
      "\xEF\xBB\xBF"
      "a,b\r\n1,2\r\n\r\n3\r\n",
      "runs.csv");
  ASSERT_FALSE(read.ok());
  const Diagnostic& error = read.errors().front();
  EXPECT_EQ(error.where.line, 4);
  EXPECT_EQ(error.code, "csv-width");
  EXPECT_EQ(error.to_string(),
            "runs.csv:4: error: expected 2 fields (as the header), found 1 [csv-width]");
}

TEST(ParseCsv, RejectsBadQuotingAndEmptyInput) {
  EXPECT_EQ(parse_csv("a,b\n\"x\"y,1\n").errors().front().code, "csv-quote");
  const auto unclosed = parse_csv("a,b\n1,\"open\n2\n");
  EXPECT_EQ(unclosed.errors().front().code, "csv-unclosed");
  EXPECT_EQ(unclosed.errors().front().where.line, 2);
  EXPECT_EQ(parse_csv("").errors().front().code, "csv-empty");
  EXPECT_EQ(parse_csv("\n\n").errors().front().code, "csv-empty");
}

TEST(ParseCsv, TheOldResultShapeAgrees) {
  const auto read = read_csv("a,b\n1\n");
  EXPECT_FALSE(read.ok);
  EXPECT_EQ(read.error_line, 2);
  EXPECT_TRUE(read_csv("a\n1\n").ok);
  EXPECT_EQ(csv_column({"a", "b"}, "b"), 1);
  EXPECT_EQ(csv_column({"a", "b"}, "c"), -1);
}

TEST(StrategyKinds, OneTableForTheBuiltIns) {
  EXPECT_EQ(builtin_parameter_kind("labella"), ParameterKind::leave_probability_per_s);
  EXPECT_EQ(builtin_parameter_kind("li"), ParameterKind::rest_time_s);
  EXPECT_FALSE(builtin_parameter_kind("my-new-strategy").has_value());
}

}  // namespace
}  // namespace preylab::core
