// `vivfarm simulate` as a process: with --json, stdout is one JSON object and
// log lines go to stderr; the exit codes say ok (0), bad input (2), diverged (3).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

const fs::path kExampleDeck =
    fs::path(VIVFARM_SOURCE_DIR) / "examples" / "decks" / "p1" / "cable_baseline.dat";

// The example bare-cable deck (and its current beside it) in `dir`, with the
// OPTIONS row `row` replaced by `with` (rows as the file writes them).
fs::path example_deck_with(const fs::path& dir, const std::string& row, const std::string& with) {
  std::string text = file_text(kExampleDeck);
  const std::size_t at = text.find(row);
  if (at == std::string::npos) throw std::logic_error("row not in the example deck: " + row);
  text.replace(at, row.size(), with);
  const fs::path deck = dir / "cable.dat";
  std::ofstream(deck) << text;
  fs::copy_file(kExampleDeck.parent_path() / "current_profile_dynamic.txt",
                dir / "current_profile_dynamic.txt", fs::copy_options::overwrite_existing);
  return deck;
}

struct Outcome {
  int code = -1;
  std::string out, err;
};

Outcome simulate(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "out.txt", err = dir / "err.txt";
  const std::string command =
      std::string(VIVFARM_BIN) + " simulate " + args + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(command.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = file_text(out);
  o.err = file_text(err);
  return o;
}

TEST(SimulateCommand, WithJsonStdoutIsOneJsonObjectWhenTheDeckWarns) {
  TempDir dir;
  // CFL beside dtM is ignored, with a warning at its row, 20 (as MoorDyn ignores it).
  const fs::path deck = example_deck_with(dir.path(), "0.0001   dtM\n", "0.0001   dtM\n0.5 CFL\n");
  const Outcome o = simulate(dir.path(), deck.string() + " --t-end 0.05 --window 0,0.05 --json");
  ASSERT_EQ(o.code, 0) << o.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(o.out)) << "stdout is not one JSON object:\n" << o.out;
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("dt"), 1e-4);
  EXPECT_EQ(j.at("P2P").size(), 3u);
  ASSERT_EQ(j.at("warnings").size(), 1u) << j.dump();
  const std::string warning = j.at("warnings")[0];
  EXPECT_NE(warning.find("cable.dat:20: option CFL is ignored"), std::string::npos) << warning;
  EXPECT_NE(o.err.find("option CFL is ignored"), std::string::npos) << o.err;  // logged on stderr
}

TEST(SimulateCommand, WithoutDtMTheDeckRunsAtMoorDynsCflStepAndThisCableDiverges) {
  TempDir dir;
  const fs::path deck = example_deck_with(dir.path(), "0.0001   dtM\n", "");
  const Outcome o = simulate(dir.path(), deck.string() + " --t-end 0.1 --window 0,0.1 --json");
  // MoorDyn's default CFL 0.5 times 2 pi (L/N) sqrt(w/EA) of the cable's segments (25.5 m in
  // 40, 4.73 kg/m, 9e6 N), shortened to whole steps in 0.1 s. RK4 at that step blows up within
  // 0.01 s, as MoorDyn does (docs/model-equations.md section 9).
  const double cfl_step = 0.5 * 2 * std::numbers::pi * (25.5 / 40) * std::sqrt(4.73 / 9e6);
  ASSERT_EQ(o.code, 3) << o.out << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("status"), "diverged");
  EXPECT_DOUBLE_EQ(j.at("dt").get<double>(), 0.1 / std::ceil(0.1 / cfl_step));
  EXPECT_LT(j.at("t_diverged").get<double>(), 0.01);
  EXPECT_NE(o.err.find("dtM is not given: the time step is MoorDyn's CFL step, CFL 0.5"), std::string::npos)
      << o.err;
}

