// `vivfarm study create` and `vivfarm case show`, run as the real program.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "base/text_file.hpp"
#include "solver/deck/deck_reader.hpp"

namespace vivfarm::study {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

CommandRun run(const std::string& args) {
  const std::string command = std::string(VIVFARM_BIN) + " " + args + " 2>&1";
  CommandRun r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class StudyCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vivfarm_study_cmd_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    db_ = (dir_ / "demo.db").string();
    spec_ = (fs::path(VIVFARM_SOURCE_DIR) / "examples/studies/demo.toml").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string db_, spec_;
};

TEST_F(StudyCommands, CreateReportsCasesAndSeedAndRefusesToOverwrite) {
  CommandRun first = run("study create " + spec_ + " --db " + db_);
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_NE(first.out.find("25 cases (baseline + 24 designs), seed 7"), std::string::npos)
      << first.out;  // demo.toml: n_designs 24, seed 7
  const auto size = fs::file_size(db_);

  CommandRun again = run("study create " + spec_ + " --db " + db_);
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("--force"), std::string::npos) << again.out;
  EXPECT_EQ(fs::file_size(db_), size);

  CommandRun forced = run("study create " + spec_ + " --db " + db_ + " --force");
  EXPECT_EQ(forced.code, 0) << forced.out;
}

TEST_F(StudyCommands, CreateNamesTheSpecErrorAndExitsBadInput) {
  const fs::path bad = dir_ / "bad.toml";
  std::string text = *read_text_file(spec_, "spec");
  text.replace(text.find("n_designs = 24"), 14, "n_design = 24");
  std::FILE* f = std::fopen(bad.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  CommandRun r = run("study create " + bad.string() + " --db " + db_);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.toml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("n_design"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(db_));
}

TEST_F(StudyCommands, CaseShowPrintsDesignOverridesAndADeckThatReads) {
  ASSERT_EQ(run("study create " + spec_ + " --db " + db_).code, 0);
  CommandRun shown = run("case show --db " + db_ + " 3");
  ASSERT_EQ(shown.code, 0) << shown.out;
  EXPECT_NE(shown.out.find("case 3: design"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("point.3.mass"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("line_type.cable.mass_per_length"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("state: pending"), std::string::npos) << shown.out;

  CommandRun with_deck = run("case show --db " + db_ + " 0 --deck");
  ASSERT_EQ(with_deck.code, 0) << with_deck.out;
  const std::size_t at = with_deck.out.find("deck:\n");
  ASSERT_NE(at, std::string::npos) << with_deck.out;
  auto deck = deck::read_deck_text(with_deck.out.substr(at + 6), "case 0 deck");
  ASSERT_TRUE(deck.ok()) << deck.error().message;
  EXPECT_EQ(deck->points.size(), 2u);  // the baseline: anchor and fairlead only
  EXPECT_TRUE(deck->sliders.empty());

  CommandRun missing = run("case show --db " + db_ + " 99");
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("99"), std::string::npos) << missing.out;
}

}  // namespace
}  // namespace vivfarm::study
