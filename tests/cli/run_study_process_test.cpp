// A whole study through `vivfarm run` (a coordinator and two workers as
// child processes), checked through the exports and the database.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "tests/farm/child_process.hpp"
#include "tests/farm/csv_table.hpp"
#include "tests/farm/farm_checks.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kRunBound = std::chrono::seconds(240);
constexpr auto kQuickBound = std::chrono::seconds(60);

// J of a results/pareto row from its raw columns (docs/storage.md, "Export").
ObjectiveVector row_objectives(const std::map<std::string, std::string>& row) {
  ObjectiveVector j{std::abs(cell_number(row, "E_drag_J")), std::abs(cell_number(row, "E_VIV_J"))};
  for (int k = 1; row.count("P2P" + std::to_string(k) + "_m") != 0; ++k)
    j.push_back(cell_number(row, "P2P" + std::to_string(k) + "_m"));
  return j;
}

TEST(RunStudyProcess, EveryCaseDoneOnceAndTheExportedFrontIsTheBruteForceFront) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 12;
  const fs::path spec = write_test_spec(dir.path(), options);
  const fs::path db = dir.path() / "study.db";
  const fs::path log = dir.path() / "run.log";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "2"}, log);
  auto code = run.wait_for(kRunBound);
  ASSERT_TRUE(code.has_value()) << "vivfarm run did not finish within the bound\n" << run.log_text();
  ASSERT_EQ(*code, 0) << run.log_text();
  EXPECT_NE(run.log_text().find("Pareto front:"), std::string::npos) << run.log_text();

  const fs::path results_csv = dir.path() / "results.csv";
  const fs::path front_csv = dir.path() / "front.csv";
  ASSERT_EQ(run_vivfarm({"export", "results", "--db", db.string(), "-o", results_csv.string()},
                        dir.path() / "export.log", kQuickBound),
            0);
  ASSERT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", front_csv.string()},
                        dir.path() / "export.log", kQuickBound),
            0);
  const CsvTable results = read_csv(results_csv);
  const CsvTable front = read_csv(front_csv);

  // The baseline and 12 designs, each done, each leased exactly once (no fault here).
  const std::size_t cases = static_cast<std::size_t>(options.n_designs) + 1;
  ASSERT_EQ(results.rows.size(), cases);
  std::set<long> ids;
  std::vector<std::pair<std::int64_t, ObjectiveVector>> designs;
  ObjectiveVector baseline;
  for (const auto& row : results.rows) {
    const long id = std::stol(row.at("case_id"));
    EXPECT_TRUE(ids.insert(id).second) << "case " << id << " exported twice";
    EXPECT_EQ(row.at("status"), "done") << "case " << id;
    EXPECT_EQ(row.at("attempts"), "1") << "case " << id;
    if (row.at("is_baseline") == "1") {
      baseline = row_objectives(row);
    } else {
      designs.emplace_back(id, row_objectives(row));
    }
  }
  EXPECT_EQ(*ids.begin(), 0);
  EXPECT_EQ(*ids.rbegin(), options.n_designs);

  std::set<std::int64_t> expected;
  for (const auto& [id, j] : designs) {
    bool dominated = false;
    for (const auto& [other, k] : designs) dominated = dominated || brute_dominates(k, j);
    if (!dominated) expected.insert(id);
  }
  std::set<std::int64_t> exported;
  std::int64_t selected = -1;
  for (const auto& row : front.rows) {
    exported.insert(std::stol(row.at("case_id")));
    if (row.at("selected") == "1") selected = std::stol(row.at("case_id"));
  }
  EXPECT_EQ(exported, expected);
  ASSERT_FALSE(expected.empty());

  // The selected design: the front member nearest the origin once each
  // objective is divided by the baseline's (docs/model-equations.md section 6).
  std::int64_t nearest = -1;
  double best = INFINITY;
  for (const auto& [id, j] : designs) {
    if (expected.count(id) == 0) continue;
    double norm = 0;
    for (std::size_t k = 0; k < j.size(); ++k) norm += std::pow(j[k] / baseline[k], 2);
    if (norm < best) best = norm, nearest = id;
  }
  EXPECT_EQ(selected, nearest);
  // run's summary names it with its norm and the next member's (the same brute force).
  double next = INFINITY;
  std::int64_t next_id = -1;
  for (const auto& [id, j] : designs) {
    if (expected.count(id) == 0 || id == nearest) continue;
    double norm = 0;
    for (std::size_t k = 0; k < j.size(); ++k) norm += std::pow(j[k] / baseline[k], 2);
    if (norm < next) next = norm, next_id = id;
  }
  char said[200];
  std::snprintf(said, sizeof said,
                "selected design (* above): case %lld, its objectives over the baseline's of norm %.5g",
                static_cast<long long>(nearest), std::sqrt(best));
  EXPECT_NE(run.log_text().find(said), std::string::npos) << said << "\n" << run.log_text();
  if (next_id >= 0) {
    std::snprintf(said, sizeof said, "; next case %lld at %.5g", static_cast<long long>(next_id),
                  std::sqrt(next));
    EXPECT_NE(run.log_text().find(said), std::string::npos) << said << "\n" << run.log_text();
  }

  // --deck-fields: each front member's derived damping is the spec's rule of its EA
  // (farm_study.hpp: BA = max(EA/1e6, 300)), and its masses are its design values.
  const fs::path fields_csv = dir.path() / "fields.csv";
  ASSERT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", fields_csv.string(), "--deck-fields"},
                        dir.path() / "export.log", kQuickBound),
            0);
  const CsvTable fields = read_csv(fields_csv);
  ASSERT_EQ(fields.rows.size(), front.rows.size());
  for (const auto& row : fields.rows) {
    for (int k = 1; k <= 3; ++k) {
      const std::string n = std::to_string(k);
      EXPECT_EQ(cell_number(row, "line_type.bungee" + n + ".BA"),
                std::max(cell_number(row, "EA" + n) / 1e6, 300.0))
          << "case " << row.at("case_id");
      EXPECT_EQ(cell_number(row, "point." + std::to_string(k + 2) + ".mass"), cell_number(row, "M" + n));
    }
    EXPECT_LT(cell_number(row, "line_type.cable.mass_per_length"), 4.73);  // matched: lighter than the deck's
  }

  // Running the finished study again resumes it and changes nothing.
  ASSERT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "1"},
                        dir.path() / "rerun.log", kQuickBound),
            0);
  auto reader = storage::StudyDb::open_read_only(db.string());
  ASSERT_TRUE(reader);
  auto counts = reader->state_counts();
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->done, static_cast<std::int64_t>(cases));
  EXPECT_EQ(reader->load_results()->size(), cases);
}

