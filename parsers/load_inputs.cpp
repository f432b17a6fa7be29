// load_inputs(): files and folders -> one checked ImportBatch. See load_inputs.hpp.
#include "parsers/load_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <streambuf>
#include <system_error>
#include <utility>
#include <variant>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/run_checks.hpp"
#include "core/sha256.hpp"
#include "core/version.hpp"
#include "parsers/text_input.hpp"

namespace preylab::parsers {

namespace fs = std::filesystem;
using detail::quote_text;

namespace {

core::Diagnostic file_diagnostic(core::Severity severity, const std::string& file, std::string code,
                                 std::string message, int line = 0) {
  return core::Diagnostic{severity, core::SourcePosition{file, line, 0}, std::move(code),
                          std::move(message)};
}

// The parsed value, or nullopt when the file was rejected; its diagnostics go to `diagnostics`.
template <class T>
std::optional<T> take_value(core::Expected<T> result, std::vector<core::Diagnostic>& diagnostics) {
  diagnostics = result.take_diagnostics();
  if (!result.ok())
    return std::nullopt;
  return std::move(result.value());
}

// Paths are quoted in full (quote_text() shortens long text).
std::string quote_path(const std::string& path) {
  return '"' + path + '"';
}

std::string importer_version() {
  return core::tool_version();
}

std::string first_line_of(std::string_view bytes) {
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF")
    bytes.remove_prefix(3);
  const auto start = bytes.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos)
    return {};
  bytes.remove_prefix(start);
  return std::string(bytes.substr(0, std::min(bytes.find_first_of("\r\n"), std::size_t{80})));
}

// One file read once, with what its parser made of it.
struct LoadedFile {
  std::string path;           // as given (or as resolved from a manifest)
  std::size_t raw_index = 0;  // into batch.files
  FileFormat format = FileFormat::unknown;
  bool ok = false;  // parsed without errors
  std::optional<core::Instance> instance;
  std::optional<core::Run> simlog;
  std::optional<RcxDownload> rcx;
  std::optional<LabSession> manifest;
  std::vector<core::Run> csv_runs;
  std::vector<core::Diagnostic> warnings;
  bool referenced = false;         // an RCX file named by a manifest
  bool named_by_manifest = false;  // reached through a manifest's path, not given by the user
};

// Largest input file read (bytes), documented in docs/formats.md, "Size limits".
// The study keeps every input's bytes in one SQLite value, and SQLite's longest value is
// 1,000,000,000 bytes (SQLITE_MAX_LENGTH): a larger file could be parsed but never stored.
constexpr std::int64_t kMaxInputBytes = 1'000'000'000;
constexpr const char* kMaxInputText = "1,000,000,000 bytes (1 GB)";
constexpr std::size_t kHeadBytes = 4096;  // what format detection looks at

class Loader {
 public:
  // Files above `stream_above_bytes` are parsed as they are read and never held in memory
  // whole, so the peak memory of a large log is its parsed events, not its bytes as well.
  Loader(core::ImportBatch& batch, const Progress& progress, std::uint64_t stream_above_bytes)
      : batch_(batch), progress_(progress), stream_above_bytes_(stream_above_bytes) {}

  // Index into files_ of the file at `path`, reading and parsing it the first time.
  // nullopt when it cannot be read (an error is recorded) or the load was cancelled.
  // `named_by_manifest`: the path came from a manifest, so an error never quotes its content
  // (it may be any file on the machine, e.g. a "../" path).
  std::optional<std::size_t> load(const std::string& path, bool warn_duplicate,
                                  bool named_by_manifest = false) {
    if (!core::is_valid_utf8(path)) {
      batch_.diagnostics.push_back(file_diagnostic(
          core::Severity::error, quote_text(path), "path-invalid-utf8",
          "the file name is not valid UTF-8; rename the file (the study keeps names as UTF-8)"));
      return std::nullopt;
    }
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(fs::path(path), ec);
    const std::string key = ec ? path : canonical.string();
    if (auto it = by_key_.find(key); it != by_key_.end()) {
      if (warn_duplicate) {
        batch_.diagnostics.push_back(
            file_diagnostic(core::Severity::warning, path, "duplicate-input",
                            "the same file was given twice (also as " +
                                quote_path(files_[it->second].path) + "); read once"));
      }
      return it->second;
    }
    if (cancelled_)
      return std::nullopt;
    const std::optional<OpenedFile> opened = open_regular_file(path);
    if (!opened)
      return std::nullopt;
    LoadedFile file;
    file.path = path;
    file.named_by_manifest = named_by_manifest;
    core::RawFile raw;
    raw.path = path;
    if (opened->size > stream_above_bytes_) {
      if (!parse_streamed(file, raw, *opened))
        return std::nullopt;
    } else {
      std::string bytes;
      if (!read_whole(path, *opened, bytes) || !parse_in_memory(file, raw, std::move(bytes)))
        return std::nullopt;
    }
    return keep(key, std::move(file), std::move(raw));
  }

