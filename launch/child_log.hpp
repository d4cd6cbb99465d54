// The log the children of one run share: opened for appending (created if missing), so
// what they write follows what earlier runs left, and read back from where this run
// began. Not thread-safe; one owner, who hands fd() to each child it starts.
#pragma once

#include <filesystem>
#include <string>

#include "base/expected.hpp"

namespace vivfarm::launch {

class ChildLog {
 public:
  static Expected<ChildLog> open(const std::filesystem::path& path);

  ChildLog(const ChildLog&) = delete;
  ChildLog& operator=(const ChildLog&) = delete;
  ChildLog(ChildLog&& other) noexcept;
  ChildLog& operator=(ChildLog&& other) noexcept;
  ~ChildLog();

  int fd() const { return fd_; }  // -1 once closed; close-on-exec (a child gets it as stdout)
  const std::filesystem::path& path() const { return path_; }
  void close();

  // The last non-empty line written since open (what a child of this run said before it
  // stopped, not an earlier run's), or "".
  std::string last_line() const;

 private:
  ChildLog(int fd, std::filesystem::path path, long long start)
      : fd_(fd), path_(std::move(path)), start_(start) {}

  int fd_ = -1;
  std::filesystem::path path_;
  long long start_ = 0;  // bytes: the log's size when this run opened it
};

}  // namespace vivfarm::launch
