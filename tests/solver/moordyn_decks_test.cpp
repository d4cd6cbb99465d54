// MoorDyn's own test decks (docs/verification.md, "MoorDyn's test decks"): four decks of MoorDyn
// v2.7.1's test suite, read unchanged from the reference folder, run by `vivfarm simulate` and
// judged against MoorDyn's output files by its compare_out.py (the worst channel's largest
// difference over its range in MoorDyn's file), at 5 %, or where MoorDyn is chaotic at the
// figure MoorDyn itself gives against the same file when its inputs move by 1e-12.
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "tests/solver/moordyn_decks_support.hpp"

namespace vivfarm::moordyn_test {
namespace {

struct File {
  std::string suffix;  // "" (the main file) or "_Line1"...
  double bound;        // compare_out.py's figure, a fraction
};

struct Deck {
  std::string name;  // the folder; the deck is <name>_par.txt
  std::string t_end;
  bool compat;  // --compat moordyn
  std::vector<File> files;
};

void PrintTo(const Deck& d, std::ostream* os) { *os << d.name << (d.compat ? " --compat moordyn" : ""); }

// The 5 %. viv's seabed friction chatters (mu FricDamp / m = 5.8e4 1/s at dtM 1e-4, beyond
// RK4's real-axis limit), and its anchor-side tensions take one of two courses: MoorDyn v2.7.1,
// driven as the reference was, reproduces its file exactly (0.00 %), but with the water density
// or g moved by 1e-12 (up or down) it is 8.5909-8.5931 % off on the main file (ANCHTEN1) and
// 8.4751-8.4772 % on the line file (Seg8Te); vivfarm's figure must be no larger than the largest.
constexpr double kTol = 0.05;
constexpr double kVivMainFloor = 0.085931, kVivLineFloor = 0.084772;

const std::vector<Deck> kCases{
    {"test_dynamic_currents", "2", false, {{"", kTol}, {"_Line1", kTol}}},
    {"test_dynamic_currents", "2", true, {{"", kTol}, {"_Line1", kTol}}},
    {"WD0050_Chain", "2", true, {{"", kTol}, {"_Line1", kTol}}},
    {"RodHanging", "2", true, {{"", kTol}, {"_Line1", kTol}, {"_Line2", kTol}}},
    {"viv", "15", true, {{"", kVivMainFloor}, {"_Line1", kVivLineFloor}}},
};

std::string case_name(const ::testing::TestParamInfo<Deck>& info) {
  std::string out;
  for (char c : info.param.name)
    if (c != '_') out += c;
  return out + (info.param.compat ? "Compat" : "Default");
}

class MoorDynDecks : public ::testing::TestWithParam<Deck> {};

TEST_P(MoorDynDecks, MatchMoorDynsFiles) {
  const Deck& d = GetParam();
  Scratch dir;
  copy_deck(d.name, dir.path());
  std::vector<std::string> args{"simulate", d.name + "_par.txt", "--t-end", d.t_end, "--out", "out"};
  if (d.compat) args.insert(args.end(), {"--compat", "moordyn"});
  const Outcome run = vivfarm(dir.path(), args);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.err.find("fileIC"), std::string::npos) << "fileIC is an option vivfarm reads:\n" << run.err;
  for (const File& f : d.files) {
    const std::string base = d.name + "_par" + f.suffix + ".out";
    const Comparison c = compare_out(kDecks / d.name / (base + ".gz"), dir.path() / "out" / base, f.bound);
    std::printf("%s%s: %s", d.name.c_str(), d.compat ? " (--compat moordyn)" : "", c.line.c_str());
    EXPECT_TRUE(c.within) << base << " beyond " << f.bound * 100 << " %: " << c.line;
  }
}

INSTANTIATE_TEST_SUITE_P(FourDecks, MoorDynDecks, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace vivfarm::moordyn_test