TEST(RunStudyProcess, RunRefusesADatabaseHoldingAnotherStudy) {
  TempDir dir;
  TestStudyOptions first;
  first.n_designs = 2;
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), first), db);
  TestStudyOptions other = first;
  other.seed = first.seed + 1;
  const fs::path other_spec = dir.path() / "other.toml";
  std::ofstream(other_spec) << test_spec_text(other);
  // Exit code 2: bad input (docs/protocol.md, "Exit codes").
  EXPECT_EQ(run_vivfarm({"run", other_spec.string(), "--db", db.string(), "--workers", "1"},
                        dir.path() / "run.log", kQuickBound),
            2);
  EXPECT_NE(file_text(dir.path() / "run.log").find("the seed and the cases of"), std::string::npos)
      << file_text(dir.path() / "run.log");
}

// The stored study is compared with the spec built again, not with its text: a comment
// resumes it; the same text naming a deck that changed on disk does not.
TEST(RunStudyProcess, RunResumesASpecThatDiffersOnlyInCommentsAndRefusesAChangedDeck) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 2;
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), o), db);
  const fs::path commented = dir.path() / "commented.toml";
  std::ofstream(commented) << "# the same study, annotated\n" << test_spec_text(o) << "# end\n";
  EXPECT_EQ(run_vivfarm({"run", commented.string(), "--db", db.string(), "--workers", "1"},
                        dir.path() / "run.log", kQuickBound),
            0)
      << file_text(dir.path() / "run.log");
  EXPECT_NE(file_text(dir.path() / "run.log").find("resuming the study in"), std::string::npos);

  // The same spec text, naming a copy of the deck in which one line type's EA changed.
  const fs::path deck_dir = dir.path() / "deck";
  fs::create_directories(deck_dir);
  const fs::path example = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1";
  fs::copy_file(example / "current_profile_dynamic.txt", deck_dir / "current_profile_dynamic.txt");
  std::string deck = file_text(example / "cable_bnes3.dat");
  std::string spec = test_spec_text(o);
  spec.replace(spec.find(example.string()), example.string().size(), deck_dir.string());
  const fs::path moved_spec = dir.path() / "moved.toml";
  std::ofstream(moved_spec) << spec;
  std::ofstream(deck_dir / "cable_bnes3.dat") << deck;
  const fs::path db2 = dir.path() / "study2.db";
  create_study_db(moved_spec, db2);
  const std::string ea = " 9e6 ";  // the cable's EA as the example deck writes it
  ASSERT_NE(deck.find(ea), std::string::npos);
  deck.replace(deck.find(ea), ea.size(), " 9.1e6 ");
  std::ofstream(deck_dir / "cable_bnes3.dat") << deck;
  EXPECT_EQ(run_vivfarm({"run", moved_spec.string(), "--db", db2.string(), "--workers", "1"},
                        dir.path() / "run2.log", kQuickBound),
            2);
  EXPECT_NE(file_text(dir.path() / "run2.log").find("the study deck"), std::string::npos)
      << file_text(dir.path() / "run2.log");
  EXPECT_NE(file_text(dir.path() / "run2.log").find("(the files it names changed)"), std::string::npos);

  // A deck that no longer reads (EA < 0) is a change too, not a reason to resume as stored.
  deck.replace(deck.find(" 9.1e6 "), 7, " -9e6 ");
  std::ofstream(deck_dir / "cable_bnes3.dat") << deck;
  EXPECT_EQ(run_vivfarm({"run", moved_spec.string(), "--db", db2.string(), "--workers", "1"},
                        dir.path() / "run3.log", kQuickBound),
            2)
      << file_text(dir.path() / "run3.log");
  // A changed deck with its current gone is still a changed deck.
  deck.replace(deck.find(" -9e6 "), 6, " 9.1e6 ");
  std::ofstream(deck_dir / "cable_bnes3.dat") << deck;
  fs::remove(deck_dir / "current_profile_dynamic.txt");
  EXPECT_EQ(run_vivfarm({"run", moved_spec.string(), "--db", db2.string(), "--workers", "1"},
                        dir.path() / "run3b.log", kQuickBound),
            2)
      << file_text(dir.path() / "run3b.log");
  EXPECT_NE(file_text(dir.path() / "run3b.log").find("cable_bnes3.dat changed since the study was created"),
            std::string::npos)
      << file_text(dir.path() / "run3b.log");
  // A deck that is gone is not needed: the stored study is complete without it.
  fs::remove(deck_dir / "cable_bnes3.dat");
  EXPECT_EQ(run_vivfarm({"run", moved_spec.string(), "--db", db2.string(), "--workers", "1"},
                        dir.path() / "run4.log", kQuickBound),
            0)
      << file_text(dir.path() / "run4.log");
  EXPECT_NE(file_text(dir.path() / "run4.log").find("cable_bnes3.dat is gone; resuming the study as stored"),
            std::string::npos)
      << file_text(dir.path() / "run4.log");
}