TEST(SimulateCommand, ADeckSchemeVivfarmDoesNotStepIsBadInputAtItsLine) {
  TempDir dir;
  const fs::path deck = example_deck_with(dir.path(), "rk4      tScheme\n", "Midpoint25 tScheme\n");
  const Outcome o = simulate(dir.path(), deck.string() + " --t-end 0.05 --window 0,0.05");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("cable.dat:18: expected tScheme to be one that vivfarm steps"), std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("got 'Midpoint25'"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("cable.dat: " + dir.path().string()), std::string::npos)
      << "the path twice: " << o.err;
}

// Every item of --sensors and --window is a number: an empty one is bad input naming the
// option (CLI11's split dropped it, so "-5,,-19" ran two sensors, and "" ran one at z = 0).
TEST(SimulateCommand, ListsWithAnEmptyItemAreBadInput) {
  TempDir dir;
  for (const std::string bad : {"--sensors ''", "--sensors -5,,-19", "--sensors -5,-10,", "--window 0,,0.05",
                                "--window 0", "--window 0,0.01,0.05"}) {
    const Outcome o = simulate(dir.path(), kExampleDeck.string() + " --t-end 0.05 " + bad);
    EXPECT_EQ(o.code, 2) << bad << ": " << o.out << o.err;
    EXPECT_NE(o.err.find(bad.substr(0, bad.find(' ')) + ": expected"), std::string::npos) << o.err;
  }
  const Outcome o =
      simulate(dir.path(), kExampleDeck.string() + " --t-end 0.05 --window 0,0.05 --sensors -12 --json");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out).at("P2P").size(), 1u);
  // The forms a vector option took before stay: numbers apart, or the option repeated.
  for (const char* apart :
       {"--sensors -5 -12 --window 0 0.05", "--sensors -5 --sensors -12 --window 0,0.05"}) {
    const Outcome a = simulate(dir.path(), kExampleDeck.string() + " --t-end 0.05 --json " + apart);
    ASSERT_EQ(a.code, 0) << apart << ": " << a.err;
    const nlohmann::json j = nlohmann::json::parse(a.out);
    EXPECT_EQ(j.at("P2P").size(), 2u) << apart;
    EXPECT_EQ(j.at("window")[1], 0.05) << apart;
  }
}

// Options may come before DECK: a list option's words used to run on into DECK, so
// `--sensors -5,-10 DECK` was refused as a bad depth. Each form measures the same run as
// DECK given first.
TEST(SimulateCommand, ListOptionsBeforeTheDeckLeaveTheDeckAlone) {
  TempDir dir;
  const std::string deck = kExampleDeck.string();
  const Outcome first = simulate(dir.path(), deck + " --t-end 0.05 --json --sensors -5,-12 --window 0,0.05");
  ASSERT_EQ(first.code, 0) << first.err;
  const nlohmann::json expected = nlohmann::json::parse(first.out);
  for (const std::string& before :
       {"--sensors -5,-12 --window 0,0.05 " + deck, "--window 0,0.05 --sensors -5 -12 " + deck,
        "--sensors -5,-12 --window 0 0.05 " + deck, "--window 0 0.05 " + deck + " --sensors -5,-12"}) {
    const Outcome o = simulate(dir.path(), "--t-end 0.05 --json " + before);
    ASSERT_EQ(o.code, 0) << before << ": " << o.err;
    const nlohmann::json j = nlohmann::json::parse(o.out);
    EXPECT_EQ(j.at("P2P"), expected.at("P2P")) << before;
    EXPECT_EQ(j.at("E_VIV"), expected.at("E_VIV")) << before;
    EXPECT_EQ(j.at("window"), expected.at("window")) << before;
  }
  // A last word that is neither a number nor a file is still refused, naming what it was taken for.
  const Outcome missing =
      simulate(dir.path(), "--t-end 0.05 --sensors -5 " + (dir.path() / "none.dat").string());
  EXPECT_EQ(missing.code, 2) << missing.err;
  EXPECT_NE(missing.err.find("--sensors: '" + (dir.path() / "none.dat").string() +
                             "' is neither comma-separated finite numbers nor a DECK (File does not exist"),
            std::string::npos)
      << missing.err;
  const Outcome after = simulate(dir.path(), deck + " --t-end 0.05 --sensors -5 other");
  EXPECT_EQ(after.code, 2) << after.err;
  EXPECT_NE(after.err.find("--sensors: expected"), std::string::npos) << after.err;
}

