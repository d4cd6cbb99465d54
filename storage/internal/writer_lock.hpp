// The one-writer rule of a study, enforced: the writer holds an exclusive
// flock(2) on "<db>.writer.lock" (beside the resolved path) for as long as it is open. The kernel drops
// the lock when the process dies (kill -9 included), so a restarted
// coordinator never finds a stale lock. The lock file itself stays; it holds
// only the pid and host of the last writer, for messages.
#pragma once

#include <string>

#include "base/expected.hpp"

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

  // "<db>.writer.lock" beside the file the path leads to: symbolic links and relative paths
  // are resolved, so that every path to one database takes one lock (hard links and a
  // second mount of the folder still look like other databases).
  static std::string lock_path(const std::string& db_path);

 private:
  explicit WriterLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace vivfarm::storage
