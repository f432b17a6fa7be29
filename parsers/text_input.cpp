#include "parsers/text_input.hpp"

#include "core/table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

#include <unistd.h>

#include <cerrno>

#include "core/run_checks.hpp"

namespace preylab::parsers::detail {

namespace {
constexpr std::size_t kChunkBytes = 1 << 16;  // 64 KiB per read
constexpr std::string_view kBom = "\xEF\xBB\xBF";

// True when every byte is ASCII: eight bytes at a time, the hot path of every text parser.
bool all_ascii(std::string_view text) {
  std::size_t i = 0;
  for (; i + 8 <= text.size(); i += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, text.data() + i, 8);
    if ((word & 0x8080808080808080ULL) != 0)
      return false;
  }
  for (; i < text.size(); ++i) {
    if (static_cast<unsigned char>(text[i]) >= 0x80)
      return false;
  }
  return true;
}
}  // namespace

LineReader::LineReader(std::istream& in, const Progress& progress, DiagnosticSink* sink)
    : in_(in), progress_(progress), sink_(sink) {
  buffer_.resize(kChunkBytes);
}

bool LineReader::fill() {
  if (eof_ || cancelled_)
    return false;
  // Move the unread tail to the front, grow when one line fills the whole buffer.
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size())
    buffer_.resize(buffer_.size() * 2);
  in_.read(buffer_.data() + end_, static_cast<std::streamsize>(buffer_.size() - end_));
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (got == 0 || !in_)
    eof_ = true;
  end_ += got;
  bytes_done_ += got;
  if (progress_ && got > 0 && !progress_(bytes_done_)) {
    cancelled_ = true;
    return false;
  }
  return got > 0;
}

FileStreambuf::FileStreambuf(int fd, std::uint64_t size)
    : fd_(fd), size_(size), buffer_(std::size_t{1} << 20) {}
FileStreambuf::~FileStreambuf() = default;

std::uint64_t FileStreambuf::remaining() const {
  return static_cast<std::uint64_t>(egptr() - gptr()) + (size_ - read_);
}

FileStreambuf::int_type FileStreambuf::underflow() {
  if (gptr() < egptr())
    return traits_type::to_int_type(*gptr());
  if (read_ >= size_ || error_ != 0)
    return traits_type::eof();
  const std::size_t want =
      static_cast<std::size_t>(std::min<std::uint64_t>(buffer_.size(), size_ - read_));
  ssize_t got = 0;
  do {
    got = ::read(fd_, buffer_.data(), want);
  } while (got < 0 && errno == EINTR);
  if (got < 0) {
    error_ = errno;
    return traits_type::eof();
  }
  if (got == 0) {
    size_ = read_;  // the file shrank: finish() reports it through the size check
    return traits_type::eof();
  }
  const auto bytes = static_cast<std::size_t>(got);
  hash_.update(std::string_view(buffer_.data(), bytes));
  read_ += bytes;
  setg(buffer_.data(), buffer_.data(), buffer_.data() + bytes);
  return traits_type::to_int_type(*gptr());
}

bool FileStreambuf::finish() {
  const std::uint64_t expected = size_;
  while (underflow() != traits_type::eof())
    setg(egptr(), egptr(), egptr());
  if (error_ != 0 || read_ != expected)
    return false;
  char probe = 0;  // one more byte means the file grew after fstat
  ssize_t got = 0;
  do {
    got = ::read(fd_, &probe, 1);
  } while (got < 0 && errno == EINTR);
  return got == 0;
}

std::string FileStreambuf::sha256_hex() {
  return hash_.hex();
}

std::uint64_t LineReader::remaining_lines(std::uint64_t bytes_per_line) const {
  const auto count_newlines = [](std::string_view text) {
    return static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  };
  std::uint64_t lines =
      count_newlines(std::string_view(buffer_.data() + begin_, end_ - begin_)) + 1;
  std::streambuf* source = in_.rdbuf();
  if (const auto* memory = dynamic_cast<const MemoryStreambuf*>(source)) {
    lines += count_newlines(memory->remaining());
  } else if (const auto* file = dynamic_cast<const FileStreambuf*>(source)) {
    lines += file->remaining() / bytes_per_line;
  } else if (source != nullptr) {
    const std::streamsize pending = source->in_avail();
    lines += static_cast<std::uint64_t>(std::max<std::streamsize>(pending, 0)) / bytes_per_line;
  }
  return lines;
}

