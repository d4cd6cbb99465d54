// What the report draws of a study's recorded results, read from one snapshot: every design
// with a result as one point (a robust study's designs by their aggregates over their
// scenarios), normalised to the baseline exactly as `vivfarm export` normalises them, the
// front, the selected design, the race's rounds, and what is missing. Plain and robust
// studies give the same shape, so the figures do not ask which.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::report {

struct DesignPoint {
  std::int64_t design_id = 0;  // a plain study's case id
  std::int64_t case_id =
      0;  // the run whose series stand for it: a robust study's lowest scenario with a result
  std::optional<std::int64_t> scenario;   // that run's scenario (robust studies)
  std::map<std::string, double> design;   // variable -> value
  std::vector<double> objectives;         // J (robust: the aggregate)
  std::vector<double> reference;          // the baseline's J it is compared with (robust: over its scenarios)
  std::vector<double> d_pct;              // (K - K_ref) / |K_ref| * 100 per objective: export's d_ columns
  std::vector<double> low_pct, high_pct;  // robust, on the front: the change's interval; else empty
  std::int64_t scenarios = 1;
  bool on_front = false;
  bool selected = false;
};

// One decision of a robust study's race, as recorded.
struct RaceRound {
  int round = 0;
  std::int64_t cases_run = 0;       // cases of rounds up to this one, the baseline's included
  std::int64_t designs_racing = 0;  // designs in the race when it was decided
  std::optional<std::int64_t> selected;
  double norm = 0, low = 0, high = 0;  // the selected design's norm and its interval (NaN bounds: one block)
};

struct StudyDigest {
  std::string name;
  bool robust = false;
  bool races = false;
  double confidence = 0.95;  // of the robust intervals
  storage::StateCounts counts;
  std::vector<std::string> variable_names, objective_names;
  std::vector<double> sensor_z;                 // m
  std::optional<std::vector<double>> baseline;  // J of the baseline (robust: over all its scenarios)
  std::vector<DesignPoint> designs;             // with a result (robust: and no failed run), ascending id
  std::optional<std::int64_t> selected;         // design id
  std::vector<RaceRound> race;
  std::vector<std::string> missing;  // what the report cannot show yet, and why, for the reader

  const DesignPoint* design(std::int64_t id) const;
  // The baseline's run under the same current as `point`'s run (its scenario); 0 in a plain study.
  std::int64_t baseline_case_for(const DesignPoint& point) const;
  std::map<std::int64_t, std::int64_t> baseline_cases;  // scenario (-1: none) -> the baseline's case
};

Expected<StudyDigest> digest_study(const storage::StudySnapshot& snapshot);

}  // namespace vivfarm::report
