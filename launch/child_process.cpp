#include "launch/child_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <exception>
#include <filesystem>
#include <thread>
#include <utility>

namespace vivfarm::launch {
namespace {

using Clock = std::chrono::steady_clock;

int exit_code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

bool all_ended(std::span<ChildProcess* const> children) {
  bool all = true;
  for (ChildProcess* c : children) {
    c->poll();
    all = all && !c->running();
  }
  return all;
}

// True once every child has ended; false at `deadline`, or at once when `stop` is set.
bool all_ended_by(std::span<ChildProcess* const> children, Clock::time_point deadline,
                  const std::atomic<bool>* stop) {
  for (;;) {
    if (all_ended(children)) return true;
    if (Clock::now() >= deadline || (stop != nullptr && stop->load())) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), code_(std::exchange(other.code_, std::nullopt)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    kill_now();
    pid_ = std::exchange(other.pid_, -1);
    code_ = std::exchange(other.code_, std::nullopt);
  }
  return *this;
}

ChildProcess::~ChildProcess() { kill_now(); }

Expected<ChildProcess> ChildProcess::start(const std::string& program, const std::vector<std::string>& args,
                                           int log_fd) {
  try {
    std::vector<std::string> text{program};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    // exec's errno comes back through this pipe; a successful exec closes it empty.
    int report[2];
    if (pipe2(report, O_CLOEXEC) != 0)
      return Error{"cannot start " + program + ": pipe: " + std::strerror(errno)};
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) {
      const int why = errno;
      close(report[0]);
      close(report[1]);
      return Error{"cannot start " + program + ": fork: " + std::strerror(why)};
    }
    if (pid == 0) {
      // Only async-signal-safe calls until exec.
      close(report[0]);
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
      if (log_fd >= 0) {
        dup2(log_fd, STDOUT_FILENO);
        dup2(log_fd, STDERR_FILENO);
      }
      execv(argv[0], argv.data());
      const int why = errno;
      [[maybe_unused]] const ssize_t written = write(report[1], &why, sizeof why);
      _exit(127);
    }
    close(report[1]);
    int exec_errno = 0;
    ssize_t got = 0;
    do {
      got = read(report[0], &exec_errno, sizeof exec_errno);
    } while (got < 0 && errno == EINTR);
    close(report[0]);
    ChildProcess child;
    child.pid_ = pid;
    if (got == static_cast<ssize_t>(sizeof exec_errno)) {
      child.kill_now();
      return Error{"cannot run " + program + ": " + std::strerror(exec_errno)};
    }
    return child;
  } catch (const std::exception& e) {
    return Error{"cannot start " + program + ": " + e.what()};
  }
}

std::optional<int> ChildProcess::poll() {
  if (pid_ > 0) {
    int status = 0;
    const pid_t got = waitpid(pid_, &status, WNOHANG);
    if (got == pid_) {
      code_ = exit_code_of(status);
      pid_ = -1;
    } else if (got < 0 && errno == ECHILD) {  // reaped elsewhere: ended, its code unknown
      code_ = -1;
      pid_ = -1;
    }
  }
  return running() ? std::nullopt : code_;
}

void ChildProcess::signal(int sig) const {
  if (pid_ > 0) ::kill(pid_, sig);
}

void ChildProcess::kill_now() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  pid_t got = 0;
  do {
    got = waitpid(pid_, &status, 0);
  } while (got < 0 && errno == EINTR);
  code_ = got == pid_ ? exit_code_of(status) : -1;
  pid_ = -1;
}

std::string current_program() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

void stop_children(std::span<ChildProcess* const> children, std::chrono::milliseconds grace,
                   std::chrono::milliseconds term_bound, const std::atomic<bool>* stop) {
  if (all_ended_by(children, Clock::now() + grace, stop)) return;
  for (ChildProcess* c : children) c->signal(SIGTERM);
  if (all_ended_by(children, Clock::now() + term_bound, nullptr)) return;
  for (ChildProcess* c : children) c->kill_now();
}

void terminate_children(std::span<ChildProcess* const> children, std::chrono::milliseconds term_bound,
                        const std::atomic<bool>* stop) {
  for (ChildProcess* c : children) c->signal(SIGTERM);
  stop_children(children, term_bound, term_bound, stop);
}

}  // namespace vivfarm::launch
