// The study store: one SQLite file (schema in core/store_schema.cpp, docs/study-store.md).
#include "core/study_store.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

#include "core/event_blob.hpp"
#include "core/sha256.hpp"
#include "core/store_sqlite.hpp"
#include "core/version.hpp"

namespace preylab::core {

using store_detail::exec;
using store_detail::SqliteError;
using store_detail::Statement;

namespace {

static_assert(std::endian::native == std::endian::little,
              "the prey blob is little endian; add byte swapping for big-endian hosts");

Diagnostic store_error(std::string code, std::string message, std::string file = {}) {
  return Diagnostic{Severity::error, SourcePosition{std::move(file), 0, 0}, std::move(code),
                    std::move(message)};
}

std::string now_iso8601_utc() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  char fraction[8];
  std::snprintf(fraction, sizeof fraction, ".%03dZ", static_cast<int>(ms));
  return std::string(buffer) + fraction;
}

std::string default_importer_version() {
  return tool_version();
}

// Shortest round-trip text of a double, locale independent; "nan"/"inf" spelled out so the
// canonical form of a run never depends on the C library.
void append_number(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  if (std::isinf(value)) {
    out += value > 0 ? "inf" : "-inf";
    return;
  }
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, end);
}

// Length-prefixed so that no choice of field text can make two runs serialize alike.
void append_field(std::string& out, std::string_view text) {
  out += std::to_string(text.size());
  out += ':';
  out += text;
  out += '|';
}

bool events_sorted(const std::vector<Event>& events) {
  return std::is_sorted(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t_ms != b.t_ms ? a.t_ms < b.t_ms : a.robot < b.robot;
  });
}

std::vector<Event> sorted_events(const std::vector<Event>& events) {
  std::vector<Event> sorted = events;
  // Stable: events of one robot at the same ms keep their logged order (deposit, then back).
  std::stable_sort(sorted.begin(), sorted.end(), [](const Event& a, const Event& b) {
    return a.t_ms != b.t_ms ? a.t_ms < b.t_ms : a.robot < b.robot;
  });
  return sorted;
}

// SHA-256 of the run's canonical content: everything measured or configured, not where it
// came from (paths, importer version, warnings). Two imports of the same data from different
// folders are therefore the same content. Hashed in 64 KiB pieces so that a run of millions of
// events never has its canonical text in memory at once.
std::string run_content_hash(const Run& run, const std::vector<Event>& events) {
  constexpr std::size_t kFlushBytes = 1 << 16;
  Sha256 hash;
  std::string out = "preylab-run-v1|";
  append_field(out, to_string(run.source));
  append_field(out, run.emulated ? "1" : "0");
  append_field(out, run.setup.key());
  append_field(out, run.strategy);
  append_field(out, to_string(run.parameter_kind));
  append_field(out, run.instance_id);
  append_field(out, run.instance_hash);
  append_field(out, run.seed ? std::to_string(*run.seed) : std::string("-"));
  append_field(out, run.run_index ? std::to_string(*run.run_index) : std::string("-"));
  append_field(out, std::to_string(run.duration_ms));
  append_field(out, to_string(run.status));
  append_field(out, run.discard_reason);
  append_field(out, run.session_date);
  append_field(out, run.operator_name);
  append_field(out, run.notes);
  out += "parameters|";
  for (const auto& [name, value] : run.parameters) {
    append_field(out, name);
    append_field(out, value);
  }
  out += "robots|";
  for (const Robot& robot : run.robots) {
    append_field(out, std::to_string(robot.id));
    append_field(out, robot.label);
  }
  out += "events|";
  for (const Event& event : events) {
    out += std::to_string(event.t_ms);
    out += ' ';
    out += std::to_string(event.robot);
    out += ' ';
    out += to_string(event.kind);
    out += ' ';
    append_number(out, event.value);
    out += '\n';
    if (out.size() >= kFlushBytes) {
      hash.update(out);
      out.clear();
    }
  }
  hash.update(out);
  return hash.hex();
}

std::string pack_prey(const std::vector<Prey>& prey) {
  std::string blob(prey.size() * 24, '\0');
  char* cursor = blob.data();
  for (const Prey& p : prey) {
    std::memcpy(cursor, &p.appear_ms, 8);
    std::memcpy(cursor + 8, &p.x_cm, 8);
    std::memcpy(cursor + 16, &p.y_cm, 8);
    cursor += 24;
  }
  return blob;
}

std::vector<Prey> unpack_prey(const std::string& blob) {
  std::vector<Prey> prey(blob.size() / 24);
  const char* cursor = blob.data();
  for (Prey& p : prey) {
    std::memcpy(&p.appear_ms, cursor, 8);
    std::memcpy(&p.x_cm, cursor + 8, 8);
    std::memcpy(&p.y_cm, cursor + 16, 8);
    cursor += 24;
  }
  return prey;
}

std::optional<std::uint64_t> parse_seed(const Statement& statement, int column) {
  if (statement.is_null(column))
    return std::nullopt;
  const std::string text = statement.column_text(column);
  std::uint64_t seed = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (ec != std::errc() || end != text.data() + text.size())
    return std::nullopt;
  return seed;
}

std::string parameters_json(const std::map<std::string, std::string>& parameters) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& [name, value] : parameters)
    object[name] = value;
  return object.dump();
}

std::map<std::string, std::string> parameters_from_json(const std::string& text) {
  std::map<std::string, std::string> parameters;
  const nlohmann::json object = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!object.is_object())
    return parameters;
  for (const auto& [name, value] : object.items()) {
    parameters[name] = value.is_string() ? value.get<std::string>() : value.dump();
  }
  return parameters;
}

std::string describe_files(const std::vector<std::string>& paths) {
  if (paths.empty())
    return "(unknown file)";
  std::string out;
  for (const std::string& path : paths) {
    if (!out.empty())
      out += ", ";
    out += path;
  }
  return out;
}

std::vector<std::string> provenance_paths(const Run& run) {
  std::vector<std::string> paths;
  for (const SourceFile& file : run.provenance.files)
    paths.push_back(file.path);
  return paths;
}

// Rolls back unless committed: a thrown error or an early return never leaves a transaction
// open.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { exec(db_, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_)
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

