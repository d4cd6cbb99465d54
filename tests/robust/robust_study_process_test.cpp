// A robust study through the real program: every (design, scenario) run recorded once,
// the exported aggregates equal to those recomputed from the exported runs, the front the
// brute-force front of the aggregates, and, with the coordinator killed (kill -9) at
// seeded random moments and resumed, the same runs, aggregates, front and selection as an
// uninterrupted run, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "tests/farm/csv_table.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kBound = std::chrono::seconds(300);

// Four designs so alike (M1 in [4, 4.001] kg, EA1 in [1e6, 1.001e6] N) that 5 % scale and
// 0.05 s shift draws of the current decide their order: the race cannot stop any of them
// and doubles their scenarios from 2 to 4 to 8, three rounds. 0.3 s runs keep it quick.
std::string robust_spec_text() {
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  return "name = \"robust-test\"\nseed = 11\ndeck = \"" + deck.string() +
         "\"\nmass_matching = true\n"
         "[simulation]\nt_end = 0.3\nscheme = \"auto\"\n"
         "[metrics]\nwindow = [0.0, 0.3]\n"
         "[sampling]\nn_designs = 4\n"
         "[[variable]]\nname = \"M1\"\ntarget = \"point.3.mass\"\nmin = 4.0\nmax = 4.001\n"
         "[[variable]]\nname = \"EA1\"\ntarget = \"line_type.bungee1.EA\"\nmin = 1e6\nmax = 1.001e6\n"
         "scale = \"log10\"\n"
         "[[derived]]\ntarget = \"line_type.bungee1.BA\"\nexpr = \"max(EA1/1e6, 300)\"\n"
         "[scenarios]\n"
         "[scenarios.scale]\nspread = 0.05\n"
         "[scenarios.time_shift]\ndistribution = \"uniform\"\nspread = 0.05\n"
         "[scenarios.race]\nmin = 2\nmax = 8\nconfidence = 0.95\ntolerance = 0\n";
}

fs::path write_spec(const fs::path& dir) {
  const fs::path spec = dir / "robust.toml";
  std::ofstream(spec) << robust_spec_text();
  return spec;
}

CsvTable exported(const fs::path& dir, const fs::path& db, const std::string& kind) {
  const fs::path out = dir / (kind + ".csv");
  EXPECT_EQ(
      run_vivfarm({"export", kind, "--db", db.string(), "-o", out.string()}, dir / "export.log", kBound), 0)
      << file_text(dir / "export.log");
  return read_csv(out);
}

// The runs' table without what depends on the machine that ran them.
std::string machine_free(const CsvTable& t) {
  std::ostringstream out;
  for (const auto& row : t.rows) {
    for (const auto& [column, value] : row)
      if (column != "worker" && column != "wall_s" && column != "attempts" && column != "#fields")
        out << column << "=" << value << ";";
    out << "\n";
  }
  return out.str();
}

std::string text_of(const CsvTable& t) {
  std::ostringstream out;
  for (const auto& row : t.rows) {
    for (const auto& [column, value] : row) out << column << "=" << value << ";";
    out << "\n";
  }
  return out.str();
}

nlohmann::json status_json(const fs::path& dir, const fs::path& db) {
  const fs::path out = dir / "status.json";
  const std::string command = std::string(VIVFARM_BIN) + " status --db " + db.string() + " --json > " +
                              out.string() + " 2> " + (dir / "status.err").string();
  EXPECT_EQ(std::system(command.c_str()), 0) << file_text(dir / "status.err");
  return nlohmann::json::parse(file_text(out));
}

