// The one-writer rule of a study, enforced: the writer holds an exclusive
// flock(2) on "<db>.writer.lock" for as long as it is open. The kernel drops
// the lock when the process dies (kill -9 included), so a restarted
// coordinator never finds a stale lock. The lock file itself stays; it holds
// only the pid and host of the last writer, for messages.
#pragma once

#include <string>

#include "common/expected.hpp"

namespace vivfarm::storage {

class WriterLock {
 public:
  // Fails, naming the holder, when another open file description holds it.
  static Expected<WriterLock> acquire(const std::string& db_path);

  WriterLock() = default;
  WriterLock(WriterLock&& other) noexcept;
  WriterLock& operator=(WriterLock&& other) noexcept;
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  ~WriterLock();

  static std::string lock_path(const std::string& db_path) { return db_path + ".writer.lock"; }

 private:
  explicit WriterLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace vivfarm::storage
