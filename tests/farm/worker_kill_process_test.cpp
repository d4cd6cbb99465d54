// kill -9 of a worker in the middle of a case: the coordinator drops it after
// interval x liveness of silence, the case goes to another worker, and it is
// recorded once, by that worker.
#include <gtest/gtest.h>

#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

TEST(WorkerKillProcess, CaseOfAKilledWorkerIsRerunElsewhereAndRecordedOnce) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 3;
  options.t_end = 0.3;  // s: long enough (about half a CPU second) to be killed mid-case
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), options), db);

  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();

  // One solver thread, no prefetch: the victim holds exactly one case at a time.
  ChildProcess victim({"worker", "--connect", endpoint, "--jobs", "1", "--prefetch", "0", "--name", "victim"},
                      dir.path() / "victim.log");
  std::int64_t victim_case = -1;
  ASSERT_TRUE(wait_for(
      "a case leased to the victim",
      [&] {
        for (const auto& c : read_study(db).cases) {
          if (c.state == storage::CaseState::leased && c.lease_worker == "victim") {
            victim_case = c.definition.id;
            return true;
          }
        }
        return false;
      },
      std::chrono::seconds(60), std::chrono::milliseconds(5)))
      << coordinator.log_text();
  victim.kill9();
  // The baseline goes first, and the victim took it.
  EXPECT_EQ(victim_case, 0);
  EXPECT_EQ(read_study(db).results.size(), 0u) << "the victim finished its case before the kill";

  ChildProcess rescuer({"worker", "--connect", endpoint, "--jobs", "2", "--name", "rescuer", "--until-done"},
                       dir.path() / "rescuer.log");
  auto coordinator_code = coordinator.wait_for(std::chrono::seconds(240));
  ASSERT_TRUE(coordinator_code.has_value()) << "study did not complete\n" << coordinator.log_text();
  EXPECT_EQ(*coordinator_code, 0) << coordinator.log_text();
  auto rescuer_code = rescuer.wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(rescuer_code.has_value()) << rescuer.log_text();
  EXPECT_EQ(*rescuer_code, 0);

  const storage::StudySnapshot study = read_study(db);
  const std::size_t cases = static_cast<std::size_t>(options.n_designs) + 1;
  ASSERT_EQ(study.results.size(), cases);
  for (const auto& r : study.results) EXPECT_EQ(r.worker, "rescuer") << "case " << r.case_id;
  for (const auto& c : study.cases) {
    EXPECT_EQ(c.state, storage::CaseState::done) << "case " << c.definition.id;
    // The victim's lease and the rescuer's: two for its case, one for the rest.
    EXPECT_EQ(c.attempts, c.definition.id == victim_case ? 2 : 1) << "case " << c.definition.id;
  }
  EXPECT_NE(coordinator.log_text().find("fell silent"), std::string::npos);
}

}  // namespace
}  // namespace vivfarm::farm_test