TEST(RobustStudyProcess, EveryRunOnceAndTheAggregatesAndFrontFollowFromTheRuns) {
  TempDir dir;
  const fs::path spec = write_spec(dir.path());
  const fs::path db = dir.path() / "study.db";
  ASSERT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "2"}, dir.path() / "run.log",
                        kBound),
            0)
      << file_text(dir.path() / "run.log");

  const CsvTable cases = exported(dir.path(), db, "cases");
  const CsvTable designs = exported(dir.path(), db, "results");
  const CsvTable front = exported(dir.path(), db, "pareto");

  // Every run once: a (design, scenario) pair is one row, every row done.
  std::set<std::pair<long, long>> pairs;
  std::map<long, std::vector<const std::map<std::string, std::string>*>> runs_of;
  for (const auto& row : cases.rows) {
    const long design = std::stol(row.at("design_id")), scenario = std::stol(row.at("scenario"));
    EXPECT_TRUE(pairs.insert({design, scenario}).second)
        << "design " << design << " scenario " << scenario << " twice";
    EXPECT_EQ(row.at("status"), "done");
    runs_of[design].push_back(&row);
  }
  // Three rounds: 2, 4 and 8 scenarios for the baseline and the four designs.
  EXPECT_EQ(pairs.size(), 5u * 8u);
  const nlohmann::json status = status_json(dir.path(), db);
  EXPECT_EQ(status.at("robust").at("round"), 2);
  EXPECT_EQ(status.at("robust").at("scenarios_per_design"), 8);
  EXPECT_TRUE(status.at("complete").get<bool>());
  // Run again, the finished race resumes as the same study (its later rounds are the race's,
  // not the spec's) and runs nothing more.
  ASSERT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "1"},
                        dir.path() / "rerun.log", kBound),
            0)
      << file_text(dir.path() / "rerun.log");
  EXPECT_NE(file_text(dir.path() / "rerun.log").find("resuming the study"), std::string::npos)
      << file_text(dir.path() / "rerun.log");
  EXPECT_EQ(exported(dir.path(), db, "cases").rows.size(), cases.rows.size());

  // Each design's exported aggregate is the weighted mean of its runs' objectives, summed
  // in scenario order as the study sums them (exact to a few ulps).
  const std::vector<std::string> objectives{"abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"};
  for (const auto& row : designs.rows) {
    const long design = std::stol(row.at("design_id"));
    auto runs = runs_of.at(design);
    std::sort(runs.begin(), runs.end(),
              [](auto* a, auto* b) { return std::stol(a->at("scenario")) < std::stol(b->at("scenario")); });
    EXPECT_EQ(std::stol(row.at("scenarios")), static_cast<long>(runs.size()));
    for (const std::string& name : objectives) {
      double sum = 0, weight = 0;
      for (const auto* run : runs) {
        const double w = std::stod(run->at("weight"));
        const double v = name == "abs_E_drag"  ? std::abs(std::stod(run->at("E_drag_J")))
                         : name == "abs_E_VIV" ? std::abs(std::stod(run->at("E_VIV_J")))
                                               : std::stod(run->at(name + "_m"));
        sum += w * v;
        weight += w;
      }
      const std::string column = name + (name.rfind("P2P", 0) == 0 ? "_m" : "_J");
      EXPECT_DOUBLE_EQ(std::stod(row.at(column)), sum / weight) << "design " << design << " " << name;
    }
  }

  // The front is the brute-force non-dominated set of the designs' aggregates.
  std::vector<std::pair<long, std::vector<double>>> points;
  for (const auto& row : designs.rows) {
    if (row.at("is_baseline") == "1") continue;
    std::vector<double> j;
    for (const std::string& name : objectives)
      j.push_back(std::stod(row.at(name + (name.rfind("P2P", 0) == 0 ? "_m" : "_J"))));
    points.emplace_back(std::stol(row.at("design_id")), j);
  }
  std::set<long> brute;
  for (const auto& [id, j] : points) {
    bool dominated = false;
    for (const auto& [other, k] : points) {
      bool no_worse = true, better = false;
      for (std::size_t m = 0; m < j.size(); ++m) {
        no_worse = no_worse && k[m] <= j[m];
        better = better || k[m] < j[m];
      }
      dominated = dominated || (other != id && no_worse && better);
    }
    if (!dominated) brute.insert(id);
  }
  std::set<long> on_front;
  for (const auto& row : front.rows) on_front.insert(std::stol(row.at("design_id")));
  EXPECT_EQ(on_front, brute);
  int selected = 0;
  for (const auto& row : front.rows) selected += row.at("selected") == "1";
  EXPECT_EQ(selected, 1);
}

TEST(RobustStudyProcess, KilledAndResumedItEndsAsAnUninterruptedRunDoes) {
  TempDir dir;
  const fs::path spec = write_spec(dir.path());

  // The uninterrupted run.
  const fs::path plain_dir = dir.path() / "plain";
  fs::create_directories(plain_dir);
  const fs::path plain = plain_dir / "study.db";
  ASSERT_EQ(run_vivfarm({"run", spec.string(), "--db", plain.string(), "--workers", "2"},
                        plain_dir / "run.log", kBound),
            0)
      << file_text(plain_dir / "run.log");

  // The same study, its coordinator killed at seeded moments.
  const fs::path killed_dir = dir.path() / "killed";
  fs::create_directories(killed_dir);
  const fs::path db = killed_dir / "study.db";
  ASSERT_EQ(
      run_vivfarm({"study", "create", spec.string(), "--db", db.string()}, killed_dir / "create.log", kBound),
      0)
      << file_text(killed_dir / "create.log");
  std::mt19937 rng(20261225);
  ChildProcess coordinator;
  const fs::path log = killed_dir / "coordinator.log";
  const std::string endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*", log);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  std::vector<ChildProcess> workers;
  for (int i = 0; i < 2; ++i)
    workers.emplace_back(
        std::vector<std::string>{"worker", "--connect", endpoint, "--jobs", "1", "--until-done"},
        killed_dir / ("worker" + std::to_string(i) + ".log"));
  int kills = 0;
  for (std::size_t target : {3u, 9u, 16u, 27u, 36u}) {
    // At a random moment after the target-th result: some land on a round's boundary.
    if (!wait_for(
            std::to_string(target) + " results in the study",
            [&] { return read_study(db).results.size() >= target; }, std::chrono::seconds(200),
            std::chrono::milliseconds(5)) ||
        !coordinator.running())
      break;
    // Not a wait for anything: the random delay is the test's own (the kill's moment).
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 200)(rng)));
    if (!coordinator.running()) break;
    coordinator.kill9();
    ++kills;
    ASSERT_FALSE(start_coordinator(coordinator, db, endpoint, log).empty()) << coordinator.log_text();
  }
  EXPECT_GE(kills, 3) << "the study ran too fast to be interrupted";
  auto code = coordinator.wait_for(kBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text();
  EXPECT_EQ(*code, 0) << coordinator.log_text();
  for (ChildProcess& w : workers) w.wait_for(std::chrono::seconds(30));

  EXPECT_EQ(machine_free(exported(killed_dir, db, "cases")),
            machine_free(exported(plain_dir, plain, "cases")));
  EXPECT_EQ(text_of(exported(killed_dir, db, "results")), text_of(exported(plain_dir, plain, "results")));
  EXPECT_EQ(text_of(exported(killed_dir, db, "pareto")), text_of(exported(plain_dir, plain, "pareto")));
  const nlohmann::json a = status_json(killed_dir, db), b = status_json(plain_dir, plain);
  EXPECT_EQ(a.at("selected"), b.at("selected"));
  EXPECT_EQ(a.at("robust").at("p_best"), b.at("robust").at("p_best"));
}

}  // namespace
}  // namespace vivfarm::farm_test
