// The study file's schema and its migrations (docs/study-store.md describes every table).
// A migration is appended, never edited: a study written by an older preylab is upgraded in
// place on open; a study newer than this build is refused (see StudyStore::open).
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/event_blob.hpp"
#include "core/model.hpp"
#include "core/store_sqlite.hpp"

namespace preylab::core::store_detail {

namespace {

struct Migration {
  int version;
  const char* description;
  const char* sql;
  void (*convert)(sqlite3* db) = nullptr;  // data conversion after `sql`, same transaction
};

// Version 1: everything. Times are integer ms, probabilities per second, as in core/model.hpp.
constexpr const char* kMigration1 = R"sql(
CREATE TABLE schema_migrations (
  version     INTEGER PRIMARY KEY,
  description TEXT NOT NULL,
  applied_at  TEXT NOT NULL
);
CREATE TABLE imports (
  id               INTEGER PRIMARY KEY,
  imported_at      TEXT NOT NULL,            -- ISO 8601 UTC
  importer_version TEXT NOT NULL,
  runs_added       INTEGER NOT NULL,
  runs_unchanged   INTEGER NOT NULL,
  runs_replaced    INTEGER NOT NULL,
  instances_added  INTEGER NOT NULL,
  files_stored     INTEGER NOT NULL
);
CREATE TABLE instances (
  id               TEXT PRIMARY KEY,
  content_hash     TEXT NOT NULL,            -- SHA-256 hex of the canonical prey list
  duration_ms      INTEGER NOT NULL,
  prey_probability REAL NOT NULL,            -- per second
  seed             TEXT,                     -- decimal uint64; NULL when not generated
  prey_count       INTEGER NOT NULL,
  prey             BLOB NOT NULL,            -- prey_count x (int64 appear_ms, f64 x_cm, f64 y_cm), little endian
  arena_diameter_cm REAL,                    -- informational, from the instance header
  nest_radius_cm   REAL,
  import_id        INTEGER NOT NULL REFERENCES imports(id)
);
CREATE TABLE runs (
  pk               INTEGER PRIMARY KEY,
  key              TEXT NOT NULL,            -- core::run_key()
  version          INTEGER NOT NULL,         -- 1, 2, ... per key; --replace adds one
  is_current       INTEGER NOT NULL CHECK (is_current IN (0, 1)),
  source           TEXT NOT NULL CHECK (source IN ('sim', 'real')),
  emulated         INTEGER NOT NULL CHECK (emulated IN (0, 1)),
  colony_size      INTEGER NOT NULL,
  prey_probability REAL NOT NULL,            -- per second
  setup            TEXT NOT NULL,            -- core::Setup::key(), e.g. "4x0.01"
  strategy         TEXT NOT NULL,
  parameter_kind   TEXT NOT NULL CHECK (parameter_kind IN ('leave_probability_per_s', 'rest_time_s')),
  instance_id      TEXT NOT NULL REFERENCES instances(id),
  instance_hash    TEXT NOT NULL,
  seed             TEXT,                     -- decimal uint64; NULL for real runs
  run_index        INTEGER,
  duration_ms      INTEGER NOT NULL,
  status           TEXT NOT NULL CHECK (status IN ('valid', 'discarded')),
  discard_reason   TEXT NOT NULL,
  session_date     TEXT NOT NULL,
  operator         TEXT NOT NULL,
  notes            TEXT NOT NULL,
  parameters       TEXT NOT NULL,            -- JSON object of the simulator's header parameters
  importer_version TEXT NOT NULL,
  content_hash     TEXT NOT NULL,            -- SHA-256 of the run's canonical content
  import_id        INTEGER NOT NULL REFERENCES imports(id),
  imported_at      TEXT NOT NULL,
  UNIQUE (key, version)
);
CREATE UNIQUE INDEX runs_one_current ON runs(key) WHERE is_current = 1;
CREATE INDEX runs_by_instance ON runs(instance_id);
CREATE TABLE robots (
  run   INTEGER NOT NULL REFERENCES runs(pk),
  robot INTEGER NOT NULL,
  label TEXT NOT NULL,
  PRIMARY KEY (run, robot)
) WITHOUT ROWID;
CREATE TABLE event_kinds (
  code INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE
);
INSERT INTO event_kinds (code, name) VALUES
  (0, 'left_nest'), (1, 'prey_gripped'), (2, 'prey_deposited'),
  (3, 'gave_up'), (4, 'back_in_nest'), (5, 'parameter');
CREATE TABLE events (
  run   INTEGER NOT NULL REFERENCES runs(pk),
  seq   INTEGER NOT NULL,                    -- position after sorting by (t_ms, robot)
  t_ms  INTEGER NOT NULL,
  robot INTEGER NOT NULL,
  kind  INTEGER NOT NULL REFERENCES event_kinds(code),
  value REAL,                                -- NULL = NaN (no value / unknown prey)
  PRIMARY KEY (run, seq)
) WITHOUT ROWID;
CREATE TABLE warnings (
  run      INTEGER NOT NULL REFERENCES runs(pk),
  seq      INTEGER NOT NULL,
  severity TEXT NOT NULL,
  file     TEXT NOT NULL,
  line     INTEGER NOT NULL,
  column   INTEGER NOT NULL,
  code     TEXT NOT NULL,
  message  TEXT NOT NULL,
  PRIMARY KEY (run, seq)
) WITHOUT ROWID;
CREATE TABLE raw_files (
  sha256     TEXT PRIMARY KEY,               -- hex of bytes; content is stored once
  path       TEXT NOT NULL,                  -- path as first imported
  format     TEXT NOT NULL,
  size_bytes INTEGER NOT NULL,
  bytes      BLOB NOT NULL,
  import_id  INTEGER NOT NULL REFERENCES imports(id)
);
CREATE TABLE run_files (
  run    INTEGER NOT NULL REFERENCES runs(pk),
  seq    INTEGER NOT NULL,                   -- order of Provenance::files
  sha256 TEXT NOT NULL REFERENCES raw_files(sha256),
  path   TEXT NOT NULL,                      -- path as given for this run's import
  format TEXT NOT NULL,
  PRIMARY KEY (run, seq)
) WITHOUT ROWID;
)sql";

// Version 2: a run's events in one packed blob (core/event_blob.hpp) instead of one row per
// event; the rows of a version-1 study are packed by pack_v1_events() and the table dropped.
constexpr const char* kMigration2 = R"sql(
CREATE TABLE run_events (
  run         INTEGER PRIMARY KEY REFERENCES runs(pk),
  event_count INTEGER NOT NULL,
  encoding    TEXT NOT NULL,                 -- 'packed-v1' (docs/study-store.md, "Event blob")
  events      BLOB NOT NULL
);
)sql";

