#pragma once
// The tool's one table writer: the tidy Cell/Table (CSV and JSON rows). Every table the tool
// writes (export, analyze, validate, histogram, simulate, calibrate) goes through here, so they
// agree on missing values, booleans and quoting (docs/formats.md, "Tidy tables"). Number texts
// live in core/text.hpp, the CSV reader and field quoter in core/csv.hpp.
#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/csv.hpp"
#include "core/text.hpp"

namespace preylab::core {

// One table cell: text, a number, a count, a seed, a truth value or missing.
struct Cell {
  enum class Kind {
    text,
    number,
    integer,
    unsigned_integer,
    boolean,
    missing
  } kind = Kind::missing;
  std::string text;
  double number = 0.0;
  std::int64_t integer = 0;
  std::uint64_t unsigned_integer = 0;  // seeds: full 64-bit range, never printed signed
  bool boolean = false;

  static Cell of(std::string value);
  static Cell of(const char* value) { return of(std::string(value)); }
  static Cell of(double value);
  static Cell of_int(std::int64_t value);
  static Cell of_unsigned(std::uint64_t value);
  static Cell of_bool(bool value);
  static Cell missing() { return Cell{}; }
  // Empty text is missing (a run without operator, a robot without label).
  static Cell of_text_or_missing(std::string value);
  template <class T>
  static Cell of_optional(const std::optional<T>& value) {
    if (!value)
      return missing();
    if constexpr (std::is_floating_point_v<T>) {
      return of(static_cast<double>(*value));
    } else if constexpr (std::is_same_v<T, bool>) {
      return of_bool(*value);
    } else if constexpr (std::is_unsigned_v<T>) {
      return of_unsigned(static_cast<std::uint64_t>(*value));
    } else {
      return of_int(static_cast<std::int64_t>(*value));
    }
  }
};

// CSV text of a cell: TRUE/FALSE for booleans, NA for missing values.
[[nodiscard]] std::string cell_csv(const Cell& cell);
// JSON of a cell: null for missing values and for non-finite numbers.
[[nodiscard]] nlohmann::ordered_json cell_json(const Cell& cell);

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
  Table() = default;
  explicit Table(std::vector<std::string> names) : columns(std::move(names)) {}
  // Appends a row; throws std::logic_error when it has not one cell per column.
  void add(std::vector<Cell> row);
};

void write_csv(std::ostream& out, const Table& table);
[[nodiscard]] std::string csv_text(const Table& table);
// One object per row, keyed by column name, in column order.
[[nodiscard]] nlohmann::ordered_json rows_json(const Table& table);

// parse_csv's result in the shape of the first reader, for callers not yet moved to parse_csv
// (app/gui/result_table.cpp, tests/report/interfaces_test.cpp). New code calls parse_csv.
struct CsvReadResult {
  bool ok = false;
  CsvData data;
  int error_line = 0;
  std::string error;
};
[[nodiscard]] CsvReadResult read_csv(std::string_view bytes);

}  // namespace preylab::core