  // The input the caller read from stdin (LoadOptions::stdin_bytes), recorded under `name`.
  // Given twice, it is read once, like a file.
  std::optional<std::size_t> load_stdin(const std::string& name, const std::string& bytes) {
    // No path can canonicalise to this key, so stdin never merges with a file of the same name.
    return load_memory(std::string("\0stdin", 6), name, bytes, "stdin (-) was given twice");
  }
  // Bytes held in memory under `name`; `key` (starting with NUL, so no path matches it) tells
  // the same input given twice.
  std::optional<std::size_t> load_memory(const std::string& key, const std::string& name,
                                         const std::string& bytes, const std::string& twice) {
    if (auto it = by_key_.find(key); it != by_key_.end()) {
      batch_.diagnostics.push_back(
          file_diagnostic(core::Severity::warning, name, "duplicate-input", twice + "; read once"));
      return it->second;
    }
    if (cancelled_)
      return std::nullopt;
    if (!core::is_valid_utf8(name)) {
      fail(quote_text(name), "path-invalid-utf8",
           "the name given to stdin is not valid UTF-8 (the study keeps names as UTF-8)");
      return std::nullopt;
    }
    if (static_cast<std::int64_t>(bytes.size()) > kMaxInputBytes) {
      fail(name, "too-large",
           "stdin holds " + std::to_string(bytes.size()) + " bytes; inputs are limited to " +
               kMaxInputText);
      return std::nullopt;
    }
    LoadedFile file;
    file.path = name;
    core::RawFile raw;
    raw.path = name;
    if (!parse_in_memory(file, raw, bytes))
      return std::nullopt;
    return keep(key, std::move(file), std::move(raw));
  }

  [[nodiscard]] bool cancelled() const { return cancelled_; }
  std::vector<LoadedFile>& files() { return files_; }
  [[nodiscard]] core::SourceFile source_file(const LoadedFile& file) const {
    const auto& raw = batch_.files[file.raw_index];
    return core::SourceFile{raw.path, raw.sha256, raw.size(), raw.format};
  }

 private:
  // A regular file open for reading; closed with its owner.
  class OpenedFile {
   public:
    explicit OpenedFile(int fd) : fd_(fd) {}
    ~OpenedFile() {
      if (fd_ >= 0)
        ::close(fd_);
    }
    OpenedFile(OpenedFile&& other) noexcept : fd_(std::exchange(other.fd_, -1)), size(other.size) {}
    OpenedFile(const OpenedFile&) = delete;
    OpenedFile& operator=(const OpenedFile&) = delete;
    OpenedFile& operator=(OpenedFile&&) = delete;
    [[nodiscard]] int fd() const { return fd_; }

   private:
    int fd_;

   public:
    std::uint64_t size = 0;  // fstat's size
  };

  // Opens a regular file for reading. FIFOs, devices, sockets and folders are refused without
  // blocking (O_NONBLOCK open, then fstat), and so are files above kMaxInputBytes.
  std::optional<OpenedFile> open_regular_file(const std::string& path) {
    const auto fail = [&](std::string code, std::string message) -> std::optional<OpenedFile> {
      this->fail(path, std::move(code), std::move(message));
      return std::nullopt;
    };
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
      return fail("unreadable", std::string("cannot open the file: ") + std::strerror(errno));
    OpenedFile opened(fd);
    struct stat info {};
    if (::fstat(fd, &info) != 0)
      return fail("unreadable", std::string("cannot stat the file: ") + std::strerror(errno));
    if (S_ISDIR(info.st_mode))
      return fail("not-a-regular-file", "expected a file, found a folder");
    if (!S_ISREG(info.st_mode)) {
      return fail("not-a-regular-file", std::string("expected a regular file, found a ") +
                                            (S_ISFIFO(info.st_mode)   ? "FIFO (named pipe)"
                                             : S_ISCHR(info.st_mode)  ? "character device"
                                             : S_ISBLK(info.st_mode)  ? "block device"
                                             : S_ISSOCK(info.st_mode) ? "socket"
                                                                      : "special file") +
                                            "; only regular files are imported");
    }
    if (info.st_size > kMaxInputBytes) {
      return fail("too-large", "the file has " + std::to_string(info.st_size) +
                                   " bytes; inputs are limited to " + kMaxInputText);
    }
    opened.size = static_cast<std::uint64_t>(info.st_size);
    return opened;
  }

