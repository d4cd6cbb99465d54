// `vivfarm report` as a real process on a small real study: the page and every figure as
// SVG and PNG, the maps' marks one per done design, the numbers those of `vivfarm export`,
// the re-runs bit for bit the recorded runs, a study without results told what is missing,
// and the database's bytes untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>

#include "tests/farm/farm_processes.hpp"
#include "tests/report/report_study.hpp"

namespace vivfarm::report_test {
namespace {

// The figures every report of a plain study draws (docs/report.md).
const std::vector<std::string> kFigures{"performance_map",   "energy_cumulative", "sensor_displacement",
                                        "bnes_displacement", "viv_power",         "rank_correlation"};

// Width and height of a PNG from its IHDR chunk (bytes 16-23, big-endian); 0 when not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return {0, 0};
  auto be = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) |
           (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  return {be(16), be(20)};
}

// The first ` name="NUMBER"` in `svg`, or 0.
double svg_attribute(const std::string& svg, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = svg.find(key);
  if (at == std::string::npos) return 0;
  return std::stod(svg.substr(at + key.size()));
}

std::size_t done_designs(const CsvTable& results) {
  std::size_t n = 0;
  for (const auto& row : results.rows) n += row.at("status") == "done" && row.at("is_baseline") == "0";
  return n;
}

TEST(ReportProcess, WritesThePageAndEveryFigureAsSvgAndPng) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 6);
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");

  const std::string html = file_text(out / "report.html");
  // The page holds every figure inline, its tables and no reference to anything outside.
  EXPECT_GT(html.size(), 50'000u);
  EXPECT_EQ(count_matches(html, "<svg "), kFigures.size());
  EXPECT_EQ(html.find("http://cdn"), std::string::npos);
  EXPECT_EQ(count_matches(html, "<script"), 0u);
  EXPECT_EQ(count_matches(html, "src=\"http"), 0u);
  EXPECT_NE(html.find("id=\"bnes-table\""), std::string::npos);
  for (const std::string& id : kFigures) {
    const std::string svg = file_text(out / (id + ".svg"));
    const std::string png = file_text(out / (id + ".png"));
    // Each figure's SVG is the one inline in the page, and its PNG that SVG drawn at twice
    // its size (the report's default --png-scale).
    EXPECT_GT(svg.size(), 3'000u) << id;
    EXPECT_NE(html.find(svg), std::string::npos) << id << " is not the page's";
    const auto [w, h] = png_size(png);
    EXPECT_EQ(w, static_cast<std::uint32_t>(std::ceil(2 * svg_attribute(svg, "width")))) << id;
    EXPECT_EQ(h, static_cast<std::uint32_t>(std::ceil(2 * svg_attribute(svg, "height")))) << id;
    // A figure drawn, not a blank canvas: a white 1000 x 600 PNG compresses to a few kB.
    EXPECT_GT(png.size(), 20'000u) << id;
  }
  // A plain study has no race to draw; 0.05 s runs are too short for a spectrum, and the
  // page says so.
  EXPECT_FALSE(fs::exists(out / "race.svg"));
  EXPECT_FALSE(fs::exists(out / "spectra_sensors.svg"));
  EXPECT_NE(html.find("too short for a spectrum"), std::string::npos);
}

TEST(ReportProcess, TheMapsHoldOneDotPerDoneDesignTheFrontAndOneSelected) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 8);
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  const CsvTable results = exported(dir.path(), db, "results");
  const CsvTable front = exported(dir.path(), db, "pareto");
  const std::size_t designs = done_designs(results);
  ASSERT_EQ(designs, 8u) << "the study's 8 designs all have results";

  const std::string svg = file_text(out / "performance_map.svg");
  // Six panels (two energies times three sensors), each with every design once, the front's
  // designs blue, one red selected design and the baseline's cross.
  const std::size_t panels = 6;
  EXPECT_EQ(count_matches(svg, "class=\"panel\""), panels);
  EXPECT_EQ(count_matches(svg, "<circle class=\"design"), panels * designs);
  EXPECT_EQ(count_matches(svg, "<circle class=\"design front"), panels * front.rows.size());
  EXPECT_EQ(count_matches(svg, "<circle class=\"design front selected\""), panels);
  EXPECT_EQ(count_matches(svg, "<path class=\"baseline\""), panels);
  // Per panel too: the first panel, the paper's Fig. 6a.
  const std::string first = element(svg, "performance-map-drag-p2p1", "</g>\n</g>");
  EXPECT_EQ(count_matches(first, "<circle class=\"design"), designs);
  // report.json counts the same marks.
  const auto json = nlohmann::json::parse(file_text(out / "report.json"));
  for (const auto& f : json.at("figures"))
    if (f.at("id") == "performance_map") {
      EXPECT_EQ(f.at("marks").at("design").get<std::size_t>() +
                    f.at("marks").at("design front").get<std::size_t>() +
                    f.at("marks").at("design front selected").get<std::size_t>(),
                panels * designs);
    }
  // One rank correlation cell per (variable, objective): six variables, five objectives.
  EXPECT_EQ(count_matches(file_text(out / "rank_correlation.svg"), "<rect class=\"cell\""), 6u * 5u);
  // Each BNES mass's displacement: one panel per device of the selected design.
  EXPECT_EQ(count_matches(file_text(out / "bnes_displacement.svg"), "class=\"panel\""), 3u);
  // The time histories: the baseline's and the selected design's line in each sensor's panel.
  const std::string sensors = file_text(out / "sensor_displacement.svg");
  EXPECT_EQ(count_matches(sensors, "<polyline class=\"series baseline\""), 3u);
  EXPECT_EQ(count_matches(sensors, "<polyline class=\"series selected\""), 3u);
}

