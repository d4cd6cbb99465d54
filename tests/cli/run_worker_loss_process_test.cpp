// `vivfarm run` when its workers keep dying (kill -9 of each worker it starts): it restarts
// them three times per worker, then stops the coordinator and exits 1, rather than waiting
// for ever on a study no worker is left to finish.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/farm/child_process.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

// For a worker of `run` to start, connect and take a case, or to be gone once killed: well
// under a second each on an idle machine; generous for a loaded one.
constexpr auto kWorkerBound = std::chrono::seconds(60);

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

// A worker child of `run` (the first /proc lists), or 0 if it has none.
pid_t worker_of(ChildProcess& run) {
  const std::vector<pid_t> workers = children_running(run.pid(), " worker ");
  return workers.empty() ? 0 : workers.front();
}

// Whether the study at `db` has a case leased to the worker process `pid` (a worker names
// itself HOST:PID): it has connected and holds a case.
bool holds_a_case(const fs::path& db, pid_t pid) {
  const std::string id = std::to_string(pid);
  for (const auto& c : read_study(db).cases) {
    const std::size_t colon = c.lease_worker.rfind(':');
    if (c.state == storage::CaseState::leased && colon != std::string::npos &&
        c.lease_worker.substr(colon + 1) == id)
      return true;
  }
  return false;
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

  // One worker and 3 restarts: the fourth kill leaves none. Each kill lands on a worker
  // that has connected and holds a case.
  for (int death = 1; death <= 4; ++death) {
    SCOPED_TRACE("kill " + std::to_string(death) + " of 4");
    pid_t worker = 0;
    ASSERT_TRUE(wait_for(
        "a worker of run", [&] { return (worker = worker_of(run)) != 0 || !run.running(); }, kWorkerBound))
        << file_text(log);
    ASSERT_NE(worker, 0) << "run ended before its worker was killed:\n" << file_text(log);
    ASSERT_TRUE(wait_for(
        "worker " + std::to_string(worker) + " to hold a case",
        [&] { return holds_a_case(db, worker) || !run.running(); }, kWorkerBound))
        << file_text(log);
    ::kill(worker, SIGKILL);
    // Until the killed worker is gone (reaped, or replaced by a new one).
    ASSERT_TRUE(wait_for(
        "killed worker " + std::to_string(worker) + " to be gone",
        [&] { return worker_of(run) != worker || !run.running(); }, kWorkerBound))
        << file_text(log);
  }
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
  pid_t worker = 0;
  ASSERT_TRUE(wait_for(
      "a worker of run", [&] { return (worker = worker_of(run)) != 0 || !run.running(); }, kWorkerBound))
      << file_text(log);
  ASSERT_NE(worker, 0) << "run ended before it started a worker:\n" << file_text(log);
  ASSERT_TRUE(wait_for(
      "worker " + std::to_string(worker) + " to hold a case",
      [&] { return holds_a_case(db, worker) || !run.running(); }, kWorkerBound))
      << file_text(log);
  ::kill(worker, SIGTERM);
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