TEST(RunStudyProcess, AStudyStoredWithAnotherSpellingOfItsTargetsResumes) {
  // Before targets were stored in one spelling, a spec's "line_type.bungee1.ba" was stored as
  // written; the spec built again now says "...BA". The same study, so run resumes it.
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 2;
  const fs::path spec = write_test_spec(dir.path(), o);
  auto built = study::create_study(spec);
  ASSERT_TRUE(built) << built.error().message;
  std::vector<study::CaseDef> cases = built->cases;
  int respelled = 0;
  for (auto& c : cases) {
    for (auto& [path, value] : c.overrides) {
      if (path == "line_type.bungee1.BA") {
        path = "line_type.bungee1.ba";
        ++respelled;
      }
    }
  }
  ASSERT_EQ(respelled, o.n_designs);  // every design derives bungee1's BA
  const fs::path db = dir.path() / "study.db";
  ASSERT_TRUE(storage::StudyDb::create(db.string(), built->definition, cases, false));
  EXPECT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "1"}, dir.path() / "run.log",
                        kQuickBound),
            0)
      << file_text(dir.path() / "run.log");
  EXPECT_NE(file_text(dir.path() / "run.log").find("resuming the study in"), std::string::npos);
}

TEST(RunStudyProcess, StatusJsonOfADatabaseWhosePathIsNotUtf8IsStillJson) {
  // A file name is bytes; JSON is UTF-8. The path is written with U+FFFD for what does not
  // decode (the program aborted on an uncaught exception, exit 134).
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1, "bad\xff.db");
  const fs::path out = dir.path() / "status.json";
  ASSERT_EQ(run_vivfarm({"status", "--db", db.string(), "--json"}, out, kQuickBound), 0) << file_text(out);
  const std::string text = file_text(out);
  EXPECT_NE(text.find("\"db\": \""), std::string::npos) << text;
  EXPECT_NE(text.find("bad\xef\xbf\xbd.db"), std::string::npos) << text;  // U+FFFD in UTF-8
}

