// A study database, a spec or a deck that is not what a command expects, or a machine that
// fails under it: each is reported as what it is, with the exit code docs/protocol.md gives
// (1 for a failure of the machine, 2 for bad input).
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

#include "tests/farm/child_process.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kBound = std::chrono::seconds(60);

// `vivfarm ARGS` run where no file may grow past 4 KiB, as on a full disk: a write past it
// fails with EFBIG (SIGXFSZ ignored). The log stays below the limit; the database's WAL
// index (32 KiB, made at the first read) does not fit.
int run_on_full_disk(const std::vector<std::string>& args, const fs::path& log) {
  ChildProcess child;
  child.with_limit(RLIMIT_FSIZE, 4096, 4096).ignoring(SIGXFSZ);
  child.start(args, log);
  const auto code = child.wait_for(kBound);
  return code ? *code : -1;
}

TEST(StudyFileFaults, ADiskFullAtOpenIsAnIoFailureNotBadInput) {
  // Before, `status --db` on a full disk said "cannot read: disk I/O error" and exited 2,
  // as for a file that is not a study.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  int k = 0;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"status", "--db", db.string()},
        std::vector<std::string>{"export", "results", "--db", db.string(), "-o", "-"},
        std::vector<std::string>{"export", "results", "--db", db.string(), "-o",
                                 (dir.path() / "r.csv").string()},
        std::vector<std::string>{"coordinator", "--db", db.string(), "--bind", "tcp://127.0.0.1:*"}}) {
    const fs::path log = dir.path() / ("out" + std::to_string(k++) + ".txt");
    EXPECT_EQ(run_on_full_disk(args, log), 1) << args[0] << ": " << file_text(log);
    EXPECT_NE(file_text(log).find("disk I/O error (File too large)"), std::string::npos) << file_text(log);
  }
}

// A study of `n_designs` designs run to its end by `vivfarm run` (one worker); its path.
fs::path finished_study(const fs::path& dir, int n_designs) {
  const fs::path db = stored_study(dir, n_designs);
  const fs::path log = dir / "run.txt";
  EXPECT_EQ(
      run_vivfarm({"run", (dir / "study.toml").string(), "--db", db.string(), "--workers", "1"}, log, kBound),
      0)
      << file_text(log);
  return db;
}

// Runs `sql` on the study file, as another program (or a scribble on the disk) would.
void scribble(const fs::path& db, const std::string& sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  char* why = nullptr;
  EXPECT_EQ(sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, &why), SQLITE_OK) << (why ? why : "");
  sqlite3_free(why);
  sqlite3_close(handle);
}

TEST(StudyFileFaults, AnExportOfAStudyWithACorruptStoredDesignIsRefusedNamingTheCase) {
  // Before, a stored design whose names were scribbled on was exported with empty design
  // columns, and the export exited 0.
  TempDir dir;
  const fs::path db = finished_study(dir.path(), 3);
  scribble(db, "UPDATE cases SET design_json = replace(design_json, '\"M2\"', '\"M@\"') WHERE id = 2");
  for (const char* kind : {"results", "pareto"}) {
    const fs::path log = dir.path() / (std::string(kind) + ".txt");
    EXPECT_EQ(run_vivfarm({"export", kind, "--db", db.string(), "-o", (dir.path() / "out.csv").string()}, log,
                          kBound),
              1)
        << file_text(log);
    EXPECT_NE(file_text(log).find("case 2: its stored design names {EA1, EA2, EA3, M1, M3, M@}"),
              std::string::npos)
        << file_text(log);
    EXPECT_FALSE(fs::exists(dir.path() / "out.csv"));
  }
}

// `vivfarm ARGS` with its output in `log`, as a user who may not write the study's folder:
// as root (who may write any folder) the program runs as nobody.
int run_as_reader(const std::vector<std::string>& args, const fs::path& log) {
  std::string command = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  command += std::string("'") + VIVFARM_BIN + "'";
  for (const std::string& a : args) command += " '" + a + "'";
  command += " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(StudyFileFaults, AFinishedStudyOnReadOnlyMediaIsRead) {
  // Before, `status --db` and `export` on a folder they could not write said "unable to
  // open database file": SQLite could not make the WAL index beside the study.
  TempDir dir;
  const fs::path db = finished_study(dir.path(), 3);
  const fs::path shelf = dir.path() / "shelf";
  fs::create_directory(shelf);
  // Copied as a folder is: with the empty -wal its last reader leaves, if it is there.
  fs::copy_file(db, shelf / "study.db");
  if (fs::exists(db.string() + "-wal")) {
    ASSERT_EQ(fs::file_size(db.string() + "-wal"), 0u) << "every commit of a finished study is in the file";
    fs::copy_file(db.string() + "-wal", shelf / "study.db-wal");
  }
  fs::permissions(dir.path(), fs::perms(0755));
  fs::permissions(shelf / "study.db", fs::perms(0444));
  fs::permissions(shelf, fs::perms(0555));
  const fs::path out = dir.path() / "out";
  fs::create_directory(out);
  fs::permissions(out, fs::perms(0777));
  EXPECT_EQ(run_as_reader({"status", "--db", (shelf / "study.db").string()}, out / "status.txt"), 0)
      << file_text(out / "status.txt");
  EXPECT_NE(file_text(out / "status.txt").find("4 total: 4 done"), std::string::npos)
      << file_text(out / "status.txt");
  EXPECT_EQ(
      run_as_reader({"export", "results", "--db", (shelf / "study.db").string(), "-o", "-"}, out / "ro.csv"),
      0)
      << file_text(out / "ro.csv");
  // The same rows as from the study where it was made.
  const fs::path log = dir.path() / "rw.txt";
  EXPECT_EQ(run_vivfarm({"export", "results", "--db", db.string(), "-o", (dir.path() / "rw.csv").string()},
                        log, kBound),
            0)
      << file_text(log);
  EXPECT_EQ(file_text(out / "ro.csv"), file_text(dir.path() / "rw.csv"));
  EXPECT_FALSE(fs::exists(shelf / "study.db-shm"));
  fs::permissions(shelf, fs::perms(0755));  // for the clean-up
}

