// What the program says when a command cannot go on: the cause, not only its symptom.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tests/farm/child_process.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kBound = std::chrono::seconds(60);

TEST(CliMessages, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  TempDir dir;
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"--log-level", "warn", "simulat"}, log, kBound), 2);
  EXPECT_NE(file_text(log).find("unknown command 'simulat' (commands: simulate,"), std::string::npos)
      << file_text(log);
}

TEST(CliMessages, AnUnknownCommandOfAGroupIsNamedWithItsCommands) {
  TempDir dir;
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"study", "crate", "spec.toml"}, log, kBound), 2);
  EXPECT_NE(file_text(log).find("vivfarm study: unknown command 'crate' (commands: create;"),
            std::string::npos)
      << file_text(log);
  const fs::path log2 = dir.path() / "out2.txt";
  EXPECT_EQ(run_vivfarm({"case", "list"}, log2, kBound), 2);
  EXPECT_NE(file_text(log2).find("unknown command 'list' (commands: show, export, series;"),
            std::string::npos)
      << file_text(log2);
}

TEST(CliMessages, AnExportOrAStudyIntoAMissingFolderSaysTheFolderIsMissing) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const fs::path spec = dir.path() / "study.toml";
  const fs::path missing = dir.path() / "missing";
  const fs::path log = dir.path() / "out.txt";
  EXPECT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", (missing / "front.csv").string()},
                        log, kBound),
            1);
  EXPECT_NE(file_text(log).find("no folder " + missing.string()), std::string::npos) << file_text(log);
  const fs::path log2 = dir.path() / "out2.txt";
  EXPECT_EQ(
      run_vivfarm({"study", "create", spec.string(), "--db", (missing / "s.db").string()}, log2, kBound), 1);
  EXPECT_NE(file_text(log2).find("no folder " + missing.string()), std::string::npos) << file_text(log2);
}

TEST(CliMessages, RunOnAStudyAnotherCoordinatorServesSaysSo) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const fs::path spec = dir.path() / "study.toml";
  ChildProcess holder;
  const std::string endpoint =
      start_coordinator(holder, db, "tcp://127.0.0.1:*", dir.path() / "holder.log", false);
  ASSERT_FALSE(endpoint.empty()) << file_text(dir.path() / "holder.log");
  const fs::path log = dir.path() / "run.txt";
  EXPECT_EQ(run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "1"}, log, kBound), 1);
  EXPECT_NE(file_text(log).find("before listening: vivfarm coordinator: study database"), std::string::npos)
      << file_text(log);
  EXPECT_NE(file_text(log).find("already open for writing by another process"), std::string::npos)
      << file_text(log);
}

// Numbers are read in decimal, as the checks read them: CLI11's integer conversion took
// "010" as octal 8 (`case show 010` printed case 8) and "0x3" as hex, and strtod took hex
// floats and a leading blank.
TEST(CliMessages, NumbersAreReadInDecimal) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 10);  // cases 0..10
  int k = 0;
  for (const auto& [id, said] :
       {std::pair<std::string, std::string>{"010", "case 10: design"}, {"+3", "case 3: design"}}) {
    const fs::path log = dir.path() / ("show" + std::to_string(k++) + ".txt");
    ASSERT_EQ(run_vivfarm({"case", "show", "--db", db.string(), id}, log, kBound), 0)
        << id << ": " << file_text(log);
    EXPECT_NE(file_text(log).find(said), std::string::npos) << id << ": " << file_text(log);
  }
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"case", "show", "--db", db.string(), "0x3"},
        {"case", "show", "--db", db.string(), " 3"},
        {"case", "show", "--db", db.string(), "99999999999999999999"},
        // Through a double these were 0, 4 and 2^53: not what was typed.
        {"case", "show", "--db", db.string(), "1e-400"},
        {"case", "show", "--db", db.string(), "4.0000000000000001"},
        {"case", "show", "--db", db.string(), "3.0"},
        {"simulate", "--db", db.string(), "--case", "0x1"},
        {"run", (dir.path() / "study.toml").string(), "--db", db.string(), "--workers", "0x2"},
        {"simulate", (fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_baseline.dat").string(),
         "--t-end", "0x1p-3"}}) {
    const fs::path log = dir.path() / ("bad" + std::to_string(k++) + ".txt");
    EXPECT_EQ(run_vivfarm(bad, log, kBound), 2) << bad.back() << ": " << file_text(log);
    EXPECT_NE(file_text(log).find(": expected "), std::string::npos) << file_text(log);
  }
}

