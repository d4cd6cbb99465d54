// A child process of this one, started with fork/exec, its stdout and stderr on a
// log, and always stopped by its pid: a ChildProcess still running when it goes is
// killed (SIGKILL) and reaped, so no child outlives its owner. Not thread-safe; one
// owner.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::launch {

class ChildProcess {
 public:
  ChildProcess() = default;  // no process
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ~ChildProcess();

  // Runs `program args...`, its stdout and stderr on `log_fd` (-1: this process's own). The
  // child inherits this process's environment, and gets SIGTERM when the thread that
  // started it ends (PR_SET_PDEATHSIG: Linux ties it to the thread, so start children from
  // a thread that outlives them). An error when fork or exec fails.
  static Expected<ChildProcess> start(const std::string& program, const std::vector<std::string>& args,
                                      int log_fd);

  pid_t pid() const { return pid_; }  // -1 once it has ended
  bool running() const { return pid_ > 0; }

  // Non-blocking: the exit code once the child has ended (128 + the signal's number when a
  // signal ended it), and it is reaped; nullopt while it runs or when there was none.
  std::optional<int> poll();

  void signal(int sig) const;  // nothing once it has ended
  void kill_now();             // SIGKILL, and waits for it

 private:
  pid_t pid_ = -1;
  std::optional<int> code_;
};

// The program running in this process (/proc/self/exe resolved), to start children of
// this same program.
std::string current_program();

// Waits up to `grace` for every child to end (cut short once `stop` is set, when given);
// then SIGTERM to those left, and SIGKILL to any still there `term_bound` later. Every
// child has ended and been reaped on return.
void stop_children(std::span<ChildProcess* const> children, std::chrono::milliseconds grace,
                   std::chrono::milliseconds term_bound, const std::atomic<bool>* stop = nullptr);

// SIGTERM to every child at once, then stop_children with `term_bound` as the grace.
void terminate_children(std::span<ChildProcess* const> children, std::chrono::milliseconds term_bound,
                        const std::atomic<bool>* stop = nullptr);

}  // namespace vivfarm::launch