  // Detects the format of bytes held in memory, hashes and parses them.
  bool parse_in_memory(LoadedFile& file, core::RawFile& raw, std::string bytes) {
    file.format = detect_format(std::string_view(bytes).substr(0, kHeadBytes));
    raw.format = to_string(file.format);
    raw.sha256 = core::sha256_hex(bytes);
    raw.bytes = std::move(bytes);
    if (!count_progress(file.path, raw.bytes.size()))
      return false;
    const std::string_view in_memory = raw.bytes;
    detail::MemoryStreambuf buffer(in_memory);
    std::istream in(&buffer);
    parse(file, in_memory, /*whole=*/true, in);
    return true;
  }

  std::size_t keep(const std::string& key, LoadedFile file, core::RawFile raw) {
    file.raw_index = batch_.files.size();
    batch_.files.push_back(std::move(raw));
    files_.push_back(std::move(file));
    by_key_.emplace(key, files_.size() - 1);
    return files_.size() - 1;
  }

  bool fail(const std::string& path, std::string code, std::string message) {
    batch_.diagnostics.push_back(
        file_diagnostic(core::Severity::error, path, std::move(code), std::move(message)));
    return false;
  }

  // Counts `bytes` more for the progress callback; false (and an error) when it cancels.
  bool count_progress(const std::string& path, std::uint64_t bytes) {
    bytes_done_ += bytes;
    if (progress_ && !progress_(bytes_done_)) {
      cancelled_ = true;
      fail(path, "cancelled", "import cancelled");
      return false;
    }
    return true;
  }

  // Reads an opened file in full.
  bool read_whole(const std::string& path, const OpenedFile& opened, std::string& bytes) {
    const auto fail = [&](std::string code, std::string message) {
      return this->fail(path, std::move(code), std::move(message));
    };
    const int fd = opened.fd();
    bytes.resize(static_cast<std::size_t>(opened.size));
    std::size_t done = 0;
    char probe[4096];  // reads past the stat size go here first: no over-allocation
    for (;;) {
      const bool at_size = done == bytes.size();
      const ssize_t got = at_size ? ::read(fd, probe, sizeof probe)
                                  : ::read(fd, bytes.data() + done, bytes.size() - done);
      if (got < 0) {
        if (errno == EINTR)
          continue;
        return fail("unreadable", std::string("reading the file failed: ") + std::strerror(errno));
      }
      if (got == 0)
        break;
      if (at_size) {
        // The file grew since fstat: read on, within the limit.
        if (static_cast<std::int64_t>(bytes.size()) + got > kMaxInputBytes) {
          return fail("too-large", std::string("the file grew beyond the limit of ") +
                                       kMaxInputText + " while read");
        }
        bytes.append(probe, static_cast<std::size_t>(got));
      }
      done += static_cast<std::size_t>(got);
    }
    bytes.resize(done);
    return true;
  }

  // Parses a large file as it is read from disk: its bytes are hashed on the way and never
  // held in memory whole (the store copies the file again and checks the hash).
  bool parse_streamed(LoadedFile& file, core::RawFile& raw, const OpenedFile& opened) {
    std::string head(kHeadBytes, '\0');
    ssize_t got = 0;
    do {
      got = ::pread(opened.fd(), head.data(), head.size(), 0);
    } while (got < 0 && errno == EINTR);
    if (got < 0)
      return fail(file.path, "unreadable",
                  std::string("reading the file failed: ") + std::strerror(errno));
    head.resize(static_cast<std::size_t>(got));
    file.format = detect_format(head);
    raw.format = to_string(file.format);
    detail::FileStreambuf buffer(opened.fd(), opened.size);
    std::istream in(&buffer);
    parse(file, head, /*whole=*/false, in);
    if (!buffer.finish()) {
      file.ok = false;
      return fail(
          file.path, "unreadable",
          buffer.read_error() != 0
              ? std::string("reading the file failed: ") + std::strerror(buffer.read_error())
              : std::string("the file changed size while it was read; import it again"));
    }
    raw.sha256 = buffer.sha256_hex();
    raw.stream_from = file.path;
    raw.size_bytes = static_cast<std::int64_t>(opened.size);
    return count_progress(file.path, opened.size);
  }

