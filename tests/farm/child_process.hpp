// Real processes for the farm and CLI tests: the built `vivfarm` program (VIVFARM_BIN)
// started with fork/exec, its output in a log file, waited for with a bound,
// and always stopped by its pid: a ChildProcess kills (SIGKILL) and reaps its
// process when it goes out of scope, and the child dies with the test.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/wait_for.hpp"

namespace vivfarm::farm_test {

using test_support::wait_for;

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const std::vector<std::string>& args, const std::filesystem::path& log) { start(args, log); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept { *this = std::move(other); }
  ChildProcess& operator=(ChildProcess&& other) noexcept {
    std::swap(pid_, other.pid_);
    std::swap(code_, other.code_);
    std::swap(log_, other.log_);
    return *this;
  }
  ~ChildProcess() { kill9(); }

  // For the next start(): the child runs under this resource limit (setrlimit before exec),
  // and with `ignored` signals ignored (say SIGXFSZ, so that a write beyond RLIMIT_FSIZE
  // fails with EFBIG as on a full disk, instead of killing it).
  ChildProcess& with_limit(int resource, rlim_t soft, rlim_t hard) {
    limits_.push_back({resource, soft, hard});
    return *this;
  }
  ChildProcess& ignoring(int signal_number) {
    ignored_.push_back(signal_number);
    return *this;
  }

  void start(const std::vector<std::string>& args, const std::filesystem::path& log) {
    log_ = log;
    std::vector<std::string> text{VIVFARM_BIN};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      for (const Limit& l : limits_) {
        const rlimit value{l.soft, l.hard};
        if (setrlimit(l.resource, &value) != 0) _exit(126);
      }
      for (int sig : ignored_) ::signal(sig, SIG_IGN);
      execv(argv[0], argv.data());
      _exit(127);
    }
    if (fd >= 0) close(fd);
    code_.reset();
  }

  pid_t pid() const { return pid_; }
  bool running() {
    poll();
    return pid_ > 0;
  }

  // The exit code (128 + signal when killed) once the process has ended
  // within `bound`; nullopt while it is still running.
  std::optional<int> wait_for(std::chrono::milliseconds bound) {
    test_support::wait_for(
        "the end of vivfarm", [this] { return poll(); }, bound);
    return code_;
  }

  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  void kill9() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    code_ = 128 + SIGKILL;
    pid_ = -1;
  }

  std::string log_text() const {
    std::ifstream in(log_);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

 private:
  bool poll() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return true;
  }

  struct Limit {
    int resource;
    rlim_t soft, hard;
  };
  std::vector<Limit> limits_;
  std::vector<int> ignored_;
  pid_t pid_ = -1;
  std::optional<int> code_;
  std::filesystem::path log_;
};

// Runs vivfarm to its end within `bound`; the exit code, or -1 if it had to be killed.
inline int run_vivfarm(const std::vector<std::string>& args, const std::filesystem::path& log,
                       std::chrono::seconds bound) {
  ChildProcess child(args, log);
  auto code = child.wait_for(bound);
  return code ? *code : -1;
}

}  // namespace vivfarm::farm_test
