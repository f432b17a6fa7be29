#pragma once
// Internal helpers shared by the text parsers: a buffered line reader over an istream, a field
// cursor that tracks columns, locale-independent number parsing, and a diagnostic sink.
// Not part of the public API (formats.hpp is).
#include <charconv>
#include <cstdint>
#include <functional>
#include <istream>
#include <optional>
#include <set>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostic.hpp"
#include "core/model.hpp"
#include "core/sha256.hpp"
#include "parsers/formats.hpp"

namespace preylab::parsers::detail {

class DiagnosticSink;

// Read-only istream buffer over bytes already in memory, so each file is read from disk once
// and parsed without a copy (std::istringstream would copy the string). A parser that sees one
// can size its vectors exactly (count_remaining_lines) instead of growing them.
class MemoryStreambuf : public std::streambuf {
 public:
  explicit MemoryStreambuf(std::string_view bytes) {
    char* begin = const_cast<char*>(bytes.data());  // NOLINT: get area is never written
    setg(begin, begin, begin + bytes.size());
  }
  [[nodiscard]] std::string_view remaining() const {
    return std::string_view(gptr(), static_cast<std::size_t>(egptr() - gptr()));
  }
};

// Read-only istream buffer over an open file, read in 1 MiB pieces up to `size` bytes (the
// size fstat reported) and hashed as it goes: load_inputs parses a large file straight from
// disk with it, so the file's bytes are never all in memory. The descriptor stays the caller's.
class FileStreambuf : public std::streambuf {
 public:
  FileStreambuf(int fd, std::uint64_t size);
  ~FileStreambuf() override;
  FileStreambuf(const FileStreambuf&) = delete;
  FileStreambuf& operator=(const FileStreambuf&) = delete;
  // Bytes not handed out yet (buffered or still on disk, up to `size`).
  [[nodiscard]] std::uint64_t remaining() const;
  // Reads (and hashes) what the parser left unread. False when a read failed or the file holds
  // more bytes than `size` (it grew while it was read).
  [[nodiscard]] bool finish();
  [[nodiscard]] int read_error() const { return error_; }  // errno of a failed read; 0 if none
  [[nodiscard]] std::string sha256_hex();                  // after finish()

 protected:
  int_type underflow() override;

 private:
  int fd_;
  std::uint64_t size_;
  std::uint64_t read_ = 0;
  int error_ = 0;
  std::vector<char> buffer_;
  core::Sha256 hash_;
};

// Reads an istream in large chunks and hands out lines as views into its buffer (valid until
// the next call). Strips a UTF-8 BOM at the start and the CR of CRLF line ends. Hand-written
// instead of std::getline because getline copies every line and is the bottleneck of the
// simulator-log benchmark.
class LineReader {
 public:
  // With a sink, every line is checked to be valid UTF-8 (error `text-invalid-utf8` at
  // file:line:column); the line is still handed out so that parsing goes on.
  LineReader(std::istream& in, const Progress& progress, DiagnosticSink* sink = nullptr);
  // False at the end of the input or when the progress callback cancelled.
  bool next(std::string_view& line);
  [[nodiscard]] int line_number() const { return line_number_; }
  [[nodiscard]] bool cancelled() const { return cancelled_; }
  [[nodiscard]] std::uint64_t bytes_done() const { return bytes_done_; }
  // Lines not handed out yet: exact when the stream reads a MemoryStreambuf (as load_inputs
  // does for small files), else the buffered lines plus the bytes left / `bytes_per_line`
  // (an upper bound when `bytes_per_line` is the shortest line). Used to reserve event vectors
  // once: growing one of millions doubles the peak memory, while reserved pages that are never
  // written cost no memory.
  [[nodiscard]] std::uint64_t remaining_lines(std::uint64_t bytes_per_line) const;
  // Bytes read from the stream but not handed out as lines yet.
  [[nodiscard]] std::uint64_t buffered_bytes() const { return end_ - begin_; }
  // Length (in characters) of the last line handed out, for "end of line" positions.
  [[nodiscard]] int last_line_length() const { return last_line_length_; }

 private:
  bool fill();

  std::istream& in_;
  const Progress& progress_;
  DiagnosticSink* sink_ = nullptr;
  std::string buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  bool cancelled_ = false;
  bool first_line_ = true;
  int line_number_ = 0;
  int last_line_length_ = 0;
  std::uint64_t bytes_done_ = 0;
};

struct Field {
  std::string_view text;
  int column = 0;  // 1-based
};

// Splits a line into blank-separated (space or tab) fields, tracking columns.
class FieldCursor {
 public:
  explicit FieldCursor(std::string_view line) : line_(line) {}
  std::optional<Field> next();
  // Everything after the current position with leading blanks and trailing blanks removed.
  Field rest();
  [[nodiscard]] bool at_end();
  [[nodiscard]] int column() const { return static_cast<int>(pos_) + 1; }

