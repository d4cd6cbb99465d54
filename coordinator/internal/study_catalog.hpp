// What the coordinator serves of one study, read once from its database: the
// texts workers fetch by content hash, the shared run settings, each case's
// deck reference and overrides, and the study key that ties every message to
// this study. Builds the CaseAssignment a stateless worker needs.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "base/expected.hpp"
#include "proto/vivfarm.pb.h"
#include "storage/study_db.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::coordinator {

class StudyCatalog {
 public:
  static StudyCatalog build(const study::StudyDefinition& definition,
                            const std::vector<storage::CaseRecord>& cases, double wall_limit_s);

  const std::string& study_key() const { return study_key_; }
  bool is_baseline(std::int64_t case_id) const;
  // How many P2P sensors the study measures: a result carries one P2P for each.
  std::size_t sensors() const { return sensors_; }
  // nullptr when no text has that hash.
  const std::string* text(const std::string& hash) const;

  // The message for one lease; case_id must be in the study.
  wire::CaseAssignment assignment(std::int64_t case_id, int attempt) const;
  // A case added after the study opened (a race's next round).
  void add_case(const study::CaseDef& c);

 private:
  struct CaseEntry {
    bool baseline = false;
    std::vector<std::pair<std::string, double>> overrides;  // path, value (field's SI unit)
    std::string current_hash;                               // its scenario's current, or the study's
  };

  std::string study_key_;
  std::string design_deck_hash_, baseline_deck_hash_, current_hash_;
  std::vector<std::string> scenario_hashes_;  // a robust study's scenario currents, by index
  int current_kind_ = 0;
  double wall_limit_s_ = 0;    // s
  std::string settings_json_;  // study::settings_to_json of the study's settings
  std::size_t sensors_ = 0;
  std::unordered_map<std::string, std::string> texts_;  // hash -> text
  std::unordered_map<std::int64_t, CaseEntry> cases_;
};

// A key naming the study's content: the same spec, seed, texts and settings
// give the same key, so a result is never recorded into another study.
std::string study_key_of(const study::StudyDefinition& definition);

}  // namespace vivfarm::coordinator
