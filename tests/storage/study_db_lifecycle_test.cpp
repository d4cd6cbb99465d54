// Creating, reopening and refusing study files: real SQLite files in a temp folder.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "storage/study_db.hpp"
#include "tests/storage/study_fixture.hpp"

namespace vivfarm::storage {
namespace {

using testing::sample_cases;
using testing::sample_definition;
using testing::TempDir;

Expected<StudyDb> open_as(const std::string& path, bool read_only) {
  return read_only ? StudyDb::open_read_only(path) : StudyDb::open(path);
}

bool mentions(const Error& e, const std::string& what) { return e.message.find(what) != std::string::npos; }

// Runs one statement on the file through the plain SQLite API (outside StudyDb).
void raw_exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

TEST(StudyDbLifecycle, CreateThenReopenGivesBackEverything) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  const study::StudyDefinition d = sample_definition();
  const auto cases = sample_cases(4);
  {
    auto db = StudyDb::create(path, d, cases, false);
    ASSERT_TRUE(db) << db.error().message;
    EXPECT_FALSE(db->read_only());
  }
  auto db = StudyDb::open(path);
  ASSERT_TRUE(db) << db.error().message;
  auto loaded = db->load_definition();
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->spec_text, d.spec_text);
  EXPECT_EQ(loaded->spec_name, d.spec_name);
  EXPECT_EQ(loaded->seed, d.seed);
  EXPECT_EQ(loaded->deck_text, d.deck_text);
  EXPECT_EQ(loaded->baseline_deck_text, d.baseline_deck_text);
  EXPECT_EQ(loaded->current_text, d.current_text);
  EXPECT_EQ(loaded->current_kind, 2);
  EXPECT_EQ(loaded->settings.t_end, d.settings.t_end);
  EXPECT_EQ(loaded->settings.dt, d.settings.dt);
  EXPECT_EQ(loaded->settings.scheme, d.settings.scheme);
  EXPECT_EQ(loaded->settings.sensor_z, d.settings.sensor_z);
  EXPECT_EQ(loaded->settings.window, d.settings.window);
  EXPECT_EQ(loaded->variable_names, d.variable_names);
  // Not given, so the default J names were stored.
  EXPECT_EQ(loaded->objective_names,
            (std::vector<std::string>{"abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"}));

  auto stored = db->load_cases();
  ASSERT_TRUE(stored) << stored.error().message;
  ASSERT_EQ(stored->size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = (*stored)[i];
    EXPECT_EQ(c.definition.id, cases[i].id);
    EXPECT_EQ(c.definition.is_baseline(), cases[i].is_baseline());
    EXPECT_EQ(c.definition.design, cases[i].design);  // every double to the bit
    EXPECT_EQ(c.definition.overrides, cases[i].overrides);
    EXPECT_EQ(c.state, CaseState::pending);
    EXPECT_EQ(c.attempts, 0);
  }
  auto counts = db->state_counts();
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->pending, 5);  // baseline + 4 designs
  EXPECT_EQ(counts->total(), 5);
}

TEST(StudyDbLifecycle, RefusesToOverwriteUnlessAsked) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(2), false)); }
  auto again = StudyDb::create(path, sample_definition(), sample_cases(7), false);
  ASSERT_FALSE(again);
  EXPECT_TRUE(mentions(again.error(), path)) << again.error().message;
  EXPECT_TRUE(mentions(again.error(), "already exists")) << again.error().message;
  {
    auto db = StudyDb::open(path);
    ASSERT_TRUE(db);
    EXPECT_EQ(db->state_counts()->total(), 3);  // the first study, untouched
  }
  auto replaced = StudyDb::create(path, sample_definition(), sample_cases(7), true);
  ASSERT_TRUE(replaced) << replaced.error().message;
  EXPECT_EQ(replaced->state_counts()->total(), 8);
}