// status --db says what every case runs with (the P2P columns are these sensors over this
// window): farm_study.hpp's defaults, t_end 0.01 s, auto, sensors -5 -10 -19 m.
TEST(RunStudyProcess, StatusOfADatabaseGivesTheStudysSettings) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const fs::path out = dir.path() / "status.txt";
  ASSERT_EQ(run_vivfarm({"status", "--db", db.string()}, out, kQuickBound), 0) << file_text(out);
  EXPECT_NE(file_text(out).find(
                "  run       t_end 0.01 s, scheme auto, P2P1..3 at z -5 -10 -19 m over [0, 0.01] s"),
            std::string::npos)
      << file_text(out);
  const fs::path json_out = dir.path() / "status.json";
  ASSERT_EQ(run_vivfarm({"status", "--db", db.string(), "--json"}, json_out, kQuickBound), 0);
  const std::string text = file_text(json_out);
  EXPECT_NE(text.find("\"settings\": {"), std::string::npos) << text;
  EXPECT_NE(text.find("\"scheme\": \"auto\""), std::string::npos) << text;
}

TEST(RunStudyProcess, ACompleteStudyWhoseBaselineFailedExitsOne) {
  // RK4 at 1e-2 s on the example cable, whose Jacobian's spectral radius is about 8,600 1/s
  // (docs/solver-model.md, "The auto scheme"): h rho is about 86, far past RK4's real-axis
  // limit of 2.785, so the baseline and every design diverge within a few steps.
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 2;
  options.t_end = 0.05;
  options.scheme = "rk4";
  options.dt = 0.01;
  const fs::path spec = write_test_spec(dir.path(), options);
  const fs::path db = dir.path() / "study.db";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "1"}, dir.path() / "run.log");
  auto code = run.wait_for(kRunBound);
  ASSERT_TRUE(code.has_value()) << run.log_text();
  EXPECT_EQ(*code, 1) << run.log_text();
  EXPECT_NE(run.log_text().find("its baseline failed"), std::string::npos) << run.log_text();
  EXPECT_FALSE(fs::exists(db.string() + ".endpoint")) << "the endpoint of a coordinator that is gone";
  auto reader = storage::StudyDb::open_read_only(db.string());
  ASSERT_TRUE(reader);
  auto counts = reader->state_counts();
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->failed, 3);
}

}  // namespace
}  // namespace vivfarm::farm_test
