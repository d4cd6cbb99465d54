// The local farm with real child processes: the built `vivfarm` program as coordinator
// and workers, or /bin/sh scripts in their place that exit, hang, ignore SIGTERM or die
// by a signal. After every run no child is left (waitpid says there is none to wait for).
#include "launch/local_farm.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <mutex>
#include <thread>

#include "launch/run_summary.hpp"
#include "launch/stop_signals.hpp"
#include "tests/launch/launch_study.hpp"

namespace vivfarm::launch_test {
namespace {

using launch::FarmEnd;

struct WorkerExit {
  int worker = 0;
  int code = 0;
  bool replaced = false;
};

// What the farm reported. The counts may be read from another thread while it runs.
class Recorder : public launch::FarmObserver {
 public:
  void listening(const std::string& endpoint) override {
    const std::lock_guard lock(mutex_);
    endpoint_ = endpoint;
  }
  void worker_exited(int worker, int code, bool replaced) override {
    const std::lock_guard lock(mutex_);
    exits_.push_back({worker, code, replaced});
  }
  void progress(const launch::FarmProgress& p) override {
    const std::lock_guard lock(mutex_);
    last_ = p;
    ++progress_reports_;
  }
  std::string endpoint() const {
    const std::lock_guard lock(mutex_);
    return endpoint_;
  }
  std::vector<WorkerExit> exits() const {
    const std::lock_guard lock(mutex_);
    return exits_;
  }
  int progress_reports() const {
    const std::lock_guard lock(mutex_);
    return progress_reports_;
  }
  launch::FarmProgress last_progress() const {
    const std::lock_guard lock(mutex_);
    return last_;
  }

 private:
  mutable std::mutex mutex_;
  std::string endpoint_;
  std::vector<WorkerExit> exits_;
  int progress_reports_ = 0;
  launch::FarmProgress last_;
};

// A program that runs `coordinator` for `PROGRAM coordinator ARGS` and `worker` for
// `PROGRAM worker ARGS` (shell text: "$@" are ARGS, $args the same as one line, and
// $endpoint_file the coordinator's --endpoint-file).
fs::path farm_program(const fs::path& dir, const std::string& coordinator, const std::string& worker) {
  return write_script(
      dir / "farm.sh",
      "role=$1; shift\n"
      "args=\"$*\"\n"
      "prev=\n"
      "for a in \"$@\"; do [ \"$prev\" = --endpoint-file ] && endpoint_file=$a; prev=$a; done\n"
      "case $role in\n"
      "  coordinator) " +
          coordinator +
          " ;;\n"
          "  worker) " +
          worker +
          " ;;\n"
          "esac\n");
}

// The real coordinator, on the plan's database.
std::string real_coordinator() { return std::string("exec '") + VIVFARM_BIN + "' coordinator \"$@\""; }

launch::FarmPlan plan_for(const fs::path& dir, const fs::path& program, const fs::path& db, int workers) {
  launch::FarmPlan plan;
  plan.program = program.string();
  plan.db = db.string();
  plan.log = (dir / "farm.log").string();
  plan.workers = workers;
  return plan;
}

bool no_child_left() {
  errno = 0;
  return waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD;
}

std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(LocalFarm, WorkersThatKeepDyingAreRestartedUpToTheLimitThenTheFarmStops) {
  // Two workers and 3 restarts each: 2 + 6 exits, the last two with none left.
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{});
  ASSERT_FALSE(db.empty());
  const fs::path program =
      farm_program(dir.path(), real_coordinator(), "echo \"worker args: $args\"; exit 3");
  launch::FarmPlan plan = plan_for(dir.path(), program, db, 2);
  plan.jobs = 4;
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::workers_used_up) << file_text(plan.log);
  EXPECT_TRUE(farm->listened);
  EXPECT_EQ(farm->restarts, 6);
  EXPECT_EQ(farm->restart_limit, 6);
  const std::vector<WorkerExit> exits = recorder.exits();
  ASSERT_EQ(exits.size(), 8u) << file_text(plan.log);
  for (std::size_t k = 0; k < exits.size(); ++k) {
    EXPECT_EQ(exits[k].code, 3);
    EXPECT_EQ(exits[k].replaced, k < 6) << "exit " << k;
    EXPECT_TRUE(exits[k].worker == 1 || exits[k].worker == 2);
  }
  EXPECT_TRUE(no_child_left()) << "the coordinator went with its workers";
  EXPECT_FALSE(fs::exists(launch::endpoint_file_of(db.string())));
  EXPECT_EQ(count_of(file_text(plan.log),
                     "worker args: --connect " + recorder.endpoint() + " --jobs 4 --until-done\n"),
            8u)
      << file_text(plan.log);
}