TEST(ReportProcess, ItsNumbersAreThoseOfExportAndItsReRunsTheRecordedRuns) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 6);
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  const auto json = nlohmann::json::parse(file_text(out / "report.json"));
  const CsvTable results = exported(dir.path(), db, "results");
  const CsvTable front = exported(dir.path(), db, "pareto", /*deck_fields=*/true);
  const std::vector<std::string> objectives{"abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"};

  // The selected design: export's row with selected = 1.
  const std::map<std::string, std::string>* chosen = nullptr;
  for (const auto& row : front.rows)
    if (row.at("selected") == "1") chosen = &row;
  ASSERT_NE(chosen, nullptr);
  const auto& selected = json.at("selected");
  ASSERT_FALSE(selected.is_null());
  EXPECT_EQ(selected.at("design_id").get<long>(), std::stol(chosen->at("case_id")));
  for (std::size_t k = 0; k < objectives.size(); ++k)
    EXPECT_EQ(selected.at("d_pct").at(k).get<double>(), std::stod(chosen->at("d_" + objectives[k] + "_pct")))
        << objectives[k];
  for (const char* v : {"M1", "M2", "M3", "EA1", "EA2", "EA3"})
    EXPECT_EQ(selected.at("design").at(v).get<double>(), std::stod(chosen->at(v))) << v;

  // Its BNES table, top first: the deck fields export lists for it (the example deck's
  // points 3, 4, 5 and chord types bungee1..3 from the top, z -6.5, -12.5, -14.5 m).
  const auto& bnes = selected.at("bnes");
  ASSERT_EQ(bnes.size(), 3u);
  const std::string html = file_text(out / "report.html");
  const std::string table = element(html, "bnes-table", "</table>");
  const double depths[] = {-6.5, -12.5, -14.5};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& row = bnes.at(k);
    const int point = row.at("point_id").get<int>();
    const std::string type = row.at("chord_type").get<std::string>();
    EXPECT_EQ(point, static_cast<int>(k) + 3);
    EXPECT_EQ(type, "bungee" + std::to_string(k + 1));
    EXPECT_NEAR(row.at("depth_m").get<double>(), depths[k], 1e-12);
    EXPECT_EQ(row.at("mass_kg").get<double>(),
              std::stod(chosen->at("point." + std::to_string(point) + ".mass")));
    EXPECT_EQ(row.at("EA_N").get<double>(), std::stod(chosen->at("line_type." + type + ".EA")));
    EXPECT_EQ(row.at("BA_Ns").get<double>(), std::stod(chosen->at("line_type." + type + ".BA")));
    // phi0 from the deck's geometry: the mass 0.031049457 m off a rod of half-length
    // 0.499035 m (examples/README.md), atan(0.031049457 / 0.499035) = 3.5603 deg.
    EXPECT_NEAR(row.at("phi0_deg").get<double>(), std::atan(0.031049457 / 0.499035) * 180 / M_PI, 1e-9);
    // The page's table carries the same exact values.
    EXPECT_NE(table.find("data-value=\"" + chosen->at("point." + std::to_string(point) + ".mass") + "\""),
              std::string::npos);
    EXPECT_NE(table.find("data-value=\"" + chosen->at("line_type." + type + ".EA") + "\""),
              std::string::npos);
  }
  // The page's objectives table holds export's changes, exactly.
  const std::string changes = element(html, "selected-objectives", "</table>");
  for (const std::string& name : objectives)
    EXPECT_NE(changes.find("data-value=\"" + chosen->at("d_" + name + "_pct") + "\""), std::string::npos)
        << name;

  // Every design's changes as the maps place them are export's d_ columns.
  std::map<long, const std::map<std::string, std::string>*> row_of;
  for (const auto& row : results.rows) row_of[std::stol(row.at("case_id"))] = &row;
  ASSERT_EQ(json.at("designs").size(), 6u);
  for (const auto& d : json.at("designs")) {
    const auto& row = *row_of.at(d.at("design_id").get<long>());
    for (std::size_t k = 0; k < objectives.size(); ++k)
      EXPECT_EQ(d.at("d_pct").at(k).get<double>(), std::stod(row.at("d_" + objectives[k] + "_pct")));
    EXPECT_EQ(d.at("on_front").get<bool>(), row.at("on_front") == "1");
  }

  // The two re-runs reproduce the recorded results bit for bit.
  ASSERT_EQ(json.at("reruns").size(), 2u);
  for (const auto& r : json.at("reruns")) {
    EXPECT_EQ(r.at("status"), "ok");
    EXPECT_TRUE(r.at("has_stored").get<bool>());
    EXPECT_TRUE(r.at("matches_stored").get<bool>()) << r.dump();
    const auto& row = *row_of.at(r.at("case_id").get<long>());
    EXPECT_EQ(r.at("E_VIV_J").get<double>(), std::stod(row.at("E_VIV_J")));
    EXPECT_EQ(r.at("E_drag_J").get<double>(), std::stod(row.at("E_drag_J")));
  }
  EXPECT_EQ(json.at("reruns").at(1).at("case_id").get<long>(), selected.at("case_id").get<long>());
}

