#pragma once
// Reading a block table for the stats commands: a header row of treatment names, one block per
// row, an optional first column named `block`; empty or NA cells are missing (NaN).
// Numbers are parsed locale-independently (std::from_chars).
#include <istream>
#include <string>
#include <vector>

#include "stats/common.hpp"

namespace preylab::stats {

struct BlockTable {
  std::vector<std::string> treatments;  // column names, in file order
  std::vector<std::string> block_ids;   // from the `block` column, or "1", "2", ...
  BlockMatrix values;                   // blocks x treatments; NaN = missing
};

struct BlockTableResult {
  bool ok = false;
  BlockTable table;
  int error_line = 0;  // 1-based line of the first error; 0 = whole file
  std::string error;   // what was wrong, when !ok
};

[[nodiscard]] BlockTableResult read_block_table(std::istream& in);

}  // namespace preylab::stats
