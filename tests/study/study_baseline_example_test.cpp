// examples/decks/pN/cable_study_baseline.dat is the deck a study of pN's cable_bnes3.dat runs
// as its baseline (examples/README.md): what `vivfarm case export --db STUDY 0` writes for
// examples/studies/pN.toml, and it runs to the study's own baseline result bit for bit.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "base/text_file.hpp"

namespace vivfarm::study {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = VIVFARM_SOURCE_DIR;

struct CommandRun {
  int code = -1;
  std::string out;  // stdout (stderr too unless split)
};

CommandRun run(const std::string& args, bool with_stderr = true) {
  const std::string command =
      std::string(VIVFARM_BIN) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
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

std::string text(const fs::path& file) {
  auto t = read_text_file(file, "example");
  EXPECT_TRUE(t.ok()) << t.error().message;
  return t.ok() ? *t : std::string();
}

class StudyBaselineExample : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vivfarm_study_baseline_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(StudyBaselineExample, IsWhatEachPaperStudyExportsAsItsBaseline) {
  for (const std::string p : {"p1", "p2", "p3"}) {
    const std::string db = (dir_ / (p + ".db")).string();
    const CommandRun created =
        run("study create " + (kSource / "examples/studies" / (p + ".toml")).string() + " --db " + db);
    ASSERT_EQ(created.code, 0) << created.out;
    const fs::path out = dir_ / p;
    const CommandRun exported = run("case export --db " + db + " 0 --out " + out.string());
    ASSERT_EQ(exported.code, 0) << exported.out;
    EXPECT_EQ(text(kSource / "examples/decks" / p / "cable_study_baseline.dat"), text(out / "case0.dat"))
        << p;
  }
}

TEST_F(StudyBaselineExample, RunsToTheStudysBaselineBitForBit) {
  const std::string db = (dir_ / "demo.db").string();
  ASSERT_EQ(run("study create " + (kSource / "examples/studies/demo.toml").string() + " --db " + db).code, 0);
  // 0.3 s of both, as the study runs its cases (auto), with the study's sensors.
  const std::string settings = " --t-end 0.3 --window 0,0.3 --json";
  const CommandRun stored = run("simulate --db " + db + " --case 0" + settings, false);
  const CommandRun shipped =
      run("simulate " + (kSource / "examples/decks/p1/cable_study_baseline.dat").string() +
              " --scheme auto --sensors -5,-10,-19" + settings,
          false);
  ASSERT_EQ(stored.code, 0) << stored.out;
  ASSERT_EQ(shipped.code, 0) << shipped.out;
  const auto a = nlohmann::json::parse(stored.out), b = nlohmann::json::parse(shipped.out);
  EXPECT_EQ(a.at("E_VIV").get<double>(), b.at("E_VIV").get<double>());
  EXPECT_EQ(a.at("E_drag").get<double>(), b.at("E_drag").get<double>());
  EXPECT_EQ(a.at("P2P"), b.at("P2P"));
  // ... and the bare cable of cable_baseline.dat is another model: it differs.
  const CommandRun bare = run(
      "simulate " + (kSource / "examples/decks/p1/cable_baseline.dat").string() + " --scheme auto" + settings,
      false);
  ASSERT_EQ(bare.code, 0) << bare.out;
  EXPECT_NE(nlohmann::json::parse(bare.out).at("E_VIV").get<double>(), a.at("E_VIV").get<double>());
}

}  // namespace
}  // namespace vivfarm::study