void pack_v1_events(sqlite3* db) {
  Statement runs(db, "SELECT pk FROM runs ORDER BY pk");
  Statement rows(db, "SELECT t_ms, robot, kind, value FROM events WHERE run = ? ORDER BY seq");
  Statement insert(
      db, "INSERT INTO run_events (run, event_count, encoding, events) VALUES (?, ?, ?, ?)");
  while (runs.step()) {
    const std::int64_t pk = runs.column_int64(0);
    std::vector<Event> events;
    rows.bind(1, pk);
    while (rows.step()) {
      Event event;
      event.t_ms = rows.column_int64(0);
      event.robot = rows.column_int(1);
      event.kind = static_cast<EventKind>(std::clamp(rows.column_int(2), 0, 5));
      event.value =
          rows.is_null(3) ? std::numeric_limits<double>::quiet_NaN() : rows.column_double(3);
      events.push_back(event);
    }
    rows.reset();
    const std::string blob = pack_events(events);
    insert.bind(1, pk)
        .bind(2, static_cast<std::int64_t>(events.size()))
        .bind(3, kEventBlobEncoding)
        .bind_blob(4, blob)
        .run();
  }
  exec(db, "DROP TABLE events");
}

// Version 3: the validation ledger (core/validation_ledger.hpp, docs/study-store.md
// "Validation looks"): the margins fixed at the first look that saw each member, every look,
// and the matched cells each anytime look added. Written only by
// StudyStore::record_validation_look, one look per transaction; never updated.
constexpr const char* kMigration3 = R"sql(
CREATE TABLE validation_margins (
  member        TEXT PRIMARY KEY,            -- "SCOPE|METRIC|level|STRATEGY" or "SCOPE|METRIC|effect|A|B"
  margin        REAL NOT NULL,               -- +-margin, the metric's unit (absolute)
  scale         REAL NOT NULL,               -- betting scale c of the member's sequence, the metric's unit
  sim_reference REAL NOT NULL,               -- sim's mean (level) or sim's effect A - B (effect), the metric's unit
  rule          TEXT NOT NULL,               -- as given: "10%" (of sim_reference) or "3" (absolute)
  first_look    INTEGER NOT NULL             -- the look that fixed it
);
CREATE TABLE validation_looks (
  look              INTEGER PRIMARY KEY,     -- 1, 2, ... in the order recorded
  recorded_at       TEXT NOT NULL,           -- ISO 8601 UTC with ms, set by the store
  design            TEXT NOT NULL CHECK (design IN ('anytime','fixed')),
  lab_runs          INTEGER NOT NULL,        -- lab runs in the study's matched cells at this look
  lab_runs_per_cell REAL NOT NULL,           -- mean lab runs per strategy x setup cell at this look
  summary_json      TEXT NOT NULL,           -- the look's verdicts (docs/results-json.md, "looks[]")
  preylab_version   TEXT NOT NULL            -- as imports.importer_version
);
CREATE TABLE validation_look_cells (
  look        INTEGER NOT NULL REFERENCES validation_looks(look),
  setup       TEXT,                          -- core::Setup::key(), e.g. "4x0.01"
  strategy    TEXT,
  instance_id TEXT,
  lab_run_ids TEXT NOT NULL,                 -- JSON array of run keys (core::run_key())
  sim_run_ids TEXT NOT NULL,                 -- JSON array of run keys
  PRIMARY KEY (look, setup, strategy, instance_id)
);
)sql";

