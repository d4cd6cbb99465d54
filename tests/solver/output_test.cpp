// Run output files (solver/output, docs/outputs.md): a short run of a small
// deck written here, read back. The deck is built so that parts of it are in
// exact static equilibrium, whatever the integrator does:
//   line 1: neutrally buoyant, horizontal, stretched between fixed points 1
//           and 2 in still water (every node's forces cancel; tension known);
//   rod 1 + point 5: a neutrally buoyant free rod with a neutrally buoyant
//           mass on a slider, in still water, at rest (nothing moves);
//   line 2: a VIV cable in a 1 m/s current (it moves; its energies are the
//           ones RunResult reports).
#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "solver/current/current_field.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/output/run_outputs.hpp"
#include "solver/run/simulate.hpp"

namespace vivfarm::run {
namespace {

namespace fs = std::filesystem;

constexpr double kRho = 1025;                                    // kg/m^3, WtrDnsty
constexpr double kD = 0.076;                                     // m, diameter of every member
const double kNeutralW = kRho * std::numbers::pi / 4 * kD * kD;  // kg/m, mass per length = displaced water
constexpr double kEA1 = 1e5;                                     // N, line 1
constexpr double kEA2 = 9e6;                                     // N, line 2
constexpr double kSliderS0 = 0.3;  // m, point 5 offset along +y from the rod axis

std::string num(double v) {
  std::array<char, 32> buf;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string deck_text(const std::string& outputs, const std::string& line2_flags) {
  const std::string w = num(kNeutralW);
  // Point 5: 1 kg with the volume of 1 kg of water.
  const std::string vol = num(1.0 / kRho);
  return "--------------------- MoorDyn Input File ------------------------------------\n"
         "output test deck\n"
         "---------------------- LINE TYPES -------------------------------------------\n"
         "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx Cl dF cF\n"
         "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-) (-) (-) (-)\n"
         "neutral 0.076 " +
         w + " " + num(kEA1) +
         " 0 0 1.2 1.0 0 0 0 0.08 0.18\n"
         "cable 0.076 4.73 " +
         num(kEA2) +
         " -1 71e3 1.2 1.0 0.0 0.0 1.2 0.08 0.18\n"
         "---------------------- ROD TYPES --------------------------------------------\n"
         "TypeName Diam Mass/m Cd Ca CdEnd CaEnd\n"
         "(name) (m) (kg/m) (-) (-) (-) (-)\n"
         "neutralrod 0.076 " +
         w +
         " 1.2 1.0 0.0 0.0\n"
         "---------------------- RODS -------------------------------------------------\n"
         "ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs\n"
         "(#) (name) (word/ID) (m) (m) (m) (m) (m) (m) (-) (-)\n"
         "1 neutralrod Free 20 0 -1 20 0 -3 2 -\n"
         "---------------------- POINTS -----------------------------------------------\n"
         "ID Attachment X Y Z Mass Volume CdA Ca\n"
         "(#) (word) (m) (m) (m) (kg) (m^3) (m^2) (-)\n"
         "1 Fixed 0 0 -2 0 0 0 0\n"
         "2 Fixed 4 0 -2 0 0 0 0\n"
         "3 Fixed 10 0 -24 0 0 0 0\n"
         "4 Fixed 10 0 -12 0 0 0 0\n"
         "5 Free 20 " +
         num(kSliderS0) + " -2 1 " + vol +
         " 0 0\n"
         "---------------------- LINES ------------------------------------------------\n"
         "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs\n"
         "(#) (name) (ID) (ID) (m) (-) (-)\n"
         "1 neutral 1 2 3.96 4 -\n"
         "2 cable 3 4 12 4 " +
         line2_flags +
         "\n"
         "---------------------- SLIDERS ----------------------------------------------\n"
         "ID Point Rod RefDir\n"
         "(#) (#) (#) (-)\n"
         "1 5 1 y\n"
         "---------------------- OPTIONS ----------------------------------------------\n"
         "rk4 tScheme\n"
         "0.0001 dtM\n"
         "25 WtrDpth\n"
         "1025 WtrDnsty\n"
         "9.81 g\n"
         "0 TmaxIC\n"
         "0.01 dtOut\n"
         "---------------------- OUTPUTS ----------------------------------------------\n" +
         outputs + "------------------------- need this line ------------------------------------\n";
}

const std::string kOutputs =
    "FAIRTEN1\nANCHTEN1\nL1N2T\nL1N2PX\nPOINT5PY\nPOINT2VX\nROD1NBPZ\nL2N2VY\nFAIRTEN2\n";

// 1 m/s along +x below z = -8 m, still water above z = -6 m (lines 1 and the rod).
current::CurrentField test_current() {
  return current::CurrentField::steady({-25, -8, -6, 0}, {{1, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 0}});
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string s; std::getline(in, s);) out.push_back(s);
  return out;
}

std::vector<std::string> words_of(const std::string& s, char sep = ' ') {
  std::vector<std::string> out;
  std::string w;
  std::istringstream in(s);
  while (std::getline(in, w, sep))
    if (!w.empty()) out.push_back(w);
  return out;
}

std::vector<double> numbers_of(const std::string& s, char sep = ' ') {
  std::vector<double> out;
  for (const auto& w : words_of(s, sep)) out.push_back(std::stod(w));
  return out;
}

class RunOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vivfarm_output_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Expected<RunResult> run(const std::string& outputs, const std::string& flags, const fs::path& out_dir) {
    const fs::path deck_path = dir_ / "bare.dat";
    std::ofstream(deck_path) << deck_text(outputs, flags);
    auto deck = deck::read_deck_file(deck_path);
    EXPECT_TRUE(deck.ok()) << deck.error().message;
    if (!deck) return deck.error();
    RunSettings s;
    s.t_end = 0.05;
    s.sensor_z = {-2.0, -18.0};
    const auto files = output::open_run_outputs(out_dir, /*metric_series=*/true);
    StepObserver* const observers[] = {files.get()};
    return simulate(*deck, test_current(), s, observers);
  }