TEST(LocalFarm, AWorkerKilledByASignalCountsAs128PlusItsNumberAndIsReplaced) {
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{});
  ASSERT_FALSE(db.empty());
  const fs::path program = farm_program(dir.path(), real_coordinator(), "kill -KILL $$");
  launch::FarmPlan plan = plan_for(dir.path(), program, db, 1);
  plan.limits.restarts_per_worker = 2;
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::workers_used_up);
  EXPECT_EQ(farm->restart_limit, 2);
  const std::vector<WorkerExit> exits = recorder.exits();
  ASSERT_EQ(exits.size(), 3u);
  for (std::size_t k = 0; k < exits.size(); ++k) {
    EXPECT_EQ(exits[k].worker, 1);
    EXPECT_EQ(exits[k].code, 128 + SIGKILL);
    EXPECT_EQ(exits[k].replaced, k < 2);
  }
  EXPECT_TRUE(no_child_left());
}

TEST(LocalFarm, AWorkerThatExitsZeroBeforeTheStudyIsCompleteIsReplaced) {
  // Exit 0 is also what a worker stopped from outside does: the coordinator, asked, says
  // the study is not complete, so the exit counts against the restarts.
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{});
  ASSERT_FALSE(db.empty());
  const fs::path program = farm_program(dir.path(), real_coordinator(), "exit 0");
  launch::FarmPlan plan = plan_for(dir.path(), program, db, 1);
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::workers_used_up);
  const std::vector<WorkerExit> exits = recorder.exits();
  ASSERT_EQ(exits.size(), 4u);  // one worker and 3 restarts
  for (const WorkerExit& e : exits) EXPECT_EQ(e.code, 0);
  EXPECT_TRUE(no_child_left());
}

TEST(LocalFarm, SigtermStopsTheFarmAndEveryChild) {
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{});
  ASSERT_FALSE(db.empty());
  const fs::path program = farm_program(dir.path(), real_coordinator(), "exec sleep 600");
  const launch::FarmPlan plan = plan_for(dir.path(), program, db, 2);
  Recorder recorder;
  const launch::StopSignals signals;
  // SIGTERM to this process once the workers run (a progress report comes after they start).
  std::atomic<bool> sent{false};
  std::thread terminator([&] {
    if (wait_for(
            "a progress report", [&] { return recorder.progress_reports() > 0; }, kSoon)) {
      ::kill(getpid(), SIGTERM);
      sent = true;
    }
  });
  const auto farm = launch::run_local_farm(plan, recorder, signals.requested());
  terminator.join();
  ASSERT_TRUE(sent) << "no progress report within the bound\n" << file_text(plan.log);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::interrupted);
  EXPECT_TRUE(farm->listened);
  EXPECT_TRUE(recorder.exits().empty()) << "stopped workers are not restarted";
  EXPECT_TRUE(no_child_left());
  EXPECT_FALSE(fs::exists(launch::endpoint_file_of(db.string())));
  // What the coordinator said: the baseline and 2 designs, and no worker of these connected.
  EXPECT_EQ(recorder.last_progress().cases_total, 3u);
  EXPECT_EQ(recorder.last_progress().workers_alive, 0u);
}

TEST(LocalFarm, ChildrenThatIgnoreSigtermAreKilled) {
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{});
  ASSERT_FALSE(db.empty());
  const fs::path program =
      farm_program(dir.path(), real_coordinator(), "trap '' TERM; echo ignoring TERM; exec sleep 600");
  launch::FarmPlan plan = plan_for(dir.path(), program, db, 2);
  plan.limits.term = std::chrono::milliseconds(1000);
  Recorder recorder;
  std::atomic<bool> stop{false};
  // The stop once both workers have set their trap (SIGTERM before would end them).
  std::thread stopper([&] {
    wait_for(
        "both workers to set their trap",
        [&] { return count_of(file_text(plan.log), "ignoring TERM\n") == 2; }, kSoon);
    stop = true;
  });
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  stopper.join();
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::interrupted) << file_text(plan.log);
  EXPECT_EQ(count_of(file_text(plan.log), "ignoring TERM\n"), 2u) << file_text(plan.log);
  EXPECT_TRUE(no_child_left()) << "SIGKILL after the bound";
}

TEST(LocalFarm, ACoordinatorThatQuitsBeforeListeningLeavesItsLastWordsNotAnEarlierRunsOnes) {
  ScratchDir dir;
  const fs::path program =
      farm_program(dir.path(), "echo 'the study database is gone'; echo; exit 2", "exit 9");
  const launch::FarmPlan plan = plan_for(dir.path(), program, dir.path() / "study.db", 2);
  std::ofstream(plan.log) << "an earlier run's last words\n";
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::coordinator_quit_early);
  EXPECT_EQ(farm->coordinator_code, 2);
  EXPECT_EQ(farm->last_log_line, "the study database is gone");
  EXPECT_FALSE(farm->listened);
  EXPECT_TRUE(recorder.exits().empty()) << "no worker started";
  EXPECT_TRUE(no_child_left());
}