bool LineReader::next(std::string_view& line) {
  if (cancelled_)
    return false;
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    std::size_t length = 0;
    if (newline != nullptr) {
      length = static_cast<std::size_t>(newline - start);
      begin_ += length + 1;
    } else if (!fill()) {
      if (cancelled_ || begin_ == end_)
        return false;
      // Last line without a terminating newline.
      length = end_ - begin_;
      start = buffer_.data() + begin_;
      begin_ = end_;
    } else {
      continue;
    }
    line = std::string_view(start, length);
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    if (first_line_) {
      first_line_ = false;
      if (line.substr(0, kBom.size()) == kBom)
        line.remove_prefix(kBom.size());
    }
    ++line_number_;
    last_line_length_ = static_cast<int>(std::min<std::size_t>(line.size(), 1'000'000));
    std::size_t bad = 0;
    if (sink_ != nullptr && !all_ascii(line) && !core::is_valid_utf8(line, &bad)) {
      constexpr char kHex[] = "0123456789abcdef";
      const auto byte = static_cast<unsigned char>(line[bad]);
      sink_->error(line_number_, static_cast<int>(std::min<std::size_t>(bad, 1'000'000)) + 1,
                   "text-invalid-utf8",
                   std::string("expected UTF-8 text, found the byte \\x") + kHex[byte >> 4] +
                       kHex[byte & 0xF] + " (convert the file to UTF-8)");
    }
    return true;
  }
}

void FieldCursor::skip_blanks() {
  while (pos_ < line_.size() && (line_[pos_] == ' ' || line_[pos_] == '\t'))
    ++pos_;
}

bool FieldCursor::at_end() {
  skip_blanks();
  return pos_ >= line_.size();
}

std::optional<Field> FieldCursor::next() {
  skip_blanks();
  if (pos_ >= line_.size())
    return std::nullopt;
  const std::size_t start = pos_;
  while (pos_ < line_.size() && line_[pos_] != ' ' && line_[pos_] != '\t')
    ++pos_;
  return Field{line_.substr(start, pos_ - start), static_cast<int>(start) + 1};
}

Field FieldCursor::rest() {
  skip_blanks();
  const std::size_t start = pos_;
  pos_ = line_.size();
  return Field{trim(line_.substr(start)), static_cast<int>(start) + 1};
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  return text;
}

bool is_blank(std::string_view line) {
  return trim(line).empty();
}

bool is_identifier(std::string_view text) {
  return !text.empty() && std::none_of(text.begin(), text.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return byte <= 0x20 || byte == 0x7F;
  });
}

std::string quote_text(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "\"";
  const std::size_t shown = std::min(text.size(), kMaxShown);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x20 || byte == 0x7F || byte >= 0x80 || byte == '"' || byte == '\\') {
      if (byte >= 0x80 || byte < 0x20 || byte == 0x7F) {
        constexpr char kHex[] = "0123456789abcdef";
        out += "\\x";
        out += kHex[byte >> 4];
        out += kHex[byte & 0xF];
      } else {
        out += '\\';
        out += static_cast<char>(byte);
      }
    } else {
      out += static_cast<char>(byte);
    }
  }
  if (text.size() > kMaxShown)
    out += "...";
  out += '"';
  return out;
}

bool parse_finite_double(std::string_view text, double& out) {
  if (text.empty())
    return false;
  // from_chars accepts "inf"/"nan"; insist on a digit or a sign/point followed by one.
  const char first = text.front();
  if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '-' || first == '.')) {
    return false;
  }
  const char* begin = text.data();
  const char* end = begin + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, out, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

