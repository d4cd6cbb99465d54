// ChildLog: appended to, and read back only from where this run began.
#include "launch/child_log.hpp"

#include <gtest/gtest.h>

#include "launch/child_process.hpp"
#include "tests/launch/scratch.hpp"

namespace vivfarm::launch_test {
namespace {

using launch::ChildLog;

TEST(ChildLog, ItsLastLineIsThisRunsNotAnEarlierOnes) {
  ScratchDir dir;
  const fs::path path = dir.path() / "run.log";
  std::ofstream(path) << "an earlier run's last words\n";
  auto log = ChildLog::open(path);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->last_line(), "") << "nothing written since it was opened";
  auto child =
      launch::ChildProcess::start("/bin/sh", {"-c", "printf 'first\\n\\nthe reason\\n\\n'"}, log->fd());
  ASSERT_TRUE(child) << child.error().message;
  ASSERT_TRUE(wait_for(
      "the child's end", [&] { return child->poll().has_value(); }, kSoon));
  EXPECT_EQ(log->last_line(), "the reason") << "empty lines do not count";
  EXPECT_EQ(file_text(path), "an earlier run's last words\nfirst\n\nthe reason\n\n") << "appended";
}

TEST(ChildLog, AFolderIsNoLogAndTheErrorSaysWhich) {
  ScratchDir dir;
  auto log = ChildLog::open(dir.path());
  ASSERT_FALSE(log);
  EXPECT_NE(log.error().message.find("cannot open the log " + dir.path().string()), std::string::npos)
      << log.error().message;
  EXPECT_NE(log.error().message.find("Is a directory"), std::string::npos) << log.error().message;
}

TEST(ChildLog, IsClosedOnExecSoAChildHoldsItOnlyAsItsOutput) {
  // A child's descriptors beyond stdout and stderr: none is the log.
  ScratchDir dir;
  const fs::path path = dir.path() / "run.log";
  auto log = ChildLog::open(path);
  ASSERT_TRUE(log) << log.error().message;
  auto child = launch::ChildProcess::start(
      "/bin/sh", {"-c", "for f in /proc/$$/fd/*; do readlink $f; done | grep -q run.log"}, -1);
  ASSERT_TRUE(child) << child.error().message;
  std::optional<int> code;
  ASSERT_TRUE(wait_for(
      "the child's end", [&] { return (code = child->poll()).has_value(); }, kSoon));
  EXPECT_EQ(code, 1) << "grep -q exits 1 when no line names the log";
}

}  // namespace
}  // namespace vivfarm::launch_test
