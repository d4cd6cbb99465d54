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

// Refuses a file that is not a SQLite database, not a vivfarm study, or a
// study of another schema version, with a message saying which.
Status check_version(sqlite::Connection& connection);

}  // namespace vivfarm::storage::schema
