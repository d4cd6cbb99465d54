// `vivfarm wavelet` as a process (VIVFARM_BIN): the tidy CSV of tones' power with the cone,
// its defaults, a run's own metric series against the library, the refusals (exit 2 and 1)
// and the help.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/frequency_grid.hpp"
#include "analysis/morlet_cwt.hpp"
#include "analysis/sampled_signal.hpp"
#include "analysis/series_csv.hpp"
#include "tests/analysis/scratch_files.hpp"

namespace vivfarm::analysis_test {
namespace {

struct Row {
  std::string column;
  double t, frequency, power;
  int in_cone;
};

std::vector<Row> read_tidy(const fs::path& path, std::string& header) {
  std::ifstream in(path);
  std::getline(in, header);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    Row r{};
    const auto comma = line.find(',');
    if (comma == std::string::npos) throw std::runtime_error("bad row: " + line);
    r.column = line.substr(0, comma);
    char c1 = 0, c2 = 0, c3 = 0;
    std::istringstream words(line.substr(comma + 1));
    words >> r.t >> c1 >> r.frequency >> c2 >> r.power >> c3 >> r.in_cone;
    if (!words || c1 != ',' || c2 != ',' || c3 != ',') throw std::runtime_error("bad row: " + line);
    rows.push_back(r);
  }
  return rows;
}

// t, y (a tone of amplitude 0.5 at 2 Hz plus an offset), x (0.2 at 1 Hz); 20 s at 0.01 s,
// and a closing row 0.004 s after the last, as a metric series ends at t-end.
fs::path write_tone_csv(const fs::path& dir) {
  const fs::path path = dir / "tone.csv";
  std::ofstream out(path);
  out << "t,y,x\n";
  for (int n = 0; n <= 2000; ++n) {
    const double t = 0.01 * n;
    char row[128];
    std::snprintf(row, sizeof row, "%.10g,%.9e,%.9e\n", t,
                  1.5 + 0.5 * std::cos(2 * std::numbers::pi * 2.0 * t),
                  0.2 * std::cos(2 * std::numbers::pi * 1.0 * t + 0.3));
    out << row;
  }
  out << "20.004,1.5,0\n";
  return path;
}

Outcome wavelet(const fs::path& dir, const std::string& args) {
  return run_shell(dir, std::string(VIVFARM_BIN) + " wavelet " + args);
}

TEST(WaveletCommand, WritesEachColumnsTonePowerAtItsFrequencyWithTheConeMarked) {
  ScratchDir dir;
  const fs::path csv = write_tone_csv(dir.path());
  const fs::path out = dir.path() / "power.csv";
  const Outcome o =
      wavelet(dir.path(),
              csv.string() + " --column y,x --fmin 1 --fmax 4 --voices 16 --stride 10 -o " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  // The closing row is dropped, with a word.
  EXPECT_NE(o.err.find("dropped the last row (line 2003, t = 20.004 s)"), std::string::npos) << o.err;
  // 2 columns x 201 times x 33 frequencies.
  EXPECT_NE(o.out.find("wrote 13266 rows to " + out.string() +
                       ": y, x; cmor1.5-1 at 33 frequencies from 1 to 4 Hz"),
            std::string::npos)
      << o.out;
  std::string header;
  const std::vector<Row> rows = read_tidy(out, header);
  EXPECT_EQ(header, "column,t,frequency,power,in_cone");
  ASSERT_EQ(rows.size(), 2u * 201u * 33u);
  // Rows by column, time, then frequency: 1 Hz to 4 Hz, 2 Hz the 17th.
  EXPECT_EQ(rows[0].frequency, 1.0);
  EXPECT_EQ(rows[32].frequency, 4.0);
  EXPECT_NEAR(rows[33].t, 0.1, 1e-12);
  EXPECT_NEAR(rows[16].frequency, 2.0, 1e-12);
  // Each column's tone: (column, its frequency's row, amplitude).
  struct Tone {
    std::string column;
    std::size_t k;
    double amplitude;
  };
  for (const Tone& tone : {Tone{"y", 16, 0.5}, Tone{"x", 0, 0.2}}) {
    const std::size_t base = tone.column == "y" ? 0 : 201 * 33;
    const double f0 = tone.k == 16 ? 2.0 : 1.0;
    for (std::size_t j = 0; j < 201; ++j) {
      const double t = 0.1 * double(j);
      for (std::size_t k = 0; k < 33; ++k) {
        const Row& r = rows[base + j * 33 + k];
        ASSERT_EQ(r.column, tone.column);
        ASSERT_NEAR(r.t, t, 1e-9);
        // In the cone within sqrt(1.5) / f s of either end.
        const double tau = std::sqrt(1.5) / r.frequency;
        ASSERT_EQ(r.in_cone, (t < tau - 1e-9 || 20.0 - t < tau - 1e-9) ? 1 : 0)
            << "t " << t << " f " << r.frequency;
      }
      // From 3 e-folding times off the ends (the record's edge then moves the power by
      // 4e-5 of it, 1 - erf(3) twice): the tone's power A^2 / 4 at its frequency, the mean
      // taken out, and the largest of its time.
      const double tau0 = std::sqrt(1.5) / f0;
      if (t < 3 * tau0 || 20.0 - t < 3 * tau0) continue;
      const Row& at_tone = rows[base + j * 33 + tone.k];
      EXPECT_NEAR(at_tone.power / (tone.amplitude * tone.amplitude / 4), 1.0, 1e-4)
          << tone.column << " t " << t;
      for (std::size_t k = 0; k < 33; ++k)
        ASSERT_LE(rows[base + j * 33 + k].power, at_tone.power) << "t " << t;
    }
  }
}

TEST(WaveletCommand, DefaultsLeaveTheMiddleHalfOutsideTheConeAtFminAndStopAtHalfNyquist) {
  ScratchDir dir;
  const fs::path csv = write_tone_csv(dir.path());
  const Outcome o = wavelet(dir.path(), csv.string() + " --column y -o -");
  ASSERT_EQ(o.code, 0) << o.err;
  // fmin = 4 sqrt(1.5) / 20 s = 0.2449 Hz; fmax = 25 Hz (Nyquist 50 Hz); 16 voices over
  // log2(25 / 0.2449) = 6.67 octaves: 107 intervals; rows every 1 / (4 fmax) = 0.01 s.
  EXPECT_NE(
      o.err.find("wrote 216108 rows to stdout: y; cmor1.5-1 at 108 frequencies from 0.2449 to 25 Hz, 2001 "
                 "times from 0 to 20 s every 0.01 s"),
      std::string::npos)
      << o.err;
  EXPECT_EQ(o.out.substr(0, 33), "column,t,frequency,power,in_cone\n");
  // At fmin the cone's edge is a quarter of the record, 5 s, from each end: t = 4.99 s is
  // inside it, 5.01 s outside (5 s itself is on the edge to the last bit).
  std::istringstream lines(o.out);
  std::string line;
  std::getline(lines, line);
  std::size_t n = 0;
  std::string at_499, at_501;
  while (std::getline(lines, line)) {
    if (n == 499 * 108) at_499 = line;
    if (n == 501 * 108) at_501 = line;
    ++n;
  }
  EXPECT_EQ(n, 216108u);
  EXPECT_EQ(at_499.rfind("y,4.99,0.2449489743,", 0), 0u) << at_499;
  EXPECT_EQ(at_499.back(), '1') << at_499;
  EXPECT_EQ(at_501.rfind("y,5.01,0.2449489743,", 0), 0u) << at_501;
  EXPECT_EQ(at_501.back(), '0') << at_501;
}

TEST(WaveletCommand, WritesTheLibrarysPowerOfASimulationsMetricSeries) {
  ScratchDir dir;
  const std::string deck = std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_baseline.dat";
  const Outcome sim =
      run_shell(dir.path(), std::string(VIVFARM_BIN) + " simulate " + deck +
                                " --t-end 2 --window 0,2 --out " + (dir.path() / "run").string());
  ASSERT_EQ(sim.code, 0) << sim.err;
  const fs::path metrics = dir.path() / "run" / "cable_baseline_metrics.csv";
  ASSERT_TRUE(fs::exists(metrics)) << sim.err;
  const fs::path out = dir.path() / "spectra.csv";
  const Outcome o =
      wavelet(dir.path(),
              metrics.string() + " --column y_z-5,P_VIV --fmin 3 --fmax 40 --voices 8 -o " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  std::string header;
  const std::vector<Row> rows = read_tidy(out, header);
  EXPECT_EQ(header, "column,t,frequency,power,in_cone");

  // The same columns through the library: the CLI writes its numbers (9 digits).
  auto series = analysis::read_series_csv(metrics, "t", {"y_z-5", "P_VIV"});
  ASSERT_TRUE(series.ok()) << series.error().message;
  const auto f = analysis::log_frequency_grid(3.0, 40.0, 8);
  ASSERT_TRUE(f.ok());
  const std::size_t stride = 6;  // floor(1 / (4 * 40 Hz * 1 ms)): dtOut is 1 ms
  std::size_t row = 0;
  double peak_y = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    std::vector<double> times = series->time, values = series->values[c];
    // The closing row at t-end is on the 1 ms step here (2 s is a whole number of steps).
    const auto signal = analysis::make_sampled_signal(times, values, "metrics");
    ASSERT_TRUE(signal.ok()) << signal.error().message;
    const auto map = analysis::wavelet_power(*signal, *f, analysis::MorletWavelet{1.5, 1.0}, {}, stride);
    ASSERT_TRUE(map.ok()) << map.error().message;
    ASSERT_EQ(rows.size() - row, (2 - c) * map->n_times * f->size()) << "column " << c;
    double peak = 0;
    for (double p : map->power) peak = std::max(peak, p);
    ASSERT_GT(peak, 0.0);
    if (c == 0) peak_y = peak;
    for (std::size_t j = 0; j < map->n_times; ++j) {
      for (std::size_t k = 0; k < f->size(); ++k, ++row) {
        const Row& r = rows[row];
        ASSERT_EQ(r.column, series->names[c]);
        ASSERT_NEAR(r.t, map->t0 + map->dt * double(j), 1e-9);
        ASSERT_NEAR(r.power, map->at(k, j), 1e-8 * map->at(k, j) + 1e-300);
        ASSERT_EQ(r.in_cone, map->in_cone(k, j) ? 1 : 0);
      }
    }
  }
  std::printf("y_z-5: peak power %.3e m^2 over 2 s of the example baseline\n", peak_y);
}

TEST(WaveletCommand, RefusesBadInputWithExitTwoAndAReason) {
  ScratchDir dir;
  const std::string csv = write_tone_csv(dir.path()).string();
  const std::string o = " -o " + (dir.path() / "out.csv").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {csv + " --column y,z" + o, "no value column 'z' (columns: t, y, x)"},
      {csv + " --column y --time-column time" + o, "no time column 'time'"},
      {csv + " --column y --fmax 60" + o, "above the Nyquist frequency 50 Hz"},
      {csv + " --column y --fmin 5 --fmax 5" + o, "fmax must be a finite number above fmin"},
      {csv + " --column y --fmin 30" + o, "(fmax 25 Hz is the default; give --fmax)"},
      {csv + " --column y --fmin 0.05" + o, "cone of influence covers every sample"},
      {csv + " --column y --window 30,40" + o, "holds 0 rows"},
      {csv + " --column y --window 5" + o, "expected two times"},
      {csv + " --column y --voices 0" + o, "a whole number from 1 to 1024"},
      {csv + " --column y --bandwidth 0.3" + o, "B C^2 = 0.3"},
      {csv + " --column y -o " + csv, "is the input CSV"},
      {csv + o, "--column is required"},
      {(dir.path() / "absent.csv").string() + " --column y" + o, "absent.csv"},
  };
  for (const auto& [args, reason] : cases) {
    const Outcome r = wavelet(dir.path(), args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << args << "\nstderr: " << r.err;
  }
  // Uneven times: one row moved by 10 % of a step.
  const fs::path uneven = dir.path() / "uneven.csv";
  {
    std::ofstream out(uneven);
    out << "t,y\n";
    for (int n = 0; n < 100; ++n) out << (n == 50 ? 0.501 : 0.01 * n) << "," << n % 3 << "\n";
  }
  const Outcome r = wavelet(dir.path(), uneven.string() + " --column y --fmin 1 --fmax 10" + o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sample 50 at t = 0.501 s is off the uniform grid"), std::string::npos) << r.err;
  // The input is intact after the refusal to overwrite it.
  EXPECT_NE(file_text(csv).find("t,y,x\n"), std::string::npos);
  // An output that cannot be created is a runtime failure: exit 1.
  const Outcome nowhere =
      wavelet(dir.path(), csv + " --column y -o " + (dir.path() / "absent" / "out.csv").string());
  EXPECT_EQ(nowhere.code, 1) << nowhere.err;
  EXPECT_NE(nowhere.err.find("cannot create"), std::string::npos) << nowhere.err;
}

TEST(WaveletCommand, HelpSaysWhatTheCsvHolds) {
  ScratchDir dir;
  const Outcome o = wavelet(dir.path(), "--help");
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* word :
       {"--column", "--time-column", "--fmin", "--fmax", "--voices", "--window", "--stride", "--bandwidth",
        "--centre", "--keep-mean", "in_cone", "A^2/4", "1.326", "4 sqrt(B) C / T", "Exit codes"})
    EXPECT_NE(o.out.find(word), std::string::npos) << word << "\n" << o.out;
}

}  // namespace
}  // namespace vivfarm::analysis_test
