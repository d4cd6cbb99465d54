// `vivfarm export` as a user runs it: the real program on a real study file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "tests/storage/csv_reader.hpp"
#include "tests/storage/export_study.hpp"

namespace vivfarm::storage {
namespace {

using namespace testing;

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
  int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

class ExportCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    db_path_ = dir_.file("study.db");
    auto db = StudyDb::create(db_path_, sample_definition(), sample_cases(6), false);
    ASSERT_TRUE(db) << db.error().message;
    ASSERT_TRUE(fill_export_study(*db));
    writer_.emplace(std::move(*db));  // the coordinator is still "running"
  }
  TempDir dir_;
  std::string db_path_;
  std::optional<StudyDb> writer_;
};

TEST_F(ExportCommand, WritesTheFrontWhileTheWriterIsOpen) {
  const std::string csv = dir_.file("front.csv");
  ProgramRun run = run_vivfarm("export pareto --db '" + db_path_ + "' -o '" + csv + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("wrote 2 rows"), std::string::npos) << run.output;
  CsvTable t = parse_csv(read_text(csv));
  ASSERT_EQ(t.rows.size(), 2u);  // front {1, 2} (export_study.hpp)
  EXPECT_EQ(t.rows[0].at("case_id"), "1");
  EXPECT_EQ(t.rows[0].at("selected"), "1");
  EXPECT_EQ(t.rows[1].at("d_abs_E_drag_pct"), "-80");
}

TEST_F(ExportCommand, ResultsToStandardOutput) {
  ProgramRun run = run_vivfarm("export results --db '" + db_path_ + "' -o -");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  CsvTable t = parse_csv(run.output);
  ASSERT_EQ(t.rows.size(), 5u);  // cases 0-4 (export_study.hpp)
  EXPECT_EQ(t.rows[4].at("failure_message"), kFailureMessage);
}

TEST_F(ExportCommand, MissingDatabaseIsBadInputAndNamed) {
  const std::string absent = dir_.file("absent.db");
  ProgramRun run = run_vivfarm("export pareto --db '" + absent + "' -o '" + dir_.file("x.csv") + "'");
  EXPECT_EQ(run.exit_code, 2) << run.output;  // kExitBadInput
  EXPECT_NE(run.output.find(absent), std::string::npos) << run.output;
}

TEST_F(ExportCommand, NotAStudyIsBadInput) {
  const std::string csv = dir_.file("front.csv");
  ProgramRun run = run_vivfarm("export pareto --db '" + csv + "' -o '" + dir_.file("y.csv") + "'");
  EXPECT_EQ(run.exit_code, 2) << run.output;  // the file does not exist yet
  std::FILE* f = std::fopen(csv.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("case_id\n1\n", f);
  std::fclose(f);
  run = run_vivfarm("export pareto --db '" + csv + "' -o '" + dir_.file("y.csv") + "'");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("not a readable SQLite database"), std::string::npos) << run.output;
}

TEST_F(ExportCommand, MissingArgumentsAreBadInputAndHelpIsTruthful) {
  ProgramRun run = run_vivfarm("export pareto --db '" + db_path_ + "'");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--output"), std::string::npos) << run.output;
  run = run_vivfarm("export --help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("pareto"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("results"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace vivfarm::storage