bool parse_seconds_ms(std::string_view text, core::Millis& out) {
  // Digits first: "-0.5" must not read as 500 ms (from_chars takes "-0" as zero).
  if (text.empty() || text.front() < '0' || text.front() > '9')
    return false;
  const std::size_t point = text.find('.');
  const std::string_view whole = text.substr(0, point);
  std::int64_t seconds = 0;
  if (!parse_integer(whole, seconds) || seconds < 0)
    return false;
  // Limit so that seconds * 1000 cannot overflow (≈ 292 million years).
  if (seconds > std::numeric_limits<std::int64_t>::max() / 1000 - 1)
    return false;
  std::int64_t fraction_ms = 0;
  if (point != std::string_view::npos) {
    const std::string_view fraction = text.substr(point + 1);
    if (fraction.empty() || fraction.size() > 3)
      return false;
    for (const char c : fraction) {
      if (c < '0' || c > '9')
        return false;
    }
    std::int64_t digits = 0;
    if (!parse_integer(fraction, digits))
      return false;
    for (std::size_t i = fraction.size(); i < 3; ++i)
      digits *= 10;
    fraction_ms = digits;
  }
  out = seconds * 1000 + fraction_ms;
  return true;
}

std::string format_double(double value) {
  return core::number_text(value);
}

std::string format_seconds(core::Millis ms) {
  const bool negative = ms < 0;
  const std::uint64_t magnitude =
      negative ? 0 - static_cast<std::uint64_t>(ms) : static_cast<std::uint64_t>(ms);
  // Appends only: GCC 12 -O3 reports a false -Wrestrict on `"-" + std::to_string(...)`.
  std::string out;
  if (negative)
    out += '-';
  out += std::to_string(magnitude / 1000);
  const auto fraction = static_cast<unsigned>(magnitude % 1000);
  if (fraction != 0) {
    const char digits[3] = {static_cast<char>('0' + fraction / 100),
                            static_cast<char>('0' + fraction / 10 % 10),
                            static_cast<char>('0' + fraction % 10)};
    std::size_t length = 3;
    while (digits[length - 1] == '0')
      --length;
    out += '.';
    out.append(digits, length);
  }
  return out;
}

std::string format_fixed1(double value) {
  // Fixed notation of the largest finite double needs 309 integer digits: size the buffer for
  // every finite value, so a huge (out-of-arena) coordinate still round-trips.
  char buffer[400];
  auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 1);
  std::string text = ec == std::errc() ? std::string(buffer, end) : std::string("nan");
  if (text == "-0.0")
    text = "0.0";  // one canonical zero, so the content hash is stable
  return text;
}

void DiagnosticSink::add(core::Severity severity, int line, int column, std::string code,
                         std::string message) {
  int& count = severity == core::Severity::error     ? errors_
               : severity == core::Severity::warning ? warnings_
                                                     : notes_;
  ++count;
  if (count > kMaxStored)
    return;
  out_.push_back(core::Diagnostic{severity, core::SourcePosition{file_, line, column},
                                  std::move(code), std::move(message)});
}

void DiagnosticSink::error(int line, int column, std::string code, std::string message) {
  add(core::Severity::error, line, column, std::move(code), std::move(message));
}

void DiagnosticSink::warning(int line, int column, std::string code, std::string message) {
  add(core::Severity::warning, line, column, std::move(code), std::move(message));
}

void DiagnosticSink::note(int line, int column, std::string code, std::string message) {
  add(core::Severity::note, line, column, std::move(code), std::move(message));
}

void DiagnosticSink::finish() {
  if (errors_ > kMaxStored) {
    out_.push_back(core::Diagnostic{core::Severity::error, core::SourcePosition{file_, 0, 0},
                                    "too-many-errors",
                                    "stopped after " + std::to_string(kMaxStored) +
                                        " errors; the file is not in a known format"});
  }
  if (warnings_ > kMaxStored) {
    out_.push_back(core::Diagnostic{
        core::Severity::warning, core::SourcePosition{file_, 0, 0}, "too-many-warnings",
        std::to_string(warnings_ - kMaxStored) + " more warnings not shown"});
  }
  if (notes_ > kMaxStored) {
    out_.push_back(core::Diagnostic{core::Severity::note, core::SourcePosition{file_, 0, 0},
                                    "too-many-notes",
                                    std::to_string(notes_ - kMaxStored) + " more notes not shown"});
  }
}