TEST(StudyDbLifecycle, RefusesAnyFileThatExists) {
  TempDir dir;
  const std::string path = dir.file("notes.txt");
  std::ofstream(path) << "not a study\n";
  auto db = StudyDb::create(path, sample_definition(), sample_cases(1), false);
  ASSERT_FALSE(db);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "not a study");
}

TEST(StudyDbLifecycle, OneWriterAtATime) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  auto writer = StudyDb::create(path, sample_definition(), sample_cases(1), false);
  ASSERT_TRUE(writer);
  auto second = StudyDb::open(path);
  ASSERT_FALSE(second);
  EXPECT_TRUE(mentions(second.error(), "already open for writing")) << second.error().message;
  auto overwrite = StudyDb::create(path, sample_definition(), sample_cases(1), true);
  ASSERT_FALSE(overwrite);  // never replace a study under its running writer
  auto reader = StudyDb::open_read_only(path);
  EXPECT_TRUE(reader) << reader.error().message;  // readers are always welcome
  writer = Error{"closed"};                       // drop the writer
  EXPECT_TRUE(StudyDb::open(path)) << "the lock goes with the writer";
}

TEST(StudyDbLifecycle, OneWriterWhateverThePathToTheFile) {
  // A symbolic link to the database, or a path through another folder, is the same study:
  // a second writer by either is refused (two coordinators would compute every case twice).
  TempDir dir;
  const std::string path = dir.file("study.db");
  auto writer = StudyDb::create(path, sample_definition(), sample_cases(1), false);
  ASSERT_TRUE(writer);
  const std::string link = dir.file("link.db");
  std::filesystem::create_symlink(path, link);
  std::filesystem::create_directories(dir.file("sub"));
  for (const std::string& other : {link, dir.file("sub") + "/../study.db"}) {
    auto second = StudyDb::open(other);
    ASSERT_FALSE(second) << other;
    EXPECT_TRUE(mentions(second.error(), "already open for writing")) << second.error().message;
  }
}

TEST(StudyDbLifecycle, AMissingFolderIsNamed) {
  TempDir dir;
  const std::string path = dir.file("no_such_folder") + "/study.db";
  auto db = StudyDb::create(path, sample_definition(), sample_cases(1), false);
  ASSERT_FALSE(db);
  EXPECT_TRUE(mentions(db.error(), "no folder " + dir.file("no_such_folder"))) << db.error().message;
}

TEST(StudyDbLifecycle, ReadOnlyRefusesWrites) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(1), false)); }
  auto reader = StudyDb::open_read_only(path);
  ASSERT_TRUE(reader);
  EXPECT_TRUE(reader->read_only());
  EXPECT_FALSE(reader->mark_leased({1}, "w", 1));
  EXPECT_FALSE(reader->reset_leases());
  EXPECT_EQ(reader->load_case(1)->state, CaseState::pending);
}

TEST(StudyDbLifecycle, MissingFileIsNamed) {
  TempDir dir;
  const std::string path = dir.file("absent.db");
  for (bool read_only : {false, true}) {
    auto db = open_as(path, read_only);
    ASSERT_FALSE(db);
    EXPECT_TRUE(mentions(db.error(), path)) << db.error().message;
    EXPECT_TRUE(mentions(db.error(), "no such file")) << db.error().message;
  }
  EXPECT_FALSE(std::filesystem::exists(path));  // opening never creates a study
}

TEST(StudyDbLifecycle, UnknownSchemaVersionIsRefused) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(1), false)); }
  raw_exec(path, "PRAGMA user_version = 99");
  for (bool read_only : {false, true}) {
    auto db = open_as(path, read_only);
    ASSERT_FALSE(db);
    EXPECT_TRUE(mentions(db.error(), "schema version 99")) << db.error().message;
    EXPECT_TRUE(mentions(db.error(), "version " + std::to_string(kSchemaVersion))) << db.error().message;
  }
}