  // `head`: the file's first bytes, or all of them when `whole`; `in` reads the file from its
  // start. (A streamed empty file is reported by its parser, or as of unknown format.)
  void parse(LoadedFile& file, std::string_view head, bool whole, std::istream& in) {
    const std::string_view body = head.substr(head.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0);
    if (whole && body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
      batch_.diagnostics.push_back(file_diagnostic(core::Severity::error, file.path, "empty-file",
                                                   "the file is empty: nothing to import"));
      return;
    }
    if (file.format == FileFormat::unknown) {
      batch_.diagnostics.push_back(file_diagnostic(
          core::Severity::error, file.path, "unknown-format",
          "not a preylab input: expected a first line \"# preylab-instance 1\", \"# preylab-simlog "
          "1\", "
          "\"RCXLOG 1\", 'format = \"preylab-lab-session\"' or the event CSV header, found " +
              (file.named_by_manifest
                   ? std::string("another kind of file (its content is not shown: "
                                 "the path came from a manifest)")
                   : quote_text(first_line_of(body))),
          1));
      return;
    }
    std::vector<core::Diagnostic> diagnostics;
    switch (file.format) {
      case FileFormat::instance: {
        file.instance = take_value(parse_instance(in, file.path), diagnostics);
        break;
      }
      case FileFormat::simlog: {
        file.simlog = take_value(parse_simlog(in, file.path), diagnostics);
        break;
      }
      case FileFormat::rcx: {
        file.rcx = take_value(parse_rcx(in, file.path), diagnostics);
        break;
      }
      case FileFormat::manifest: {
        file.manifest = take_value(parse_manifest(in, file.path), diagnostics);
        break;
      }
      case FileFormat::events_csv: {
        if (auto runs = take_value(parse_events_csv(in, file.path), diagnostics))
          file.csv_runs = std::move(*runs);
        break;
      }
      case FileFormat::unknown:
        break;
    }
    file.ok = !core::has_errors(diagnostics);
    if (file.named_by_manifest && !file.ok && file.format != FileFormat::rcx &&
        file.format != FileFormat::instance) {
      // A manifest's path led to some other file: report that it is not what the manifest
      // says, never its content.
      diagnostics.erase(std::remove_if(diagnostics.begin(), diagnostics.end(),
                                       [](const core::Diagnostic& d) {
                                         return d.severity == core::Severity::error;
                                       }),
                        diagnostics.end());
      diagnostics.push_back(file_diagnostic(core::Severity::error, file.path, "wrong-format",
                                            "the file a manifest names is not an RCX download "
                                            "or an instance file"));
    }
    for (const auto& d : diagnostics) {
      if (d.severity != core::Severity::error)
        file.warnings.push_back(d);
    }
    batch_.diagnostics.insert(batch_.diagnostics.end(), diagnostics.begin(), diagnostics.end());
  }

  core::ImportBatch& batch_;
  const Progress& progress_;
  const std::uint64_t stream_above_bytes_;
  std::vector<LoadedFile> files_;
  std::map<std::string, std::size_t> by_key_;
  std::uint64_t bytes_done_ = 0;
  bool cancelled_ = false;
};

// Regular files under `folder`, hidden entries skipped, sorted for a deterministic order.
std::vector<std::string> walk_folder(const std::string& folder,
                                     std::vector<core::Diagnostic>& diagnostics) {
  std::vector<std::string> files;
  std::error_code ec;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.empty() && name.front() == '.') {
      if (it->is_directory(ec))
        it.disable_recursion_pending();
      continue;
    }
    // A job array's work folder (OUT/slurm/: batch script, task logs and status) is the
    // executor's, not input; sim/job_array.cpp marks it so `import OUT` reads only the outputs.
    if (it->is_directory(ec) && fs::exists(it->path() / kNotInputMarker, ec)) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(ec))
      files.push_back(it->path().generic_string());
  }
  if (ec) {
    diagnostics.push_back(file_diagnostic(core::Severity::error, folder, "unreadable",
                                          "cannot list the folder: " + ec.message()));
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string resolve_relative(const std::string& manifest_path, const std::string& relative) {
  const fs::path target(relative);
  if (target.is_absolute())
    return target.lexically_normal().generic_string();
  return (fs::path(manifest_path).parent_path() / target).lexically_normal().generic_string();
}

}  // namespace

