// ChildProcess and the stopping of children, with /bin/sh children that exit, hang,
// ignore SIGTERM or die by a signal.
#include "launch/child_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>

#include "launch/child_log.hpp"
#include "tests/launch/scratch.hpp"

namespace vivfarm::launch_test {
namespace {

using launch::ChildLog;
using launch::ChildProcess;

ChildProcess shell(const std::string& script, int log_fd = -1) {
  auto child = ChildProcess::start("/bin/sh", {"-c", script}, log_fd);
  if (!child) ADD_FAILURE() << child.error().message;
  return child ? std::move(*child) : ChildProcess();
}

// The exit code once the child has ended within kSoon; nullopt if it had not.
std::optional<int> ended(ChildProcess& child) {
  std::optional<int> code;
  wait_for(
      "the child's end", [&] { return (code = child.poll()).has_value(); }, kSoon);
  return code;
}

TEST(ChildProcess, ItsExitCodeIsTheProgramsOwn) {
  ChildProcess child = shell("exit 3");
  EXPECT_EQ(ended(child), 3);
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.pid(), -1);
  EXPECT_EQ(child.poll(), 3) << "the code stays once reaped";
}

TEST(ChildProcess, ADeathBySignalIs128PlusTheSignalsNumber) {
  ChildProcess child = shell("kill -KILL $$");
  EXPECT_EQ(ended(child), 128 + SIGKILL);
}

TEST(ChildProcess, ItsStdoutAndStderrGoToTheLog) {
  ScratchDir dir;
  auto log = ChildLog::open(dir.path() / "run.log");
  ASSERT_TRUE(log) << log.error().message;
  ChildProcess child = shell("echo out; echo err >&2", log->fd());
  EXPECT_EQ(ended(child), 0);
  EXPECT_EQ(file_text(dir.path() / "run.log"), "out\nerr\n");
}

TEST(ChildProcess, AProgramThatCannotRunIsAnErrorNamingItAndWhy) {
  ScratchDir dir;
  const fs::path missing = dir.path() / "no-such-program";
  auto child = ChildProcess::start(missing.string(), {}, -1);
  ASSERT_FALSE(child);
  EXPECT_NE(child.error().message.find(missing.string()), std::string::npos) << child.error().message;
  EXPECT_NE(child.error().message.find("No such file"), std::string::npos) << child.error().message;
}

TEST(ChildProcess, AChildStillRunningIsKilledAndReapedWhenItsOwnerGoes) {
  pid_t pid = -1;
  {
    ChildProcess child = shell("exec sleep 600");
    pid = child.pid();
    ASSERT_GT(pid, 0);
    ASSERT_EQ(::kill(pid, 0), 0) << "running";
  }
  errno = 0;
  EXPECT_EQ(::kill(pid, 0), -1) << "reaped: the pid names no process, not even a zombie";
  EXPECT_EQ(errno, ESRCH);
}

TEST(StopChildren, AChildThatIgnoresSigtermIsKilledAfterTheBound) {
  ScratchDir dir;
  auto log = ChildLog::open(dir.path() / "run.log");
  ASSERT_TRUE(log) << log.error().message;
  ChildProcess stubborn = shell("trap '' TERM; echo ready; exec sleep 600", log->fd());
  ChildProcess obedient = shell("exec sleep 600");
  // SIGTERM only once the trap is set, or it would end the shell before.
  ASSERT_TRUE(wait_for(
      "the stubborn child to say ready", [&] { return log->last_line() == "ready"; }, kSoon));
  ChildProcess* both[] = {&stubborn, &obedient};
  launch::stop_children(both, std::chrono::milliseconds(0), std::chrono::milliseconds(500));
  EXPECT_FALSE(stubborn.running());
  EXPECT_FALSE(obedient.running());
  EXPECT_EQ(stubborn.poll(), 128 + SIGKILL);
  EXPECT_EQ(obedient.poll(), 128 + SIGTERM);
}

TEST(StopChildren, ChildrenThatEndWithinTheGraceGetNoSignal) {
  // The child ends by itself 0.2 s on; the grace is far longer, so its own code stays.
  ChildProcess child = shell("sleep 0.2; exit 4");
  ChildProcess* one[] = {&child};
  launch::stop_children(one, kSoon, std::chrono::milliseconds(500));
  EXPECT_EQ(child.poll(), 4);
}

TEST(StopChildren, AStopRequestCutsTheGraceShort) {
  // A grace of ten minutes, past the test's own timeout: only the request ends the wait.
  ChildProcess child = shell("exec sleep 600");
  const std::atomic<bool> stop{true};
  ChildProcess* one[] = {&child};
  launch::stop_children(one, std::chrono::minutes(10), kSoon, &stop);
  EXPECT_EQ(child.poll(), 128 + SIGTERM);
}

TEST(TerminateChildren, SendsSigtermAtOnce) {
  ChildProcess child = shell("exec sleep 600");
  ChildProcess* one[] = {&child};
  launch::terminate_children(one, kSoon);
  EXPECT_EQ(child.poll(), 128 + SIGTERM);
}

TEST(CurrentProgram, IsThisTestsOwnExecutable) {
  const fs::path self = launch::current_program();
  EXPECT_TRUE(self.is_absolute()) << self;
  EXPECT_EQ(self.filename(), "child_process_test");
}

}  // namespace
}  // namespace vivfarm::launch_test
