// A small real study for the report tests, run by the real program, and the report's files
// read back: the farm tests' study (tests/farm/farm_study.hpp) with runs long enough to have
// series worth drawing.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "tests/farm/child_process.hpp"
#include "tests/farm/csv_table.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::report_test {

using namespace farm_test;  // NOLINT: the farm tests' helpers, by their names
constexpr auto kBound = std::chrono::seconds(240);

// The example cable with three BNES under P1: `designs` designs of 0.05 s (50 output rows
// at the deck's dtOut 1 ms, 200 steps of the auto scheme), run by `vivfarm run`.
inline fs::path run_small_study(const fs::path& dir, int designs, bool run = true) {
  TestStudyOptions o;
  o.n_designs = designs;
  o.t_end = 0.05;
  const fs::path spec = write_test_spec(dir, o);
  const fs::path db = dir / "study.db";
  if (!run) {
    create_study_db(spec, db);
    return db;
  }
  const int code =
      run_vivfarm({"run", spec.string(), "--db", db.string(), "--workers", "2"}, dir / "run.log", kBound);
  EXPECT_EQ(code, 0) << file_text(dir / "run.log");
  return db;
}

// `vivfarm report`'s exit code, its output in dir/report.log.
inline int make_report(const fs::path& dir, const fs::path& db, const fs::path& out) {
  return run_vivfarm({"report", "--db", db.string(), "-o", out.string()}, dir / "report.log", kBound);
}

inline CsvTable exported(const fs::path& dir, const fs::path& db, const std::string& kind,
                         bool deck_fields = false) {
  const fs::path out = dir / (kind + ".csv");
  std::vector<std::string> args{"export", kind, "--db", db.string(), "-o", out.string()};
  if (deck_fields) args.push_back("--deck-fields");
  EXPECT_EQ(run_vivfarm(args, dir / "export.log", kBound), 0) << file_text(dir / "export.log");
  return read_csv(out);
}

// How many times the literal `pattern` occurs in `text` (not a regular expression:
// libstdc++'s std::regex recurses once per character a repetition matches, so a pattern
// such as [^"]* over a long attribute overflows the stack under AddressSanitizer).
inline std::size_t count_matches(const std::string& text, const std::string& pattern) {
  std::size_t n = 0;
  for (std::size_t at = text.find(pattern); at != std::string::npos;
       at = text.find(pattern, at + pattern.size()))
    ++n;
  return n;
}

// The element with id="`id`" and everything up to its closing tag `end` (a figure's <svg>, a <table>).
inline std::string element(const std::string& text, const std::string& id, const std::string& end) {
  const std::size_t at = text.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const std::size_t stop = text.find(end, at);
  return text.substr(at, stop == std::string::npos ? std::string::npos : stop - at);
}

}  // namespace vivfarm::report_test