constexpr std::array kMigrations = {
    Migration{1, "initial schema: instances, runs, robots, events, warnings, raw files",
              kMigration1},
    Migration{2, "events of a run in one packed blob (run_events) instead of one row each",
              kMigration2, pack_v1_events},
    Migration{3,
              "validation looks: margins fixed at the first look, each look and the matched "
              "cells it added",
              kMigration3},
};

int pragma_int(sqlite3* db, const char* sql) {
  Statement statement(db, sql);
  return statement.step() ? statement.column_int(0) : 0;
}

}  // namespace

int latest_schema_version() {
  return kMigrations.back().version;
}
int read_user_version(sqlite3* db) {
  return pragma_int(db, "PRAGMA user_version");
}
int read_application_id(sqlite3* db) {
  return pragma_int(db, "PRAGMA application_id");
}

void migrate(sqlite3* db) {
  const int current = read_user_version(db);
  for (const Migration& migration : kMigrations) {
    if (migration.version <= current)
      continue;
    exec(db, "BEGIN IMMEDIATE");
    try {
      exec(db, migration.sql);
      if (migration.convert != nullptr)
        migration.convert(db);
      Statement record(db,
                       "INSERT INTO schema_migrations (version, description, applied_at) "
                       "VALUES (?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))");
      record.bind(1, migration.version).bind(2, migration.description).run();
      // PRAGMA takes no bound parameters; the values are our own integers.
      exec(db, ("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str());
      exec(db, ("PRAGMA user_version = " + std::to_string(migration.version)).c_str());
      exec(db, "COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
}

}  // namespace preylab::core::store_detail
