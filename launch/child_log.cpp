#include "launch/child_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <utility>

namespace vivfarm::launch {

Expected<ChildLog> ChildLog::open(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"cannot open the log " + path.string() + ": " + std::strerror(errno)};
  const off_t end = lseek(fd, 0, SEEK_END);
  return ChildLog(fd, path, end < 0 ? 0 : static_cast<long long>(end));
}

ChildLog::ChildLog(ChildLog&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)), start_(other.start_) {}

ChildLog& ChildLog::operator=(ChildLog&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    start_ = other.start_;
  }
  return *this;
}

ChildLog::~ChildLog() { close(); }

void ChildLog::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string ChildLog::last_line() const {
  try {
    std::ifstream in(path_);
    in.seekg(static_cast<std::streamoff>(start_));
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    return last;
  } catch (const std::exception&) {
    return {};
  }
}

}  // namespace vivfarm::launch