  fs::path dir_;
};

// 500 steps of 1e-4 s; a sample at every 100th step (t = 0 .. 0.04 s, the
// deck's dtOut 0.01 s) plus the closing one at t_end: 6 rows.
const std::vector<double> kTimes{0.0, 0.01, 0.02, 0.03, 0.04, 0.05};

TEST_F(RunOutputs, MainFileHasMoorDynLayoutAndStaticValues) {
  auto res = run(kOutputs, "pvUDVtcsd", dir_ / "out");
  ASSERT_TRUE(res.ok()) << res.error().message;
  ASSERT_EQ(res->status, RunStatus::Ok) << res->reason;
  const auto rows = lines_of(dir_ / "out" / "bare.out");
  ASSERT_EQ(rows.size(), 2 + kTimes.size());
  // Names as the deck writes them, right-aligned: Time in 10 columns, channels in 20.
  EXPECT_EQ(rows[0],
            "      Time            FAIRTEN1            ANCHTEN1               L1N2T              L1N2PX"
            "            POINT5PY            POINT2VX            ROD1NBPZ              L2N2VY"
            "            FAIRTEN2");
  EXPECT_EQ(rows[1],
            "       (s)                   N                   N                   N                   m"
            "                   m                 m/s                   m                 m/s"
            "                   N");
  // Line 1's tension: EA * strain, its segments 0.99 m long stretched to 1 m.
  const double T1 = kEA1 * (1.0 / 0.99 - 1.0);
  for (std::size_t k = 0; k < kTimes.size(); ++k) {
    const std::string& row = rows[2 + k];
    ASSERT_EQ(row.size(), 10u + 20u * 9u) << row;
    char t_text[16];
    std::snprintf(t_text, sizeof t_text, "%10.4f", kTimes[k]);
    EXPECT_EQ(row.substr(0, 10), t_text);
    // Scientific with 7 digits after the point: d.ddddddde+XX, 13 characters.
    EXPECT_EQ(row.substr(10, 20).find_first_not_of(' '), 7u) << row;
    const auto v = numbers_of(row);
    ASSERT_EQ(v.size(), 10u);
    // 8 significant digits printed: half a unit in the 8th digit.
    EXPECT_NEAR(v[1], T1, 5e-8 * T1) << "FAIRTEN1 at " << kTimes[k];
    EXPECT_NEAR(v[2], T1, 5e-8 * T1) << "ANCHTEN1";
    EXPECT_NEAR(v[3], T1, 5e-8 * T1) << "L1N2T";
    EXPECT_DOUBLE_EQ(v[4], 2.0) << "L1N2PX: node 2 of 4 between x = 0 and 4";
    EXPECT_NEAR(v[5], kSliderS0, 1e-12) << "POINT5PY: the slider mass at rest";
    EXPECT_EQ(v[6], 0.0) << "POINT2VX: a fixed point";
    EXPECT_NEAR(v[7], -3.0, 1e-12) << "ROD1NBPZ: the rod at rest";
    // Line 2 moves: its end force carries half a segment's drag, at least.
    EXPECT_GT(v[9], 0.0);
  }
}

TEST_F(RunOutputs, LineFileHasMoorDynColumnsAndKnownValues) {
  auto res = run(kOutputs, "pvUDVtcsd", dir_ / "out");
  ASSERT_TRUE(res.ok()) << res.error().message;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "bare_Line1.out")) << "line 1's flags are '-'";
  const auto rows = lines_of(dir_ / "out" / "bare_Line2.out");
  ASSERT_EQ(rows.size(), 2 + kTimes.size());
  const auto names = words_of(rows[0]);
  const auto units = words_of(rows[1]);
  // 4 segments, 5 nodes: p v U D V (5 x 3 each), t (4), c (4 x 3), s (4), d (4).
  const std::size_t n_cols = 1 + 5 * 15 + 4 + 12 + 4 + 4;
  ASSERT_EQ(names.size(), n_cols);
  ASSERT_EQ(units.size(), n_cols);
  EXPECT_EQ(rows[0].size(), 10u + 20u * (n_cols - 1));
  const auto col = [&](const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return i;
    ADD_FAILURE() << "no column " << n;
    return std::size_t{0};
  };
  EXPECT_EQ(names[0], "Time");
  EXPECT_EQ(names[1], "Node0px");
  EXPECT_EQ(names[15], "Node4pz");
  EXPECT_EQ(names[16], "Node0vx");
  EXPECT_EQ(col("Node0Ux"), 31u);
  EXPECT_EQ(col("Node0Dx"), 46u);
  EXPECT_EQ(col("Node0Vx"), 61u);
  EXPECT_EQ(col("Seg1Te"), 76u);
  EXPECT_EQ(col("Seg1cx"), 80u);
  EXPECT_EQ(col("Seg1St"), 92u);
  EXPECT_EQ(col("Seg4dSt"), n_cols - 1);
  EXPECT_EQ(units[0], "(s)");
  EXPECT_EQ(units[col("Node2py")], "(m)");
  EXPECT_EQ(units[col("Node2vy")], "(m/s)");
  EXPECT_EQ(units[col("Node2Ux")], "(m/s)");
  EXPECT_EQ(units[col("Node2Dx")], "(N)");
  EXPECT_EQ(units[col("Seg2St")], "(-)");
  EXPECT_EQ(units[col("Seg2dSt")], "(-/s)");

  const auto main_rows = lines_of(dir_ / "out" / "bare.out");
  ASSERT_EQ(main_rows.size(), rows.size());
  for (std::size_t k = 0; k < kTimes.size(); ++k) {
    const auto v = numbers_of(rows[2 + k]);
    ASSERT_EQ(v.size(), n_cols);
    EXPECT_NEAR(v[0], kTimes[k], 5e-5);
    // The fixed ends stay where the deck puts them.
    EXPECT_EQ(v[col("Node0px")], 10.0);
    EXPECT_EQ(v[col("Node0pz")], -24.0);
    EXPECT_EQ(v[col("Node4pz")], -12.0);
    for (int i = 0; i <= 4; ++i) {
      const std::string n = "Node" + std::to_string(i);
      // The test current: 1 m/s along x below z = -8 m.
      EXPECT_EQ(v[col(n + "Ux")], 1.0) << n;
      EXPECT_EQ(v[col(n + "Uy")], 0.0) << n;
      EXPECT_EQ(v[col(n + "Uz")], 0.0) << n;
    }
    // Lift acts on internal nodes only (docs/model-equations.md section 9).
    for (const char* c : {"Node0Vx", "Node0Vy", "Node0Vz", "Node4Vx", "Node4Vy", "Node4Vz"})
      EXPECT_EQ(v[col(c)], 0.0) << c;
    for (int j = 1; j <= 4; ++j) {
      const std::string s = "Seg" + std::to_string(j);
      const double strain = v[col(s + "St")], te = v[col(s + "Te")];
      // Te = EA * strain when taut, 0 when slack; each printed to 8 digits.
      if (strain > 0)
        EXPECT_NEAR(te, kEA2 * strain, 2e-7 * te) << s;
      else
        EXPECT_EQ(te, 0.0) << s;
    }
    // The main file's L2N2VY is this file's Node2vy: the same number, printed alike.
    const auto words = words_of(rows[2 + k]);
    const auto main_words = words_of(main_rows[2 + k]);
    EXPECT_EQ(main_words[8], words[col("Node2vy")]);
  }
  // At the start the nodes are (nearly) at rest in the current: the drag on an
  // internal node is 0.5 rho Cd d l |u| u with l = 3 m (two half segments),
  // 140.22 N; within the first step a node gains about 5e-4 m/s (140 N on
  // 28 kg of mass and added mass), hence 1 %.
  const auto first = numbers_of(rows[2]);
  const double drag = 0.5 * kRho * 1.2 * kD * 3.0 * 1.0 * 1.0;
  for (const char* c : {"Node1Dx", "Node2Dx", "Node3Dx"}) EXPECT_NEAR(first[col(c)], drag, 0.01 * drag) << c;
}

