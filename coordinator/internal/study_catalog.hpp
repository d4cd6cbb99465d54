// What the coordinator serves of one study: the texts workers fetch by content
// hash, the shared run settings and the study key that ties every message to
// this study, read once from its database; and the deck reference and overrides
// of each case the coordinator holds (all of a robust study's; of a plain
// study's, the cases in flight, added as they are paged in and forgotten once
// final). Builds the CaseAssignment a stateless worker needs.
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
  // A case to serve: paged in, or added after the study opened (a race's next round).
  void add_case(const study::CaseDef& c);
  // A case final and committed: nothing more is sent of it.
  void forget(std::int64_t case_id) { cases_.erase(case_id); }
  std::size_t cases_held() const { return cases_.size(); }

 private:
  // Held for every case served (a robust study's hundreds of thousands): the fields a case
  // sets and its current are shared by all cases alike (a study has a handful of each), so a
  // case keeps only their indices and its values, about a hundred bytes.
  struct CaseEntry {
    bool baseline = false;
    std::uint32_t paths = 0;     // into override_paths_: the fields its overrides set, in order
    std::uint32_t current = 0;   // into current_hashes_: its scenario's current, or the study's
    std::vector<double> values;  // the overrides' values (each field's SI unit), as its paths
  };
  static std::uint32_t index_of(std::vector<std::string> item, std::vector<std::vector<std::string>>& table);

  std::string study_key_;
  std::string design_deck_hash_, baseline_deck_hash_, current_hash_;
  std::vector<std::string> scenario_hashes_;  // a robust study's scenario currents, by index
  int current_kind_ = 0;
  double wall_limit_s_ = 0;    // s
  std::string settings_json_;  // study::settings_to_json of the study's settings
  std::size_t sensors_ = 0;
  std::unordered_map<std::string, std::string> texts_;    // hash -> text
  std::vector<std::vector<std::string>> override_paths_;  // distinct lists of fields set
  std::vector<std::vector<std::string>> current_hashes_;  // distinct, each a list of one hash
  std::unordered_map<std::int64_t, CaseEntry> cases_;
};

// A key naming the study's content: the same spec, seed, texts and settings
// give the same key, so a result is never recorded into another study.
std::string study_key_of(const study::StudyDefinition& definition);

}  // namespace vivfarm::coordinator
