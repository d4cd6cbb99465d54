// The live page's status document over a real study database: outcomes written as the
// coordinator writes them (StudyDb::apply), read back read-only as the page reads them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

#include "results/objectives.hpp"
#include "results/study_front.hpp"
#include "storage/study_db.hpp"
#include "tests/farm/farm_study.hpp"
#include "web/status_document.hpp"

namespace vivfarm::web {
namespace {

using farm_test::TempDir;
using nlohmann::json;

storage::CaseResult result_of(std::int64_t id, double e_drag, double e_viv, double p2p,
                              const std::string& worker, std::int64_t recorded_ms, double wall_s) {
  storage::CaseResult r;
  r.case_id = id;
  r.metrics.e_drag = e_drag;
  r.metrics.e_viv = e_viv;
  r.metrics.p2p = {p2p, p2p, p2p};
  r.stats.steps = 10;
  r.stats.dt_s = 1e-3;
  r.stats.scheme = "rk4";
  r.wall_s = wall_s;
  r.worker = worker;
  r.recorded_ms = recorded_ms;
  return r;
}

// A study of six designs: the baseline and designs 1-4 done, 5 failed, 6 running on w2.
// J (|E_drag| J, |E_VIV| J, P2P m at each of three sensors):
//   baseline (10, 20, 0.1); 1 (5, 10, 0.05) dominates 2 (6, 12, 0.06) and 4 (12, 25, 0.2);
//   3 (4, 15, 0.05) is not dominated by 1 (less drag). The front is {1, 3}.
class StatusDocument : public ::testing::Test {
 protected:
  void SetUp() override {
    db_path = farm_test::stored_study(dir.path(), 6).string();
    auto db = storage::StudyDb::open(db_path);
    ASSERT_TRUE(db) << db.error().message;
    storage::CaseUpdateBatch batch;
    for (std::int64_t id = 0; id <= 5; ++id) batch.lease({id, id % 2 == 0 ? "w1" : "w3", 9'999'999'999'999});
    batch.lease({6, "w2", 9'999'999'999'999});
    batch.result(result_of(0, -10, 20, 0.1, "w1", 1000, 0.5));
    batch.result(result_of(1, 5, -10, 0.05, "w3", 2000, 0.25));
    batch.result(result_of(2, 6, 12, 0.06, "w1", 3000, 0.5));
    batch.result(result_of(3, 4, 15, 0.05, "w3", 4000, 0.75));
    batch.result(result_of(4, 12, 25, 0.2, "w1", 5000, 1.5));
    storage::CaseFailure failure;
    failure.case_id = 5;
    failure.kind = "diverged";
    failure.message = "the solver blew up at t = 0.0123 s";
    failure.t_s = 0.0123;
    failure.worker = "w3";
    batch.failure(failure);
    auto applied = db->apply(batch);
    ASSERT_TRUE(applied) << applied.error().message;
    auto reader = storage::StudyDb::open_read_only(db_path);
    ASSERT_TRUE(reader) << reader.error().message;
    auto read = reader->load_snapshot();
    ASSERT_TRUE(read) << read.error().message;
    snapshot = std::move(*read);
  }