 private:
  void skip_blanks();
  std::string_view line_;
  std::size_t pos_ = 0;
};

[[nodiscard]] std::string_view trim(std::string_view text);
[[nodiscard]] bool is_blank(std::string_view line);
// An id (strategy, instance): non-empty, no blanks, no control characters (so that every
// format, including CSV, writes it back unchanged).
[[nodiscard]] bool is_identifier(std::string_view text);

// `text` quoted for a message: at most 40 characters, non-printable bytes as \xNN.
[[nodiscard]] std::string quote_text(std::string_view text);

// Whole-field integer parse (no sign for unsigned types, no spaces).
template <class T>
[[nodiscard]] bool parse_integer(std::string_view text, T& out) {
  if (text.empty())
    return false;
  const char* first = text.data();
  const char* last = first + text.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}
// Whole-field finite double (rejects nan, inf and hex floats).
[[nodiscard]] bool parse_finite_double(std::string_view text, double& out);
// Non-negative seconds with at most 3 decimals ("3600", "12.5") to exact milliseconds.
[[nodiscard]] bool parse_seconds_ms(std::string_view text, core::Millis& out);

// Shortest text that round-trips the double (std::to_chars), locale-independent.
[[nodiscard]] std::string format_double(double value);
// Milliseconds as seconds, without trailing zeros: 3600000 -> "3600", 12500 -> "12.5".
[[nodiscard]] std::string format_seconds(core::Millis ms);
[[nodiscard]] std::string format_fixed1(double value);  // 1 decimal, e.g. "-37.5"

// Collects diagnostics for one file. Stores at most kMaxStored of each severity so that a
// pathological input cannot produce megabytes of messages; the rest are counted and summarized
// by finish().
class DiagnosticSink {
 public:
  static constexpr int kMaxStored = 100;
  DiagnosticSink(std::vector<core::Diagnostic>& out, std::string file)
      : out_(out), file_(std::move(file)) {}
  void error(int line, int column, std::string code, std::string message);
  void warning(int line, int column, std::string code, std::string message);
  // A labelled fact of the input (e.g. records lost in an RCX download): never rejects.
  void note(int line, int column, std::string code, std::string message);
  [[nodiscard]] bool has_error() const { return errors_ > 0; }
  // True once so many errors were found that parsing should stop.
  [[nodiscard]] bool saturated() const { return errors_ > kMaxStored; }
  [[nodiscard]] const std::string& file() const { return file_; }
  void finish();  // appends "N more ... omitted" notes
  // Warnings and notes stored so far (copied into Run::warnings).
  [[nodiscard]] std::vector<core::Diagnostic> warnings() const;

 private:
  void add(core::Severity severity, int line, int column, std::string code, std::string message);
  std::vector<core::Diagnostic>& out_;
  std::string file_;
  int errors_ = 0;
  int warnings_ = 0;
  int notes_ = 0;
};

// Sorts events by (t_ms, robot), keeping the file order of equal keys; a no-op pass when the
// events are already in order (the usual case, and the benchmark's hot path).
void sort_events(std::vector<core::Event>& events);

// Outcome of checking a file's first line against a magic and a version.
// Reports `unknown-format` or `unsupported-version` and returns false when it does not match.
[[nodiscard]] bool expect_magic(std::string_view line, int line_number, std::string_view magic,
                                std::string_view format_name, DiagnosticSink& sink);

// Reads up to the first non-blank line and checks it with expect_magic. False (with an error:
// unknown-format, empty-file or cancelled) when the input does not start with the magic line.
[[nodiscard]] bool read_magic_line(LineReader& reader, std::string_view magic,
                                   std::string_view format_name, DiagnosticSink& sink);

// Line (1-based) of the `occurrence`-th (0-based) event row equal to `event` (time, robot,
// kind) in a simulator log / event CSV; 0 when not found. Used only to position semantic
// findings, so a rescan of the bytes costs nothing on the accepted path.
[[nodiscard]] int find_simlog_event_line(std::string_view bytes, const core::Event& event,
                                         int occurrence);
[[nodiscard]] int find_events_csv_line(std::string_view bytes, const core::Event& event,
                                       int occurrence);
// Line (1-based) of the `occurrence`-th prey line of an instance file with this time and
// position; 0 when not found (positions semantic findings of an instance).
[[nodiscard]] int find_instance_prey_line(std::string_view bytes, const core::Prey& prey,
                                          int occurrence);
// A header key seen for the first time; else `duplicate-key` at (line, column) and false.
[[nodiscard]] bool first_header_key(std::set<std::string, std::less<>>& seen, std::string_view key,
                                    int line, int column, DiagnosticSink& sink);
// `missing-value` (nothing after the key) or `code` for a header value that is not `what`.
void bad_header_value(DiagnosticSink& sink, int line, const Field& value, std::string_view key,
                      const std::string& what, const char* code);
// Calls `row(line_number, cursor)` for every non-blank line after the first line whose first
// field is `marker` ("events", "prey"), until it returns true; returns that line, else 0.
[[nodiscard]] int find_row_after(std::string_view bytes, std::string_view marker,
                                 const std::function<bool(FieldCursor& cursor)>& row);

}  // namespace preylab::parsers::detail
