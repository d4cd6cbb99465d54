// `vivfarm run` when its workers keep dying (kill -9 of each worker it starts): it restarts
// them three times per worker, then stops the coordinator and exits 1, rather than waiting
// for ever on a study no worker is left to finish.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/farm/child_process.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

// The pids of live processes whose command line holds `word` (from /proc): children of
// `parent` only, unless it is 0.
std::vector<pid_t> children_running(pid_t parent, const std::string& word) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string stat = file_text(entry.path() / "stat");
    // pid (comm) state ppid ...: the fields after the last ')'.
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 1));
    char state = 0;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if ((parent != 0 && ppid != parent) || state == 'Z') continue;
    std::string cmdline = file_text(entry.path() / "cmdline");
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    if (cmdline.find(word) != std::string::npos) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

TEST(RunWorkerLoss, WhenEveryRestartIsUsedUpRunStopsAndExitsOne) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 40;
  o.t_end = 2.0;  // about 0.4 s a case here: the study outlasts the kills below by far
  const fs::path spec = write_test_spec(dir.path(), o);
  const fs::path db = dir.path() / "study.db";
  const fs::path log = dir.path() / "run.log";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "1"}, log);

  // One worker and 3 restarts: the fourth kill leaves none.
  int kills = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (kills < 4 && run.running() && std::chrono::steady_clock::now() < deadline) {
    const std::vector<pid_t> workers = children_running(run.pid(), " worker ");
    if (workers.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let it connect and take a case
    ::kill(workers.front(), SIGKILL);
    ++kills;
    // Until the killed worker is gone (reaped, or replaced by a new one).
    for (;;) {
      const std::vector<pid_t> now = children_running(run.pid(), " worker ");
      if (!run.running() || now.empty() || now.front() != workers.front()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ASSERT_EQ(kills, 4) << file_text(log);
  const auto code = run.wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(code.has_value()) << "run did not stop after its last worker died:\n" << file_text(log);
  EXPECT_EQ(*code, 1) << file_text(log);
  EXPECT_NE(file_text(log).find("every worker died and the 3 restarts are used up"), std::string::npos)
      << file_text(log);
  // Its coordinator went with it.
  EXPECT_TRUE(children_running(0, "coordinator --db " + db.string()).empty());
}

TEST(RunWorkerLoss, AWorkerStoppedFromOutsideIsReplacedAndTheStudyCompletes) {
  // A worker stopped by SIGTERM exits 0, as one told the study is complete does; run asks the
  // coordinator which it was, and replaces it (with one worker, counting it "done" stopped
  // the coordinator with cases not run).
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 8;
  o.t_end = 1.0;
  const fs::path spec = write_test_spec(dir.path(), o);
  const fs::path db = dir.path() / "study.db";
  const fs::path log = dir.path() / "run.log";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "1"}, log);
  std::vector<pid_t> workers;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (workers.empty() && run.running() && std::chrono::steady_clock::now() < deadline) {
    workers = children_running(run.pid(), " worker ");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(workers.empty()) << file_text(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // connected, a case in hand
  ::kill(workers.front(), SIGTERM);
  const auto code = run.wait_for(std::chrono::seconds(120));
  ASSERT_TRUE(code.has_value()) << file_text(log);
  EXPECT_EQ(*code, 0) << file_text(log);
  EXPECT_NE(file_text(log).find("worker 1 exited (code 0); starting another"), std::string::npos)
      << file_text(log);
  auto reader = storage::StudyDb::open_read_only(db.string());
  ASSERT_TRUE(reader) << reader.error().message;
  auto counts = reader->state_counts();
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->done, o.n_designs + 1);
}

}  // namespace
}  // namespace vivfarm::farm_test