TEST(StudyDbLifecycle, ForeignSqliteFileIsRefused) {
  TempDir dir;
  const std::string path = dir.file("other.db");
  raw_exec(path, "CREATE TABLE t (x); PRAGMA application_id = 1234;");
  auto db = StudyDb::open(path);
  ASSERT_FALSE(db);
  EXPECT_TRUE(mentions(db.error(), "not a vivfarm study")) << db.error().message;
  EXPECT_TRUE(mentions(db.error(), "1234")) << db.error().message;
}

TEST(StudyDbLifecycle, NonSqliteFileGivesACleanError) {
  TempDir dir;
  const std::string path = dir.file("garbage.db");
  {
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>((i * 37) % 251));
  }
  for (bool read_only : {false, true}) {
    auto db = open_as(path, read_only);
    ASSERT_FALSE(db);
    EXPECT_TRUE(mentions(db.error(), path)) << db.error().message;
    EXPECT_TRUE(mentions(db.error(), "not a readable SQLite database")) << db.error().message;
  }
}

TEST(StudyDbLifecycle, CorruptPagesGiveAnErrorNotACrash) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(300), false)); }
  {
    // Keep the 100-byte header (so the file still claims to be SQLite) and
    // overwrite everything after the first page with garbage.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    for (int i = 0; i < 16384; ++i) f.put(static_cast<char>(0xA5));
  }
  auto db = StudyDb::open_read_only(path);
  if (db) {
    auto cases = db->load_cases();
    ASSERT_FALSE(cases);
    EXPECT_TRUE(mentions(cases.error(), path)) << cases.error().message;
  } else {
    EXPECT_TRUE(mentions(db.error(), path)) << db.error().message;
  }
}

TEST(StudyDbLifecycle, InvalidInputIsRefusedAndLeavesNoFile) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  auto cases = sample_cases(2);
  cases.push_back(cases[1]);  // case 1 twice
  auto dup = StudyDb::create(path, sample_definition(), cases, false);
  ASSERT_FALSE(dup);
  EXPECT_TRUE(mentions(dup.error(), "case 1 appears twice")) << dup.error().message;

  cases = sample_cases(2);
  cases[2].deck_ref = "neither";
  auto unknown_deck = StudyDb::create(path, sample_definition(), cases, false);
  ASSERT_FALSE(unknown_deck);
  EXPECT_TRUE(mentions(unknown_deck.error(), "case 2")) << unknown_deck.error().message;

  auto d = sample_definition();
  d.settings.sensor_z.clear();
  auto no_sensor = StudyDb::create(path, d, sample_cases(1), false);
  ASSERT_FALSE(no_sensor);
  EXPECT_TRUE(mentions(no_sensor.error(), "no sensor")) << no_sensor.error().message;

  d = sample_definition();
  d.objective_names = {"abs_E_drag", "abs_E_VIV", "P2P1"};  // three sensors need five
  auto objectives = StudyDb::create(path, d, sample_cases(1), false);
  ASSERT_FALSE(objectives);
  EXPECT_TRUE(mentions(objectives.error(), "expected 5 objective names")) << objectives.error().message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

// A scribbled stored design (the file edited or damaged outside vivfarm) is refused when
// the cases are read, naming the case: it is never read as a design without values.
TEST(StudyDbLifecycle, CorruptStoredDesignIsRefusedNamingTheCase) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(3), false)); }
  raw_exec(path, "UPDATE cases SET design_json = '{\"m1\": 0.3, \"m2' WHERE id = 2");
  auto db = StudyDb::open_read_only(path);
  ASSERT_TRUE(db) << db.error().message;
  auto cases = db->load_cases();
  ASSERT_FALSE(cases);
  EXPECT_TRUE(mentions(cases.error(), "case 2")) << cases.error().message;
  EXPECT_TRUE(mentions(cases.error(), "design values")) << cases.error().message;
}

TEST(StudyDbLifecycle, FileIsInWalMode) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(1), false)); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

}  // namespace
}  // namespace vivfarm::storage
