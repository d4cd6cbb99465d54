// Reading columns of a time-series CSV, and the refusals that name file and line.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "analysis/series_csv.hpp"
#include "tests/analysis/scratch_files.hpp"

namespace vivfarm::analysis {
namespace {

using analysis_test::ScratchDir;

std::string write(const ScratchDir& dir, const std::string& text) {
  const auto path = dir.path() / "series.csv";
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

TEST(SeriesCsv, ReadsTheNamedColumnsAsTheMetricSeriesWritesThem) {
  ScratchDir dir;
  const std::string path = write(dir,
                                 "t,E_VIV,E_drag,P_VIV,P_drag,y_z-5,s_rel_1\r\n"
                                 "0,0.000000000e+00,0.000000000e+00,1.5e-01,2e-1,-3.000000000e-02,0\r\n"
                                 "0.001,1.0e-03,2.0e-03,1.6e-01,2e-1,-3.100000000e-02,1e-4\r\n"
                                 "\r\n");
  const auto s = read_series_csv(path, "t", {"y_z-5", "P_VIV"});
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->time.size(), 2u);
  EXPECT_EQ(s->time[1], 0.001);
  ASSERT_EQ(s->values.size(), 2u);
  EXPECT_EQ(s->names[1], "P_VIV");
  EXPECT_EQ(s->values[0][0], -0.03);
  EXPECT_EQ(s->values[0][1], -0.031);
  EXPECT_EQ(s->values[1][1], 0.16);
  EXPECT_EQ(s->lines[1], 3);
}

TEST(SeriesCsv, NamesAMissingColumnAndListsTheHeader) {
  ScratchDir dir;
  const std::string path = write(dir, "t,y\n0,1\n");
  const auto s = read_series_csv(path, "t", {"y", "y_z-5"});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(":1: no value column 'y_z-5' (columns: t, y)"), std::string::npos)
      << s.error().message;
  const auto t = read_series_csv(path, "time", {"y"});
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("no time column 'time'"), std::string::npos) << t.error().message;
}

TEST(SeriesCsv, RefusesBadCellsAndRowsByLine) {
  ScratchDir dir;
  auto s = read_series_csv(write(dir, "t,y\n0,1\n0.1,nan\n"), "t", {"y"});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(":3: expected a finite number in column y, got 'nan'"), std::string::npos)
      << s.error().message;
  s = read_series_csv(write(dir, "t,y\n0,1\n0.1\n"), "t", {"y"});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(":3: 1 fields, the header has 2"), std::string::npos) << s.error().message;
  s = read_series_csv(write(dir, ""), "t", {"y"});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("empty file"), std::string::npos) << s.error().message;
  s = read_series_csv(write(dir, "t,y\n"), "t", {"y"});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("no rows"), std::string::npos) << s.error().message;
  s = read_series_csv(dir.path() / "absent.csv", "t", {"y"});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("no such file"), std::string::npos) << s.error().message;
  s = read_series_csv(write(dir, "t,y\n0,1\n"), "t", {});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("no value column asked for"), std::string::npos) << s.error().message;
}

TEST(SeriesCsv, WindowKeepsTheRowsInsideAndRefusesTooFew) {
  SeriesColumns s;
  s.names = {"y", "z"};
  s.values.resize(2);
  for (int i = 0; i <= 100; ++i) {
    s.time.push_back(0.1 * i);
    s.values[0].push_back(i);
    s.values[1].push_back(-i);
    s.lines.push_back(i + 2);
  }
  const auto w = window_of(s, 2.0, 5.0, 8);
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_EQ(w->time.front(), 0.1 * 20);
  EXPECT_EQ(w->time.back(), 0.1 * 50);
  ASSERT_EQ(w->values.size(), 2u);
  EXPECT_EQ(w->values[0].size(), 31u);
  EXPECT_EQ(w->values[1].front(), -20);
  EXPECT_EQ(w->names, s.names);
  const auto few = window_of(s, 2.0, 2.45, 8);
  ASSERT_FALSE(few.ok());
  EXPECT_NE(few.error().message.find("holds 5 rows, at least 8"), std::string::npos) << few.error().message;
  EXPECT_NE(few.error().message.find("from t = 0 to 10 s"), std::string::npos) << few.error().message;
  EXPECT_FALSE(window_of(s, 5.0, 2.0, 8).ok());
}

}  // namespace
}  // namespace vivfarm::analysis