TEST(LocalFarm, ACoordinatorThatNeverListensIsStoppedAfterTheStartupBound) {
  ScratchDir dir;
  const fs::path program = farm_program(dir.path(), "exec sleep 600", "exit 9");
  launch::FarmPlan plan = plan_for(dir.path(), program, dir.path() / "study.db", 1);
  plan.limits.startup = std::chrono::milliseconds(500);
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::coordinator_not_listening);
  EXPECT_FALSE(farm->listened);
  EXPECT_TRUE(no_child_left());
}

TEST(LocalFarm, ACoordinatorThatFailsWhileListeningTakesItsWorkersWithIt) {
  // It writes an endpoint nobody answers at, waits for a worker to start, and exits 5;
  // the workers would wait for it for ever.
  ScratchDir dir;
  const fs::path started = dir.path() / "worker-started";
  const fs::path program = farm_program(
      dir.path(),
      "echo \"coordinator args: $args\"; echo tcp://127.0.0.1:1 > \"$endpoint_file\"; i=0; while [ ! -e '" +
          started.string() + "' ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i+1)); done; exit 5",
      "touch '" + started.string() + "'; exec sleep 600");
  const fs::path db = dir.path() / "study.db";
  launch::FarmPlan plan = plan_for(dir.path(), program, db, 2);
  plan.bind = "tcp://127.0.0.1:*";
  plan.case_wall_limit_s = 1e-7;
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::coordinator_failed) << file_text(plan.log);
  EXPECT_EQ(farm->coordinator_code, 5);
  EXPECT_EQ(recorder.endpoint(), "tcp://127.0.0.1:1");
  EXPECT_TRUE(recorder.exits().empty()) << "workers stopped by the farm are not restarted";
  EXPECT_TRUE(no_child_left());
  EXPECT_FALSE(fs::exists(launch::endpoint_file_of(db.string())));
  // 1e-7 as %.17g: the text that reads back to the same double.
  EXPECT_NE(file_text(plan.log).find("coordinator args: --db " + db.string() +
                                     " --bind tcp://127.0.0.1:* --exit-when-done --endpoint-file " +
                                     launch::endpoint_file_of(db.string()) +
                                     " --case-wall-limit 9.9999999999999995e-08\n"),
            std::string::npos)
      << file_text(plan.log);
}

TEST(LocalFarm, AStudyRunToItsEndLeavesTheCoordinatorDoneAndEveryCaseDone) {
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{.n_designs = 3});
  ASSERT_FALSE(db.empty());
  const launch::FarmPlan plan = plan_for(dir.path(), VIVFARM_BIN, db, 2);
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_TRUE(farm) << farm.error().message;
  EXPECT_EQ(farm->end, FarmEnd::coordinator_done) << file_text(plan.log);
  EXPECT_EQ(farm->coordinator_code, 0);
  EXPECT_EQ(farm->restarts, 0) << file_text(plan.log);
  EXPECT_TRUE(recorder.exits().empty()) << "workers told the study is complete are not restarted";
  EXPECT_TRUE(no_child_left());
  auto summary = launch::summarize_study(db.string());
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(summary->counts.done, 4);  // the baseline and 3 designs
  EXPECT_TRUE(summary->complete());
  EXPECT_TRUE(summary->comparable());
  EXPECT_TRUE(summary->has_baseline);
  ASSERT_FALSE(summary->front.empty());
  ASSERT_TRUE(summary->selection);
  EXPECT_EQ(std::count_if(summary->front.begin(), summary->front.end(),
                          [&](const launch::FrontRow& r) { return r.selected; }),
            1);
}

TEST(LocalFarm, ALogThatCannotBeOpenedIsAnErrorAndNothingStarts) {
  ScratchDir dir;
  const fs::path program =
      farm_program(dir.path(), "touch '" + (dir.path() / "ran").string() + "'", "exit 9");
  launch::FarmPlan plan = plan_for(dir.path(), program, dir.path() / "study.db", 1);
  plan.log = dir.path().string();  // a folder
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_FALSE(farm);
  EXPECT_NE(farm.error().message.find("cannot open the log " + plan.log), std::string::npos)
      << farm.error().message;
  EXPECT_FALSE(fs::exists(dir.path() / "ran"));
}

TEST(LocalFarm, AFarmWithoutWorkersIsRefused) {
  ScratchDir dir;
  launch::FarmPlan plan = plan_for(dir.path(), "/bin/true", dir.path() / "study.db", 0);
  Recorder recorder;
  const std::atomic<bool> stop{false};
  const auto farm = launch::run_local_farm(plan, recorder, stop);
  ASSERT_FALSE(farm);
  EXPECT_NE(farm.error().message.find("at least one worker"), std::string::npos) << farm.error().message;
}

}  // namespace
}  // namespace vivfarm::launch_test
