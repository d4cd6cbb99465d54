// `vivfarm report` on a robust study with a race, through the real program: every design a
// dot at its aggregate, the front's designs with error bars, the race one mark per recorded
// round, and the numbers those of `vivfarm export`.
#include <gtest/gtest.h>

#include "tests/farm/farm_processes.hpp"
#include "tests/report/report_study.hpp"

namespace vivfarm::report_test {
namespace {

// The robust process test's study (tests/robust/): four designs so alike (M1 in [4, 4.001] kg,
// EA1 in [1e6, 1.001e6] N) that 5 % scale and 0.05 s shift draws of the current decide their
// order, so the race cannot stop any of them; here it doubles their scenarios from 2 to at
// most 4: two rounds, two recorded decisions. 0.3 s runs.
std::string robust_spec_text() {
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  return "name = \"robust-report\"\nseed = 11\ndeck = \"" + deck.string() +
         "\"\nmass_matching = true\n"
         "[simulation]\nt_end = 0.3\nscheme = \"auto\"\n"
         "[metrics]\nwindow = [0.0, 0.3]\n"
         "[sampling]\nn_designs = 4\n"
         "[[variable]]\nname = \"M1\"\ntarget = \"point.3.mass\"\nmin = 4.0\nmax = 4.001\n"
         "[[variable]]\nname = \"EA1\"\ntarget = \"line_type.bungee1.EA\"\nmin = 1e6\nmax = 1.001e6\n"
         "scale = \"log10\"\n"
         "[[derived]]\ntarget = \"line_type.bungee1.BA\"\nexpr = \"max(EA1/1e6, 300)\"\n"
         "[scenarios]\n[scenarios.scale]\nspread = 0.05\n"
         "[scenarios.time_shift]\ndistribution = \"uniform\"\nspread = 0.05\n"
         "[scenarios.race]\nmin = 2\nmax = 4\nconfidence = 0.95\ntolerance = 0\n";
}

TEST(RobustReportProcess, DrawsAggregatesWithIntervalsAndTheRaceByRound) {
  TempDir dir;
  const fs::path spec = dir.path() / "robust.toml";
  std::ofstream(spec) << robust_spec_text();
  const fs::path db = dir.path() / "study.db";
  ASSERT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "2"}, dir.path() / "run.log",
                        kBound),
            0)
      << file_text(dir.path() / "run.log");
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  const auto json = nlohmann::json::parse(file_text(out / "report.json"));
  const CsvTable designs = exported(dir.path(), db, "results");
  const CsvTable front = exported(dir.path(), db, "pareto");
  const storage::StudySnapshot stored = read_study(db);

  EXPECT_TRUE(json.at("robust").get<bool>());
  const std::size_t panels = 6;
  const std::string map = file_text(out / "performance_map.svg");
  std::size_t done = 0;
  for (const auto& row : designs.rows) done += row.at("is_baseline") == "0" && row.at("status") != "failed";
  EXPECT_EQ(done, 4u);
  EXPECT_EQ(count_matches(map, "<circle class=\"design"), panels * done);
  EXPECT_EQ(count_matches(map, "<circle class=\"design front"), panels * front.rows.size());
  // An x and a y bar on each front design in each panel: four scenarios are four blocks, so
  // every interval is finite.
  EXPECT_EQ(count_matches(map, "<line class=\"errorbar\""), 2 * panels * front.rows.size());

  // The race: one mark per recorded decision.
  ASSERT_GE(stored.race_rounds.size(), 2u);
  EXPECT_EQ(count_matches(file_text(out / "race.svg"), "<circle class=\"race-round\""),
            stored.race_rounds.size());
  EXPECT_EQ(json.at("race").size(), stored.race_rounds.size());
  // ... at the cases run by then, as export's runs count them: the first round's are the
  // baseline's and the four designs' two scenarios each, 10.
  const CsvTable runs = exported(dir.path(), db, "cases");
  EXPECT_EQ(json.at("race").at(0).at("cases_run").get<long>(), 10);
  for (const auto& r : json.at("race")) {
    long by_then = 0;
    for (const auto& row : runs.rows) by_then += std::stol(row.at("round")) <= r.at("round").get<long>();
    EXPECT_EQ(r.at("cases_run").get<long>(), by_then) << "round " << r.at("round");
  }

  // The selected design and its changes, export's (its d_ columns against the baseline's
  // aggregate over the same scenarios).
  for (const auto& row : front.rows) {
    if (row.at("selected") != "1") continue;
    const auto& s = json.at("selected");
    EXPECT_EQ(s.at("design_id").get<long>(), std::stol(row.at("design_id")));
    int k = 0;
    for (const std::string name : {"abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"})
      EXPECT_EQ(s.at("d_pct").at(k++).get<double>(), std::stod(row.at("d_" + name + "_pct"))) << name;
    // Its series are its run under its first scenario, with the baseline's under the same.
    EXPECT_EQ(s.at("scenario").get<long>(), 0);
    for (const auto& r : json.at("reruns")) {
      EXPECT_EQ(r.at("scenario").get<long>(), 0);
      EXPECT_TRUE(r.at("matches_stored").get<bool>()) << r.dump();
    }
  }
  ASSERT_FALSE(json.at("selected").is_null());
}

}  // namespace
}  // namespace vivfarm::report_test
