// `vivfarm case series` as a real process: one stored case run again as the study ran it,
// its time series as one tidy CSV whose last row ends where the recorded result does.
#include <gtest/gtest.h>

#include "tests/report/report_study.hpp"

namespace vivfarm::report_test {
namespace {

TEST(CaseSeriesProcess, WritesOneRowPerOutputStepEndingOnTheRecordedResult) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 3);
  const CsvTable results = exported(dir.path(), db, "results");
  for (const char* id : {"0", "2"}) {
    const fs::path csv = dir.path() / (std::string("case") + id + ".csv");
    ASSERT_EQ(run_vivfarm({"case", "series", "--db", db.string(), id, "-o", csv.string()},
                          dir.path() / "series.log", kBound),
              0)
        << file_text(dir.path() / "series.log");
    const CsvTable series = read_csv(csv);
    const std::map<std::string, std::string>* recorded = nullptr;
    for (const auto& row : results.rows)
      if (row.at("case_id") == id) recorded = &row;
    ASSERT_NE(recorded, nullptr);
    // A row at t = 0, one every round(dtOut / dt) steps before the last (the deck's dtOut is
    // 1 ms), and one at t_end (docs/outputs.md): 2 + floor((n - 1) / every) for n steps.
    const long steps = std::stol(recorded->at("steps"));
    const long every = std::max(1L, std::lround(0.001 / std::stod(recorded->at("dt_s"))));
    ASSERT_EQ(series.rows.size(), static_cast<std::size_t>(2 + (steps - 1) / every)) << id;
    std::vector<std::string> expected{"case_id", "design_id", "scenario", "t_s",      "E_VIV_J", "E_drag_J",
                                      "P_VIV_W", "P_drag_W",  "y_z-5_m",  "y_z-10_m", "y_z-19_m"};
    if (std::string(id) != "0")  // the designs' three BNES sliders (the baseline has none)
      for (const char* s : {"s_rel_1_m", "s_rel_2_m", "s_rel_3_m"}) expected.push_back(s);
    EXPECT_EQ(series.header, expected) << id;
    EXPECT_EQ(series.rows.front().at("t_s"), "0");
    EXPECT_NEAR(std::stod(series.rows.back().at("t_s")), 0.05, 1e-15);  // n steps of 0.05 / n s
    EXPECT_EQ(series.rows.back().at("case_id"), id);
    EXPECT_EQ(series.rows.back().at("scenario"), "");
    // The last row's energies are the run's (docs/outputs.md), and the re-run is the
    // recorded run bit for bit.
    EXPECT_EQ(std::stod(series.rows.back().at("E_VIV_J")), std::stod(recorded->at("E_VIV_J"))) << id;
    EXPECT_EQ(std::stod(series.rows.back().at("E_drag_J")), std::stod(recorded->at("E_drag_J"))) << id;
    // P2P at each sensor over the window [0, t_end] bounds the max - min of the rows' y,
    // which sample a subset of the steps the metric sees.
    for (int k = 1; k <= 3; ++k) {
      const std::string column = series.header[static_cast<std::size_t>(7 + k)];
      double lo = 1e300, hi = -1e300;
      for (const auto& row : series.rows) {
        lo = std::min(lo, std::stod(row.at(column)));
        hi = std::max(hi, std::stod(row.at(column)));
      }
      EXPECT_LE(hi - lo, std::stod(recorded->at("P2P" + std::to_string(k) + "_m"))) << id << " " << column;
    }
  }
  EXPECT_EQ(run_vivfarm({"case", "series", "--db", db.string(), "99", "-o", (dir.path() / "x.csv").string()},
                        dir.path() / "series.log", kBound),
            2);
  EXPECT_EQ(run_vivfarm({"case", "series", "--db", db.string(), "0", "-o", db.string()},
                        dir.path() / "series.log", kBound),
            2)
      << "writing over the study is refused";
}

}  // namespace
}  // namespace vivfarm::report_test
