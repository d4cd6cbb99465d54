#include "storage/internal/schema.hpp"

#include <string>
#include <utility>
#include <vector>

#include "storage/internal/study_db_impl.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::storage::schema {
namespace {

// Version 3. Any change to a table here is a new kSchemaVersion, an upgrade step
// below and a new section in docs/storage.md.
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
  created_by           TEXT    NOT NULL,
  robust_json          TEXT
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
  failure_worker    TEXT,
  design_id         INTEGER NOT NULL,
  scenario          INTEGER,
  round             INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX cases_by_state ON cases (state);
CREATE TABLE scenarios (
  idx           INTEGER PRIMARY KEY,
  source        INTEGER NOT NULL,
  source_name   TEXT    NOT NULL,
  weight        REAL    NOT NULL,
  scale         REAL    NOT NULL,
  time_shift_s  REAL    NOT NULL,
  shear         REAL    NOT NULL,
  current_text  TEXT    NOT NULL
);
CREATE TABLE race_rounds (
  round         INTEGER PRIMARY KEY,
  scenarios     INTEGER NOT NULL,
  decision_json TEXT    NOT NULL,
  recorded_ms   INTEGER NOT NULL
);
CREATE TABLE results (
  case_id     INTEGER PRIMARY KEY REFERENCES cases (id),
  e_viv       REAL,
  e_drag      REAL,
  p2p_json    TEXT    NOT NULL,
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

Expected<int> check_version(sqlite::Connection& connection) {
  const std::string& path = connection.path();
  // The first read of the file: a file that is not SQLite fails here.
  auto application_id = connection.query_int("PRAGMA application_id");
  if (!application_id) {
    if ((sqlite3_errcode(connection.handle()) & 0xff) == SQLITE_NOTADB) {
      return Error{"study database " + path + ": not a readable SQLite database (" +
                   sqlite3_errmsg(connection.handle()) + ")"};
    }
    return connection.error("cannot read");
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
  if (*version < 1 || *version > kSchemaVersion) {
    return Error{"study database " + path + ": schema version " + std::to_string(*version) +
                 ", but this vivfarm reads version 1 up to version " + std::to_string(kSchemaVersion) +
                 " only (docs/storage.md)"};
  }
  return static_cast<int>(*version);
}

namespace {

// 1 -> 2: a result's P2P, three columns p2p1..p2p3, becomes one JSON list p2p_json, so
// that a study may have any number of sensors. The values are rewritten by this code, not
// SQLite's json_array (which prints 15 digits), so that every double keeps its bits.
Status upgrade_1_to_2(sqlite::Connection& db) {
  if (auto st = db.exec("ALTER TABLE results ADD COLUMN p2p_json TEXT NOT NULL DEFAULT '[]'"); !st) return st;
  auto read = db.prepare("SELECT case_id, p2p1, p2p2, p2p3 FROM results");
  if (!read) return read.error();
  std::vector<std::pair<std::int64_t, std::string>> rows;  // read all before writing any
  for (;;) {
    auto rc = read->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    rows.emplace_back(read->column_int64(0),
                      p2p_json({read->column_double(1), read->column_double(2), read->column_double(3)}));
  }
  auto write = db.prepare("UPDATE results SET p2p_json = ?2 WHERE case_id = ?1");
  if (!write) return write.error();
  for (const auto& [case_id, json] : rows) {
    write->bind(1, case_id);
    write->bind(2, json);
    if (auto st = write->run(); !st) return st;
  }
  for (const char* column : {"p2p1", "p2p2", "p2p3"}) {
    if (auto st = db.exec(std::string("ALTER TABLE results DROP COLUMN ") + column); !st) return st;
  }
  return ok_status();
}

// 2 -> 3: robust studies. A case is a design under a scenario: cases gain their design
// (design_id, the case's own id in a study without scenarios), scenario and round; the
// study its robust plan; new tables hold the scenarios and the race's decisions.
Status upgrade_2_to_3(sqlite::Connection& db) {
  for (const char* sql :
       {"ALTER TABLE study ADD COLUMN robust_json TEXT",
        "ALTER TABLE cases ADD COLUMN design_id INTEGER NOT NULL DEFAULT 0",
        "ALTER TABLE cases ADD COLUMN scenario INTEGER",
        "ALTER TABLE cases ADD COLUMN round INTEGER NOT NULL DEFAULT 0", "UPDATE cases SET design_id = id",
        "CREATE TABLE scenarios (idx INTEGER PRIMARY KEY, source INTEGER NOT NULL,"
        " source_name TEXT NOT NULL, weight REAL NOT NULL, scale REAL NOT NULL,"
        " time_shift_s REAL NOT NULL, shear REAL NOT NULL, current_text TEXT NOT NULL)",
        "CREATE TABLE race_rounds (round INTEGER PRIMARY KEY, scenarios INTEGER NOT NULL,"
        " decision_json TEXT NOT NULL, recorded_ms INTEGER NOT NULL)"}) {
    if (auto st = db.exec(sql); !st) return st;
  }
  return ok_status();
}

}  // namespace

Status upgrade(sqlite::Connection& connection, int from) {
  if (auto st = connection.exec("BEGIN IMMEDIATE"); !st) return st;
  Status done = [&]() -> Status {
    if (from < 2) {
      if (auto st = upgrade_1_to_2(connection); !st) return st;
    }
    if (from < 3) {
      if (auto st = upgrade_2_to_3(connection); !st) return st;
    }
    if (auto st = connection.exec("PRAGMA user_version = " + std::to_string(kSchemaVersion)); !st) return st;
    return connection.exec("COMMIT");
  }();
  if (!done) {
    connection.exec("ROLLBACK");
    return Error{"study database " + connection.path() + ": cannot upgrade it from schema version " +
                 std::to_string(from) + ": " + done.error().message};
  }
  return ok_status();
}

}  // namespace vivfarm::storage::schema
