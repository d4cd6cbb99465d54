// Opening a study database: as its writer or read-only, with the schema checked.
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <system_error>
#include <utility>

#include "base/text_file.hpp"
#include "storage/internal/schema.hpp"
#include "storage/internal/study_db_impl.hpp"

namespace vivfarm::storage {
namespace {

// The writer's connection settings. WAL lets readers run beside the writer;
// the synchronous level is the durability choice (docs/storage.md).
Status configure_writer(sqlite::Connection& connection, const WriterOptions& options) {
  sqlite3_busy_timeout(connection.handle(), options.busy_timeout_ms);
  auto mode = connection.prepare("PRAGMA journal_mode = WAL");
  if (!mode) return mode.error();
  auto rc = mode->step();
  if (!rc) return rc.error();
  std::string got = *rc == SQLITE_ROW ? mode->column_text(0) : std::string();
  if (got != "wal") {
    return Error{"study database " + connection.path() + ": cannot switch to WAL journal mode (got \"" + got +
                 "\"); the file must be on a local file system"};
  }
  const char* sync = options.durability == Durability::power_loss ? "PRAGMA synchronous = FULL"
                                                                  : "PRAGMA synchronous = NORMAL";
  if (auto st = connection.exec(sync); !st) return st;
  return connection.exec("PRAGMA foreign_keys = ON");
}

// A study on read-only media (a read-only mount, a folder this user may not write): SQLite
// cannot make the WAL index (-shm) beside it, so a plain read-only open fails ("unable to
// open database file"). With nothing in a -wal file there (none, or the empty one the last
// reader of a finished study leaves), every commit is in the file itself and no writer can
// open it there, so it is opened immutable: read as it is, without locks or a WAL index.
bool on_read_only_media(const std::string& path) {
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  if (::access(folder.c_str(), W_OK) == 0) return false;
  std::error_code ec;
  const std::uintmax_t wal = std::filesystem::file_size(path + "-wal", ec);
  return ec || wal == 0;
}

// file:PATH?immutable=1, with the characters a URI gives meaning to escaped.
std::string immutable_uri(const std::string& path) {
  std::string uri = "file:";
  for (const unsigned char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c >= 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      uri += '%';
      uri += hex[c >> 4];
      uri += hex[c & 0xf];
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

std::string p2p_json(const std::vector<double>& p2p) { return nlohmann::json(p2p).dump(); }

std::int64_t now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

Error StudyDb::Impl::abort(Error error) {
  sqlite3_exec(connection.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  return error;
}

StudyDb::StudyDb(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StudyDb::StudyDb(StudyDb&&) noexcept = default;
StudyDb& StudyDb::operator=(StudyDb&&) noexcept = default;
StudyDb::~StudyDb() = default;

const std::string& StudyDb::path() const { return impl_->path; }
bool StudyDb::read_only() const { return impl_->read_only; }

Expected<std::unique_ptr<StudyDb::Impl>> StudyDb::Impl::open_writer(const std::string& path, WriterLock lock,
                                                                    const WriterOptions& options) {
  auto connection = sqlite::Connection::open(path, SQLITE_OPEN_READWRITE);
  if (!connection) return connection.error();
  auto version = schema::check_version(*connection);
  if (!version) return version.error();
  if (auto st = configure_writer(*connection, options); !st) return st.error();
  if (*version < kSchemaVersion) {
    if (auto st = schema::upgrade(*connection, *version); !st) return st.error();
  }
  auto statements = WriterStatements::prepare(*connection);
  if (!statements) return statements.error();

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = false;
  impl->lock = std::move(lock);
  impl->connection = std::move(*connection);
  impl->writer = std::move(*statements);
  return impl;
}

Expected<StudyDb> StudyDb::open(const std::string& path, WriterOptions options) {
  if (std::error_code ec; !std::filesystem::is_regular_file(path, ec))
    return Error{"study database " + path + ": " + not_a_file(std::filesystem::path(path))};
  auto lock = WriterLock::acquire(path);
  if (!lock) return lock.error();
  auto impl = Impl::open_writer(path, std::move(*lock), options);
  if (!impl) return impl.error();
  return StudyDb(std::move(*impl));
}

Expected<StudyDb> StudyDb::open_read_only(const std::string& path) {
  if (std::error_code ec; !std::filesystem::is_regular_file(path, ec))
    return Error{"study database " + path + ": " + not_a_file(std::filesystem::path(path))};
  auto connection = on_read_only_media(path)
                        ? sqlite::Connection::open_uri(path, immutable_uri(path), SQLITE_OPEN_READONLY)
                        : sqlite::Connection::open(path, SQLITE_OPEN_READONLY);
  if (!connection) return connection.error();
  // A reader waits briefly rather than fail while the writer recovers or checkpoints.
  sqlite3_busy_timeout(connection->handle(), 5000);
  auto version = schema::check_version(*connection);
  if (!version) return version.error();

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = true;
  impl->schema_version = *version;
  impl->connection = std::move(*connection);
  return StudyDb(std::move(impl));
}

}  // namespace vivfarm::storage