// The statements one import needs, prepared once per import.
struct ImportStatements {
  explicit ImportStatements(sqlite3* db)
      : insert_import(db,
                      "INSERT INTO imports (imported_at, importer_version, runs_added, "
                      "runs_unchanged, runs_replaced, instances_added, files_stored) "
                      "VALUES (?, ?, 0, 0, 0, 0, 0)"),
        update_import(db,
                      "UPDATE imports SET runs_added = ?, runs_unchanged = ?, runs_replaced = ?, "
                      "instances_added = ?, files_stored = ? WHERE id = ?"),
        find_instance(db, "SELECT content_hash FROM instances WHERE id = ?"),
        insert_instance(db,
                        "INSERT INTO instances (id, content_hash, duration_ms, prey_probability, "
                        "seed, prey_count, prey, import_id, arena_diameter_cm, nest_radius_cm) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
        insert_raw(db,
                   "INSERT OR IGNORE INTO raw_files (sha256, path, format, size_bytes, bytes, "
                   "import_id) VALUES (?, ?, ?, ?, ?, ?)"),
        insert_raw_zeroblob(db,
                            "INSERT OR IGNORE INTO raw_files (sha256, path, format, size_bytes, "
                            "bytes, import_id) VALUES (?, ?, ?, ?, zeroblob(?), ?)"),
        find_current(
            db,
            "SELECT pk, version, content_hash, status FROM runs WHERE key = ? AND is_current = 1"),
        current_files(db, "SELECT path FROM run_files WHERE run = ? ORDER BY seq"),
        retire(db, "UPDATE runs SET is_current = 0 WHERE pk = ?"),
        insert_run(db,
                   "INSERT INTO runs (key, version, is_current, source, emulated, colony_size, "
                   "prey_probability, setup, strategy, parameter_kind, instance_id, "
                   "instance_hash, seed, run_index, duration_ms, status, discard_reason, "
                   "session_date, operator, notes, parameters, importer_version, content_hash, "
                   "import_id, imported_at) VALUES (?, ?, 1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                   "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
        insert_robot(db, "INSERT INTO robots (run, robot, label) VALUES (?, ?, ?)"),
        insert_run_events(db,
                          "INSERT INTO run_events (run, event_count, encoding, events) "
                          "VALUES (?, ?, ?, ?)"),
        insert_run_events_zeroblob(db,
                                   "INSERT INTO run_events (run, event_count, encoding, events) "
                                   "VALUES (?, ?, ?, zeroblob(?))"),
        insert_warning(db,
                       "INSERT INTO warnings (run, seq, severity, file, line, \"column\", code, "
                       "message) VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
        insert_run_file(db,
                        "INSERT INTO run_files (run, seq, sha256, path, format) "
                        "VALUES (?, ?, ?, ?, ?)") {}
  Statement insert_import, update_import, find_instance, insert_instance, insert_raw,
      insert_raw_zeroblob, find_current, current_files, retire, insert_run, insert_robot,
      insert_run_events, insert_run_events_zeroblob, insert_warning, insert_run_file;
};

}  // namespace

// ---- open -----------------------------------------------------------------------------------

StudyStore::StudyStore(sqlite3* db) : db_(db) {}
StudyStore::~StudyStore() {
  sqlite3_close_v2(db_);
}

Expected<std::unique_ptr<StudyStore>> StudyStore::open(const std::string& path, OpenMode mode) {
  if (mode == OpenMode::existing_only && !std::filesystem::exists(path)) {
    return Expected<std::unique_ptr<StudyStore>>::failure(store_error(
        "study-missing", "no study file here (create one with `preylab import --study`)", path));
  }
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX |
                    (mode == OpenMode::create_or_open ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string message = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close_v2(db);
    return Expected<std::unique_ptr<StudyStore>>::failure(
        store_error("study-open", "cannot open the study: " + message, path));
  }
  std::unique_ptr<StudyStore> store(new StudyStore(db));
  try {
    // Waits for another importer's transaction instead of failing at once.
    sqlite3_busy_timeout(db, 10'000);
    const int application_id = store_detail::read_application_id(db);
    const int version = store_detail::read_user_version(db);
    if (application_id != store_detail::kApplicationId && (application_id != 0 || version != 0)) {
      return Expected<std::unique_ptr<StudyStore>>::failure(
          store_error("study-foreign",
                      "this SQLite file is not a preylab study (application_id " +
                          std::to_string(application_id) + ")",
                      path));
    }
    if (version > store_detail::latest_schema_version()) {
      return Expected<std::unique_ptr<StudyStore>>::failure(store_error(
          "study-too-new",
          "the study has schema version " + std::to_string(version) +
              " but this preylab knows versions up to " +
              std::to_string(store_detail::latest_schema_version()) + "; use a newer preylab",
          path));
    }
    if (version == 0) {
      // A fresh file, or an empty one: only then is it ours to initialise.
      Statement tables(db, "SELECT count(*) FROM sqlite_master");
      if (tables.step() && tables.column_int(0) > 0) {
        return Expected<std::unique_ptr<StudyStore>>::failure(store_error(
            "study-foreign", "this SQLite file has tables but is not a preylab study", path));
      }
    }
    exec(db, "PRAGMA journal_mode = WAL");
    // NORMAL is durable across application crashes in WAL mode; only an OS crash can lose the
    // last commits (never corrupt the file).
    exec(db, "PRAGMA synchronous = NORMAL");
    exec(db, "PRAGMA foreign_keys = ON");
    exec(db, "PRAGMA cache_size = -65536");  // 64 MiB page cache for bulk imports
    exec(db, "PRAGMA temp_store = MEMORY");
    store_detail::migrate(db);
  } catch (const std::exception& e) {
    return Expected<std::unique_ptr<StudyStore>>::failure(
        store_error("study-open", std::string("cannot open the study: ") + e.what(), path));
  }
  return store;
}

namespace {

// A new, uniquely named empty file next to `target` for a study being created.
Expected<std::string> create_temporary_study_file(const std::string& target) {
  std::string name = target + ".new-XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    return Expected<std::string>::failure(store_error(
        "study-create",
        std::string("cannot create the study next to this path: ") + std::strerror(errno), target));
  }
  close(fd);
  return name;
}

// A study file being created: removed (with its -wal and -shm) unless released. The store owns
// this cleanup; callers never delete study files or their -wal/-shm themselves.
class TemporaryStudy {
 public:
  explicit TemporaryStudy(std::string path) : path_(std::move(path)) {}
  ~TemporaryStudy() { remove(); }
  TemporaryStudy(const TemporaryStudy&) = delete;
  TemporaryStudy& operator=(const TemporaryStudy&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }
  void remove() {
    if (path_.empty())
      return;
    // Only our own uniquely named files: never the study another process may have created.
    for (const char* suffix : {"-wal", "-shm", "-journal", ""})
      ::unlink((path_ + suffix).c_str());
    path_.clear();
  }

 private:
  std::string path_;
};

}  // namespace

