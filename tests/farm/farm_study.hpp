// Small real studies for the farm tests: a spec written into a temporary
// folder (the example deck with three BNES, P1 current, a few designs of a
// few milliseconds each) and its study database, created with the study and
// storage libraries exactly as `vivfarm study create` stores a study.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "storage/study_db.hpp"
#include "study/study_builder.hpp"

namespace vivfarm::farm_test {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed at the end of the test
// (kept, for a look at the logs, when VIVFARM_KEEP_TEST_DIRS is set).
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "vivfarm-farm-XXXXXX").string();
    char* made = mkdtemp(pattern.data());
    if (made == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = made;
  }
  ~TempDir() {
    if (std::getenv("VIVFARM_KEEP_TEST_DIRS") != nullptr) {
      std::fprintf(stderr, "kept %s\n", path_.c_str());
      return;
    }
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct TestStudyOptions {
  int n_designs = 6;
  double t_end = 0.01;  // s
  std::string scheme = "auto";
  double dt = 0;         // s, 0 = the scheme's choice
  double ea_max = 1e10;  // N, upper bound of the chords' EA
  double m1_min = 3.0;   // kg, lower bound of the first BNES mass
  bool m1_log = false;   // sample the first mass on a log10 scale
  std::uint64_t seed = 11;
  std::vector<double> sensors_z;  // m; empty: the spec gives none (the default three)
};

inline std::string test_spec_text(const TestStudyOptions& o) {
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  std::ostringstream spec;
  spec.precision(17);
  spec << "name = \"farm-test\"\n"
       << "seed = " << o.seed << "\n"
       << "deck = \"" << deck.string() << "\"\n"
       << "mass_matching = true\n"
       << "[simulation]\n"
       << "t_end = " << o.t_end << "\n"
       << "scheme = \"" << o.scheme << "\"\n";
  if (o.dt > 0) spec << "dt = " << o.dt << "\n";
  spec << "[metrics]\n";
  if (!o.sensors_z.empty()) {
    spec << "sensors_z = [";
    for (std::size_t k = 0; k < o.sensors_z.size(); ++k) spec << (k ? ", " : "") << o.sensors_z[k];
    spec << "]\n";
  }
  spec << "window = [0.0, " << o.t_end << "]\n"
       << "[sampling]\n"
       << "n_designs = " << o.n_designs << "\n";
  for (int k = 1; k <= 3; ++k) {
    spec << "[[variable]]\nname = \"M" << k << "\"\ntarget = \"point." << k + 2
         << ".mass\"\nmin = " << (k == 1 ? o.m1_min : 3.0) << "\nmax = 5.0\n";
    if (k == 1 && o.m1_log) spec << "scale = \"log10\"\n";
  }
  for (int k = 1; k <= 3; ++k) {
    spec << "[[variable]]\nname = \"EA" << k << "\"\ntarget = \"line_type.bungee" << k
         << ".EA\"\nmin = 1e6\nmax = " << o.ea_max << "\nscale = \"log10\"\n";
  }
  for (int k = 1; k <= 3; ++k) {
    spec << "[[derived]]\ntarget = \"line_type.bungee" << k << ".BA\"\nexpr = \"max(EA" << k
         << "/1e6, 300)\"\n";
  }
  return spec.str();
}

inline fs::path write_test_spec(const fs::path& dir, const TestStudyOptions& o) {
  const fs::path spec = dir / "study.toml";
  std::ofstream(spec) << test_spec_text(o);
  return spec;
}

// Builds the study of `spec` and stores it at `db` (all cases pending).
inline void create_study_db(const fs::path& spec, const fs::path& db) {
  auto built = study::create_study(spec);
  ASSERT_TRUE(built) << built.error().message;
  auto db_made = storage::StudyDb::create(db.string(), built->definition, built->cases, false);
  ASSERT_TRUE(db_made) << db_made.error().message;
}

// A study of `n_designs` designs (the test spec's other defaults) written to dir/study.toml
// and stored at dir/`db_name`; returns the database's path.
inline fs::path stored_study(const fs::path& dir, int n_designs, const std::string& db_name = "study.db") {
  TestStudyOptions o;
  o.n_designs = n_designs;
  const fs::path db = dir / db_name;
  create_study_db(write_test_spec(dir, o), db);
  return db;
}

// A whole file's text ("" if it cannot be read): a log, a CSV, a command's output.
inline std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace vivfarm::farm_test
