// core::parse_number_table: the wide block table `preylab stats` reads.
#include <gtest/gtest.h>

#include <cmath>

#include "core/csv.hpp"

namespace preylab::core {
namespace {

TEST(NumberTable, ReadsHeaderIdColumnAndMissing) {
  const auto r = parse_number_table("block,labella,alliance,li\r\nA,1.5,2,NA\nB,3,,4e-1\n\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->columns, (std::vector<std::string>{"labella", "alliance", "li"}));
  EXPECT_EQ(r->row_ids, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(r->rows.size(), 2u);
  EXPECT_EQ(r->rows[0][0], 1.5);
  EXPECT_TRUE(std::isnan(r->rows[0][2]));
  EXPECT_TRUE(std::isnan(r->rows[1][1]));
  EXPECT_EQ(r->rows[1][2], 0.4);
}

TEST(NumberTable, WithoutIdColumnNumbersTheRowsAndTrimsBlanks) {
  const auto r = parse_number_table("a, b\n1 ,2\n3, 4\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->columns, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r->row_ids, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(r->rows[1][0], 3.0);
  EXPECT_EQ(r->rows[1][1], 4.0);
}

TEST(NumberTable, ReportsTheFileAndLineOfAnError) {
  const auto bad_number = parse_number_table("a,b\n1,2\n3,x\n", "t.csv");
  ASSERT_FALSE(bad_number.ok());
  EXPECT_EQ(
      bad_number.errors().front().to_string(),
      "t.csv:3: error: column 2: 'x' is not a number (empty or NA mean missing) [bad-number]");
  const auto bad_width = parse_number_table("a,b\n1,2,3\n");
  ASSERT_FALSE(bad_width.ok());
  EXPECT_EQ(bad_width.errors().front().where.line, 2);
  EXPECT_EQ(parse_number_table("").errors().front().code, "csv-empty");
  EXPECT_EQ(parse_number_table("\na,b\n").errors().front().code, "table-no-rows");
  EXPECT_EQ(parse_number_table("\na,b\n").errors().front().where.line, 2);
  EXPECT_EQ(parse_number_table("block\n1\n").errors().front().code, "table-no-columns");
  EXPECT_EQ(parse_number_table("a,,b\n1,2,3\n").errors().front().code, "table-empty-name");
  EXPECT_FALSE(number_field("inf").has_value());
  EXPECT_TRUE(std::isnan(*number_field("NA")));
}

}  // namespace
}  // namespace preylab::core
