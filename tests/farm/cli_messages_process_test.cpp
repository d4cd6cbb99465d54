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


TEST(CliMessages, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  TempDir dir;
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"--log-level", "warn", "simulat"}, log, kBound), 2);
  EXPECT_NE(file_text(log).find("unknown command 'simulat' (commands: simulate,"), std::string::npos) << file_text(log);
}

TEST(CliMessages, AnExportOrAStudyIntoAMissingFolderSaysTheFolderIsMissing) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const fs::path spec = dir.path() / "study.toml";
  const fs::path missing = dir.path() / "missing";
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", (missing / "front.csv").string()}, log, kBound),
            1);
  EXPECT_NE(file_text(log).find("no folder " + missing.string()), std::string::npos) << file_text(log);
  const fs::path log2 = dir.path() / "out2.txt";
  EXPECT_EQ(run_vivfarm({"study", "create", spec.string(), "--db", (missing / "s.db").string()}, log2, kBound), 1);
  EXPECT_NE(file_text(log2).find("no folder " + missing.string()), std::string::npos) << file_text(log2);
}

TEST(CliMessages, RunOnAStudyAnotherCoordinatorServesSaysSo) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const fs::path spec = dir.path() / "study.toml";
  ChildProcess holder;
  const std::string endpoint = start_coordinator(holder, db, "tcp://127.0.0.1:*", dir.path() / "holder.log", false);
  ASSERT_FALSE(endpoint.empty()) << file_text(dir.path() / "holder.log");
  const fs::path log = dir.path() / "run.txt";
  EXPECT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "1"}, log, kBound), 1);
  EXPECT_NE(file_text(log).find("before listening: vivfarm coordinator: study database"), std::string::npos)
      << file_text(log);
  EXPECT_NE(file_text(log).find("already open for writing by another process"), std::string::npos) << file_text(log);
}

}  // namespace
}  // namespace vivfarm::farm_test
