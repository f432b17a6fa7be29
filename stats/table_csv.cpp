#include "stats/table_csv.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

namespace preylab::stats {
namespace {

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
    text = text.substr(1, text.size() - 2);
  }
  return text;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos)
      break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

BlockTableResult read_block_table(std::istream& in) {
  BlockTableResult result;
  auto fail = [&](int line, std::string message) {
    result.ok = false;
    result.error_line = line;
    result.error = std::move(message);
    return result;
  };
  std::string line;
  int line_number = 0;
  std::vector<std::string_view> header;
  std::string header_line;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      line.erase(0, 3);  // UTF-8 byte order mark
    }
    if (!trim(line).empty())
      break;
  }
  if (trim(line).empty())
    return fail(0, "empty table: no header row");
  header_line = line;
  header = split_fields(header_line);
  const bool has_block_column = header.front() == "block";
  const std::size_t first_value = has_block_column ? 1 : 0;
  for (std::size_t c = first_value; c < header.size(); ++c) {
    if (header[c].empty()) {
      return fail(line_number, "empty treatment name in column " + std::to_string(c + 1));
    }
    result.table.treatments.emplace_back(header[c]);
  }
  if (result.table.treatments.empty())
    return fail(line_number, "no treatment columns");
  const int header_line_number = line_number;

  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty())
      continue;
    const auto fields = split_fields(line);
    if (fields.size() != header.size()) {
      return fail(line_number, "expected " + std::to_string(header.size()) + " fields, found " +
                                   std::to_string(fields.size()));
    }
    std::vector<double> row;
    for (std::size_t c = first_value; c < fields.size(); ++c) {
      const std::string_view cell = fields[c];
      if (cell.empty() || cell == "NA") {
        row.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      double value = 0.0;
      const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (error != std::errc{} || end != cell.data() + cell.size() || !std::isfinite(value)) {
        return fail(line_number, "column " + std::to_string(c + 1) + ": '" + std::string(cell) +
                                     "' is not a number (empty or NA mean missing)");
      }
      row.push_back(value);
    }
    result.table.block_ids.push_back(has_block_column ? std::string(fields.front())
                                                      : std::to_string(rows.size() + 1));
    rows.push_back(std::move(row));
  }
  if (rows.empty())
    return fail(header_line_number, "no block rows after the header");
  const auto k = static_cast<Eigen::Index>(result.table.treatments.size());
  result.table.values.resize(static_cast<Eigen::Index>(rows.size()), k);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (Eigen::Index c = 0; c < k; ++c) {
      result.table.values(static_cast<Eigen::Index>(r), c) = rows[r][static_cast<std::size_t>(c)];
    }
  }
  result.ok = true;
  return result;
}

}  // namespace preylab::stats
