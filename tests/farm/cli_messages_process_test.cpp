// What the program says when a command cannot go on: the cause, not only its symptom.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "child_process.hpp"
#include "farm_processes.hpp"
#include "farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kBound = std::chrono::seconds(60);

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliMessages, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  TempDir dir;
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"--log-level", "warn", "simulat"}, log, kBound), 2);
  EXPECT_NE(text_of(log).find("unknown command 'simulat' (commands: simulate,"), std::string::npos) << text_of(log);
}

TEST(CliMessages, AnExportOrAStudyIntoAMissingFolderSaysTheFolderIsMissing) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 1;
  const fs::path spec = write_test_spec(dir.path(), o);
  const fs::path db = dir.path() / "study.db";
  create_study_db(spec, db);
  const fs::path missing = dir.path() / "missing";
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", (missing / "front.csv").string()}, log, kBound),
            1);
  EXPECT_NE(text_of(log).find("no folder " + missing.string()), std::string::npos) << text_of(log);
  const fs::path log2 = dir.path() / "out2.txt";
  EXPECT_EQ(run_vivfarm({"study", "create", spec.string(), "--db", (missing / "s.db").string()}, log2, kBound), 1);
  EXPECT_NE(text_of(log2).find("no folder " + missing.string()), std::string::npos) << text_of(log2);
}

TEST(CliMessages, RunOnAStudyAnotherCoordinatorServesSaysSo) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 1;
  const fs::path spec = write_test_spec(dir.path(), o);
  const fs::path db = dir.path() / "study.db";
  create_study_db(spec, db);
  ChildProcess holder;
  const std::string endpoint = start_coordinator(holder, db, "tcp://127.0.0.1:*", dir.path() / "holder.log", false);
  ASSERT_FALSE(endpoint.empty()) << text_of(dir.path() / "holder.log");
  const fs::path log = dir.path() / "run.txt";
  EXPECT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "1"}, log, kBound), 1);
  EXPECT_NE(text_of(log).find("before listening: vivfarm coordinator: study database"), std::string::npos)
      << text_of(log);
  EXPECT_NE(text_of(log).find("already open for writing by another process"), std::string::npos) << text_of(log);
}

}  // namespace
}  // namespace vivfarm::farm_test