// A stored case runs on the study's deck: a DECK beside --case, and --db or --case alone,
// are refused rather than ignored (--current beside --case runs it under that file, below).
TEST(SimulateCommand, OptionsThatAStoredCaseWouldIgnoreAreBadInput) {
  TempDir dir;
  const std::string db = (dir.path() / "any.db").string();
  std::ofstream(db) << "not opened: the arguments are refused first";
  const std::string deck = kExampleDeck.string();
  const std::string current = (kExampleDeck.parent_path() / "current_profile_dynamic.txt").string();
  for (const std::string& args : {"--db " + db + " " + deck, "--case 1 " + deck, "--db " + db + " --case -3",
                                  "--db " + db + " --case 1 --current " + current + " " + deck}) {
    const Outcome o = simulate(dir.path(), args);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_EQ(o.out, "") << args;
  }
}

// `vivfarm case export --db DB ID --out OUT`, and the simulate arguments it prints to run the
// case as the study does ("" when it failed or printed none; its output is in dir/export.txt).
std::string exported_command(const fs::path& dir, const std::string& db, int id, const fs::path& out) {
  const std::string said_file = (dir / "export.txt").string();
  const std::string command = std::string(VIVFARM_BIN) + " case export --db " + db + " " +
                              std::to_string(id) + " --out " + out.string() + " > " + said_file + " 2>&1";
  if (std::system(command.c_str()) != 0) return {};
  const std::string said = file_text(said_file);
  const std::string prefix = "run it as the study does: vivfarm simulate ";
  const std::size_t at = said.find(prefix);
  if (at == std::string::npos) return {};
  return said.substr(at + prefix.size(), said.find('\n', at) - at - prefix.size());
}

