// Internal to storage/: what a StudyDb holds. The writer's statements are
// prepared once at open and reused for every batch.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "storage/internal/sqlite_connection.hpp"
#include "storage/internal/writer_lock.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::storage {

struct WriterStatements {
  sqlite::Statement lease;      // pending|leased -> leased, attempts + 1
  sqlite::Statement requeue;    // pending|leased -> pending, keeps the reason
  sqlite::Statement mark_done;  // pending|leased -> done
  sqlite::Statement insert_result;
  sqlite::Statement mark_failed;  // pending|leased -> failed
  sqlite::Statement case_exists;

  static Expected<WriterStatements> prepare(sqlite::Connection& connection);
};

struct StudyDb::Impl {
  std::string path;
  bool read_only = true;
  int schema_version = kSchemaVersion;  // of the file; a reader may hold an older one
  WriterLock lock;                      // held by the writer only; released last
  sqlite::Connection connection;
  std::optional<WriterStatements> writer;  // set for the writer only

  // A failed statement inside a transaction: roll back, keep the first error.
  Error abort(Error error);

  // The writer's connection on a checked study file, under `lock`.
  static Expected<std::unique_ptr<Impl>> open_writer(const std::string& path, WriterLock lock,
                                                     const WriterOptions& options);
};

std::int64_t now_ms();

// Inserts cases (all pending) at the current schema; inside the caller's transaction.
Status insert_cases(sqlite::Connection& connection, const std::vector<study::CaseDef>& cases);

// P2P values as the results table stores them (version 2 on): a JSON array in shortest
// round-trip form, so a value read back is the same double; a NaN is null.
std::string p2p_json(const std::vector<double>& p2p);

}  // namespace vivfarm::storage