Expected<StudyStore::ImportInto> StudyStore::import_into(const std::string& path,
                                                         const ImportBatch& batch,
                                                         const ImportPolicy& policy) {
  const auto into_existing = [&](bool created) -> Expected<ImportInto> {
    auto opened = open(path, OpenMode::existing_only);
    if (!opened.ok())
      return opened.errors();
    ImportInto out;
    out.store = std::move(opened.value());
    out.created = created;
    if (!created) {
      auto report = out.store->import_batch(batch, policy);
      if (!report.ok())
        return report.errors();
      out.report = std::move(report.value());
    }
    return out;
  };
  std::error_code ec;
  if (std::filesystem::exists(path, ec) || std::filesystem::is_symlink(path, ec))
    return into_existing(false);

  auto temporary_path = create_temporary_study_file(path);
  if (!temporary_path.ok())
    return temporary_path.errors();
  TemporaryStudy temporary(std::move(temporary_path.value()));
  ImportReport report;
  {
    auto opened = open(temporary.path(), OpenMode::create_or_open);
    if (!opened.ok())
      return opened.errors();
    sqlite3* db = opened.value()->db_;
    try {
      // The temporary file is this process's alone until it is linked into place and is
      // removed on any failure: a rollback journal in memory is enough, so each page is
      // written once (not to the WAL and then to the file), and the file is synced once below.
      exec(db, "PRAGMA journal_mode = MEMORY");
      exec(db, "PRAGMA synchronous = OFF");
    } catch (const std::exception& e) {
      return Expected<ImportInto>::failure(
          store_error("study-create", std::string("cannot create the study: ") + e.what(), path));
    }
    auto imported = opened.value()->import_batch(batch, policy);
    if (!imported.ok())
      return imported.errors();  // ~TemporaryStudy removes the new file: nothing is left behind
    report = std::move(imported.value());
    try {
      exec(db, "PRAGMA journal_mode = WAL");  // recorded in the file: every later open uses WAL
    } catch (const std::exception& e) {
      return Expected<ImportInto>::failure(
          store_error("study-create", std::string("cannot create the study: ") + e.what(), path));
    }
  }
  if (const int fd = ::open(temporary.path().c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
    const bool synced = ::fsync(fd) == 0;  // on disk before it becomes the study
    ::close(fd);
    if (!synced) {
      return Expected<ImportInto>::failure(store_error(
          "study-create", std::string("cannot sync the new study: ") + std::strerror(errno), path));
    }
  }
  if (::link(temporary.path().c_str(), path.c_str()) != 0) {
    const int error = errno;
    temporary.remove();
    if (error == EEXIST)
      return into_existing(false);  // another process created the study first: import there
    return Expected<ImportInto>::failure(store_error(
        "study-create", std::string("cannot create the study: ") + std::strerror(error), path));
  }
  temporary.remove();  // the study now lives under `path` only
  auto out = into_existing(true);
  if (out.ok())
    out.value().report = std::move(report);
  return out;
}

int StudyStore::schema_version() const {
  return store_detail::read_user_version(db_);
}

// ---- import ---------------------------------------------------------------------------------

Expected<ImportReport> StudyStore::import_batch(const ImportBatch& batch,
                                                const ImportPolicy& policy) {
  try {
    return import_batch_transaction(batch, policy);
  } catch (const std::exception& e) {
    // Disk full, I/O error, a corrupted file: nothing was committed.
    return Expected<ImportReport>::failure(
        store_error("store-failure", std::string("the import was rolled back: ") + e.what()));
  }
}

namespace {

// One import inside its transaction, in three steps: the instances, the raw files, then one run
// at a time. Problems are collected in `errors` (the caller rolls back when there are any).
class ImportWriter {
 public:
  ImportWriter(sqlite3* db, const ImportBatch& batch, const ImportPolicy& policy)
      : db_(db), batch_(batch), policy_(policy), s_(db), imported_at_(now_iso8601_utc()) {
    s_.insert_import.bind(1, imported_at_).bind(2, importer_version_).run();
    import_id_ = sqlite3_last_insert_rowid(db_);
    // Warnings and notes of the batch that belong to a run's files are stored with that run.
    for (const Diagnostic& d : batch.diagnostics)
      diagnostics_by_file_[d.where.file].push_back(&d);
  }

  void write_instances() {
    std::map<std::string, std::string> batch_instance_hash;  // id -> hash within this batch
    for (const Instance& instance : batch_.instances) {
      auto [it, inserted] = batch_instance_hash.emplace(instance.id, instance.content_hash);
      if (!inserted) {
        if (it->second != instance.content_hash) {
          errors.push_back(store_error("instance-conflict",
                                       "instance " + instance.id +
                                           " appears twice in this import with different prey "
                                           "lists (hashes " +
                                           it->second + " and " + instance.content_hash + ")"));
        }
        continue;
      }
      s_.find_instance.bind(1, instance.id);
      if (s_.find_instance.step()) {
        const std::string stored_hash = s_.find_instance.column_text(0);
        s_.find_instance.reset();
        if (stored_hash == instance.content_hash) {
          ++report.instances_unchanged;
        } else {
          errors.push_back(store_error("instance-conflict",
                                       "instance " + instance.id +
                                           " is already in the study with a different prey list "
                                           "(stored hash " +
                                           stored_hash + ", new hash " + instance.content_hash +
                                           "); give the new instance another id"));
        }
        continue;
      }
      s_.find_instance.reset();
      const std::string blob = pack_prey(instance.prey);
      s_.insert_instance.bind(1, instance.id)
          .bind(2, instance.content_hash)
          .bind(3, instance.duration_ms)
          .bind(4, instance.prey_probability)
          .bind(6, static_cast<std::int64_t>(instance.prey.size()))
          .bind_blob(7, blob)
          .bind(8, import_id_)
          .bind_optional(9, instance.arena_diameter_cm)
          .bind_optional(10, instance.nest_radius_cm);
      if (instance.seed)
        s_.insert_instance.bind(5, std::to_string(*instance.seed));
      s_.insert_instance.run();
      ++report.instances_added;
    }
  }

  // Files above this size are written into a zeroblob in pieces (incremental blob I/O): a
  // bound blob is first copied whole into the record SQLite builds, which would double the
  // memory of importing one large log.
  static constexpr std::size_t kIncrementalBlobBytes = std::size_t{4} << 20;  // 4 MiB
  static constexpr std::size_t kBlobPieceBytes = std::size_t{1} << 20;        // 1 MiB

  void write_raw_files() {
    for (const RawFile& file : batch_.files) {
      const std::int64_t size = file.size();
      const bool incremental =
          !file.stream_from.empty() || static_cast<std::size_t>(size) > kIncrementalBlobBytes;
      Statement& insert = incremental ? s_.insert_raw_zeroblob : s_.insert_raw;
      insert.bind(1, file.sha256).bind(2, file.path).bind(3, file.format).bind(4, size);
      if (incremental) {
        insert.bind(5, size);
      } else {
        insert.bind_blob(5, file.bytes);
      }
      insert.bind(6, import_id_).run();
      const int added = sqlite3_changes(db_);
      if (incremental && added > 0) {
        const std::int64_t rowid = sqlite3_last_insert_rowid(db_);
        if (file.stream_from.empty()) {
          write_blob_in_pieces("raw_files", "bytes", rowid, file.bytes);
        } else if (!copy_file_into_blob(rowid, file)) {
          return;  // an error is recorded: the transaction is rolled back
        }
      }
      report.files_stored += added;
      known_files_.insert(file.sha256);
    }
  }

  // Copies a streamed file from disk into its zeroblob in pieces, hashing the copy: the import
  // is refused unless the bytes are still those that were parsed.
  bool copy_file_into_blob(std::int64_t rowid, const RawFile& file) {
    const auto refuse = [&](const std::string& why) {
      errors.push_back(store_error(
          "raw-file-changed", why + "; nothing was imported, import the file again", file.path));
      return false;
    };
    const int fd = ::open(file.stream_from.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
      return refuse(std::string("the file cannot be opened again to be stored: ") +
                    std::strerror(errno));
    struct FdCloser {
      int fd;
      ~FdCloser() { ::close(fd); }
    } closer{fd};
    sqlite3_blob* blob = nullptr;
    if (sqlite3_blob_open(db_, "main", "raw_files", "bytes", rowid, 1, &blob) != SQLITE_OK) {
      sqlite3_blob_close(blob);
      throw SqliteError(db_, "opening a raw file's blob");
    }
    struct BlobCloser {
      sqlite3_blob* blob;
      ~BlobCloser() { sqlite3_blob_close(blob); }
    } blob_closer{blob};
    std::string piece(kBlobPieceBytes, '\0');
    Sha256 hash;
    std::int64_t done = 0;
    for (;;) {
      const ssize_t got = ::read(fd, piece.data(), piece.size());
      if (got < 0 && errno == EINTR)
        continue;
      if (got < 0)
        return refuse(std::string("reading the file again failed: ") + std::strerror(errno));
      if (got == 0)
        break;
      if (done + got > file.size_bytes)
        return refuse("the file grew after it was read");
      if (sqlite3_blob_write(blob, piece.data(), static_cast<int>(got), static_cast<int>(done)) !=
          SQLITE_OK) {
        throw SqliteError(db_, "writing a raw file's blob");
      }
      hash.update(std::string_view(piece.data(), static_cast<std::size_t>(got)));
      done += got;
    }
    if (done != file.size_bytes || hash.hex() != file.sha256)
      return refuse("the file changed on disk after it was read");
    return true;
  }

  void write_blob_in_pieces(const char* table, const char* column, std::int64_t rowid,
                            std::string_view bytes) {
    sqlite3_blob* blob = nullptr;
    if (sqlite3_blob_open(db_, "main", table, column, rowid, 1, &blob) != SQLITE_OK) {
      sqlite3_blob_close(blob);
      throw SqliteError(db_, "opening a raw file's blob");
    }
    for (std::size_t offset = 0; offset < bytes.size(); offset += kBlobPieceBytes) {
      const std::size_t piece = std::min(kBlobPieceBytes, bytes.size() - offset);
      if (sqlite3_blob_write(blob, bytes.data() + offset, static_cast<int>(piece),
                             static_cast<int>(offset)) != SQLITE_OK) {
        sqlite3_blob_close(blob);
        throw SqliteError(db_, "writing a raw file's blob");
      }
    }
    if (sqlite3_blob_close(blob) != SQLITE_OK)
      throw SqliteError(db_, "closing a raw file's blob");
  }

  void write_runs() {
    const int runs_total = static_cast<int>(batch_.runs.size());
    int runs_done = 0;
    for (const Run& run : batch_.runs) {
      write_run(run);
      ++runs_done;
      if (policy_.progress)
        policy_.progress(runs_done, runs_total);
    }
  }

  // Records the counts of this import; false when nothing is new (the caller then rolls back
  // so that the file is left untouched, not even an entry in `imports`).
  bool finish() {
    s_.update_import.bind(1, report.runs_added)
        .bind(2, report.runs_unchanged)
        .bind(3, report.runs_replaced)
        .bind(4, report.instances_added)
        .bind(5, report.files_stored)
        .bind(6, import_id_)
        .run();
    return report.runs_added + report.runs_replaced + report.instances_added + report.files_stored >
           0;
  }

  ImportReport report;
  std::vector<Diagnostic> errors;

 private:
  // The stored version the run becomes (1 for a new key), or nullopt when nothing is to be
  // written (unchanged, or refused with an error).
  std::optional<int> next_version(const Run& run, const std::string& key,
                                  const std::string& content_hash, const std::string& new_file) {
    auto [seen, first_in_batch] = batch_run_hash_.emplace(key, content_hash);
    if (!first_in_batch) {
      if (seen->second == content_hash) {
        ++report.runs_unchanged;
        report.messages.push_back("unchanged " + key + " (twice in this import)");
      } else {
        errors.push_back(store_error("run-conflict",
                                     "run " + key +
                                         " appears twice in this import with different content; "
                                         "the second copy is in " +
                                         new_file,
                                     new_file));
      }
      return std::nullopt;
    }
    s_.find_current.bind(1, key);
    if (!s_.find_current.step()) {
      s_.find_current.reset();
      ++report.runs_added;
      report.messages.push_back("added " + key);
      return 1;
    }
    const std::int64_t old_pk = s_.find_current.column_int64(0);
    const int old_version = s_.find_current.column_int(1);
    const std::string old_hash = s_.find_current.column_text(2);
    const bool old_discarded = s_.find_current.column_text(3) == "discarded";
    s_.find_current.reset();
    if (old_hash == content_hash) {
      ++report.runs_unchanged;
      report.messages.push_back("unchanged " + key);
      return std::nullopt;
    }
    // A run discarded for a major hardware failure is re-run on the same instance
    // (methodology §2): the valid re-run supersedes it without --replace; the discarded
    // version stays stored with its reason.
    const bool rerun_of_discarded = old_discarded && run.status == RunStatus::valid;
    if (!policy_.replace && !rerun_of_discarded) {
      std::vector<std::string> old_files;
      s_.current_files.bind(1, old_pk);
      while (s_.current_files.step())
        old_files.push_back(s_.current_files.column_text(0));
      s_.current_files.reset();
      errors.push_back(store_error(
          "run-conflict",
          "run " + key + " is already in the study with different content (stored from " +
              describe_files(old_files) + ", new from " + describe_files(provenance_paths(run)) +
              "); use --replace to make the new one current and keep the old version",
          new_file));
      return std::nullopt;
    }
    s_.retire.bind(1, old_pk).run();
    const int version = old_version + 1;
    ++report.runs_replaced;
    report.messages.push_back((rerun_of_discarded && !policy_.replace
                                   ? "re-run of discarded " + key + " (now version "
                                   : "replaced " + key + " (now version ") +
                              std::to_string(version) + ")");
    return version;
  }

  void write_run(const Run& run) {
    const std::string key = run_key(run);
    const std::string new_file =
        run.provenance.files.empty() ? std::string() : run.provenance.files.front().path;
    // The parsers deliver sorted events; a copy is made only for a caller that did not.
    std::vector<Event> sorted_copy;
    if (!events_sorted(run.events))
      sorted_copy = sorted_events(run.events);
    const std::vector<Event>& events = sorted_copy.empty() ? run.events : sorted_copy;
    const std::string content_hash = run_content_hash(run, events);

    // The instance must be stored (possibly by this very batch) and be the same prey list.
    s_.find_instance.bind(1, run.instance_id);
    std::optional<std::string> instance_hash;
    if (s_.find_instance.step())
      instance_hash = s_.find_instance.column_text(0);
    s_.find_instance.reset();
    if (!instance_hash) {
      errors.push_back(store_error(
          "instance-missing",
          "run " + key + " uses instance " + run.instance_id +
              ", which is neither in this import nor in the study; import its instance file too",
          new_file));
      return;
    }
    if (!run.instance_hash.empty() && run.instance_hash != *instance_hash) {
      errors.push_back(store_error(
          "instance-hash-mismatch",
          "run " + key + " names instance " + run.instance_id + " with hash " + run.instance_hash +
              " but the instance stored under that id has hash " + *instance_hash,
          new_file));
      return;
    }
    const std::optional<int> version = next_version(run, key, content_hash, new_file);
    if (!version || !errors.empty())
      return;  // unchanged, refused, or the transaction is rolled back anyway: skip the writes

    Statement& r = s_.insert_run;
    r.bind(1, key)
        .bind(2, *version)
        .bind(3, to_string(run.source))
        .bind(4, run.emulated ? 1 : 0)
        .bind(5, run.setup.colony_size)
        .bind(6, run.setup.prey_probability)
        .bind(7, run.setup.key())
        .bind(8, run.strategy)
        .bind(9, to_string(run.parameter_kind))
        .bind(10, run.instance_id)
        .bind(11, *instance_hash)
        .bind(14, run.duration_ms)
        .bind(15, to_string(run.status))
        .bind(16, run.discard_reason)
        .bind(17, run.session_date)
        .bind(18, run.operator_name)
        .bind(19, run.notes)
        .bind(20, parameters_json(run.parameters))
        .bind(21, run.provenance.importer_version.empty() ? importer_version_
                                                          : run.provenance.importer_version)
        .bind(22, content_hash)
        .bind(23, import_id_)
        .bind(24, imported_at_);
    if (run.seed)
      r.bind(12, std::to_string(*run.seed));
    if (run.run_index)
      r.bind(13, *run.run_index);
    r.run();
    const std::int64_t pk = sqlite3_last_insert_rowid(db_);
    for (const Robot& robot : run.robots)
      s_.insert_robot.bind(1, pk).bind(2, robot.id).bind(3, robot.label).run();
    write_events(pk, events);
    write_diagnostics(pk, run);
    write_run_files(pk, run, key);
  }

  // All events of the run as one packed blob (core/event_blob.hpp).
  void write_events(std::int64_t pk, const std::vector<Event>& events) {
    const std::string blob = pack_events(events);
    const bool incremental = blob.size() > kIncrementalBlobBytes;
    Statement& insert = incremental ? s_.insert_run_events_zeroblob : s_.insert_run_events;
    insert.bind(1, pk)
        .bind(2, static_cast<std::int64_t>(events.size()))
        .bind(3, kEventBlobEncoding);
    if (incremental) {
      insert.bind(4, static_cast<std::int64_t>(blob.size()));
    } else {
      insert.bind_blob(4, blob);
    }
    insert.run();
    if (incremental)
      write_blob_in_pieces("run_events", "events", pk, blob);
  }

  // The run's own warnings and notes, plus batch diagnostics positioned in one of its files
  // (errors never reach the store).
  void write_diagnostics(std::int64_t pk, const Run& run) {
    std::vector<const Diagnostic*> kept;
    const auto same = [](const Diagnostic* a, const Diagnostic* b) {
      return a->where.file == b->where.file && a->where.line == b->where.line &&
             a->where.column == b->where.column && a->code == b->code && a->message == b->message;
    };
    const auto keep = [&](const Diagnostic* d) {
      if (std::none_of(kept.begin(), kept.end(), [&](const auto* k) { return same(k, d); }))
        kept.push_back(d);
    };
    for (const Diagnostic& d : run.warnings)
      keep(&d);
    for (const SourceFile& file : run.provenance.files) {
      auto it = diagnostics_by_file_.find(file.path);
      if (it == diagnostics_by_file_.end())
        continue;
      for (const Diagnostic* d : it->second) {
        if (d->severity != Severity::error)
          keep(d);
      }
    }
    std::int64_t seq = 0;
    for (const Diagnostic* d : kept) {
      s_.insert_warning.bind(1, pk)
          .bind(2, seq++)
          .bind(3, to_string(d->severity))
          .bind(4, d->where.file)
          .bind(5, d->where.line)
          .bind(6, d->where.column)
          .bind(7, d->code)
          .bind(8, d->message)
          .run();
    }
  }

  void write_run_files(std::int64_t pk, const Run& run, const std::string& key) {
    std::int64_t seq = 0;
    for (const SourceFile& file : run.provenance.files) {
      if (!known_files_.contains(file.sha256)) {
        // Provenance may name a file whose bytes are already stored by an earlier import.
        Statement stored(db_, "SELECT 1 FROM raw_files WHERE sha256 = ?");
        stored.bind(1, file.sha256);
        if (!stored.step()) {
          errors.push_back(store_error("raw-file-missing",
                                       "run " + key + " names source file " + file.path +
                                           " whose bytes are not part of this import",
                                       file.path));
          return;
        }
      }
      s_.insert_run_file.bind(1, pk)
          .bind(2, seq++)
          .bind(3, file.sha256)
          .bind(4, file.path)
          .bind(5, file.format)
          .run();
    }
  }

  sqlite3* db_;
  const ImportBatch& batch_;
  const ImportPolicy& policy_;
  ImportStatements s_;
  const std::string imported_at_;
  const std::string importer_version_ = default_importer_version();
  std::int64_t import_id_ = 0;
  std::unordered_map<std::string, std::vector<const Diagnostic*>> diagnostics_by_file_;
  std::set<std::string> known_files_;                  // sha256 of every file of this batch
  std::map<std::string, std::string> batch_run_hash_;  // key -> content hash within this batch
};

}  // namespace

Expected<ImportReport> StudyStore::import_batch_transaction(const ImportBatch& batch,
                                                            const ImportPolicy& policy) {
  if (has_errors(batch.diagnostics)) {
    return Expected<ImportReport>::failure(
        store_error("batch-has-errors", "the batch holds parse errors; nothing was imported"));
  }
  Transaction transaction(db_);
  ImportWriter writer(db_, batch, policy);
  writer.write_instances();  // first: runs reference them
  writer.write_raw_files();
  writer.write_runs();
  if (!writer.errors.empty())
    return std::move(writer.errors);  // ~Transaction rolls back
  if (writer.finish())
    transaction.commit();
  return std::move(writer.report);
}

// ---- queries --------------------------------------------------------------------------------

namespace {

constexpr const char* kRunColumns =
    "pk, key, source, emulated, colony_size, prey_probability, strategy, parameter_kind, "
    "instance_id, instance_hash, seed, run_index, duration_ms, status, discard_reason, "
    "session_date, operator, notes, parameters, importer_version";

// WHERE clause for a filter over current runs; binds in the order of parameters 1..n.
std::string filter_sql(const RunFilter& filter) {
  std::string sql = " WHERE is_current = 1";
  if (filter.source)
    sql += " AND source = ?";
  if (filter.setup)
    sql += " AND colony_size = ? AND setup = ?";
  if (filter.strategy)
    sql += " AND strategy = ?";
  if (!filter.include_discarded)
    sql += " AND status = 'valid'";
  return sql;
}

void bind_filter(Statement& statement, const RunFilter& filter) {
  int index = 1;
  if (filter.source)
    statement.bind(index++, to_string(*filter.source));
  if (filter.setup) {
    statement.bind(index++, filter.setup->colony_size);
    statement.bind(index++, filter.setup->key());
  }
  if (filter.strategy)
    statement.bind(index++, *filter.strategy);
}

// A run's key, source, emulated flag, setup and strategy from columns first .. first + 5 of the
// row (the order kRunColumns and list_runs select them in), into a Run or a RunSummary.
template <typename RunLike>
void read_run_identity(const Statement& row, int first, RunLike& run) {
  run.id = row.column_text(first);
  run.source = run_source_from_string(row.column_text(first + 1)).value_or(RunSource::sim);
  run.emulated = row.column_int(first + 2) != 0;
  run.setup.colony_size = row.column_int(first + 3);
  run.setup.prey_probability = row.column_double(first + 4);
  run.strategy = row.column_text(first + 5);
}

class RunLoader {
 public:
  explicit RunLoader(sqlite3* db)
      : robots_(db, "SELECT robot, label FROM robots WHERE run = ? ORDER BY robot"),
        events_(db, "SELECT event_count, encoding, events FROM run_events WHERE run = ?"),
        warnings_(db,
                  "SELECT severity, file, line, \"column\", code, message FROM warnings "
                  "WHERE run = ? ORDER BY seq"),
        files_(db,
               "SELECT f.path, f.sha256, r.size_bytes, f.format FROM run_files f "
               "JOIN raw_files r ON r.sha256 = f.sha256 WHERE f.run = ? ORDER BY f.seq") {}

  // `row` is positioned on a row of kRunColumns.
  Run load(const Statement& row) {
    Run run;
    const std::int64_t pk = row.column_int64(0);
    read_run_identity(row, 1, run);
    run.parameter_kind =
        parameter_kind_from_string(row.column_text(7)).value_or(ParameterKind::rest_time_s);
    run.instance_id = row.column_text(8);
    run.instance_hash = row.column_text(9);
    run.seed = parse_seed(row, 10);
    if (!row.is_null(11))
      run.run_index = row.column_int(11);
    run.duration_ms = row.column_int64(12);
    run.status = run_status_from_string(row.column_text(13)).value_or(RunStatus::valid);
    run.discard_reason = row.column_text(14);
    run.session_date = row.column_text(15);
    run.operator_name = row.column_text(16);
    run.notes = row.column_text(17);
    run.parameters = parameters_from_json(row.column_text(18));
    run.provenance.importer_version = row.column_text(19);

    robots_.bind(1, pk);
    while (robots_.step())
      run.robots.push_back(Robot{robots_.column_int(0), robots_.column_text(1)});
    robots_.reset();
    events_.bind(1, pk);
    if (events_.step()) {
      const std::int64_t count = events_.column_int64(0);
      const std::string encoding = events_.column_text(1);
      std::optional<std::vector<Event>> events;
      if (encoding == kEventBlobEncoding && count >= 0)
        events = unpack_events(events_.column_blob_view(2), static_cast<std::size_t>(count));
      if (!events) {
        events_.reset();
        // A damaged study file is the user's input (load_validation_ledger's "study-damaged"),
        // but still thrown (exit 3) until load_run and load_runs return Expected; their callers
        // are in usecases/ and app/.
        throw std::runtime_error("the events of run " + run.id + " are unreadable (encoding " +
                                 encoding + "): the study file is damaged");
      }
      run.events = std::move(*events);
    }
    events_.reset();
    warnings_.bind(1, pk);
    while (warnings_.step()) {
      Diagnostic d;
      d.severity = severity_from_string(warnings_.column_text(0)).value_or(Severity::warning);
      d.where = SourcePosition{warnings_.column_text(1), warnings_.column_int(2),
                               warnings_.column_int(3)};
      d.code = warnings_.column_text(4);
      d.message = warnings_.column_text(5);
      run.warnings.push_back(std::move(d));
    }
    warnings_.reset();
    files_.bind(1, pk);
    while (files_.step()) {
      run.provenance.files.push_back(SourceFile{files_.column_text(0), files_.column_text(1),
                                                files_.column_int64(2), files_.column_text(3)});
    }
    files_.reset();
    return run;
  }

 private:
  Statement robots_, events_, warnings_, files_;
};

Instance instance_from_row(const Statement& row) {
  Instance instance;
  instance.id = row.column_text(0);
  instance.content_hash = row.column_text(1);
  instance.duration_ms = row.column_int64(2);
  instance.prey_probability = row.column_double(3);
  instance.seed = parse_seed(row, 4);
  instance.prey = unpack_prey(row.column_blob(5));
  if (!row.is_null(6))
    instance.arena_diameter_cm = row.column_double(6);
  if (!row.is_null(7))
    instance.nest_radius_cm = row.column_double(7);
  return instance;
}

constexpr const char* kInstanceColumns =
    "id, content_hash, duration_ms, prey_probability, seed, prey, arena_diameter_cm, "
    "nest_radius_cm";

}  // namespace

std::vector<RunSummary> StudyStore::list_runs(const RunFilter& filter) const {
  Statement statement(
      db_,
      "SELECT key, source, emulated, colony_size, prey_probability, strategy, "
      "instance_id, seed, status, discard_reason, "
      "(SELECT count(*) FROM warnings w WHERE w.run = runs.pk AND w.severity <> 'note'), "
      "(SELECT count(*) FROM warnings w WHERE w.run = runs.pk AND w.severity = 'note') "
      "FROM runs" +
          filter_sql(filter) + " ORDER BY key");
  bind_filter(statement, filter);
  std::vector<RunSummary> out;
  while (statement.step()) {
    RunSummary summary;
    read_run_identity(statement, 0, summary);
    summary.instance_id = statement.column_text(6);
    summary.seed = parse_seed(statement, 7);
    summary.status = run_status_from_string(statement.column_text(8)).value_or(RunStatus::valid);
    summary.discard_reason = statement.column_text(9);
    summary.warning_count = statement.column_int(10);
    summary.note_count = statement.column_int(11);
    out.push_back(std::move(summary));
  }
  return out;
}

std::optional<Run> StudyStore::load_run(const std::string& run_id) const {
  Statement statement(
      db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE key = ? AND is_current = 1");
  statement.bind(1, run_id);
  if (!statement.step())
    return std::nullopt;
  RunLoader loader(db_);
  return loader.load(statement);
}

std::vector<Run> StudyStore::load_runs(const RunFilter& filter) const {
  Statement statement(db_, std::string("SELECT ") + kRunColumns + " FROM runs" +
                               filter_sql(filter) + " ORDER BY key");
  bind_filter(statement, filter);
  RunLoader loader(db_);
  std::vector<Run> out;
  while (statement.step())
    out.push_back(loader.load(statement));
  return out;
}

std::optional<Instance> StudyStore::load_instance(const std::string& instance_id) const {
  Statement statement(db_,
                      std::string("SELECT ") + kInstanceColumns + " FROM instances WHERE id = ?");
  statement.bind(1, instance_id);
  if (!statement.step())
    return std::nullopt;
  return instance_from_row(statement);
}

std::vector<Instance> StudyStore::load_instances() const {
  Statement statement(db_,
                      std::string("SELECT ") + kInstanceColumns + " FROM instances ORDER BY id");
  std::vector<Instance> out;
  while (statement.step())
    out.push_back(instance_from_row(statement));
  return out;
}

std::vector<RawFile> StudyStore::raw_files() const {
  Statement statement(db_,
                      "SELECT path, format, sha256, bytes FROM raw_files ORDER BY path, sha256");
  std::vector<RawFile> out;
  while (statement.step()) {
    out.push_back(RawFile{statement.column_text(0),
                          statement.column_text(1),
                          statement.column_text(2),
                          statement.column_blob(3),
                          {},
                          0});
  }
  return out;
}

std::string StudyStore::content_hash() const {
  std::string text = "preylab-study-v1\n";
  Statement instances(db_, "SELECT id, content_hash FROM instances ORDER BY id");
  while (instances.step()) {
    text += "instance " + instances.column_text(0) + ' ' + instances.column_text(1) + '\n';
  }
  Statement runs(db_, "SELECT key, content_hash FROM runs WHERE is_current = 1 ORDER BY key");
  while (runs.step())
    text += "run " + runs.column_text(0) + ' ' + runs.column_text(1) + '\n';
  return sha256_hex(text);
}

std::string StudyStore::integrity_check() const {
  Statement statement(db_, "PRAGMA integrity_check");
  std::string out;
  while (statement.step()) {
    if (!out.empty())
      out += '\n';
    out += statement.column_text(0);
  }
  return out;
}

std::vector<StudyStore::RunVersion> StudyStore::run_versions(const std::string& run_id) const {
  Statement statement(db_,
                      "SELECT version, is_current, content_hash, imported_at FROM runs "
                      "WHERE key = ? ORDER BY version");
  statement.bind(1, run_id);
  std::vector<RunVersion> out;
  while (statement.step()) {
    out.push_back(RunVersion{statement.column_int(0), statement.column_int(1) != 0,
                             statement.column_text(2), statement.column_text(3)});
  }
  return out;
}

// ---- validation ledger ----------------------------------------------------------------------

namespace {

// A read transaction: the ledger's three tables are read in one snapshot, so a look recorded
// meanwhile by another process is seen whole or not at all. Never takes the write lock.
class ReadSnapshot {
 public:
  explicit ReadSnapshot(sqlite3* db) : db_(db) { exec(db_, "BEGIN"); }
  ~ReadSnapshot() { sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr); }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;

 private:
  sqlite3* db_;
};

std::string run_ids_json(const std::vector<std::string>& ids) {
  return nlohmann::json(ids).dump();
}

std::optional<std::vector<std::string>> run_ids_from_json(const std::string& text) {
  const nlohmann::json array = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!array.is_array())
    return std::nullopt;
  std::vector<std::string> ids;
  ids.reserve(array.size());
  for (const nlohmann::json& id : array) {
    if (!id.is_string())
      return std::nullopt;
    ids.push_back(id.get<std::string>());
  }
  return ids;
}

// A validation_margins row selected as (member, margin, scale, sim_reference, rule, first_look).
ValidationMarginRecord margin_from_row(const Statement& row) {
  return ValidationMarginRecord{row.column_text(0),   row.column_double(1), row.column_double(2),
                                row.column_double(3), row.column_text(4),   row.column_int(5)};
}

bool same_margin(const ValidationMarginRecord& a, const ValidationMarginRecord& b) {
  return a.member == b.member && a.margin == b.margin && a.scale == b.scale &&
         a.sim_reference == b.sim_reference && a.rule == b.rule && a.first_look == b.first_look;
}

std::string describe_margin(const ValidationMarginRecord& margin) {
  std::string out = "margin ";
  append_number(out, margin.margin);
  out += ", scale ";
  append_number(out, margin.scale);
  out += ", sim_reference ";
  append_number(out, margin.sim_reference);
  out += ", rule \"" + margin.rule + "\", first look " + std::to_string(margin.first_look);
  return out;
}

// What can be checked without the study: everything the schema would refuse, as diagnostics.
std::vector<Diagnostic> check_look(const ValidationLookRecord& look,
                                   const std::vector<ValidationMarginRecord>& new_margins) {
  std::vector<Diagnostic> errors;
  const auto invalid = [&](std::string message) {
    errors.push_back(store_error("validation-look-invalid", "look " + std::to_string(look.look) +
                                                                ": " + std::move(message) +
                                                                "; nothing was recorded"));
  };
  if (look.look < 1)
    invalid("the look number must be 1 or more");
  if (look.design != "anytime" && look.design != "fixed")
    invalid("design \"" + look.design + "\" is neither \"anytime\" nor \"fixed\"");
  if (look.lab_runs < 0)
    invalid("lab_runs is negative (" + std::to_string(look.lab_runs) + ")");
  if (!std::isfinite(look.lab_runs_per_cell) || look.lab_runs_per_cell < 0.0)
    invalid("lab_runs_per_cell is negative or not finite");
  if (!nlohmann::json::accept(look.summary_json))
    invalid("summary_json is not JSON");
  std::set<std::tuple<std::string, std::string, std::string>> cells;
  for (const ValidationCellRecord& cell : look.cells) {
    if (!cells.emplace(cell.setup, cell.strategy, cell.instance_id).second) {
      invalid("the cell " + cell.setup + " " + cell.strategy + " " + cell.instance_id +
              " is given twice");
    }
  }
  std::map<std::string, const ValidationMarginRecord*> given;
  for (const ValidationMarginRecord& margin : new_margins) {
    if (margin.member.empty())
      invalid("a margin has no member");
    if (!std::isfinite(margin.margin) || !std::isfinite(margin.scale) ||
        !std::isfinite(margin.sim_reference)) {
      invalid("the margin of " + margin.member + " is not finite (" + describe_margin(margin) +
              ")");
    }
    auto [it, inserted] = given.emplace(margin.member, &margin);
    if (!inserted && !same_margin(*it->second, margin)) {
      errors.push_back(store_error("validation-margin-conflict",
                                   "the margin of " + margin.member +
                                       " is given twice with different values (" +
                                       describe_margin(*it->second) + "; " +
                                       describe_margin(margin) + "); nothing was recorded"));
    }
  }
  return errors;
}

}  // namespace

Expected<ValidationLedger> StudyStore::load_validation_ledger() const {
  try {
    ReadSnapshot snapshot(db_);
    ValidationLedger ledger;
    Statement margins(db_,
                      "SELECT member, margin, scale, sim_reference, rule, first_look "
                      "FROM validation_margins ORDER BY member");
    while (margins.step())
      ledger.margins.push_back(margin_from_row(margins));
    Statement looks(db_,
                    "SELECT look, recorded_at, design, lab_runs, lab_runs_per_cell, summary_json "
                    "FROM validation_looks ORDER BY look");
    std::map<int, std::size_t> index_of_look;
    while (looks.step()) {
      ValidationLookRecord look;
      look.look = looks.column_int(0);
      look.recorded_at = looks.column_text(1);
      look.design = looks.column_text(2);
      look.lab_runs = looks.column_int(3);
      look.lab_runs_per_cell = looks.column_double(4);
      look.summary_json = looks.column_text(5);
      index_of_look[look.look] = ledger.looks.size();
      ledger.looks.push_back(std::move(look));
    }
    Statement cells(db_,
                    "SELECT look, setup, strategy, instance_id, lab_run_ids, sim_run_ids "
                    "FROM validation_look_cells ORDER BY look, setup, strategy, instance_id");
    while (cells.step()) {
      const int look = cells.column_int(0);
      ValidationCellRecord cell;
      cell.setup = cells.column_text(1);
      cell.strategy = cells.column_text(2);
      cell.instance_id = cells.column_text(3);
      auto lab = run_ids_from_json(cells.column_text(4));
      auto sim = run_ids_from_json(cells.column_text(5));
      const auto it = index_of_look.find(look);
      if (!lab || !sim || it == index_of_look.end()) {
        return Expected<ValidationLedger>::failure(store_error(
            "study-damaged", "the validation cell " + cell.setup + " " + cell.strategy + " " +
                                 cell.instance_id + " of look " + std::to_string(look) +
                                 " is unreadable (its run ids are not a JSON array of strings, "
                                 "or its look is missing): the study file is damaged"));
      }
      cell.lab_run_ids = std::move(*lab);
      cell.sim_run_ids = std::move(*sim);
      ledger.looks[it->second].cells.push_back(std::move(cell));
    }
    return ledger;
  } catch (const std::exception& e) {
    return Expected<ValidationLedger>::failure(store_error(
        "store-failure", std::string("cannot read the validation ledger: ") + e.what()));
  }
}

Expected<int> StudyStore::record_validation_look(
    const ValidationLookRecord& look, const std::vector<ValidationMarginRecord>& new_margins) {
  if (auto errors = check_look(look, new_margins); !errors.empty())
    return errors;
  try {
    return record_validation_look_transaction(look, new_margins);
  } catch (const std::exception& e) {
    // Disk full, I/O error, a corrupted file, a lock held past the busy timeout: nothing was
    // committed.
    return Expected<int>::failure(store_error(
        "store-failure", std::string("the validation look was not recorded: ") + e.what()));
  }
}

Expected<int> StudyStore::record_validation_look_transaction(
    const ValidationLookRecord& look, const std::vector<ValidationMarginRecord>& new_margins) {
  Transaction transaction(db_);  // BEGIN IMMEDIATE: one validate at a time past this line
  Statement last(db_, "SELECT coalesce(max(look), 0) FROM validation_looks");
  const int last_look = last.step() ? last.column_int(0) : 0;
  last.reset();
  if (look.look <= last_look) {
    return Expected<int>::failure(store_error(
        "validation-look-race", "another validate recorded look " + std::to_string(look.look) +
                                    " meanwhile (the study's last look is now " +
                                    std::to_string(last_look) +
                                    "); nothing was recorded: run validate again"));
  }
  if (look.look != last_look + 1) {
    return Expected<int>::failure(store_error(
        "validation-look-number", "look " + std::to_string(look.look) +
                                      " does not follow the study's last look " +
                                      std::to_string(last_look) + " (it must be look " +
                                      std::to_string(last_look + 1) + "); nothing was recorded"));
  }

  std::vector<Diagnostic> errors;
  std::vector<const ValidationMarginRecord*> to_insert;
  std::set<std::string> seen;
  Statement stored(db_,
                   "SELECT member, margin, scale, sim_reference, rule, first_look "
                   "FROM validation_margins WHERE member = ?");
  for (const ValidationMarginRecord& margin : new_margins) {
    if (!seen.insert(margin.member).second)
      continue;  // given twice, identically (check_look refused anything else)
    stored.bind(1, margin.member);
    if (stored.step()) {
      const ValidationMarginRecord existing = margin_from_row(stored);
      stored.reset();
      if (!same_margin(existing, margin)) {
        errors.push_back(store_error("validation-margin-conflict",
                                     "the margin of " + margin.member + " was fixed at look " +
                                         std::to_string(existing.first_look) + " (" +
                                         describe_margin(existing) +
                                         ") and cannot change (given: " + describe_margin(margin) +
                                         "); nothing was recorded"));
      }
      continue;
    }
    stored.reset();
    if (margin.first_look != look.look) {
      errors.push_back(store_error("validation-margin-look",
                                   "the new margin of " + margin.member + " names first look " +
                                       std::to_string(margin.first_look) +
                                       " but is fixed by look " + std::to_string(look.look) +
                                       "; nothing was recorded"));
      continue;
    }
    to_insert.push_back(&margin);
  }
  if (!errors.empty())
    return errors;  // ~Transaction rolls back

  Statement insert_look(db_,
                        "INSERT INTO validation_looks (look, recorded_at, design, lab_runs, "
                        "lab_runs_per_cell, summary_json, preylab_version) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?)");
  insert_look.bind(1, look.look)
      .bind(2, now_iso8601_utc())
      .bind(3, look.design)
      .bind(4, look.lab_runs)
      .bind(5, look.lab_runs_per_cell)
      .bind(6, look.summary_json)
      .bind(7, default_importer_version())
      .run();
  Statement insert_cell(db_,
                        "INSERT INTO validation_look_cells (look, setup, strategy, instance_id, "
                        "lab_run_ids, sim_run_ids) VALUES (?, ?, ?, ?, ?, ?)");
  for (const ValidationCellRecord& cell : look.cells) {
    insert_cell.bind(1, look.look)
        .bind(2, cell.setup)
        .bind(3, cell.strategy)
        .bind(4, cell.instance_id)
        .bind(5, run_ids_json(cell.lab_run_ids))
        .bind(6, run_ids_json(cell.sim_run_ids))
        .run();
  }
  Statement insert_margin(db_,
                          "INSERT INTO validation_margins (member, margin, scale, sim_reference, "
                          "rule, first_look) VALUES (?, ?, ?, ?, ?, ?)");
  for (const ValidationMarginRecord* margin : to_insert) {
    insert_margin.bind(1, margin->member)
        .bind(2, margin->margin)
        .bind(3, margin->scale)
        .bind(4, margin->sim_reference)
        .bind(5, margin->rule)
        .bind(6, margin->first_look)
        .run();
  }
  transaction.commit();
  return look.look;
}

}  // namespace preylab::core
