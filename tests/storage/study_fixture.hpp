// Shared by the storage tests: a temporary folder per test and a small study
// whose every stored value is known.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "storage/study_db.hpp"

namespace vivfarm::storage::testing {

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "vivfarm-storage-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline study::StudyDefinition sample_definition() {
  study::StudyDefinition d;
  d.spec_text = "# demo study\n[study]\nname = \"demo, with \\\"quotes\\\"\"\n";
  d.spec_name = "examples/demo/study.toml";
  d.seed = 0xFFFFFFFFFFFFFFF1ULL;  // above INT64_MAX: the uint64 must survive the INTEGER column
  d.deck_text = "--- MoorDyn v2 deck (design) ---\nline 1\n";
  d.baseline_deck_text = "--- MoorDyn v2 deck (baseline) ---\nline 1\n";
  d.current_text = "--- currents ---\n0 0 0\n";
  d.current_kind = 2;
  d.settings.t_end = 10.0;
  d.settings.scheme = "auto";
  d.settings.sensor_z = {-5, -10, -19};
  d.settings.window = {0, 10};
  d.variable_names = {"m1", "m2", "EA"};
  return d;
}

// Case 0 is the baseline; cases 1..n are designs with m1 = id/10, m2 = 2*id, EA = 1e6*id.
inline std::vector<study::CaseDef> sample_cases(int designs) {
  std::vector<study::CaseDef> cases;
  study::CaseDef baseline;
  baseline.id = 0;
  baseline.deck_ref = study::kDeckRefBaseline;
  cases.push_back(baseline);
  for (int id = 1; id <= designs; ++id) {
    study::CaseDef c;
    c.id = id;
    c.design = {{"m1", id / 10.0}, {"m2", 2.0 * id}, {"EA", 1e6 * id}};
    c.overrides = {{"point.3.mass", id / 10.0}};
    cases.push_back(c);
  }
  return cases;
}

inline CaseResult sample_result(std::int64_t case_id, double e_drag, double e_viv, std::vector<double> p2p) {
  CaseResult r;
  r.case_id = case_id;
  r.metrics.e_viv = e_viv;
  r.metrics.e_drag = e_drag;
  r.metrics.p2p = std::move(p2p);
  r.stats.steps = 1000 + case_id;
  r.stats.dt_s = 1e-4;
  r.stats.scheme = "rk4";
  r.wall_s = 0.5;
  r.worker = "worker-a";
  return r;
}

}  // namespace vivfarm::storage::testing
