#pragma once
// The tool's one CSV reader and the field quoter of its one writer (core::write_csv in
// core/table.hpp writes every table through csv_field). RFC 4180, as R's read.csv and pandas
// read them (docs/formats.md, "Tidy tables").
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostic.hpp"

namespace preylab::core {

// RFC 4180 field: quoted (doubled quotes inside) when it holds a comma, quote or line break, has
// blanks at either end, or is the text "NA" (so that it is not read as missing).
[[nodiscard]] std::string csv_field(std::string_view text);

// A CSV file as read: header and rows of fields (quotes removed), each row with its line.
struct CsvData {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // 1-based line where each row starts
  int header_line = 1;     // 1-based line of the header (blank lines before it are skipped)
};

// RFC 4180 (quoted fields may hold commas, quotes and line breaks); a UTF-8 byte order mark and
// CRLF line ends are accepted; blank lines are skipped; every row must have the header's width.
// `file` names the input in the diagnostics ("runs.csv:4: error: ... [csv-width]"); codes:
// csv-quote (text after a closing quote), csv-unclosed, csv-empty, csv-width.
[[nodiscard]] Expected<CsvData> parse_csv(std::string_view bytes, const std::string& file = "");

// A number field of a table: NaN for a missing value (empty or NA), the number for a finite
// number read locale-independently (std::from_chars), nullopt for anything else.
[[nodiscard]] std::optional<double> number_field(std::string_view text);

// A wide table of numbers, as `preylab stats` reads a block table: a header row of column
// names, one row per block, an optional first column named `id_column` naming the rows; fields
// are trimmed of blanks, missing values are NaN. Diagnostics (with file:line): as parse_csv, and
// table-no-columns, table-empty-name, table-no-rows, bad-number.
struct NumberTable {
  std::vector<std::string> columns;       // value columns, in file order
  std::vector<std::string> row_ids;       // from the id column, or "1", "2", ...
  std::vector<std::vector<double>> rows;  // rows x columns; NaN = missing
};
[[nodiscard]] Expected<NumberTable> parse_number_table(std::string_view bytes,
                                                       const std::string& file = "",
                                                       std::string_view id_column = "block");

// A column's index in a header, or -1.
[[nodiscard]] int csv_column(const std::vector<std::string>& header, std::string_view name);

}  // namespace preylab::core