// Values a command could only misuse are refused, naming the option, exit 2 (bad input):
// each of these used to run on (a blank token let any worker in; a 1e-6 s limit became
// 1 ms; a timeout of 1e16 s overflowed to "no answer within -9223372036854775808 ms";
// -o=f.csv wrote "=f.csv") or failed later, exit 1.
TEST(CliMessages, ValuesACommandWouldMisuseAreRefusedByName) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const std::string spec = (dir.path() / "study.toml").string();
  const std::string deck = (fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_baseline.dat").string();
  const fs::path folder = dir.path() / "folder";
  fs::create_directories(folder);
  struct Refused {
    std::vector<std::string> args;
    std::string said;
  };
  const std::vector<Refused> cases = {
      {{"export", "pareto", "--db", db.string(), "-o=f.csv"}, "'=f.csv' begins with '='"},
      {{"export", "pareto", "--db", db.string(), "-o", ""},
       "--output: expected a CSV file name or -, got ''"},
      {{"study", "create", spec, "--db", folder.string(), "--force"},
       "is a folder; expected a database file name"},
      {{"coordinator", "--db", folder.string()}, "is a folder; expected a study database"},
      {{"run", spec, "--db", db.string(), "--log", folder.string()}, "is a folder; expected a log file name"},
      {{"coordinator", "--db", db.string(), "--case-wall-limit", "1e-6"},
       "--case-wall-limit: expected a number of seconds"},
      {{"status", "--connect", "tcp://127.0.0.1:1", "--timeout", "1e16"},
       "--timeout: expected a number of seconds > 0"},
      {{"simulate", deck, "--scheme", ""}, "--scheme: expected a scheme name"},
      {{"worker", "--connect", "tcp://127.0.0.1:1", "--name", ""}, "--name: expected a name"},
      {{"worker", "--connect", "tcp://*:5555"}, "--connect: expected tcp://HOST:PORT"},
  };
  int k = 0;
  for (const Refused& c : cases) {
    const fs::path log = dir.path() / ("out" + std::to_string(k++) + ".txt");
    EXPECT_EQ(run_vivfarm(c.args, log, kBound), 2)
        << c.args[0] << " " << c.args.back() << ": " << file_text(log);
    EXPECT_NE(file_text(log).find(c.said), std::string::npos) << file_text(log);
  }
  EXPECT_FALSE(fs::exists(dir.path() / "=f.csv"));
  // A VIVFARM_TOKEN of blanks (or a newline) was no token: refused by the coordinator and by run.
  for (const std::string blank : {"   ", "\n"}) {
    for (const std::string& command :
         {"coordinator --db " + db.string(), "run " + spec + " --db " + db.string()}) {
      const fs::path log = dir.path() / ("token" + std::to_string(k++) + ".txt");
      const int status = std::system(("VIVFARM_TOKEN='" + blank + "' " + std::string(VIVFARM_BIN) + " " +
                                      command + " > " + log.string() + " 2>&1")
                                         .c_str());
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << command << ": " << file_text(log);
      EXPECT_NE(file_text(log).find("VIVFARM_TOKEN holds only blanks"), std::string::npos) << file_text(log);
    }
  }
  // Accepted now: --log-level after the command, and a choice in any case.
  const fs::path log = dir.path() / "accepted.txt";
  EXPECT_EQ(
      run_vivfarm({"simulate", deck, "--t-end", "0.01", "--log-level", "warn", "--rod-moments", "MoorDyn"},
                  log, kBound),
      0)
      << file_text(log);
}

// ZeroMQ retries a connect to a host that does not resolve without a word; the worker says it
// once, then retries as for an absent coordinator (".invalid" never resolves: RFC 2606).
TEST(CliMessages, AWorkersHostThatDoesNotResolveIsNamed) {
  TempDir dir;
  const fs::path log = dir.path() / "worker.txt";
  ChildProcess worker({"worker", "--connect", "tcp://nosuchhost.invalid:5609"}, log);
  const std::string said = "the host 'nosuchhost.invalid' of tcp://nosuchhost.invalid:5609 does not resolve";
  // The look runs beside the worker, which gets ready meanwhile (a resolver that does not
  // answer held it, deaf to signals, for seconds).
  EXPECT_TRUE(wait_for(
      "the worker to say its host does not resolve, and to get ready",
      [&] {
        const std::string text = worker.log_text();
        return text.find(said) != std::string::npos &&
               text.find("ready on tcp://nosuchhost.invalid:5609") != std::string::npos;
      },
      std::chrono::seconds(30)))
      << worker.log_text();
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait_for(std::chrono::seconds(20)), std::optional<int>(0)) << worker.log_text();
}

