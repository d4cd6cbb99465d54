#include "storage/internal/sqlite_connection.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace vivfarm::storage::sqlite {

Expected<Connection> Connection::open(const std::string& path, int flags) {
  return open_uri(path, path, flags);
}

Expected<Connection> Connection::open_uri(const std::string& path, const std::string& uri, int flags) {
  Connection connection;
  connection.path_ = path;
  if (uri != path) flags |= SQLITE_OPEN_URI;
  int rc = sqlite3_open_v2(uri.c_str(), &connection.db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string why = connection.db_ ? sqlite3_errmsg(connection.db_) : sqlite3_errstr(rc);
    return Error{"study database " + path + ": cannot open: " + why};
  }
  sqlite3_extended_result_codes(connection.db_, 1);
  return connection;
}

Connection::Connection(Connection&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Connection::~Connection() {
  // close_v2 defers the close until the last statement is finalised, so the
  // order in which an owner destroys its statements does not matter.
  if (db_) sqlite3_close_v2(db_);
}

Error Connection::error(std::string_view what) const {
  std::string why = db_ ? sqlite3_errmsg(db_) : "no connection";
  const int code = db_ ? sqlite3_errcode(db_) & 0xff : SQLITE_OK;
  const bool io_failure = code == SQLITE_IOERR || code == SQLITE_FULL || code == SQLITE_NOMEM;
  if (io_failure && sqlite3_system_errno(db_) != 0)
    why += std::string(" (") + std::strerror(sqlite3_system_errno(db_)) + ")";
  return Error{"study database " + path_ + ": " + std::string(what) + ": " + why, io_failure};
}

Status Connection::exec(std::string_view sql) {
  std::string text(sql);
  char* message = nullptr;
  int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    std::string why = message ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    std::string head = text.substr(0, text.find_first_of("(\n"));
    return Error{"study database " + path_ + ": " + head + ": " + why};
  }
  return ok_status();
}

Expected<Statement> Connection::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt,
                              nullptr);
  if (rc != SQLITE_OK) return error("preparing \"" + std::string(sql.substr(0, 40)) + "...\"");
  return Statement(stmt);
}

Expected<std::int64_t> Connection::query_int(std::string_view sql) {
  auto stmt = prepare(sql);
  if (!stmt) return stmt.error();
  auto rc = stmt->step();
  if (!rc) return rc.error();
  if (*rc != SQLITE_ROW) return Error{"study database " + path_ + ": no row from " + std::string(sql)};
  return stmt->column_int64(0);
}

std::int64_t Connection::changes() const { return sqlite3_changes64(db_); }

Statement::Statement(Statement&& other) noexcept : stmt_(std::exchange(other.stmt_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (stmt_) sqlite3_finalize(stmt_);
    stmt_ = std::exchange(other.stmt_, nullptr);
  }
  return *this;
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

void Statement::bind(int index, std::int64_t value) { sqlite3_bind_int64(stmt_, index, value); }

void Statement::bind(int index, double value) {
  if (std::isnan(value)) {
    sqlite3_bind_null(stmt_, index);
  } else {
    sqlite3_bind_double(stmt_, index, value);
  }
}

void Statement::bind(int index, std::string_view text) {
  sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

void Statement::bind_null(int index) { sqlite3_bind_null(stmt_, index); }

Expected<int> Statement::step() {
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW || rc == SQLITE_DONE) return rc;
  sqlite3* db = sqlite3_db_handle(stmt_);
  const char* file = sqlite3_db_filename(db, "main");
  const char* sql = sqlite3_sql(stmt_);
  std::string head = sql ? std::string(sql).substr(0, 40) : std::string("statement");
  return Error{"study database " + std::string(file ? file : "?") + ": running \"" + head +
               "...\": " + sqlite3_errmsg(db)};
}

Status Statement::run() {
  auto rc = step();
  reset();
  if (!rc) return rc.error();
  return ok_status();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::column_int64(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::column_double(int column) const {
  if (column_is_null(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  if (!text) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

bool Statement::column_is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

}  // namespace vivfarm::storage::sqlite
