#include "stats/table_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace preylab::stats {
namespace {

TEST(BlockTable, ReadsHeaderBlockColumnAndMissing) {
  std::istringstream in("block,labella,alliance,li\r\nA,1.5,2,NA\nB,3,,4e-1\n\n");
  const auto r = read_block_table(in);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.table.treatments, (std::vector<std::string>{"labella", "alliance", "li"}));
  EXPECT_EQ(r.table.block_ids, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(r.table.values.rows(), 2);
  EXPECT_EQ(r.table.values(0, 0), 1.5);
  EXPECT_TRUE(std::isnan(r.table.values(0, 2)));
  EXPECT_TRUE(std::isnan(r.table.values(1, 1)));
  EXPECT_EQ(r.table.values(1, 2), 0.4);
}

TEST(BlockTable, WithoutBlockColumnNumbersTheBlocks) {
  std::istringstream in("a,b\n1,2\n3,4\n");
  const auto r = read_block_table(in);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.table.block_ids, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(r.table.values(1, 0), 3.0);
}

TEST(BlockTable, ReportsTheLineOfAnError) {
  std::istringstream bad_number("a,b\n1,2\n3,x\n");
  const auto r = read_block_table(bad_number);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error_line, 3);
  std::istringstream bad_width("a,b\n1,2,3\n");
  const auto w = read_block_table(bad_width);
  EXPECT_FALSE(w.ok);
  EXPECT_EQ(w.error_line, 2);
  std::istringstream empty("");
  EXPECT_FALSE(read_block_table(empty).ok);
}

}  // namespace
}  // namespace preylab::stats