// A stored case re-runs alone to the bit: through --db/--case, and as the deck and current
// `case export` writes, run with the command it prints. --current beside --case runs it under
// another current, the same as that deck beside that current.
TEST(SimulateCommand, AStoredCaseRerunsAloneAndUnderAnotherCurrent) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 2;
  o.t_end = 0.05;
  const fs::path spec = write_test_spec(dir.path(), o);
  const std::string db = (dir.path() / "study.db").string();
  ASSERT_EQ(std::system((std::string(VIVFARM_BIN) + " run " + spec.string() + " --db " + db +
                         " --workers 1 > " + (dir.path() / "run.log").string() + " 2>&1")
                            .c_str()),
            0)
      << file_text(dir.path() / "run.log");
  auto reader = storage::StudyDb::open_read_only(db);
  ASSERT_TRUE(reader);
  const auto stored = reader->load_results();
  ASSERT_TRUE(stored);
  ASSERT_EQ(stored->size(), 3u);  // the baseline and 2 designs
  const storage::CaseResult& two = stored->back();
  ASSERT_EQ(two.case_id, 2);

  const Outcome again = simulate(dir.path(), "--db " + db + " --case 2 --json");
  ASSERT_EQ(again.code, 0) << again.err;
  const nlohmann::json j = nlohmann::json::parse(again.out);
  EXPECT_EQ(j.at("E_VIV").get<double>(), two.metrics.e_viv);
  EXPECT_EQ(j.at("E_drag").get<double>(), two.metrics.e_drag);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(j.at("P2P")[k].get<double>(), two.metrics.p2p[k]) << k;
  EXPECT_EQ(j.at("steps").get<std::int64_t>(), two.stats.steps);

  // case export: the deck and the study's current beside it, and the command that runs them.
  const fs::path out = dir.path() / "case2";
  const std::string exported = (dir.path() / "export.txt").string();
  const std::string printed = exported_command(dir.path(), db, 2, out);
  ASSERT_FALSE(printed.empty()) << file_text(exported);
  const Outcome alone = simulate(dir.path(), printed + " --json");
  ASSERT_EQ(alone.code, 0) << printed << ": " << alone.err;
  const nlohmann::json k = nlohmann::json::parse(alone.out);
  EXPECT_EQ(k.at("E_VIV").get<double>(), two.metrics.e_viv) << printed;
  EXPECT_EQ(k.at("P2P"), j.at("P2P")) << printed;
  // Again into the same folder: the same files, so it goes; a current there that holds
  // something else is not replaced (exit 2, bad input).
  const std::string again_export = std::string(VIVFARM_BIN) + " case export --db " + db + " 2 --out " +
                                   out.string() + " > " + exported + " 2>&1";
  EXPECT_EQ(std::system(again_export.c_str()), 0) << file_text(exported);
  std::ofstream(out / "current_profile_dynamic.txt") << "another current\n";
  const int refused = std::system(again_export.c_str());
  EXPECT_TRUE(WIFEXITED(refused) && WEXITSTATUS(refused) == 2) << file_text(exported);
  EXPECT_NE(file_text(exported).find("exists and holds something else"), std::string::npos)
      << file_text(exported);
  EXPECT_EQ(file_text(out / "current_profile_dynamic.txt"), "another current\n");

  // Under P2 (examples/decks/p2: Upeak 3 m/s against P1's 2): not the stored result, and
  // the same as the exported deck run beside the P2 file.
  const std::string p2 =
      (fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p2/current_profile_dynamic.txt").string();
  const Outcome under_p2 = simulate(dir.path(), "--db " + db + " --case 2 --json --current " + p2);
  ASSERT_EQ(under_p2.code, 0) << under_p2.err;
  const nlohmann::json m = nlohmann::json::parse(under_p2.out);
  EXPECT_NE(m.at("E_VIV").get<double>(), two.metrics.e_viv);
  ASSERT_EQ(m.at("warnings").size(), 1u) << m.dump();
  EXPECT_NE(m.at("warnings")[0].get<std::string>().find("case 2 runs under --current " + p2),
            std::string::npos);
  const Outcome beside_p2 = simulate(dir.path(), printed + " --json --current " + p2);
  ASSERT_EQ(beside_p2.code, 0) << beside_p2.err;
  EXPECT_EQ(nlohmann::json::parse(beside_p2.out).at("E_VIV"), m.at("E_VIV"));
}

// A rod's RodOutputs flags make no file (MoorDyn writes <deck>_Rod<n>.out): said, not dropped
// in silence. cable_bnes3.dat asks "pv" of its three rods.
// A spec's current_kind runs the study under a current whatever the deck's Currents says; the
// exported deck says that kind, so the printed command runs the case as the study does (it
// ran a Currents 0 deck with no current at all).
TEST(SimulateCommand, AnExportedCaseRunsUnderTheStudysCurrentKind) {
  TempDir dir;
  const fs::path example = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  std::string deck_text = file_text(example);
  deck_text.replace(deck_text.find("2        Currents"), 17, "0        Currents");
  std::ofstream(dir.path() / "nocurrent.dat") << deck_text;
  fs::copy_file(example.parent_path() / "current_profile_dynamic.txt",
                dir.path() / "current_profile_dynamic.txt");
  TestStudyOptions o;
  o.n_designs = 1;
  o.t_end = 0.05;
  std::string spec_text = test_spec_text(o);
  spec_text.replace(spec_text.find(example.string()), example.string().size(), "nocurrent.dat");
  spec_text.replace(spec_text.find("mass_matching = true\n"), 21, "mass_matching = true\ncurrent_kind = 2\n");
  const fs::path spec = dir.path() / "kind.toml";
  std::ofstream(spec) << spec_text;
  const std::string db = (dir.path() / "kind.db").string();
  const std::string made = (dir.path() / "made.txt").string();
  ASSERT_EQ(std::system((std::string(VIVFARM_BIN) + " study create " + spec.string() + " --db " + db + " > " +
                         made + " 2>&1")
                            .c_str()),
            0)
      << file_text(made);
  const Outcome stored = simulate(dir.path(), "--db " + db + " --case 1 --json");
  ASSERT_EQ(stored.code, 0) << stored.err;
  const std::string printed = exported_command(dir.path(), db, 1, dir.path() / "c1");
  ASSERT_FALSE(printed.empty()) << file_text(dir.path() / "export.txt");
  const Outcome alone = simulate(dir.path(), printed + " --json");
  ASSERT_EQ(alone.code, 0) << alone.err;
  const nlohmann::json a = nlohmann::json::parse(stored.out), b = nlohmann::json::parse(alone.out);
  EXPECT_GT(std::abs(a.at("E_VIV").get<double>()), 0.0);  // the current reached the run
  EXPECT_EQ(b.at("E_VIV"), a.at("E_VIV"));
  EXPECT_EQ(b.at("P2P"), a.at("P2P"));
}

