#include "core/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace preylab::core {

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

int csv_column(const std::vector<std::string>& header, std::string_view name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

namespace {

// Splits the bytes into records of fields; the state machine of RFC 4180. Hand-written: none of
// the project's libraries reads CSV, and the reader must report the line of a malformed record.
class CsvSplitter {
 public:
  CsvSplitter(std::string_view bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}

  // Every record with its first line, or the diagnostic of the first malformed one.
  Expected<std::vector<std::pair<int, std::vector<std::string>>>> split() {
    for (std::size_t i = 0; i < bytes_.size(); ++i) {
      const char c = bytes_[i];
      if (in_quotes_) {
        quoted_char(c, i);
        continue;
      }
      if (c == '"' && field_.empty() && !field_was_quoted_) {
        in_quotes_ = true;
        field_was_quoted_ = true;
        record_has_content_ = true;
      } else if (c == ',') {
        end_field();
        record_has_content_ = true;
      } else if (c == '\n' || c == '\r') {
        if (c == '\r' && i + 1 < bytes_.size() && bytes_[i + 1] == '\n')
          ++i;
        end_record();
        ++line_;
        record_line_ = line_;
      } else {
        if (field_was_quoted_)
          return error(line_, "text after a closing quote (a quote inside a field is written \"\")",
                       "csv-quote");
        field_ += c;
      }
    }
    if (in_quotes_)
      return error(record_line_, "a quoted field is never closed", "csv-unclosed");
    if (!field_.empty() || !record_.empty() || record_has_content_)
      end_record();
    return std::move(records_);
  }

 private:
  void quoted_char(char c, std::size_t& i) {
    if (c == '"') {
      if (i + 1 < bytes_.size() && bytes_[i + 1] == '"') {
        field_ += '"';
        ++i;
      } else {
        in_quotes_ = false;
      }
      return;
    }
    if (c == '\n')
      ++line_;
    field_ += c;
  }
  void end_field() {
    record_.push_back(std::move(field_));
    field_.clear();
    field_was_quoted_ = false;
  }
  void end_record() {
    end_field();
    // A blank line (one empty, unquoted field) is skipped.
    if (record_has_content_ || record_.size() > 1 || !record_.front().empty())
      records_.emplace_back(record_line_, std::move(record_));
    record_.clear();
    record_has_content_ = false;
  }
  [[nodiscard]] std::vector<Diagnostic> error(int line, std::string message,
                                              std::string code) const {
    return {Diagnostic{Severity::error, {file_, line, 0}, std::move(code), std::move(message)}};
  }

  std::string_view bytes_;
  std::string file_;
  std::vector<std::pair<int, std::vector<std::string>>> records_;
  std::vector<std::string> record_;
  std::string field_;
  bool in_quotes_ = false;
  bool field_was_quoted_ = false;
  bool record_has_content_ = false;
  int line_ = 1;
  int record_line_ = 1;
};

}  // namespace

Expected<CsvData> parse_csv(std::string_view bytes, const std::string& file) {
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF")
    bytes.remove_prefix(3);  // UTF-8 byte order mark
  auto records = CsvSplitter(bytes, file).split();
  if (!records)
    return records.take_diagnostics();
  if (records->empty())
    return Expected<CsvData>::failure(
        {Severity::error, {file, 0, 0}, "csv-empty", "empty table: no header row"});
  CsvData data;
  data.header = std::move(records->front().second);
  data.header_line = records->front().first;
  for (std::size_t r = 1; r < records->size(); ++r) {
    auto& [line, fields] = (*records)[r];
    if (fields.size() != data.header.size()) {
      return Expected<CsvData>::failure({Severity::error,
                                         {file, line, 0},
                                         "csv-width",
                                         "expected " + std::to_string(data.header.size()) +
                                             " fields (as the header), found " +
                                             std::to_string(fields.size())});
    }
    data.rows.push_back(std::move(fields));
    data.lines.push_back(line);
  }
  return data;
}

std::optional<double> number_field(std::string_view text) {
  if (text.empty() || text == "NA")
    return std::numeric_limits<double>::quiet_NaN();
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

namespace {
std::string_view trim_blanks(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
    text.remove_suffix(1);
  return text;
}
}  // namespace

Expected<NumberTable> parse_number_table(std::string_view bytes, const std::string& file,
                                         std::string_view id_column) {
  auto csv = parse_csv(bytes, file);
  if (!csv)
    return csv.take_diagnostics();
  const int header_line = csv->header_line;
  const bool has_ids = !csv->header.empty() && trim_blanks(csv->header.front()) == id_column;
  const std::size_t first_value = has_ids ? 1 : 0;
  NumberTable table;
  for (std::size_t c = first_value; c < csv->header.size(); ++c) {
    const std::string_view name = trim_blanks(csv->header[c]);
    if (name.empty())
      return input_error({file, header_line, 0}, "table-empty-name",
                         "empty column name in column " + std::to_string(c + 1));
    table.columns.emplace_back(name);
  }
  if (table.columns.empty())
    return input_error({file, header_line, 0}, "table-no-columns", "no value columns");
  for (std::size_t r = 0; r < csv->rows.size(); ++r) {
    const auto& fields = csv->rows[r];
    std::vector<double> row;
    for (std::size_t c = first_value; c < fields.size(); ++c) {
      const std::string_view text = trim_blanks(fields[c]);
      const auto value = number_field(text);
      if (!value)
        return input_error({file, csv->lines[r], 0}, "bad-number",
                           "column " + std::to_string(c + 1) + ": '" + std::string(text) +
                               "' is not a number (empty or NA mean missing)");
      row.push_back(*value);
    }
    table.row_ids.push_back(has_ids ? std::string(trim_blanks(fields.front()))
                                    : std::to_string(r + 1));
    table.rows.push_back(std::move(row));
  }
  if (table.rows.empty())
    return input_error({file, header_line, 0}, "table-no-rows", "no rows after the header");
  return table;
}

}  // namespace preylab::core
