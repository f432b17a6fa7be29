#include "core/table.hpp"

#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace preylab::core {

namespace {
// A cell of `kind` whose `field` holds `value`.
template <class Field, class Value>
Cell cell_with(Cell::Kind kind, Field Cell::*field, Value&& value) {
  Cell c;
  c.kind = kind;
  c.*field = std::forward<Value>(value);
  return c;
}
}  // namespace

Cell Cell::of(std::string value) {
  return cell_with(Kind::text, &Cell::text, std::move(value));
}
Cell Cell::of(double value) {
  return cell_with(Kind::number, &Cell::number, value);
}
Cell Cell::of_int(std::int64_t value) {
  return cell_with(Kind::integer, &Cell::integer, value);
}
Cell Cell::of_unsigned(std::uint64_t value) {
  return cell_with(Kind::unsigned_integer, &Cell::unsigned_integer, value);
}
Cell Cell::of_bool(bool value) {
  return cell_with(Kind::boolean, &Cell::boolean, value);
}
Cell Cell::of_text_or_missing(std::string value) {
  return value.empty() ? missing() : of(std::move(value));
}

std::string cell_csv(const Cell& cell) {
  switch (cell.kind) {
    case Cell::Kind::text:
      return csv_field(cell.text);
    case Cell::Kind::number:
      return number_text(cell.number);
    case Cell::Kind::integer:
      return std::to_string(cell.integer);
    case Cell::Kind::unsigned_integer:
      return std::to_string(cell.unsigned_integer);
    case Cell::Kind::boolean:
      return cell.boolean ? "TRUE" : "FALSE";
    case Cell::Kind::missing:
      return "NA";
  }
  return "NA";
}

nlohmann::ordered_json cell_json(const Cell& cell) {
  switch (cell.kind) {
    case Cell::Kind::text:
      return cell.text;
    case Cell::Kind::number:
      return std::isfinite(cell.number) ? nlohmann::ordered_json(cell.number)
                                        : nlohmann::ordered_json(nullptr);
    case Cell::Kind::integer:
      return cell.integer;
    case Cell::Kind::unsigned_integer:
      return cell.unsigned_integer;
    case Cell::Kind::boolean:
      return cell.boolean;
    case Cell::Kind::missing:
      return nullptr;
  }
  return nullptr;
}

void Table::add(std::vector<Cell> row) {
  if (row.size() != columns.size()) {
    throw std::logic_error("table row of " + std::to_string(row.size()) + " cells for " +
                           std::to_string(columns.size()) + " columns");
  }
  rows.push_back(std::move(row));
}

void write_csv(std::ostream& out, const Table& table) {
  for (std::size_t i = 0; i < table.columns.size(); ++i)
    out << (i ? "," : "") << csv_field(table.columns[i]);
  out << '\n';
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i)
      out << (i ? "," : "") << cell_csv(row[i]);
    out << '\n';
  }
}

std::string csv_text(const Table& table) {
  std::ostringstream out;
  write_csv(out, table);
  return out.str();
}

nlohmann::ordered_json rows_json(const Table& table) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& row : table.rows) {
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < row.size(); ++i)
      object[table.columns[i]] = cell_json(row[i]);
    rows.push_back(std::move(object));
  }
  return rows;
}

CsvReadResult read_csv(std::string_view bytes) {
  CsvReadResult result;
  auto parsed = parse_csv(bytes);
  if (parsed) {
    result.ok = true;
    result.data = std::move(*parsed);
  } else {
    result.error_line = parsed.errors().front().where.line;
    result.error = parsed.errors().front().message;
  }
  return result;
}

}  // namespace preylab::core