TEST(SimulateCommand, RodOutputFlagsThatMakeNoFileAreSaid) {
  TempDir dir;
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  const Outcome o = simulate(dir.path(), deck.string() + " --t-end 0.01 --window 0,0.01 --json --out " +
                                             (dir.path() / "out").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  int said = 0;
  for (const auto& w : j.at("warnings"))
    said += w.get<std::string>().find("RodOutputs 'pv' make no file here") != std::string::npos;
  EXPECT_EQ(said, 3) << j.at("warnings").dump();
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "cable_bnes3.out"));
  // Without --out there are no files to miss, and nothing is said.
  const Outcome quiet = simulate(dir.path(), deck.string() + " --t-end 0.01 --window 0,0.01 --json");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.out.find("RodOutputs"), std::string::npos);
}

TEST(SimulateCommand, ACurrentFileGivenToADeckWithoutCurrentsIsAppliedWithAWarning) {
  TempDir dir;
  const fs::path deck = example_deck_with(dir.path(), "2        Currents\n", "0        Currents\n");
  const std::string current = (dir.path() / "current_profile_dynamic.txt").string();
  const Outcome o =
      simulate(dir.path(), deck.string() + " --t-end 0.05 --window 0,0.05 --json --current " + current);
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j.at("warnings").size(), 1u) << j.dump();
  EXPECT_NE(j.at("warnings")[0].get<std::string>().find("the deck's Currents is 0"), std::string::npos);
}

// A full disk (Linux's /dev/full refuses every write with ENOSPC): the results or files
// that did not reach it make the run a runtime failure, exit 1, rather than a success.
TEST(SimulateCommand, OutputThatCannotBeWrittenIsAFailure) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  TempDir dir;
  const std::string run =
      std::string(VIVFARM_BIN) + " simulate " + kExampleDeck.string() + " --t-end 0.05 --window 0,0.05";
  const fs::path err = dir.path() / "err.txt";
  int status = std::system((run + " --json > /dev/full 2> " + err.string()).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << file_text(err);
  EXPECT_NE(file_text(err).find("cannot write to standard output"), std::string::npos) << file_text(err);

  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  fs::create_symlink("/dev/full", out / "cable_baseline.out");  // the run's main .out file
  const Outcome o =
      simulate(dir.path(), kExampleDeck.string() + " --t-end 0.05 --window 0,0.05 --out " + out.string());
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(
      o.err.find("cannot write output file " + (out / "cable_baseline.out").string() + ": No space left"),
      std::string::npos)
      << o.err;
  EXPECT_NE(o.out.find("E_VIV"), std::string::npos) << "the results are still printed: " << o.out;
}

}  // namespace
}  // namespace vivfarm::farm_test