std::vector<core::Diagnostic> DiagnosticSink::warnings() const {
  std::vector<core::Diagnostic> result;
  for (const auto& d : out_) {
    if (d.severity != core::Severity::error && d.where.file == file_)
      result.push_back(d);
  }
  return result;
}

void sort_events(std::vector<core::Event>& events) {
  const auto before = [](const core::Event& a, const core::Event& b) {
    return a.t_ms != b.t_ms ? a.t_ms < b.t_ms : a.robot < b.robot;
  };
  if (!std::is_sorted(events.begin(), events.end(), before)) {
    std::stable_sort(events.begin(), events.end(), before);
  }
}

bool read_magic_line(LineReader& reader, std::string_view magic, std::string_view format_name,
                     DiagnosticSink& sink) {
  std::string_view line;
  while (reader.next(line)) {
    if (!is_blank(line))
      return expect_magic(line, reader.line_number(), magic, format_name, sink);
  }
  if (reader.cancelled()) {
    sink.error(reader.line_number(), 0, "cancelled", "parse cancelled");
  } else if (!sink.has_error()) {
    sink.error(reader.line_number(), 0, "empty-file",
               "expected \"" + std::string(magic) + " 1\", found an empty file");
  }
  return false;
}

bool expect_magic(std::string_view line, int line_number, std::string_view magic,
                  std::string_view format_name, DiagnosticSink& sink) {
  FieldCursor cursor(line);
  const std::string expected = "expected the first line \"" + std::string(magic) + " 1\"";
  // The magic may itself contain blanks ("# preylab-simlog"): compare field by field.
  FieldCursor magic_cursor(magic);
  while (auto want = magic_cursor.next()) {
    auto got = cursor.next();
    if (!got || got->text != want->text) {
      sink.error(line_number, got ? got->column : 1, "unknown-format",
                 expected + " of a " + std::string(format_name) + ", found " + quote_text(line));
      return false;
    }
  }
  auto version = cursor.next();
  int number = 0;
  if (!version || !parse_integer(version->text, number)) {
    sink.error(line_number, version ? version->column : cursor.column(), "bad-version",
               "expected a format version number after \"" + std::string(magic) + "\", found " +
                   (version ? quote_text(version->text) : std::string("end of line")));
    return false;
  }
  if (number != 1) {
    sink.error(line_number, version->column, "unsupported-version",
               std::string(format_name) + " version " + std::to_string(number) +
                   " is not supported; this preylab reads version 1");
    return false;
  }
  if (auto extra = cursor.next()) {
    sink.error(line_number, extra->column, "garbled-line",
               "expected end of line after the version, found " + quote_text(extra->text));
    return false;
  }
  return true;
}

int find_row_after(std::string_view bytes, std::string_view marker,
                   const std::function<bool(FieldCursor& cursor)>& row) {
  int line_number = 0;
  bool after_marker = false;
  std::size_t start = 0;
  while (start < bytes.size()) {
    std::size_t end = bytes.find('\n', start);
    if (end == std::string_view::npos)
      end = bytes.size();
    const std::string_view line = bytes.substr(start, end - start);
    start = end + 1;
    ++line_number;
    FieldCursor cursor(line);
    if (!after_marker) {
      auto first = cursor.next();
      after_marker = first && first->text == marker;
      continue;
    }
    if (is_blank(line))
      continue;
    if (row(cursor))
      return line_number;
  }
  return 0;
}

bool first_header_key(std::set<std::string, std::less<>>& seen, std::string_view key, int line,
                      int column, DiagnosticSink& sink) {
  if (seen.count(key) != 0) {
    sink.error(line, column, "duplicate-key", "header key " + quote_text(key) + " given twice");
    return false;
  }
  seen.emplace(key);
  return true;
}

void bad_header_value(DiagnosticSink& sink, int line, const Field& value, std::string_view key,
                      const std::string& what, const char* code) {
  sink.error(line, value.column, value.text.empty() ? "missing-value" : code,
             "expected " + what + " after \"" + std::string(key) + "\", found " +
                 (value.text.empty() ? std::string("end of line") : quote_text(value.text)));
}

}  // namespace preylab::parsers::detail