TEST(ReportProcess, NeverChangesTheStudyDatabase) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 4);
  auto bytes_of = [&] {
    std::string all;
    for (const char* suffix : {"", "-wal", "-shm"})
      all += std::string(suffix) + ":" +
             (fs::exists(db.string() + suffix) ? file_text(db.string() + suffix) : "absent") + ";";
    return all;
  };
  const std::string before = bytes_of();
  const auto written = fs::last_write_time(db);
  ASSERT_EQ(make_report(dir.path(), db, dir.path() / "report"), 0) << file_text(dir.path() / "report.log");
  EXPECT_EQ(bytes_of(), before);
  EXPECT_EQ(fs::last_write_time(db), written);
  // A report into the database's own folder, and a folder named like it, still leaves it be.
  ASSERT_EQ(make_report(dir.path(), db, dir.path()), 0) << file_text(dir.path() / "report.log");
  EXPECT_EQ(bytes_of(), before);
}

TEST(ReportProcess, AStudyWithoutResultsIsToldWhatIsMissing) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 4, /*run=*/false);
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  const std::string html = file_text(out / "report.html");
  EXPECT_NE(html.find("no case has a result yet"), std::string::npos);
  EXPECT_NE(html.find("waiting for the baseline"), std::string::npos);
  EXPECT_EQ(count_matches(file_text(out / "performance_map.svg"), "<circle class=\"design"), 0u);
  const auto json = nlohmann::json::parse(file_text(out / "report.json"));
  EXPECT_TRUE(json.at("selected").is_null());
  EXPECT_TRUE(json.at("baseline").is_null());
  // The baseline is run all the same (its series need no result), and has none to match.
  ASSERT_EQ(json.at("reruns").size(), 1u);
  EXPECT_EQ(json.at("reruns").at(0).at("status"), "ok");
  EXPECT_FALSE(json.at("reruns").at(0).at("has_stored").get<bool>());
  EXPECT_NE(file_text(dir.path() / "report.log").find("no case has a result yet"), std::string::npos);
}

