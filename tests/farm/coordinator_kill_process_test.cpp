// kill -9 of the coordinator, several times at random moments of a study:
// each restart on the same database resumes it, the same workers carry on by
// themselves, no committed result is lost or changed or recorded twice, and
// the exported front equals the brute-force front of the exported results.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "proto/protocol.hpp"
#include "tests/farm/csv_table.hpp"
#include "tests/farm/farm_checks.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

using ResultKey = std::tuple<double, double, double, double, double, std::int64_t, std::string>;

// How many times `word` occurs in `text`.
std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + word.size())) ++n;
  return n;
}

ResultKey key_of(const storage::CaseResult& r) {
  return {r.metrics.e_viv,  r.metrics.e_drag, r.metrics.p2p[0], r.metrics.p2p[1],
          r.metrics.p2p[2], r.stats.steps,    r.worker};
}

TEST(CoordinatorKillProcess, StudySurvivesRepeatedKillsWithNothingLostOrDoubled) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 60;
  options.t_end = 0.1;  // s: about 0.2 s of CPU a case, so kills land mid-study
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), options), db);
  const std::size_t cases = static_cast<std::size_t>(options.n_designs) + 1;

  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("kill moments drawn with seed " + std::to_string(seed));
  std::mt19937 rng(seed);

  ChildProcess coordinator;
  const fs::path coordinator_log = dir.path() / "coordinator.log";
  const std::string endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*", coordinator_log);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  std::vector<ChildProcess> workers;
  for (int i = 0; i < 2; ++i) {
    workers.emplace_back(
        std::vector<std::string>{"worker", "--connect", endpoint, "--jobs", "1", "--until-done"},
        dir.path() / ("worker" + std::to_string(i) + ".log"));
  }

  std::map<std::int64_t, ResultKey> committed;  // every result seen so far
  auto check_committed = [&](const storage::StudySnapshot& study) {
    std::set<std::int64_t> ids;
    for (const auto& r : study.results) {
      EXPECT_TRUE(ids.insert(r.case_id).second) << "case " << r.case_id << " recorded twice";
      auto [it, fresh] = committed.emplace(r.case_id, key_of(r));
      EXPECT_TRUE(fresh || it->second == key_of(r)) << "case " << r.case_id << " changed";
    }
    for (const auto& [id, key] : committed) {
      EXPECT_EQ(ids.count(id), 1u) << "committed result of case " << id << " lost";
    }
  };

  constexpr int kKills = 4;
  int kills = 0;
  bool long_absence = false;
  for (int k = 0; k < kKills; ++k) {
    // A random moment inside the k-th fifth of the study, plus a random delay.
    std::uniform_int_distribution<std::size_t> at(cases * k / (kKills + 1) + 1,
                                                  cases * (k + 1) / (kKills + 1));
    const std::size_t target = at(rng);
    ASSERT_TRUE(wait_for(
        std::to_string(target) + " results in the study",
        [&] { return read_study(db).results.size() >= target; }, std::chrono::seconds(120)))
        << coordinator.log_text();
    // Not a wait for anything: the random delay is the test's, a kill at a moment that no
    // event of the study marks.
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 150)(rng)));
    if (!coordinator.running()) break;  // the study finished first
    coordinator.kill9();
    ++kills;
    const storage::StudySnapshot after_kill = read_study(db);
    check_committed(after_kill);
    if (after_kill.results.size() == cases) break;
    // Once, stay away until every worker has heard nothing for its peer timeout and given
    // the coordinator up: they then recreate their sockets and come back with back-off.
    if (kills == 2) {
      std::vector<std::size_t> said;  // "reconnecting" in each worker's log so far
      for (ChildProcess& w : workers) said.push_back(count_of(w.log_text(), "reconnecting"));
      for (std::size_t i = 0; i < workers.size(); ++i) {
        // The peer timeout, and ample room for a loaded machine's scheduling.
        ASSERT_TRUE(wait_for(
            "worker " + std::to_string(i) + " to give the killed coordinator up",
            [&] { return count_of(workers[i].log_text(), "reconnecting") > said[i]; },
            proto::kPeerTimeout + std::chrono::seconds(30)))
            << workers[i].log_text();
      }
      long_absence = true;
    }
    ASSERT_FALSE(start_coordinator(coordinator, db, endpoint, coordinator_log).empty())
        << coordinator.log_text();
  }
  EXPECT_GE(kills, 2) << "the study ran too fast to be interrupted";

  // One more coordinator (unless the last one is still running) finishes the
  // study if need be and tells the workers it is complete.
  if (!coordinator.running()) {
    ASSERT_FALSE(start_coordinator(coordinator, db, endpoint, coordinator_log).empty());
  }
  auto code = coordinator.wait_for(std::chrono::seconds(240));
  ASSERT_TRUE(code.has_value()) << "study did not complete\n" << coordinator.log_text();
  EXPECT_EQ(*code, 0);
  // The same workers, never restarted, finished the study and left on their own.
  for (ChildProcess& w : workers) {
    auto worker_code = w.wait_for(std::chrono::seconds(30));
    ASSERT_TRUE(worker_code.has_value()) << w.log_text();
    EXPECT_EQ(*worker_code, 0) << w.log_text();
  }
  // Each worker found its way back: after the long absence by recreating its
  // socket, after a quick restart by answering the new coordinator's Rejoin.
  for (ChildProcess& w : workers) {
    const std::string log = w.log_text();
    if (long_absence) {
      EXPECT_NE(log.find("reconnecting"), std::string::npos) << log;
    }
    EXPECT_NE(log.find("does not know this worker"), std::string::npos) << log;
  }

  const storage::StudySnapshot final_study = read_study(db);
  check_committed(final_study);
  ASSERT_EQ(final_study.results.size(), cases);
  for (const auto& c : final_study.cases) EXPECT_EQ(c.state, storage::CaseState::done);

  const fs::path front_csv = dir.path() / "front.csv";
  ASSERT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", front_csv.string()},
                        dir.path() / "export.log", std::chrono::seconds(60)),
            0);
  std::set<std::int64_t> exported;
  for (const auto& row : read_csv(front_csv).rows) exported.insert(std::stol(row.at("case_id")));
  EXPECT_EQ(exported, brute_force_front(final_study.cases, final_study.results));
}

}  // namespace
}  // namespace vivfarm::farm_test
