// The study database schema (docs/storage.md): creating it and checking that
// a file holds a schema this build understands.
#pragma once

#include "base/expected.hpp"
#include "storage/internal/sqlite_connection.hpp"

namespace vivfarm::storage::schema {

// PRAGMA application_id of every study file: "VIVF" in ASCII. Tells a study
// apart from any other SQLite file.
inline constexpr std::int64_t kApplicationId = 0x56495646;

// Creates the tables and stamps application_id and user_version. Call inside
// the creating transaction, on an empty database.
Status create_tables(sqlite::Connection& connection);

// The file's schema version, 1 to kSchemaVersion. Refuses a file that is not a SQLite
// database, not a vivfarm study, or a study of a newer schema, with a message saying which.
Expected<int> check_version(sqlite::Connection& connection);

// Upgrades a study of schema version `from` to kSchemaVersion, in one transaction
// (docs/storage.md, "Versions"). Nothing a study holds changes meaning or bits.
Status upgrade(sqlite::Connection& connection, int from);

}  // namespace vivfarm::storage::schema