namespace {

// Where instance.prey[index] is in its file (`bytes`), for a semantic finding about it.
core::SourcePosition prey_position(const core::Instance& instance, std::size_t index,
                                   const std::string& path, const std::string& bytes) {
  const core::Prey& prey = instance.prey[index];
  int occurrence = 0;
  for (std::size_t j = 0; j < index; ++j) {
    const core::Prey& other = instance.prey[j];
    occurrence +=
        other.appear_ms == prey.appear_ms && other.x_cm == prey.x_cm && other.y_cm == prey.y_cm;
  }
  return core::SourcePosition{path, detail::find_instance_prey_line(bytes, prey, occurrence), 0};
}

}  // namespace

core::Expected<core::Run> assemble_lab_run(const LabSession& session, const LabRun& run,
                                           const core::Instance& instance,
                                           const std::vector<RcxDownload>& downloads,
                                           const std::string& manifest_file) {
  std::vector<core::Diagnostic> diagnostics;
  detail::DiagnosticSink sink(diagnostics, manifest_file);
  const std::string run_where = manifest_file + ":" + std::to_string(run.line);
  if (static_cast<int>(run.robots.size()) != run.setup.colony_size) {
    sink.error(run.line, 0, "robot-count",
               "colony_size is " + std::to_string(run.setup.colony_size) + " but the run lists " +
                   std::to_string(run.robots.size()) + " robots");
  }
  if (downloads.size() != run.robots.size()) {
    sink.error(run.line, 0, "robot-count",
               "the run lists " + std::to_string(run.robots.size()) + " robots but " +
                   std::to_string(downloads.size()) + " RCX downloads were given");
  }
  const std::size_t pairs = std::min(downloads.size(), run.robots.size());
  for (std::size_t i = 0; i < pairs; ++i) {
    const auto& download = downloads[i];
    const auto& listed = run.robots[i];
    if (download.robot != listed.robot) {
      // Reported at the RCX file's ROBOT line, naming the manifest entry too.
      diagnostics.push_back(core::Diagnostic{
          core::Severity::error,
          core::SourcePosition{download.file_name.empty() ? listed.file : download.file_name,
                               download.robot_line, download.robot_line > 0 ? 7 : 0},
          "robot-mismatch",
          "the RCX download is of robot " + std::to_string(download.robot) + " but " +
              manifest_file + ":" + std::to_string(listed.line) + " lists it as robot " +
              std::to_string(listed.robot)});
    }
    if (download.program != run.strategy) {
      // The brick ran another program than the manifest says: the run would be filed under
      // the wrong strategy.
      diagnostics.push_back(core::Diagnostic{
          core::Severity::error,
          core::SourcePosition{download.file_name.empty() ? listed.file : download.file_name,
                               download.program_line, download.program_line > 0 ? 9 : 0},
          "program-mismatch",
          "the brick ran program " + quote_text(download.program) + " but " + run_where +
              " says the run's strategy is " + quote_text(run.strategy)});
    }
  }
  core::Run out;
  out.source = core::RunSource::real;
  out.emulated = session.emulated;
  out.setup = run.setup;
  out.strategy = run.strategy;
  if (run.parameter_kind) {
    out.parameter_kind = *run.parameter_kind;
  } else if (auto fallback = default_parameter_kind(run.strategy)) {
    out.parameter_kind = *fallback;
  } else {
    sink.error(run.line, 0, "missing-key",
               "strategy " + quote_text(run.strategy) +
                   " is not built in: the run needs a parameter_kind");
  }
  out.instance_id = instance.id;
  out.instance_hash =
      instance.content_hash.empty() ? instance_content_hash(instance) : instance.content_hash;
  out.run_index = run.run_index;
  out.duration_ms = run.duration_ms;
  out.status = run.status;
  out.discard_reason = run.discard_reason;
  out.session_date = session.date;
  out.operator_name = session.operator_name;
  out.notes = session.notes;
  if (!run.notes.empty())
    out.notes += (out.notes.empty() ? "" : "\n") + run.notes;
  // The run against its instance (prey probability, duration, prey indices) is checked by the
  // semantic layer (core/run_checks.hpp), the same for every format.
  for (const auto& robot : run.robots) {
    core::Robot model{robot.robot, {}};
    for (const auto& download : downloads) {
      if (download.robot == robot.robot && download.records_lost())
        model.records_lost = true;
    }
    out.robots.push_back(model);
  }
  for (const auto& download : downloads) {
    auto events = download.events();
    out.events.insert(out.events.end(), events.begin(), events.end());
  }
  detail::sort_events(out.events);
  sink.finish();
  if (core::has_errors(diagnostics))
    return diagnostics;
  out.warnings = sink.warnings();
  out.id = core::run_key(out);
  return {std::move(out), std::move(diagnostics)};
}

