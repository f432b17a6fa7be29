#pragma once
// One of each for the tool's tables: the shortest-number text, the CSV quoter, the tidy
// Cell/Table writer (CSV and JSON rows) and a small RFC 4180 reader. Every table the tool writes
// (export, analyze, validate, histogram, simulate) goes through here, so they agree on missing
// values, booleans and quoting (docs/formats.md, "Tidy tables").
#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace preylab::core {

// Locale-independent shortest round-trip text of a double ("0.05", "1e-07"); "NA" for NaN and
// "Inf"/"-Inf" for infinities (R's read.csv and pandas.read_csv read all three).
[[nodiscard]] std::string number_text(double value);
// RFC 4180 field: quoted (doubled quotes inside) when it holds a comma, quote or line break, has
// blanks at either end, or is the text "NA" (so that it is not read as missing).
[[nodiscard]] std::string csv_field(std::string_view text);
// Text a person reads: `digits` significant digits ("7.672" for 7.672400669812757); NA / Inf as
// number_text. For terminal output and HTML, never for data files.
[[nodiscard]] std::string rounded_text(double value, int digits = 4);
// rounded_text as a sentence shows it: a real minus sign (−), ∞ / −∞ for unbounded interval ends,
// "NA" for NaN, and 0 for |value| < 1e-7 (an interval end found by bisection next to 0). The
// one number text of verdict sentences, report captions and figure labels.
[[nodiscard]] std::string people_number(double value, int digits = 3);

// "1 warning", "2 warnings"; `plural` when it is not the singular plus "s". For messages,
// headings and summaries: never "warning(s)".
[[nodiscard]] std::string count_of(std::size_t n, const std::string& singular,
                                   const std::string& plural = "");

// Text for HTML and SVG, in element content and in attributes quoted either way.
[[nodiscard]] std::string html_escape(std::string_view text);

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

// A CSV file as read: header and rows of fields (quotes removed), each row with its line.
struct CsvData {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // 1-based line where each row starts
};
struct CsvReadResult {
  bool ok = false;
  CsvData data;
  int error_line = 0;
  std::string error;
};
// RFC 4180 (quoted fields may hold commas, quotes and line breaks); a UTF-8 byte order mark and
// CRLF line ends are accepted; blank lines are skipped; every row must have the header's width.
[[nodiscard]] CsvReadResult read_csv(std::string_view bytes);

}  // namespace preylab::core
