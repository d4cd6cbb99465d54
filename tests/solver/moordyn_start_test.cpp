// How MoorDyn's test decks start (docs/verification.md, "MoorDyn's test decks"): fileIC read and
// loaded, slack lines on their catenaries, lines on a free rod's end B, a slack relaxation
// without dtM, viv's relaxed start against MoorDyn's, and a deck too large to run refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tests/solver/moordyn_decks_support.hpp"

namespace vivfarm::moordyn_test {
namespace {

// The node positions of line `line` in a line file's row: Node<i>px/py/pz, i = 0..N.
std::vector<std::array<double, 3>> node_positions(const OutFile& f, const std::vector<double>& row) {
  std::vector<std::array<double, 3>> out;
  for (int i = 0;; ++i) {
    const std::string n = "Node" + std::to_string(i) + "p";
    if (std::find(f.names.begin(), f.names.end(), n + "x") == f.names.end()) break;
    out.push_back({row[f.column(n + "x")], row[f.column(n + "y")], row[f.column(n + "z")]});
  }
  return out;
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// The blocks of a MoorDyn state file, read here from its layout (MoorDyn v2.7.1 IO.cpp): "MoorDyn",
// two version bytes, a uint64 word count, then the instance count and per instance rows, cols
// and rows x cols IEEE doubles, all little endian.
std::vector<std::vector<std::vector<double>>> ic_blocks(const std::string& bytes) {
  std::size_t at = 17;
  const auto word = [&]() {
    std::uint64_t w = 0;
    for (int k = 7; k >= 0; --k)
      w = (w << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
    at += 8;
    return w;
  };
  std::vector<std::vector<std::vector<double>>> blocks(word());
  for (auto& b : blocks) {
    const std::uint64_t rows = word(), cols = word();
    b.assign(rows, std::vector<double>(cols));
    for (auto& r : b)
      for (auto& v : r) v = std::bit_cast<double>(word());
  }
  return blocks;
}

// Node positions of MoorDyn v2.7.1's start (TmaxIC 0; read after MoorDyn_Init through its C API,
// 13 digits) of three decks' slack lines: on the elastic catenary, with a seabed under viv's
// and WD0050's (WD0050 without its fileIC). vivfarm's t = 0 row, printed with 8 digits, must give
// the same nodes to 1e-5 m (half a unit in the last digit at 440 m is 5e-6 m); laid straight,
// they would be metres away.
struct NodeAt {
  int node;
  double x, z;  // m (y = 0)
};
struct CatenaryCase {
  std::string deck, file, tmax_row, drop_row;
  std::vector<NodeAt> moordyn;
};

TEST(MoorDynStart, SlackLinesStartOnMoorDynsCatenary) {
  const std::vector<CatenaryCase> cases{
      {"RodHanging",
       "RodHanging_par_Line1.out",
       "",
       "",
       {{1, -440.7660893842, -3.884059540721},
        {15, -307.9358589339, -48.50123209345},
        {30, -160.0642707057, -74.15507696922},
        {44, -19.98970375647, -75.72792223594}}},
      {"viv",
       "viv_par_Line1.out",
       "100      TmaxIC",
       "",
       {{1, -20.80538334302, -10.0},
        {10, -18.67133343018, -10.0},
        {25, -15.12861519365, -9.738590442765},
        {50, -9.479479494044, -8.001729619386},
        {99, -0.1642232293332, -1.171050859142}}},
      {"WD0050_Chain",
       "WD0050_Chain_par_Line1.out",
       "100.0                TmaxIC",
       "WD0050_Chain.txt.ic  fileIC",
       {{1, 389.9950084004, -50.0},
        {20, 199.9001680081, -50.0},
        {30, 100.3083332375, -43.78945471939},
        {40, 8.423184974723, -5.400181152487}}},
  };
  for (const auto& c : cases) {
    Scratch dir;
    copy_deck(c.deck, dir.path());
    const fs::path deck = dir.path() / (c.deck + "_par.txt");
    if (!c.tmax_row.empty()) replace_row(deck, c.tmax_row, "0 TmaxIC");
    if (!c.drop_row.empty()) replace_row(deck, c.drop_row, "");
    const Outcome run =
        vivfarm(dir.path(), {"simulate", deck.filename().string(), "--t-end", "0.01", "--out", "out"});
    ASSERT_EQ(run.code, 0) << run.err;
    const OutFile f = read_out_file(dir.path() / "out" / c.file);
    const auto nodes = node_positions(f, f.at(0.0));
    double worst = 0;
    for (const NodeAt& n : c.moordyn)
      worst = std::max(worst, distance(nodes[static_cast<std::size_t>(n.node)], {n.x, 0.0, n.z}));
    std::printf("%s, TmaxIC 0: nodes %.3g m from MoorDyn's start\n", c.deck.c_str(), worst);
    EXPECT_LT(worst, 1e-5) << c.deck;
  }
}

// WD0050's fileIC (written by MoorPy for MoorDyn 2.4): points 1 and 2, then line 1's 40 internal
// nodes (r, v); with TmaxIC 0 the run starts there, in both modes, as MoorDyn's does.
TEST(MoorDynStart, FileIcIsTheStartWithoutARelaxation) {
  const auto blocks = ic_blocks(file_text(kDecks / "WD0050_Chain" / "WD0050_Chain.txt.ic"));
  ASSERT_EQ(blocks.size(), 3u);
  ASSERT_EQ(blocks[2].size(), 40u);
  for (const bool compat : {false, true}) {
    Scratch dir;
    copy_deck("WD0050_Chain", dir.path());
    replace_row(dir.path() / "WD0050_Chain_par.txt", "100.0                TmaxIC", "0 TmaxIC");
    std::vector<std::string> args{"simulate", "WD0050_Chain_par.txt", "--t-end", "0.01", "--out", "out"};
    if (compat) args.insert(args.end(), {"--compat", "moordyn"});
    const Outcome run = vivfarm(dir.path(), args);
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_EQ(run.err.find("fileIC"), std::string::npos) << run.err;
    const OutFile f = read_out_file(dir.path() / "out" / "WD0050_Chain_par_Line1.out");
    const auto nodes = node_positions(f, f.at(0.0));
    ASSERT_EQ(nodes.size(), 42u);
    double worst = 0;
    for (std::size_t i = 1; i <= 40; ++i)
      worst = std::max(worst,
                       distance(nodes[i], {blocks[2][i - 1][0], blocks[2][i - 1][1], blocks[2][i - 1][2]}));
    std::printf("WD0050 fileIC, TmaxIC 0%s: start %.3g m from the file's nodes\n", compat ? " (compat)" : "",
                worst);
    // Printed with 8 digits: 2e-5 m at the 400 m of the farthest node. The catenary start (no
    // file) puts node 20 0.24 m higher.
    EXPECT_LT(worst, 2e-5);
  }
}

TEST(MoorDynStart, FileIcThatDoesNotFitIsRefusedAtItsRow) {
  Scratch dir;
  copy_deck("WD0050_Chain", dir.path());
  const fs::path ic = dir.path() / "WD0050_Chain.txt.ic";
  const std::string bytes = file_text(ic);
  std::ofstream(ic, std::ios::binary) << bytes.substr(0, bytes.size() - 8);  // one word short
  Outcome run = vivfarm(dir.path(), {"simulate", "WD0050_Chain_par.txt", "--t-end", "0.01"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("WD0050_Chain_par.txt:26: fileIC"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("words of data but holds"), std::string::npos) << run.err;

  std::ofstream(ic, std::ios::binary) << bytes;  // whole again, but for a line of 40 segments
  replace_row(dir.path() / "WD0050_Chain_par.txt", "1  chain  1  2  410  41  pt",
              "1  chain  1  2  410  40  pt");
  run = vivfarm(dir.path(), {"simulate", "WD0050_Chain_par.txt", "--t-end", "0.01"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("line 1 is 40 x 6 in the file, 39 x 6 in the deck"), std::string::npos) << run.err;

  fs::remove(ic);
  run = vivfarm(dir.path(), {"simulate", "WD0050_Chain_par.txt", "--t-end", "0.01"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("WD0050_Chain.txt.ic: cannot be read"), std::string::npos) << run.err;
}

// RodHanging: rope 2 ends on the free rod's end B, (10, 0, -75) on the deck. MoorDyn v2.7.1 lays
// it toward A + L B/|B| = (-7.357, 0, -94.82) (its Rod::setup quaternion) while the rod itself
// starts on its deck axis; vivfarm does so only under --compat moordyn.
TEST(MoorDynStart, LinesOnAFreeRodsEndBAreLaidTowardItsDeckEnd) {
  const std::array<double, 3> deck_b{10, 0, -75},
      moordyn_b{-10 + 20 * 10 / std::hypot(10.0, 75.0), 0, -75 - 20 * 75 / std::hypot(10.0, 75.0)};
  for (const bool compat : {false, true}) {
    Scratch dir;
    copy_deck("RodHanging", dir.path());
    std::vector<std::string> args{"simulate", "RodHanging_par.txt", "--t-end", "0.01", "--out", "out"};
    if (compat) args.insert(args.end(), {"--compat", "moordyn"});
    const Outcome run = vivfarm(dir.path(), args);
    ASSERT_EQ(run.code, 0) << run.err;
    const OutFile f = read_out_file(dir.path() / "out" / "RodHanging_par_Line2.out");
    const auto nodes = node_positions(f, f.at(0.0));
    ASSERT_EQ(nodes.size(), 46u);
    EXPECT_LT(distance(nodes[45], deck_b), 1e-6) << "the rod starts on its deck axis";
    // Node 44 is one 10 m segment from where the line was laid to end.
    const auto& toward = compat ? moordyn_b : deck_b;
    std::printf("RodHanging%s: rope 2's node 44 %.3f m from (%.3f, 0, %.3f)\n", compat ? " (compat)" : "",
                distance(nodes[44], toward), toward[0], toward[2]);
    EXPECT_LT(distance(nodes[44], toward), 10.5);
    EXPECT_GT(distance(nodes[44], compat ? deck_b : moordyn_b), 15.0);
  }
}

// viv (ICgenDynamic 1, threshIC 1e-3): under --compat moordyn the run starts from MoorDyn's
// relaxed state. At the files' first row (t = 0.005 s): every node where MoorDyn's is, to the
// files' 8 digits (1e-6 m); FAIRTEN1 within 1e-4 relative, a tenth of threshIC. (By default the
// relaxation is vivfarm's own, stopped by its own rule: 1.34 mm and 1.7e-4. ANCHTEN1 is 8.2e-4
// off in both: MoorDyn's relaxation itself moves it by 8.2e-4 when its water density moves by
// 1e-12, the seabed friction chattering.)
TEST(MoorDynStart, VivsRelaxedStartIsMoorDyns) {
  Scratch dir;
  copy_deck("viv", dir.path());
  const Outcome run = vivfarm(
      dir.path(), {"simulate", "viv_par.txt", "--t-end", "0.02", "--out", "out", "--compat", "moordyn"});
  ASSERT_EQ(run.code, 0) << run.err;
  const OutFile line = read_out_file(dir.path() / "out" / "viv_par_Line1.out");
  const OutFile md_line = read_reference(kDecks / "viv" / "viv_par_Line1.out.gz", dir.path());
  const auto ours = node_positions(line, line.at(0.005)), theirs = node_positions(md_line, md_line.at(0.005));
  ASSERT_EQ(ours.size(), 101u);
  ASSERT_EQ(theirs.size(), 101u);
  double worst = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) worst = std::max(worst, distance(ours[i], theirs[i]));
  const OutFile main = read_out_file(dir.path() / "out" / "viv_par.out");
  const OutFile md_main = read_reference(kDecks / "viv" / "viv_par.out.gz", dir.path());
  const double fair = main.at(0.005)[main.column("FAIRTEN1")],
               md_fair = md_main.at(0.005)[md_main.column("FAIRTEN1")];
  std::printf(
      "viv relaxed start (compat) at t = 0.005 s: nodes %.3g m from MoorDyn's, FAIRTEN1 %.3g relative\n",
      worst, std::abs(fair / md_fair - 1));
  EXPECT_LT(worst, 3e-6);
  EXPECT_LT(std::abs(fair / md_fair - 1), 1e-4);
}

// MoorDyn's pendulum deck (tests/Mooring/pendulum.txt of MoorDyn v2.7.1, BSD 3-clause; OUTPUTS
// added): no dtM, a 100.5 m line 1.2 mm slack, the mass 10 m aside, TmaxIC 1e4 of the stationary
// solver. Its static relaxation used to diverge (exit 3).
const char* const kPendulum = R"(--------------------- MoorDyn Input File ------------------------------------
MoorDyn input for a simple pendulum. The conection line is almost weightless,
i.e. it has the same density than water, and it has 0 damping
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI         Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)     (N-m^2)    (-)    (-)    (-)     (-)
main       0.1     7.85398    1.0E9      -0.01       0          0.0    0.0    0.0     0.0
---------------------- POINT PROPERTIES --------------------------------
ID    Type      X       Y       Z       Mass   Volume  CdA    Ca
(#)   (-)       (m)     (m)     (m)     (kg)   (m^3)   (m^2)  (-)
1     Fixed     0       0       0       0      0       0      0
2     Free      10      0       -100    1E5    0       0      0
---------------------- LINES ----------------------------------------
ID   LineType   AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)   (name)     (#)      (#)       (m)       (-)     (-)
1     main       1        2         100.5     20      -
---------------------- OPTIONS -----------------------------------------
2             writeLog      Write a log file
0.1           cfl           CFL to determine the simulation timestep
RK4           tScheme       The time integration Scheme (-)
1000.0        WtrDnsty      water density (kg/m^3)
500           WtrDpth       water depth (m)
1.0           dtIC          time interval for analyzing convergence during IC gen (s)
10000.0       TmaxIC        max time for ic gen (s)
1e-4          threshIC      threshold for IC convergence (-)
0             ICgenDynamic  IC generator (0 = stationary, 1 = legacy upscale dynamics)
---------------------- OUTPUTS -----------------------------------------
POINT2PX
POINT2PZ
------------------------- need this line --------------------------------------
)";

TEST(MoorDynStart, PendulumRelaxesWithoutDtM) {
  for (const bool compat : {false, true}) {
    Scratch dir;
    std::ofstream(dir.path() / "pendulum.txt") << kPendulum;
    std::vector<std::string> args{"simulate", "pendulum.txt", "--t-end", "0.01", "--out", "out"};
    if (compat) args.insert(args.end(), {"--compat", "moordyn"});
    const Outcome run = vivfarm(dir.path(), args);
    ASSERT_EQ(run.code, 0) << run.err;
    const OutFile f = read_out_file(dir.path() / "out" / "pendulum.out");
    const auto start = f.at(0.0);
    ASSERT_FALSE(start.empty());
    const double x = start[f.column("POINT2PX")], z = start[f.column("POINT2PZ")];
    std::printf("pendulum%s: relaxed to x = %.7f m, z = %.5f m\n", compat ? " (compat)" : "", x, z);
    if (compat) {
      // MoorDyn v2.7.1's stationary solver stops at 207 s, the mass at (9.9378738, -100.10594)
      // (run here), 10 m aside: its stopping rule is a rate, not equilibrium.
      EXPECT_NEAR(x, 9.9378738, 1e-5);
      EXPECT_NEAR(z, -100.10594, 1e-5);
    } else {
      // vivfarm's relaxes to the equilibrium: the mass under its anchor, the line stretched by
      // its weight, M g / EA (g 9.80665, the line neutrally buoyant to 2e-7).
      EXPECT_LT(std::abs(x), 0.05);
      EXPECT_NEAR(z, -100.5 * (1 + 1e5 * 9.80665 / 1e9), 1e-4);
    }
  }
}

// A line of 1e8 segments (6e8 state values, about 126 GB) is refused as bad input naming its
// row, before anything of its size is allocated: the process stays near its 12 MB of reading.
// Under AddressSanitizer the runtime itself holds about 150 MB before main (its shadow and
// allocator), so the 100 MB are counted above what `vivfarm --version` peaks at there.
TEST(MoorDynStart, ModelTooLargeToRunIsRefusedAtItsRow) {
  long runtime_kb = 0;
#if defined(__SANITIZE_ADDRESS__)
  {
    Scratch dir;
    const Outcome version = vivfarm(dir.path(), {"--version"});
    ASSERT_EQ(version.code, 0) << version.err;
    runtime_kb = version.peak_rss_kb;
  }
#endif
  for (const std::string segs : {"100000000", "1e8"}) {
    Scratch dir;
    copy_deck("test_dynamic_currents", dir.path());
    replace_row(dir.path() / "test_dynamic_currents_par.txt", "1  chain  1  2  30  30  ptUD",
                "1  chain  1  2  30  " + segs + "  ptUD");
    const Outcome run = vivfarm(dir.path(), {"simulate", "test_dynamic_currents_par.txt", "--t-end", "0.1"});
    std::printf("NumSegs %s: exit %d, peak %ld kB: %s", segs.c_str(), run.code, run.peak_rss_kb,
                run.err.c_str());
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.err.find("test_dynamic_currents_par.txt:20:"), std::string::npos) << run.err;
    if (segs == "100000000") {
      EXPECT_NE(run.err.find("line 1: NumSegs 100000000 makes a model of 600000000 state values"),
                std::string::npos)
          << run.err;
    }
    EXPECT_LT(run.peak_rss_kb, runtime_kb + 100 * 1024);
  }
}

}  // namespace
}  // namespace vivfarm::moordyn_test