  json document(const CoordinatorReading& live) {
    return json::parse(status_document(snapshot, live, db_path, 10'000));
  }

  TempDir dir;
  std::string db_path;
  storage::StudySnapshot snapshot;
};

TEST_F(StatusDocument, TheMapHoldsEveryDoneDesignOverTheBaseline) {
  const json doc = document({"tcp://127.0.0.1:1", std::nullopt, "no answer"});
  EXPECT_EQ(doc["designs_done"], 4);
  const json& map = doc["map"];
  ASSERT_TRUE(map["normalised"].get<bool>());
  ASSERT_EQ(map["points"].size(), 4u);
  const std::vector<double> baseline{10, 20, 0.1, 0.1, 0.1};
  std::set<std::int64_t> ids;
  for (const json& p : map["points"]) {
    ids.insert(p["id"].get<std::int64_t>());
    const std::vector<double> j = p["j"].get<std::vector<double>>();
    const std::vector<double> n = p["n"].get<std::vector<double>>();
    ASSERT_EQ(j.size(), 5u);
    ASSERT_EQ(n.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_GE(j[k], 0) << "J holds magnitudes";
      // The document keeps 6 significant digits.
      EXPECT_NEAR(n[k], j[k] / baseline[k], 1e-5 * j[k] / baseline[k]) << "design " << p["id"] << " k " << k;
    }
  }
  EXPECT_EQ(ids, (std::set<std::int64_t>{1, 2, 3, 4}));
}

TEST_F(StatusDocument, TheFrontAndTheSelectedDesignAreTheStudysOwn) {
  const json doc = document({"tcp://127.0.0.1:1", std::nullopt, "no answer"});
  std::set<std::int64_t> front;
  for (const json& row : doc["front"]["rows"]) front.insert(row["id"].get<std::int64_t>());
  EXPECT_EQ(front, (std::set<std::int64_t>{1, 3}));
  EXPECT_EQ(doc["front"]["size"], 2);
  std::set<std::int64_t> marked;
  for (const json& p : doc["map"]["points"])
    if (p.value("front", false)) marked.insert(p["id"].get<std::int64_t>());
  EXPECT_EQ(marked, front);

  const results::StudyFront rebuilt = results::rebuild_front(snapshot.cases, snapshot.results, 5);
  ASSERT_TRUE(rebuilt.selected.has_value());
  ASSERT_TRUE(doc["selected"].is_object());
  EXPECT_EQ(doc["selected"]["id"], *rebuilt.selected);
  EXPECT_EQ(doc["front"]["rows"][0]["id"], *rebuilt.selected) << "least norm first";
  // Its change against the baseline, per objective in J's order: design 1 halves everything.
  const json& change = doc["selected"]["change_against_baseline"];
  ASSERT_EQ(change.size(), 5u);
  EXPECT_EQ(change[0]["objective"], "abs_E_drag");
  for (const json& c : change) EXPECT_NEAR(c["pct"].get<double>(), -50.0, 1e-9) << c;
  // Its variables in the spec's order (M1..M3, EA1..EA3).
  ASSERT_EQ(doc["selected"]["design"].size(), 6u);
  EXPECT_EQ(doc["selected"]["design"][0][0], "M1");
  EXPECT_EQ(doc["selected"]["design"][3][0], "EA1");
}

TEST_F(StatusDocument, FailuresCarryTheirReasonAndWorkersTheirLastWord) {
  const json doc = document({"tcp://127.0.0.1:1", std::nullopt, "no answer"});
  ASSERT_EQ(doc["failures"].size(), 1u);
  const json& f = doc["failures"][0];
  EXPECT_EQ(f["case_id"], 5);
  EXPECT_EQ(f["kind"], "diverged");
  EXPECT_EQ(f["message"], "the solver blew up at t = 0.0123 s");
  EXPECT_DOUBLE_EQ(f["t_s"].get<double>(), 0.0123);
  EXPECT_EQ(f["worker"], "w3");

  std::map<std::string, json> workers;
  for (const json& w : doc["workers"]) workers[w["name"].get<std::string>()] = w;
  ASSERT_EQ(workers.size(), 3u);
  // w2 holds case 6 and has reported nothing; it is listed first, as busy.
  EXPECT_EQ(doc["workers"][0]["name"], "w2");
  EXPECT_EQ(workers["w2"]["running"], json::array({6}));
  EXPECT_EQ(workers["w2"]["last_word"], "no result yet");
  // w1's latest result is case 4, recorded at 5000 ms: 5 s before the document's 10,000 ms.
  EXPECT_EQ(workers["w1"]["results"], 3);
  EXPECT_EQ(workers["w1"]["last_case"], 4);
  EXPECT_EQ(workers["w1"]["last_word"], "case 4 done in 1.5 s");
  EXPECT_DOUBLE_EQ(workers["w1"]["last_heard_s"].get<double>(), 5.0);
  EXPECT_EQ(workers["w3"]["failures"], 1);
  EXPECT_EQ(workers["w3"]["last_case"], 3);
}

TEST_F(StatusDocument, CountsComeFromTheCoordinatorWhenItAnswersElseFromTheDatabase) {
  const json stored = document({"tcp://127.0.0.1:1", std::nullopt, "no answer"});
  EXPECT_EQ(stored["cases_from"], "database");
  EXPECT_EQ(stored["cases"],
            (json{{"total", 7}, {"done", 5}, {"failed", 1}, {"running", 1}, {"pending", 0}}));
  EXPECT_FALSE(stored["coordinator"]["reachable"].get<bool>());
  EXPECT_TRUE(stored["eta_s"].is_null());
  ASSERT_EQ(stored["problems"].size(), 1u);
  EXPECT_NE(stored["problems"][0].get<std::string>().find("no answer"), std::string::npos);
  EXPECT_FALSE(stored["complete"].get<bool>()) << "case 6 is still running";

  wire::StatusReply reply;
  reply.set_cases_total(7);
  reply.set_done(5);
  reply.set_failed(1);
  reply.set_running(1);
  reply.set_pending(0);
  reply.set_workers_alive(2);
  reply.set_worker_slots(3);
  reply.set_results_per_s(2.5);
  reply.set_eta_s(0.4);
  const json live = document({"tcp://127.0.0.1:1", reply, ""});
  EXPECT_EQ(live["cases_from"], "coordinator");
  EXPECT_TRUE(live["coordinator"]["reachable"].get<bool>());
  EXPECT_EQ(live["workers_alive"], 2);
  EXPECT_EQ(live["worker_slots"], 3);
  EXPECT_DOUBLE_EQ(live["results_per_s"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(live["eta_s"].get<double>(), 0.4);
  EXPECT_TRUE(live["problems"].empty());
  EXPECT_TRUE(live["race"].is_null()) << "a plain study has no race";
}

TEST(StatusDocumentWithoutStudy, SaysWhyAndKeepsTheShapeThePageReads) {
  const json doc = json::parse(status_document_without_study({"tcp://127.0.0.1:1", std::nullopt, "no answer"},
                                                             "x.db", "x.db: no such file", 1));
  EXPECT_EQ(doc["map"]["points"].size(), 0u);
  EXPECT_EQ(doc["front"]["rows"].size(), 0u);
  ASSERT_EQ(doc["problems"].size(), 2u);
  EXPECT_NE(doc["problems"][0].get<std::string>().find("x.db: no such file"), std::string::npos);
  for (const char* key : {"cases", "workers", "failures", "selected", "race", "complete", "study"})
    EXPECT_TRUE(doc.contains(key)) << key;
}

}  // namespace
}  // namespace vivfarm::web