// The test spec with its name line replaced by `name_line` (TOML source text).
fs::path spec_named(const fs::path& dir, const std::string& name_line) {
  std::string text = test_spec_text(TestStudyOptions{});
  text.replace(0, text.find('\n'), name_line);
  const fs::path spec = dir / "named.toml";
  std::ofstream(spec, std::ios::binary) << text;
  return spec;
}

TEST(StudyFileFaults, AStudyNameThatIsNotOneShortLineOfTextIsRefused) {
  TempDir dir;
  const fs::path db = dir.path() / "s.db";
  // Before, "\u0000" cut the name at it, invalid UTF-8 was stored, and a 20 MB name was
  // echoed whole in the summary.
  const std::string huge(20u << 20, 'n');
  const struct {
    std::string line, says;
  } names[] = {{"name = \"farm\\u0000hidden\"", "byte 5 is control character 0 (NUL, \\u0000)"},
               {"name = \"farm\xff\xfe\"", "invalid utf-8"},  // the TOML reader's refusal
               {"name = \"" + huge + "\"",
                "must be at most 200 bytes; it has 20971520 ('" + huge.substr(0, 40) + "...')"},
               {"name = \"two\\nlines\"", "byte 4 is control character 10"}};
  int k = 0;
  for (const auto& [line, says] : names) {
    const fs::path log = dir.path() / ("create" + std::to_string(k++) + ".txt");
    EXPECT_EQ(run_vivfarm({"study", "create", spec_named(dir.path(), line).string(), "--db", db.string()},
                          log, kBound),
              2);
    EXPECT_NE(file_text(log).find(says), std::string::npos) << file_text(log).substr(0, 2000);
    EXPECT_LT(file_text(log).size(), std::size_t{4096});
    EXPECT_FALSE(fs::exists(db));
  }
  // A name of any language is still a name.
  const fs::path log = dir.path() / "create-ok.txt";
  EXPECT_EQ(run_vivfarm({"study", "create", spec_named(dir.path(), "name = \"étude ケーブル\"").string(),
                         "--db", db.string()},
                        log, kBound),
            0)
      << file_text(log);
}

TEST(StudyFileFaults, ADeviceOrAFolderWhereAFileIsExpectedIsCalledWhatItIs) {
  // Before, a deck of /dev/null and a database that is a folder were "no such file".
  TempDir dir;
  std::string text = test_spec_text(TestStudyOptions{});
  const std::size_t deck = text.find("deck = ");
  text.replace(deck, text.find('\n', deck) - deck, "deck = \"/dev/null\"");
  std::ofstream(dir.path() / "null.toml") << text;
  const fs::path log = dir.path() / "create.txt";
  EXPECT_EQ(run_vivfarm({"study", "create", (dir.path() / "null.toml").string(), "--db",
                         (dir.path() / "s.db").string()},
                        log, kBound),
            2);
  EXPECT_NE(file_text(log).find("/dev/null: is a character device (as /dev/null is), not a file"),
            std::string::npos)
      << file_text(log);
  const fs::path folder = dir.path() / "folder.db";
  fs::create_directory(folder);
  int k = 0;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"status", "--db", folder.string()},
        std::vector<std::string>{"export", "results", "--db", folder.string(), "-o", "-"},
        std::vector<std::string>{"coordinator", "--db", folder.string()}}) {
    const fs::path out = dir.path() / ("folder" + std::to_string(k++) + ".txt");
    EXPECT_EQ(run_vivfarm(args, out, kBound), 2) << file_text(out);
    EXPECT_NE(file_text(out).find(folder.string()), std::string::npos) << file_text(out);
    EXPECT_NE(file_text(out).find("is a folder"), std::string::npos) << file_text(out);
  }
}

}  // namespace
}  // namespace vivfarm::farm_test