TEST_F(RunOutputs, MetricSeriesEndsAtTheRunResult) {
  auto res = run(kOutputs, "pvUDVtcsd", dir_ / "out");
  ASSERT_TRUE(res.ok()) << res.error().message;
  const auto rows = lines_of(dir_ / "out" / "bare_metrics.csv");
  ASSERT_EQ(rows.size(), 1 + kTimes.size());
  EXPECT_EQ(rows[0], "t,E_VIV,E_drag,P_VIV,P_drag,y_z-2,y_z-18,s_rel_1");
  const auto line_rows = lines_of(dir_ / "out" / "bare_Line2.out");
  const auto line_names = words_of(line_rows[0]);
  std::size_t node2y = 0;
  for (std::size_t i = 0; i < line_names.size(); ++i)
    if (line_names[i] == "Node2py") node2y = i;
  ASSERT_GT(node2y, 0u);
  for (std::size_t k = 0; k < kTimes.size(); ++k) {
    const auto v = numbers_of(rows[1 + k], ',');
    ASSERT_EQ(v.size(), 8u) << rows[1 + k];
    EXPECT_DOUBLE_EQ(v[0], kTimes[k]);
    // Sensor z = -2 is node 1 of line 1 (the first free node among equals: node 0 is a
    // fixed end), in static equilibrium with every force along x.
    EXPECT_EQ(v[5], 0.0);
    // Sensor z = -18 is node 2 of line 2 (z = -24 + 2 * 3 m); its y is the line file's.
    const double y_line = numbers_of(line_rows[2 + k])[node2y];
    EXPECT_NEAR(v[6], y_line, 5e-8 * std::abs(y_line) + 1e-300);
    // The slider mass is at rest at s0: s - s_eq stays 0 (s itself is 0.3 m).
    EXPECT_NEAR(v[7], 0.0, 1e-12);
  }
  // Nine digits after the point: the cumulative energies agree with the run's
  // to half a unit in the 10th significant digit.
  const auto last = numbers_of(rows.back(), ',');
  ASSERT_NE(res->E_VIV, 0.0);
  ASSERT_NE(res->E_drag, 0.0);
  EXPECT_NEAR(last[1], res->E_VIV, 5e-10 * std::abs(res->E_VIV));
  EXPECT_NEAR(last[2], res->E_drag, 5e-10 * std::abs(res->E_drag));
  // The energies start at zero.
  const auto first = numbers_of(rows[1], ',');
  EXPECT_EQ(first[1], 0.0);
  EXPECT_EQ(first[2], 0.0);
}

