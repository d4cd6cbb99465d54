#include "storage/internal/schema.hpp"

#include <string>

#include "storage/study_db.hpp"

namespace vivfarm::storage::schema {
namespace {

// Version 1. Any change to a table here is a new kSchemaVersion and a new
// section in docs/storage.md.
constexpr const char* kTables = R"sql(
CREATE TABLE study (
  singleton            INTEGER PRIMARY KEY CHECK (singleton = 1),
  spec_text            TEXT    NOT NULL,
  spec_name            TEXT    NOT NULL,
  seed                 INTEGER NOT NULL,
  deck_text            TEXT    NOT NULL,
  baseline_deck_text   TEXT    NOT NULL,
  current_text         TEXT    NOT NULL,
  current_kind         INTEGER NOT NULL CHECK (current_kind IN (1, 2)),
  settings_json        TEXT    NOT NULL,
  variable_names_json  TEXT    NOT NULL,
  objective_names_json TEXT    NOT NULL,
  created_ms           INTEGER NOT NULL,
  created_by           TEXT    NOT NULL
);
CREATE TABLE cases (
  id                INTEGER PRIMARY KEY,
  is_baseline       INTEGER NOT NULL CHECK (is_baseline IN (0, 1)),
  design_json       TEXT    NOT NULL,
  overrides_json    TEXT    NOT NULL,
  state             TEXT    NOT NULL DEFAULT 'pending'
                    CHECK (state IN ('pending', 'leased', 'done', 'failed')),
  lease_worker      TEXT,
  lease_deadline_ms INTEGER,
  attempts          INTEGER NOT NULL DEFAULT 0,
  failure_kind      TEXT,
  failure_message   TEXT,
  failure_t_s       REAL,
  failure_worker    TEXT
);
CREATE INDEX cases_by_state ON cases (state);
CREATE TABLE results (
  case_id     INTEGER PRIMARY KEY REFERENCES cases (id),
  e_viv       REAL,
  e_drag      REAL,
  p2p1        REAL,
  p2p2        REAL,
  p2p3        REAL,
  steps       INTEGER NOT NULL,
  dt_s        REAL,
  scheme      TEXT    NOT NULL,
  wall_s      REAL,
  worker      TEXT    NOT NULL,
  recorded_ms INTEGER NOT NULL
);
)sql";

}  // namespace

Status create_tables(sqlite::Connection& connection) {
  if (auto st = connection.exec(kTables); !st) return st;
  std::string stamp = "PRAGMA application_id = " + std::to_string(kApplicationId) +
                      "; PRAGMA user_version = " + std::to_string(kSchemaVersion) + ";";
  return connection.exec(stamp);
}

Status check_version(sqlite::Connection& connection) {
  const std::string& path = connection.path();
  // The first read of the file: a file that is not SQLite fails here.
  auto application_id = connection.query_int("PRAGMA application_id");
  if (!application_id) {
    if ((sqlite3_errcode(connection.handle()) & 0xff) == SQLITE_NOTADB) {
      return Error{"study database " + path + ": not a readable SQLite database (" +
                   sqlite3_errmsg(connection.handle()) + ")"};
    }
    return Error{"study database " + path + ": cannot read: " + sqlite3_errmsg(connection.handle())};
  }
  auto version = connection.query_int("PRAGMA user_version");
  if (!version) return version.error();
  if (*application_id != kApplicationId) {
    if (*application_id == 0 && *version == 0) {
      return Error{"study database " + path +
                   ": not a vivfarm study (an SQLite file without a study in it; "
                   "an interrupted `study create` leaves such a file: create it again)"};
    }
    return Error{"study database " + path + ": not a vivfarm study (application_id " +
                 std::to_string(*application_id) + ")"};
  }
  if (*version != kSchemaVersion) {
    return Error{"study database " + path + ": schema version " + std::to_string(*version) +
                 ", but this vivfarm reads version " + std::to_string(kSchemaVersion) +
                 " only (docs/storage.md)"};
  }
  return ok_status();
}

}  // namespace vivfarm::storage::schema
