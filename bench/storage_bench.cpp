// Study database throughput: results committed per second into a real file,
// for batch sizes 1, 10, 100 and 1000, under both durability levels. Each
// result goes with the lease that handed it out, as the coordinator writes
// them. Prints figures; asserts nothing.
//   build/bench/storage_bench [--dir /tmp] [--results N]
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "storage/study_db.hpp"

namespace {

using namespace vivfarm::storage;

vivfarm::study::StudyDefinition bench_definition() {
  vivfarm::study::StudyDefinition d;
  d.spec_text = "# storage benchmark\n";
  d.spec_name = "storage_bench";
  d.deck_text = std::string(20000, 'd');  // about the size of the paper's deck
  d.baseline_deck_text = std::string(20000, 'b');
  d.current_text = std::string(50000, 'c');
  d.variable_names = {"m1", "m2", "m3", "EA1", "EA2", "EA3"};
  return d;
}

std::vector<vivfarm::study::CaseDef> bench_cases(std::int64_t n) {
  std::vector<vivfarm::study::CaseDef> cases(1);
  cases[0].deck_ref = vivfarm::study::kDeckRefBaseline;
  for (std::int64_t id = 1; id < n; ++id) {
    vivfarm::study::CaseDef c;
    c.id = id;
    c.design = {{"m1", 1.25}, {"m2", 2.5}, {"m3", 3.75}, {"EA1", 1e6}, {"EA2", 2e6}, {"EA3", 3e6}};
    c.overrides = {{"point.3.mass", 1.25}, {"point.4.mass", 2.5}, {"linetype.2.EA", 1e6}};
    cases.push_back(c);
  }
  return cases;
}

CaseResult bench_result(std::int64_t id) {
  CaseResult r;
  r.case_id = id;
  r.metrics = {1.0 + static_cast<double>(id), -2.0, {0.1, 0.2, 0.3}};
  r.stats = {100000, 1e-4, "rk4"};
  r.wall_s = 12.5;
  r.worker = "node17-pid4242";
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Study database: results committed per second by batch size"};
  std::string dir = "/tmp";
  std::int64_t results = 20000;
  app.add_option("--dir", dir, "folder for the benchmark's study file (a real disk, not tmpfs)");
  app.add_option("--results", results, "results per run (batch size 1 runs a tenth of them)");
  CLI11_PARSE(app, argc, argv);

  const std::string path = dir + "/vivfarm-storage-bench-" + std::to_string(::getpid()) + ".db";
  std::printf("study file: %s\n", path.c_str());
  std::printf("%-14s %6s %9s %10s %14s %14s\n", "durability", "batch", "results", "seconds", "results/s",
              "commits/s");
  for (Durability durability : {Durability::process_crash, Durability::power_loss}) {
    const char* name = durability == Durability::process_crash ? "NORMAL" : "FULL";
    for (std::int64_t batch_size : {1, 10, 100, 1000}) {
      const std::int64_t n = batch_size == 1 ? results / 10 : results;
      WriterOptions options;
      options.durability = durability;
      auto db = StudyDb::create(path, bench_definition(), bench_cases(n), true, options);
      if (!db) {
        std::fprintf(stderr, "storage_bench: %s\n", db.error().message.c_str());
        return 1;
      }
      const auto t0 = std::chrono::steady_clock::now();
      CaseUpdateBatch batch;
      for (std::int64_t id = 0; id < n; ++id) {
        batch.lease({id, "node17-pid4242", 1'700'000'000'000});
        batch.result(bench_result(id));
        if (static_cast<std::int64_t>(batch.size()) / 2 == batch_size || id == n - 1) {
          auto report = db->apply(batch);
          if (!report) {
            std::fprintf(stderr, "storage_bench: %s\n", report.error().message.c_str());
            return 1;
          }
          batch.clear();
        }
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto batches = (n + batch_size - 1) / batch_size;  // the last one may be short
      const double commits = static_cast<double>(batches);
      std::printf("%-14s %6lld %9lld %10.3f %14.0f %14.0f\n", name, static_cast<long long>(batch_size),
                  static_cast<long long>(n), s, static_cast<double>(n) / s, commits / s);
    }
  }
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", ".writer.lock"}) {
    std::filesystem::remove(path + suffix, ec);
  }
  return 0;
}