// study create says whether the designs are mass matched (off is the spec's default, the
// paper always matches): a spec that leaves it out no longer passes without a word.
TEST(CliMessages, StudyCreateSaysWhetherTheDesignsAreMassMatched) {
  TempDir dir;
  const std::string matched = test_spec_text(TestStudyOptions{});
  std::string unmatched = matched;
  unmatched.erase(unmatched.find("mass_matching = true\n"), std::string("mass_matching = true\n").size());
  int k = 0;
  for (const auto& [text, said] :
       {std::pair<std::string, std::string>{matched, "mass     matched: every design weighs"},
        {unmatched, "mass     not matched: a design weighs the baseline plus its BNES"}}) {
    const fs::path spec = dir.path() / ("s" + std::to_string(k) + ".toml");
    std::ofstream(spec) << text;
    const fs::path log = dir.path() / ("create" + std::to_string(k++) + ".txt");
    ASSERT_EQ(run_vivfarm({"study", "create", spec.string(), "--db", spec.string() + ".db"}, log, kBound), 0)
        << file_text(log);
    EXPECT_NE(file_text(log).find(said), std::string::npos) << file_text(log);
  }
}

// An output named like an input the command reads is refused, bad input, and the input is
// left as it was: `export -o study.db` replaced the study with a CSV, exit 0.
TEST(CliMessages, AnOutputThatWouldOverwriteAnInputIsRefused) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  const fs::path spec = dir.path() / "study.toml";
  // A spec naming copies of the example deck and its current (a failing guard must not harm
  // the examples).
  const fs::path example = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  const fs::path deck = dir.path() / "cable_bnes3.dat", current = dir.path() / "current_profile_dynamic.txt";
  fs::copy_file(example, deck);
  fs::copy_file(example.parent_path() / "current_profile_dynamic.txt", current);
  const fs::path local_spec = dir.path() / "local.toml";
  std::string local_text = file_text(spec);
  local_text.replace(local_text.find(example.string()), example.string().size(), deck.filename().string());
  std::ofstream(local_spec) << local_text;
  const fs::path token = dir.path() / "token";
  std::ofstream(token) << "a-secret\n";
  const std::string db_text = file_text(db), spec_text = file_text(spec);
  const std::string deck_text = file_text(deck), current_text = file_text(current),
                    token_text = file_text(token);
  fs::create_symlink(db, dir.path() / "link.db");
  struct Refused {
    std::vector<std::string> args;
    std::string said;
  };
  const std::vector<Refused> cases = {
      {{"export", "pareto", "--db", db.string(), "-o", db.string()},
       "-o " + db.string() + " is the study database"},
      {{"export", "results", "--db", db.string(), "-o", (dir.path() / "link.db").string()},
       "is the study database"},
      {{"coordinator", "--db", db.string(), "--endpoint-file", db.string(), "--exit-when-done"},
       "--endpoint-file " + db.string() + " is the study database"},
      {{"run", spec.string(), "--db", db.string(), "--log", spec.string()},
       "--log " + spec.string() + " is the study spec"},
      {{"run", spec.string(), "--db", spec.string()}, "--db " + spec.string() + " is the study spec"},
      {{"study", "create", spec.string(), "--db", spec.string(), "--force"},
       "--db " + spec.string() + " is the study spec"},
      // The deck and current a spec names (its current beside the deck, by MoorDyn's name).
      {{"study", "create", local_spec.string(), "--db", deck.string(), "--force"},
       "--db " + deck.string() + " is the study's deck"},
      {{"run", local_spec.string(), "--db", db.string(), "--log", current.string()},
       "--log " + current.string() + " is the study's current file"},
      {{"coordinator", "--db", db.string(), "--token-file", token.string(), "--endpoint-file",
        token.string()},
       "--endpoint-file " + token.string() + " is the token file"},
  };
  int k = 0;
  for (const Refused& c : cases) {
    const fs::path log = dir.path() / ("out" + std::to_string(k++) + ".txt");
    EXPECT_EQ(run_vivfarm(c.args, log, kBound), 2) << c.args[0] << " " << c.args[1] << ": " << file_text(log);
    EXPECT_NE(file_text(log).find(c.said + " ("), std::string::npos) << file_text(log);
    EXPECT_EQ(file_text(db), db_text) << c.args[0] << " changed the database";
    EXPECT_EQ(file_text(spec), spec_text) << c.args[0] << " changed the spec";
    EXPECT_EQ(file_text(deck), deck_text) << c.args[0] << " changed the deck";
    EXPECT_EQ(file_text(current), current_text) << c.args[0] << " changed the current";
    EXPECT_EQ(file_text(token), token_text) << c.args[0] << " changed the token file";
  }
  // A relative name of a file that is not there yet (SQLite makes the -wal while it reads).
  const fs::path log = dir.path() / "wal.txt";
  const std::string in_dir = "cd " + dir.path().string() + " && " + VIVFARM_BIN + " export results --db " +
                             db.filename().string() + " -o ./" + db.filename().string() + "-wal > " +
                             log.string() + " 2>&1";
  const int status = std::system(in_dir.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << file_text(log);
  EXPECT_NE(file_text(log).find("is the study database's write-ahead log"), std::string::npos)
      << file_text(log);
  EXPECT_FALSE(fs::exists(dir.path() / (db.filename().string() + "-wal")));
}

}  // namespace
}  // namespace vivfarm::farm_test