TEST(ReportProcess, DrawsTheWaveletSpectraOfRunsLongEnoughForThem) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 2;
  o.t_end = 1.0;  // 1001 rows at 1 ms: spectra from 4 sqrt(1.5) / 1 s = 4.9 Hz to 25 Hz
  const fs::path db = dir.path() / "study.db";
  ASSERT_EQ(
      run_vivfarm({"run", write_test_spec(dir.path(), o).string(), "--db", db.string(), "--workers", "2"},
                  dir.path() / "run.log", kBound),
      0)
      << file_text(dir.path() / "run.log");
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  // Figs. 8b-c: the three sensors, baseline and selected side by side; Figs. 9d-f: the
  // selected design's three BNES; Figs. 12b-c: the power, baseline and selected.
  const std::pair<const char*, std::size_t> spectra[] = {
      {"spectra_sensors", 6}, {"spectra_bnes", 3}, {"spectra_power", 2}};
  const std::string html = file_text(out / "report.html");
  for (const auto& [id, panels] : spectra) {
    const std::string svg = file_text(out / (std::string(id) + ".svg"));
    EXPECT_EQ(count_matches(svg, "<image class=\"spectrum\""), panels) << id;
    EXPECT_EQ(count_matches(svg, "href=\"data:image/png;base64,"), panels) << id;
    EXPECT_NE(html.find(svg), std::string::npos) << id;
    EXPECT_GT(fs::file_size(out / (std::string(id) + ".png")), 20'000u) << id;
  }
  EXPECT_EQ(html.find("id=\"spectra-note\""), std::string::npos) << "every spectrum drawn, no note";
}

TEST(ReportProcess, ReadsAStudyWhileItsCoordinatorHoldsIt) {
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 3, /*run=*/false);
  // The study's one writer, with no worker: every design stays pending, and the baseline too.
  ChildProcess coordinator;
  ASSERT_NE(start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false),
            "")
      << file_text(dir.path() / "coordinator.log");
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  EXPECT_TRUE(coordinator.running()) << "the report did not disturb the writer";
  const std::string html = file_text(out / "report.html");
  EXPECT_NE(html.find("the study is not finished: 0 of 4 cases have an outcome"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(file_text(out / "report.json")).at("counts").at("pending").get<int>() +
                nlohmann::json::parse(file_text(out / "report.json")).at("counts").at("leased").get<int>(),
            4);
}

TEST(ReportProcess, RefusesAFileThatIsNotAStudy) {
  TempDir dir;
  const fs::path not_db = dir.path() / "notes.db";
  std::ofstream(not_db) << "not a database\n";
  EXPECT_EQ(make_report(dir.path(), not_db, dir.path() / "report"), 2);
  EXPECT_FALSE(fs::exists(dir.path() / "report" / "report.html"));
}

}  // namespace
}  // namespace vivfarm::report_test
