// A study database that vivfarm 0.1.0 wrote at schema version 1 (tests/storage/data/v1/:
// v1.db, made by `vivfarm run study.toml --db v1.db --workers 2` from the spec, deck and
// current beside it, and v1_results.csv, v1_pareto.csv, what that vivfarm's `export`
// wrote from it). Today's vivfarm must read it, export it the same, upgrade it when it
// opens it as the writer, and resume it.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "base/text_file.hpp"
#include "storage/study_db.hpp"
#include "tests/storage/study_fixture.hpp"

namespace vivfarm::storage {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const fs::path kData = fs::path(VIVFARM_SOURCE_DIR) / "tests/storage/data/v1";

struct ProgramRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

ProgramRun run_vivfarm(const std::string& args) {
  ProgramRun run;
  const std::string command = std::string("'") + VIVFARM_BIN + "' " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return run;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) run.output.append(buffer, n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string text_of(const fs::path& file) {
  auto text = read_text_file(file, "file");
  return text ? *text : "(unreadable: " + text.error().message + ")";
}

// PRAGMA user_version read through the plain SQLite API.
int user_version(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &stmt, nullptr), SQLITE_OK);
  EXPECT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  const int version = sqlite3_column_int(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return version;
}

void raw_exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

class Version1Database : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.file("v1.db");
    fs::copy_file(kData / "v1.db", db_);
    ASSERT_EQ(user_version(db_), 1);
  }
  // Both exports of the file, compared byte for byte with what vivfarm 0.1.0 exported.
  void expect_exports_as_version_1_did() {
    for (const char* kind : {"results", "pareto"}) {
      const std::string out = dir_.file(std::string(kind) + ".csv");
      const ProgramRun run = run_vivfarm("export " + std::string(kind) + " --db " + db_ + " -o " + out);
      ASSERT_EQ(run.exit_code, 0) << run.output;
      EXPECT_EQ(text_of(out), text_of(kData / ("v1_" + std::string(kind) + ".csv"))) << kind;
    }
  }
  TempDir dir_;
  std::string db_;
};

TEST_F(Version1Database, IsReadAsItIsAndExportsWhatVersion1Exported) {
  expect_exports_as_version_1_did();
  const ProgramRun status = run_vivfarm("status --db " + db_ + " --json");
  ASSERT_EQ(status.exit_code, 0) << status.output;
  const auto j = nlohmann::json::parse(status.output);
  EXPECT_EQ(j.at("cases").at("done"), 9);  // the baseline and 8 designs
  EXPECT_EQ(j.at("settings").at("sensor_z"), nlohmann::json::array({-5.0, -10.0, -19.0}));
  EXPECT_EQ(user_version(db_), 1);  // a reader never changes the file
}

TEST_F(Version1Database, TheWriterUpgradesItKeepingEveryResultToTheBit) {
  std::vector<CaseResult> before;
  {
    auto reader = StudyDb::open_read_only(db_);
    ASSERT_TRUE(reader) << reader.error().message;
    auto results = reader->load_results();
    ASSERT_TRUE(results) << results.error().message;
    before = *results;
  }
  {
    auto writer = StudyDb::open(db_);
    ASSERT_TRUE(writer) << writer.error().message;
  }
  EXPECT_EQ(user_version(db_), kSchemaVersion);
  auto reader = StudyDb::open_read_only(db_);
  ASSERT_TRUE(reader) << reader.error().message;
  auto after = reader->load_results();
  ASSERT_TRUE(after) << after.error().message;
  ASSERT_EQ(after->size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ((*after)[i].metrics.p2p.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(bits((*after)[i].metrics.p2p[k]), bits(before[i].metrics.p2p[k])) << "case " << i;
    EXPECT_EQ(bits((*after)[i].metrics.e_viv), bits(before[i].metrics.e_viv));
    EXPECT_EQ((*after)[i].stats.steps, before[i].stats.steps);
  }
  expect_exports_as_version_1_did();
}

// Two designs' results removed (as if the study had stopped before them): `run` resumes
// the version-1 file, keeps every recorded result and runs the two again, as `simulate`
// runs them alone.
TEST_F(Version1Database, ResumesWithTheCasesItHadNotRun) {
  raw_exec(db_,
           "DELETE FROM results WHERE case_id IN (7, 8);"
           "UPDATE cases SET state = 'pending' WHERE id IN (7, 8);");
  std::vector<CaseResult> kept;
  {
    auto reader = StudyDb::open_read_only(db_);
    ASSERT_TRUE(reader);
    kept = *reader->load_results();
    ASSERT_EQ(kept.size(), 7u);
  }
  const ProgramRun run =
      run_vivfarm("run " + (kData / "study.toml").string() + " --db " + db_ + " --workers 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("resuming the study in"), std::string::npos) << run.output;
  auto reader = StudyDb::open_read_only(db_);
  ASSERT_TRUE(reader);
  auto results = reader->load_results();
  ASSERT_TRUE(results);
  ASSERT_EQ(results->size(), 9u);
  for (const CaseResult& k : kept) {
    const CaseResult& now = (*results)[static_cast<std::size_t>(k.case_id)];
    EXPECT_EQ(bits(now.metrics.e_drag), bits(k.metrics.e_drag)) << "case " << k.case_id;
    EXPECT_EQ(now.recorded_ms, k.recorded_ms) << "case " << k.case_id;
  }
  for (int id : {7, 8}) {
    const ProgramRun alone =
        run_vivfarm("simulate --db " + db_ + " --case " + std::to_string(id) + " --json");
    ASSERT_EQ(alone.exit_code, 0) << alone.output;
    const auto j = nlohmann::json::parse(alone.output);
    const CaseResult& r = (*results)[static_cast<std::size_t>(id)];
    EXPECT_EQ(bits(j.at("E_VIV").get<double>()), bits(r.metrics.e_viv)) << "case " << id;
    EXPECT_EQ(bits(j.at("E_drag").get<double>()), bits(r.metrics.e_drag)) << "case " << id;
  }
}

}  // namespace
}  // namespace vivfarm::storage
