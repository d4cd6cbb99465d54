// `vivfarm --version` says the version that project(vivfarm VERSION ...) declares, once,
// in the top-level CMakeLists.txt, and the git revision the program was built from; the
// study databases the program creates are stamped with the same version.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cctype>
#include <cstdlib>
#include <string>

#include "tests/farm/child_process.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kBound = std::chrono::seconds(60);

// The version as the top-level CMakeLists.txt declares it, digits and dots ("" if it
// cannot be read). (No <regex>: GCC 12 warns inside it under the sanitizers.)
std::string declared_version() {
  const std::string text = file_text(fs::path(VIVFARM_SOURCE_DIR) / "CMakeLists.txt");
  const std::string key = "project(vivfarm VERSION ";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return "";
  std::size_t end = at + key.size();
  while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.')) {
    ++end;
  }
  return text.substr(at + key.size(), end - at - key.size());
}

bool is_hex_hash(const std::string& s) {
  if (s.size() < 7 || s.size() > 40) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c)) && (c < 'a' || c > 'f')) return false;
  }
  return true;
}

// The created_by stamp of a study database ("" if it cannot be read).
std::string created_by(const fs::path& db) {
  sqlite3* connection = nullptr;
  std::string stamp;
  if (sqlite3_open_v2(db.c_str(), &connection, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(connection, "SELECT created_by FROM study", -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr) {
      stamp = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    }
    sqlite3_finalize(stmt);
  }
  sqlite3_close(connection);
  return stamp;
}

TEST(Version, TheProgramSaysTheDeclaredVersionAndTheCommitItWasBuiltFrom) {
  const std::string version = declared_version();
  ASSERT_FALSE(version.empty()) << "no project(vivfarm VERSION x.y.z) in " VIVFARM_SOURCE_DIR
                                   "/CMakeLists.txt";
  TempDir dir;
  const fs::path log = dir.path() / "out.txt";
  ASSERT_EQ(run_vivfarm({"--version"}, log, kBound), 0) << file_text(log);
  const std::string said = file_text(log);
  const std::string head = "vivfarm " + version + " (git ";
  ASSERT_EQ(said.rfind(head, 0), 0u) << said;
  ASSERT_GE(said.size(), head.size() + 2) << said;
  ASSERT_EQ(said.substr(said.size() - 2), ")\n") << said;
  const std::string revision = said.substr(head.size(), said.size() - head.size() - 2);
  if (!fs::exists(fs::path(VIVFARM_SOURCE_DIR) / ".git")) {
    EXPECT_EQ(revision, "unknown");
    return;
  }
  // `git describe --always --dirty`: HASH, or TAG-N-gHASH, and -dirty for local changes.
  std::string hash = revision;
  const std::string dirty = "-dirty";
  if (hash.size() > dirty.size() && hash.compare(hash.size() - dirty.size(), dirty.size(), dirty) == 0) {
    hash.resize(hash.size() - dirty.size());
  }
  if (const std::size_t g = hash.rfind("-g"); g != std::string::npos) hash = hash.substr(g + 2);
  ASSERT_TRUE(is_hex_hash(hash)) << "revision '" << revision << "' names no commit hash";
  const std::string is_commit = "git -C '" VIVFARM_SOURCE_DIR "' cat-file -e '" + hash + "^{commit}'";
  EXPECT_EQ(std::system(is_commit.c_str()), 0) << hash << " is not a commit of " VIVFARM_SOURCE_DIR;
}

TEST(Version, AStudyTheProgramCreatesIsStampedWithTheSameVersion) {
  TempDir dir;
  TestStudyOptions o;
  o.n_designs = 2;
  const fs::path spec = write_test_spec(dir.path(), o);
  const fs::path db = dir.path() / "study.db";
  const fs::path log = dir.path() / "out.txt";
  ASSERT_EQ(run_vivfarm({"study", "create", spec.string(), "--db", db.string()}, log, kBound), 0)
      << file_text(log);
  EXPECT_EQ(created_by(db), "vivfarm " + declared_version());
}

}  // namespace
}  // namespace vivfarm::farm_test
