// A whole study on this machine: one coordinator and N workers, each a child process of
// one program (`PROGRAM coordinator ...`, `PROGRAM worker ...`: vivfarm itself), their
// output on one log. run_local_farm starts the coordinator, waits for it to listen,
// starts the workers, starts again a worker that dies (within a limit), stops the
// coordinator once every worker has heard the study is complete, and on a stop request
// stops them all. No child outlives it: each is stopped by its pid (SIGTERM, then
// SIGKILL), and each gets SIGTERM if this process dies.
//
// The study database must exist (created or checked by the caller); the children inherit
// this process's environment (the caller puts the workers' token there). Progress goes to
// a FarmObserver; nothing is printed. Runs on the calling thread, which must outlive the
// call (the children's death signal is tied to it).
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "base/expected.hpp"
#include "launch/farm_progress.hpp"

namespace vivfarm::launch {

struct FarmLimits {
  std::chrono::milliseconds startup{30000};      // for the coordinator to be listening
  std::chrono::milliseconds worker_exit{10000};  // for workers to leave once the study is complete
  std::chrono::milliseconds term{5000};          // after SIGTERM, before SIGKILL
  int restarts_per_worker = 3;                   // workers started again, N times this in all
  std::chrono::milliseconds poll{250};           // between two looks at the children
};

struct FarmPlan {
  std::string program;  // run as `program coordinator ...` and `program worker ...`
  std::string db;       // the study database
  std::string log;      // the children's stdout and stderr, appended
  int workers = 2;
  int jobs = 1;  // solver threads per worker
  std::string bind = "tcp://127.0.0.1:*";
  std::optional<double> case_wall_limit_s;  // s; the coordinator's default when none
  std::string http;                         // the coordinator's live page, `--http` ADDR:PORT; "" = none
  // CURVE key files (a private folder's): the coordinator serves with coordinator_key and admits
  // the keys in authorized_keys; the workers and this supervisor's status requests use
  // coordinator_pub and client_key. All "" = clear text.
  std::string coordinator_key, coordinator_pub, client_key, authorized_keys;
  FarmLimits limits;
};

// Where the coordinator of a farm on `db` writes its endpoint once it listens; removed
// before it starts and once it has gone.
std::string endpoint_file_of(const std::string& db);
// Where it writes its live page's address (FarmPlan::http) before its endpoint; removed likewise.
std::string http_url_file_of(const std::string& db);

// What happens during a run, called on the thread of run_local_farm. What an observer
// throws ends the run: the children are stopped and run_local_farm returns an error.
class FarmObserver {
 public:
  virtual ~FarmObserver() = default;
  // The coordinator listens at `endpoint`; the workers start next.
  virtual void listening(const std::string& /*endpoint*/) {}
  // Worker `worker` (1 to N) exited with `code` (128 + signal); `replaced` when another
  // was started in its place, false once the restarts are used up.
  virtual void worker_exited(int /*worker*/, int /*code*/, bool /*replaced*/) {}
  // The coordinator's answer to a status request, about every FarmLimits::poll.
  virtual void progress(const FarmProgress& /*progress*/) {}
};

enum class FarmEnd {
  coordinator_done,           // the coordinator exited 0: the study is served
  coordinator_failed,         // it exited with another code, once listening
  coordinator_quit_early,     // it exited before it listened
  coordinator_not_listening,  // it did not listen within FarmLimits::startup
  interrupted,                // `stop` was set
  workers_used_up,            // every worker died and no restarts were left
};

struct FarmOutcome {
  FarmEnd end = FarmEnd::coordinator_done;
  int coordinator_code = -1;  // its exit code, when it ended by itself
  bool listened = false;      // it had written its endpoint
  std::string last_log_line;  // coordinator_quit_early: the log's last line from this run
  int restarts = 0;           // workers started again
  int restart_limit = 0;      // workers x FarmLimits::restarts_per_worker
};

// Runs the farm until the coordinator ends or `stop` is set (by StopSignals, say); every
// child has ended and been reaped on return. An error only when a child cannot be started
// or the log cannot be opened; every other end is a FarmOutcome.
Expected<FarmOutcome> run_local_farm(const FarmPlan& plan, FarmObserver& observer,
                                     const std::atomic<bool>& stop) noexcept;

}  // namespace vivfarm::launch
