// Thin RAII over the SQLite C API, for storage/ only: a connection and a
// prepared statement. Errors come back as values naming the database file.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace vivfarm::storage::sqlite {

class Statement;

class Connection {
 public:
  // `flags` as for sqlite3_open_v2 (SQLITE_OPEN_READONLY, ...).
  static Expected<Connection> open(const std::string& path, int flags);
  // The same through an SQLite URI (file:...?immutable=1), named by `path` in messages.
  static Expected<Connection> open_uri(const std::string& path, const std::string& uri, int flags);

  Connection() = default;
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

  // Runs one or more statements that return no rows.
  Status exec(std::string_view sql);
  Expected<Statement> prepare(std::string_view sql);
  // Reads a single integer, e.g. `PRAGMA user_version`.
  Expected<std::int64_t> query_int(std::string_view sql);
  std::int64_t changes() const;

  // "study database PATH: WHAT: <sqlite message>", for the last call that failed; an I/O
  // error, a full disk or no memory is an io_failure, with the system's reason appended.
  Error error(std::string_view what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A prepared statement. Bind indices start at 1, column indices at 0, as in SQLite.
class Statement {
 public:
  Statement() = default;
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  void bind(int index, std::int64_t value);
  void bind(int index, int value) { bind(index, static_cast<std::int64_t>(value)); }
  void bind(int index, double value);  // a NaN is stored as NULL (SQLite has no NaN)
  void bind(int index, std::string_view text);
  void bind_null(int index);

  // SQLITE_ROW or SQLITE_DONE; anything else is returned as an Error.
  Expected<int> step();
  // Steps a statement that returns no rows.
  Status run();
  // Ready for new bindings and a new step.
  void reset();

  std::int64_t column_int64(int column) const;
  double column_double(int column) const;     // NULL reads back as NaN
  std::string column_text(int column) const;  // NULL reads back as ""
  bool column_is_null(int column) const;

 private:
  friend class Connection;
  explicit Statement(sqlite3_stmt* stmt) : stmt_(stmt) {}
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace vivfarm::storage::sqlite