core::ImportBatch load_inputs(const LoadOptions& options) {
  core::ImportBatch batch;
  Loader loader(batch, options.progress, options.stream_above_bytes);

  // 1. Read and parse every named file once, in the order given (folders sorted).
  std::vector<std::size_t> manifest_files;
  std::vector<std::size_t> given;
  const auto add = [&](const std::string& path) {
    if (auto index = loader.load(path, true))
      given.push_back(*index);
  };
  // "-" is stdin: the bytes the caller read, under options.stdin_name.
  const auto load_named = [&](const std::string& path) -> std::optional<std::size_t> {
    if (path != kStdinPath)
      return loader.load(path, true);
    if (!options.stdin_bytes) {
      batch.diagnostics.push_back(file_diagnostic(core::Severity::error, options.stdin_name,
                                                  "missing-file", "stdin (-) was not read"));
      return std::nullopt;
    }
    return loader.load_stdin(options.stdin_name, *options.stdin_bytes);
  };
  for (const auto& manifest : options.manifests) {
    if (auto index = load_named(manifest)) {
      if (loader.files()[*index].format != FileFormat::manifest) {
        batch.diagnostics.push_back(
            file_diagnostic(core::Severity::error, loader.files()[*index].path, "wrong-format",
                            "given as a manifest but its content is of another format (" +
                                to_string(loader.files()[*index].format) + ")"));
      } else {
        given.push_back(*index);
      }
    }
  }
  for (std::size_t i = 0; i < options.memory_manifests.size(); ++i) {
    const MemoryFile& memory = options.memory_manifests[i];
    if (auto index = loader.load_memory(std::string("\0memory", 7) + std::to_string(i), memory.name,
                                        memory.bytes, memory.name + " given twice")) {
      given.push_back(*index);
    }
  }
  for (const auto& path : options.paths) {
    std::error_code ec;
    if (path == kStdinPath) {
      if (auto index = load_named(path))
        given.push_back(*index);
    } else if (fs::is_directory(path, ec)) {
      for (const auto& file : walk_folder(path, batch.diagnostics))
        add(file);
    } else if (!fs::exists(path, ec)) {
      batch.diagnostics.push_back(
          file_diagnostic(core::Severity::error, path, "missing-file", "no such file or folder"));
    } else {
      add(path);
    }
    if (loader.cancelled())
      break;
  }
  for (std::size_t index : given) {
    if (loader.files()[index].format == FileFormat::manifest &&
        std::find(manifest_files.begin(), manifest_files.end(), index) == manifest_files.end()) {
      manifest_files.push_back(index);
    }
  }
  if (loader.cancelled())
    return batch;

  // 2. Lab sessions: each run with its instance and RCX downloads (read on demand when the
  //    manifest names files that were not given).
  struct PendingRun {
    core::Run run;
    std::vector<std::size_t> sources;
    core::SourcePosition where;  // the run's [[runs]] table in its manifest
  };
  std::vector<PendingRun> lab_runs;
  // RCX file (loader index) -> the manifest run that uses it, "file:line".
  std::map<std::size_t, std::string> rcx_owner;
  for (std::size_t manifest_index : manifest_files) {
    const LoadedFile manifest_file = loader.files()[manifest_index];  // copy: files() may grow
    if (!manifest_file.ok || !manifest_file.manifest)
      continue;
    const auto& session = *manifest_file.manifest;
    for (const auto& lab_run : session.runs) {
      bool usable = true;
      const std::string run_where = manifest_file.path + ":" + std::to_string(lab_run.line);
      const std::string instance_path = resolve_relative(manifest_file.path, lab_run.instance_file);
      auto instance_index = loader.load(instance_path, false, true);
      if (!instance_index) {
        batch.diagnostics.push_back(file_diagnostic(
            core::Severity::error, manifest_file.path, "missing-file",
            "the run's instance file " + quote_path(instance_path) + " cannot be read",
            lab_run.line));
        usable = false;
      } else if (loader.files()[*instance_index].format != FileFormat::instance) {
        batch.diagnostics.push_back(file_diagnostic(
            core::Severity::error, manifest_file.path, "wrong-format",
            "the run's instance " + quote_path(instance_path) + " is not an instance file",
            lab_run.line));
        usable = false;
      } else if (!loader.files()[*instance_index].ok) {
        usable = false;  // its parse errors are already reported
      }
      std::vector<RcxDownload> downloads;
      std::vector<std::size_t> sources = {manifest_index};
      if (instance_index)
        sources.push_back(*instance_index);
      for (const auto& robot : lab_run.robots) {
        const std::string robot_path = resolve_relative(manifest_file.path, robot.file);
        auto rcx_index = loader.load(robot_path, false, true);
        if (!rcx_index) {
          batch.diagnostics.push_back(
              file_diagnostic(core::Severity::error, manifest_file.path, "missing-file",
                              "robot " + std::to_string(robot.robot) + "'s RCX file " +
                                  quote_path(robot_path) + " cannot be read",
                              robot.line));
          usable = false;
          continue;
        }
        auto& rcx_file = loader.files()[*rcx_index];
        rcx_file.referenced = true;
        sources.push_back(*rcx_index);
        const std::string robot_where = manifest_file.path + ":" + std::to_string(robot.line);
        if (auto [owner, first] = rcx_owner.emplace(*rcx_index, robot_where); !first) {
          // One robot's download is one run's record: reusing it would count its events twice.
          batch.diagnostics.push_back(
              file_diagnostic(core::Severity::error, manifest_file.path, "rcx-reused",
                              "robot " + std::to_string(robot.robot) + "'s RCX file " +
                                  quote_path(robot_path) + " is already used at " + owner->second,
                              robot.line));
          usable = false;
        }
        if (rcx_file.format != FileFormat::rcx) {
          batch.diagnostics.push_back(
              file_diagnostic(core::Severity::error, manifest_file.path, "wrong-format",
                              "robot " + std::to_string(robot.robot) + "'s file " +
                                  quote_path(robot_path) + " is not an RCX download",
                              robot.line));
          usable = false;
        } else if (!rcx_file.ok || !rcx_file.rcx) {
          usable = false;
        } else {
          downloads.push_back(*rcx_file.rcx);
        }
      }
      if (!usable)
        continue;
      auto assembled = assemble_lab_run(session, lab_run, *loader.files()[*instance_index].instance,
                                        downloads, manifest_file.path);
      batch.diagnostics.insert(batch.diagnostics.end(), assembled.diagnostics().begin(),
                               assembled.diagnostics().end());
      if (!assembled.ok())
        continue;
      for (std::size_t source : sources) {
        if (loader.files()[source].format == FileFormat::rcx) {
          const auto& w = loader.files()[source].warnings;
          assembled->warnings.insert(assembled->warnings.end(), w.begin(), w.end());
        }
      }
      lab_runs.push_back(PendingRun{std::move(*assembled), std::move(sources),
                                    core::SourcePosition{manifest_file.path, lab_run.line, 0}});
    }
  }

  // The bytes of a file, to position a finding in it: a streamed file is read again (findings
  // are rare, so its bytes are in memory only when there are some).
  std::map<std::string, std::string> reread;
  const auto bytes_for_findings = [&](const core::RawFile& raw) -> const std::string& {
    if (raw.stream_from.empty())
      return raw.bytes;
    auto [it, inserted] = reread.try_emplace(raw.stream_from);
    if (inserted) {
      std::ifstream in(raw.stream_from, std::ios::binary);
      it->second.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return it->second;
  };
  // 3. Instances of the batch (one per id; the same id with other content is a conflict).
  std::map<std::string, std::size_t> instance_by_id;  // id -> file index
  for (std::size_t i = 0; i < loader.files().size(); ++i) {
    const auto& file = loader.files()[i];
    if (!file.ok || !file.instance)
      continue;
    const auto& instance = *file.instance;
    auto [it, inserted] = instance_by_id.emplace(instance.id, i);
    if (inserted) {
      batch.instances.push_back(instance);
      const auto locate_prey = [&](std::size_t index) {
        return prey_position(instance, index, file.path,
                             bytes_for_findings(batch.files[file.raw_index]));
      };
      auto findings =
          core::check_instance(instance, core::SourcePosition{file.path, 0, 0}, locate_prey);
      batch.diagnostics.insert(batch.diagnostics.end(), findings.begin(), findings.end());
    } else if (loader.files()[it->second].instance->content_hash != instance.content_hash) {
      batch.diagnostics.push_back(file_diagnostic(
          core::Severity::error, file.path, "instance-conflict",
          "instance " + quote_text(instance.id) + " has other prey than the same id in " +
              quote_path(loader.files()[it->second].path)));
    }
  }
  // The run's instance: from this import, else from the study.
  std::map<std::string, std::optional<core::Instance>> stored_instances;
  const auto find_instance = [&](const std::string& id) -> const core::Instance* {
    if (auto it = instance_by_id.find(id); it != instance_by_id.end())
      return &*loader.files()[it->second].instance;
    if (!options.stored_instance)
      return nullptr;
    auto [it, inserted] = stored_instances.emplace(id, std::nullopt);
    if (inserted)
      it->second = options.stored_instance(id);
    return it->second ? &*it->second : nullptr;
  };

  // 4. Semantic checks of every run (core/run_checks.hpp), then into the batch.
  const auto finish_run = [&](core::Run run, std::vector<std::size_t> sources,
                              const core::SourcePosition& where) {
    const core::Instance* instance = find_instance(run.instance_id);
    if (instance != nullptr) {
      if (run.instance_hash.empty())
        run.instance_hash = instance->content_hash;
      if (auto it = instance_by_id.find(run.instance_id);
          it != instance_by_id.end() &&
          std::find(sources.begin(), sources.end(), it->second) == sources.end()) {
        sources.push_back(it->second);
      }
    }
    core::RunCheckContext context;
    context.instance = instance;
    context.where = where;
    context.locate_event = [&](std::size_t index) {
      const core::Event& event = run.events[index];
      int occurrence = 0;
      for (std::size_t j = 0; j < index; ++j) {
        const core::Event& other = run.events[j];
        occurrence +=
            other.t_ms == event.t_ms && other.robot == event.robot && other.kind == event.kind;
      }
      for (std::size_t source : sources) {
        const LoadedFile& file = loader.files()[source];
        const std::string& bytes = bytes_for_findings(batch.files[file.raw_index]);
        int line = 0;
        if (file.format == FileFormat::simlog) {
          line = detail::find_simlog_event_line(bytes, event, occurrence);
        } else if (file.format == FileFormat::events_csv) {
          line = detail::find_events_csv_line(bytes, event, occurrence);
        } else if (file.format == FileFormat::rcx && file.rcx && file.rcx->robot == event.robot) {
          const int code = static_cast<int>(event.kind) + 1;
          for (const RcxRecord& record : file.rcx->records) {
            if (record.t_ms == event.t_ms && record.code == code && occurrence-- == 0) {
              line = record.line;
              break;
            }
          }
        } else {
          continue;
        }
        if (line > 0)
          return core::SourcePosition{file.path, line, 0};
      }
      return where;
    };
    auto findings = core::check_run(run, context);
    for (const auto& d : findings) {
      if (d.severity != core::Severity::error)
        run.warnings.push_back(d);
    }
    batch.diagnostics.insert(batch.diagnostics.end(), findings.begin(), findings.end());
    if (core::has_errors(findings))
      return;  // the batch is refused; a run that broke a rule is not handed on
    run.provenance.importer_version = importer_version();
    for (std::size_t source : sources)
      run.provenance.files.push_back(loader.source_file(loader.files()[source]));
    batch.runs.push_back(std::move(run));
  };
  for (auto& pending : lab_runs)
    finish_run(std::move(pending.run), std::move(pending.sources), pending.where);

  for (std::size_t i = 0; i < loader.files().size(); ++i) {
    auto& file = loader.files()[i];
    if (!file.ok)
      continue;
    if (file.simlog)
      finish_run(std::move(*file.simlog), {i}, core::SourcePosition{file.path, 1, 0});
    for (auto& csv_run : file.csv_runs)
      finish_run(std::move(csv_run), {i}, core::SourcePosition{file.path, 0, 0});
    if (file.format == FileFormat::rcx && !file.referenced) {
      batch.diagnostics.push_back(file_diagnostic(
          core::Severity::error, file.path, "unreferenced-rcx",
          "RCX download " + quote_path(file.path) +
              " is not named by any lab-session manifest: give the manifest with --manifest"));
    }
  }
  return batch;
}

}  // namespace preylab::parsers