std::string error_of(const Expected<RunResult>& r) {
  EXPECT_FALSE(r.ok()) << "the run was accepted";
  return r.ok() ? "" : r.error().message;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST_F(RunOutputs, UnsupportedChannelIsAnErrorNamingIt) {
  const std::string e = error_of(run("FAIRTEN1\nPOINT1AX\n", "pv", dir_ / "out"));
  EXPECT_TRUE(has(e, "'POINT1AX'")) << e;
  EXPECT_TRUE(has(e, "bare.dat")) << e;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "bare.out")) << "nothing is written for a refused deck";
}

TEST_F(RunOutputs, VelocityOfASlidingPointWithoutLinesIsRefused) {
  const std::string e = error_of(run("POINT5VY\n", "pv", dir_ / "out"));
  EXPECT_TRUE(has(e, "'POINT5VY'")) << e;
  EXPECT_TRUE(has(e, "point 5")) << e;
}

TEST_F(RunOutputs, LineFlagTheWriterDoesNotComputeIsAnError) {
  const std::string e = error_of(run(kOutputs, "pvK", dir_ / "out"));
  EXPECT_TRUE(has(e, "line 2")) << e;
  EXPECT_TRUE(has(e, "'K'")) << e;
}

TEST_F(RunOutputs, UnwritableFolderIsAnErrorNamingIt) {
  std::ofstream(dir_ / "plainfile") << "x";
  const fs::path bad = dir_ / "plainfile" / "out";
  const std::string e = error_of(run(kOutputs, "pv", bad));
  EXPECT_TRUE(has(e, bad.string())) << e;
}

}  // namespace
}  // namespace vivfarm::run
