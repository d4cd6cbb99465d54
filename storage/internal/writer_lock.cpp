#include "storage/internal/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

namespace vivfarm::storage {

std::string WriterLock::lock_path(const std::string& db_path) {
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(db_path, ec);
  return (ec ? db_path : resolved.string()) + ".writer.lock";
}

Expected<WriterLock> WriterLock::acquire(const std::string& db_path) {
  const std::string path = lock_path(db_path);
  // O_CLOEXEC: a child the writer spawns must not keep the study locked.
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    const std::filesystem::path folder = std::filesystem::path(db_path).parent_path();
    std::error_code ec;
    if (err == ENOENT && !folder.empty() && !std::filesystem::is_directory(folder, ec))
      return Error{"study database " + db_path + ": no folder " + folder.string() + " to hold it"};
    return Error{"study database " + db_path + ": cannot open writer lock " + path + ": " +
                 std::strerror(err)};
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int err = errno;
    std::array<char, 256> holder{};
    ssize_t n = ::pread(fd, holder.data(), holder.size() - 1, 0);
    ::close(fd);
    if (err == EWOULDBLOCK) {
      std::string who = n > 0 ? std::string(holder.data(), static_cast<std::size_t>(n)) : "unknown";
      while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
      return Error{"study database " + db_path + ": already open for writing by another process (" + who +
                   "); a study has one writer, its coordinator"};
    }
    return Error{"study database " + db_path + ": cannot lock " + path + ": " + std::strerror(err)};
  }
  std::array<char, 128> host{};
  ::gethostname(host.data(), host.size() - 1);
  std::string who = "pid " + std::to_string(::getpid()) + " on " + host.data() + "\n";
  if (::ftruncate(fd, 0) == 0) {
    // Best effort: the note only improves a message; the lock is what counts.
    [[maybe_unused]] ssize_t written = ::pwrite(fd, who.data(), who.size(), 0);
  }
  return WriterLock(fd);
}

WriterLock::WriterLock(WriterLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

WriterLock& WriterLock::operator=(WriterLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace vivfarm::storage
