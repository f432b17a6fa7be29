#pragma once
// Internal to the study store (core/study_store.cpp, core/store_schema.cpp): a thin RAII layer
// over SQLite's C API. SQLite is used directly rather than through a C++ wrapper because
// Debian 12 ships no maintained one that we already depend on; the layer is only what the store
// needs (prepared statements, typed binds and columns, transactions).
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace preylab::core::store_detail {

// SQLite failures that are not caused by the user's data (disk full, I/O error, corrupted
// file) are broken contracts for the store: they travel as this exception and the public API
// turns them into Diagnostics where it can.
class SqliteError : public std::runtime_error {
 public:
  SqliteError(sqlite3* db, const std::string& what)
      : std::runtime_error(what + ": " + (db != nullptr ? sqlite3_errmsg(db) : "sqlite")),
        code_(db != nullptr ? sqlite3_extended_errcode(db) : SQLITE_ERROR) {}
  [[nodiscard]] int code() const { return code_; }

 private:
  int code_;
};

inline void exec(sqlite3* db, const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message != nullptr ? message : "unknown error";
    sqlite3_free(message);
    throw std::runtime_error(std::string("sqlite: ") + text +
                             " (in: " + std::string(sql).substr(0, 80) + ")");
  }
}

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql) : db_(db) {
    if (sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                           &stmt_, nullptr) != SQLITE_OK) {
      throw SqliteError(db, "prepare '" + std::string(sql) + "'");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, std::int64_t value) {
    check(sqlite3_bind_int64(stmt_, index, value), "bind int");
    return *this;
  }
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  // NaN is stored as NULL (SQLite has no NaN); column_double_or_nan() reads it back.
  Statement& bind(int index, double value) {
    check(sqlite3_bind_double(stmt_, index, value), "bind double");
    return *this;
  }
  Statement& bind(int index, std::string_view text) {
    check(
        sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
        "bind text");
    return *this;
  }
  Statement& bind(int index, const std::string& text) {
    return bind(index, std::string_view(text));
  }
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  // Bytes are bound without copying: the caller keeps them alive until step() returns.
  Statement& bind_blob(int index, std::string_view bytes) {
    check(sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_STATIC),
          "bind blob");
    return *this;
  }
  Statement& bind_null(int index) {
    check(sqlite3_bind_null(stmt_, index), "bind null");
    return *this;
  }
  template <class T>
  Statement& bind_optional(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  // true while a row is available; false when done.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW)
      return true;
    if (rc == SQLITE_DONE)
      return false;
    throw SqliteError(db_, "step");
  }
  // Runs a statement that returns no row and resets it for reuse.
  void run() {
    step();
    reset();
  }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  [[nodiscard]] bool is_null(int column) const {
    return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
  }
  [[nodiscard]] std::int64_t column_int64(int column) const {
    return sqlite3_column_int64(stmt_, column);
  }
  [[nodiscard]] int column_int(int column) const { return sqlite3_column_int(stmt_, column); }
  [[nodiscard]] double column_double(int column) const {
    return sqlite3_column_double(stmt_, column);
  }
  [[nodiscard]] std::string column_text(int column) const {
    const auto* text = sqlite3_column_text(stmt_, column);
    const int size = sqlite3_column_bytes(stmt_, column);
    return text != nullptr
               ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size))
               : std::string();
  }
  // The blob without a copy; valid until the next step() or reset().
  [[nodiscard]] std::string_view column_blob_view(int column) const {
    const void* data = sqlite3_column_blob(stmt_, column);
    const int size = sqlite3_column_bytes(stmt_, column);
    return data != nullptr
               ? std::string_view(static_cast<const char*>(data), static_cast<std::size_t>(size))
               : std::string_view();
  }
  [[nodiscard]] std::string column_blob(int column) const {
    return std::string(column_blob_view(column));
  }

 private:
  void check(int rc, const char* what) const {
    if (rc != SQLITE_OK)
      throw SqliteError(db_, what);
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Schema management (core/store_schema.cpp).
inline constexpr int kApplicationId = 0x50524c42;  // "PRLB": marks a file as a preylab study
[[nodiscard]] int latest_schema_version();
[[nodiscard]] int read_user_version(sqlite3* db);
[[nodiscard]] int read_application_id(sqlite3* db);
// Applies every migration newer than the file's user_version, each in its own transaction.
void migrate(sqlite3* db);

}  // namespace preylab::core::store_detail
