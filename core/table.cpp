#include "core/table.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace preylab::core {

std::string number_text(double value) {
  if (std::isnan(value))
    return "NA";
  if (std::isinf(value))
    return value > 0 ? "Inf" : "-Inf";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("NA");
}

std::string csv_field(std::string_view text) {
  const bool blank_end = !text.empty() && (text.front() == ' ' || text.back() == ' ' ||
                                           text.front() == '\t' || text.back() == '\t');
  if (text.find_first_of(",\"\r\n") == std::string_view::npos && !blank_end && text != "NA")
    return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"')
      quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string count_of(std::size_t n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + ' ' + (n == 1 ? singular : (plural.empty() ? singular + "s" : plural));
}

std::string rounded_text(double value, int digits) {
  if (!std::isfinite(value))
    return number_text(value);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string people_number(double value, int digits) {
  if (std::isinf(value))
    return value > 0 ? "∞" : "−∞";
  if (std::abs(value) < 1e-7)
    value = 0.0;
  std::string text = rounded_text(value, digits);
  if (!text.empty() && text.front() == '-')
    text = "−" + text.substr(1);  // a real minus sign for people
  return text;
}

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Cell Cell::of(std::string value) {
  Cell c;
  c.kind = Kind::text;
  c.text = std::move(value);
  return c;
}
Cell Cell::of(double value) {
  Cell c;
  c.kind = Kind::number;
  c.number = value;
  return c;
}
Cell Cell::of_int(std::int64_t value) {
  Cell c;
  c.kind = Kind::integer;
  c.integer = value;
  return c;
}
Cell Cell::of_unsigned(std::uint64_t value) {
  Cell c;
  c.kind = Kind::unsigned_integer;
  c.unsigned_integer = value;
  return c;
}
Cell Cell::of_bool(bool value) {
  Cell c;
  c.kind = Kind::boolean;
  c.boolean = value;
  return c;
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
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF")
    bytes.remove_prefix(3);  // UTF-8 byte order mark
  std::vector<std::vector<std::string>> records;
  std::vector<int> record_lines;
  std::vector<std::string> record;
  std::string field;
  bool in_quotes = false;
  bool field_was_quoted = false;
  bool record_has_content = false;
  int line = 1;
  int record_line = 1;
  const auto end_field = [&] {
    record.push_back(std::move(field));
    field.clear();
    field_was_quoted = false;
  };
  const auto end_record = [&] {
    end_field();
    // A blank line (one empty, unquoted field) is skipped.
    if (record_has_content || record.size() > 1 || !record.front().empty()) {
      records.push_back(std::move(record));
      record_lines.push_back(record_line);
    }
    record.clear();
    record_has_content = false;
  };
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < bytes.size() && bytes[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n')
          ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && field.empty() && !field_was_quoted) {
      in_quotes = true;
      field_was_quoted = true;
      record_has_content = true;
    } else if (c == ',') {
      end_field();
      record_has_content = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < bytes.size() && bytes[i + 1] == '\n')
        ++i;
      end_record();
      ++line;
      record_line = line;
    } else {
      if (field_was_quoted) {
        result.error_line = line;
        result.error = "text after a closing quote (a quote inside a field is written \"\")";
        return result;
      }
      field += c;
    }
  }
  if (in_quotes) {
    result.error_line = record_line;
    result.error = "a quoted field is never closed";
    return result;
  }
  if (!field.empty() || !record.empty() || record_has_content)
    end_record();
  if (records.empty()) {
    result.error = "empty table: no header row";
    return result;
  }
  result.data.header = std::move(records.front());
  for (std::size_t r = 1; r < records.size(); ++r) {
    if (records[r].size() != result.data.header.size()) {
      result.error_line = record_lines[r];
      result.error = "expected " + std::to_string(result.data.header.size()) +
                     " fields (as the header), found " + std::to_string(records[r].size());
      return result;
    }
    result.data.rows.push_back(std::move(records[r]));
    result.data.lines.push_back(record_lines[r]);
  }
  result.ok = true;
  return result;
}

}  // namespace preylab::core
