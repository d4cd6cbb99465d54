// A study as it is stored and run (spec/farm.md, "A study"): the texts
// and settings every case shares, and the cases. A case's deck is one of the
// two stored deck texts with the case's overrides applied, so any case re-runs
// alone from what is stored; nothing is sampled again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "study/case_overrides.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

struct StudyDefinition {
  std::string name;                // the spec's name
  std::string spec_text;           // the spec file as given (TOML)
  std::string spec_name;           // where it came from, for messages
  std::uint64_t seed = 0;          // the seed the ensemble was drawn with
  std::string deck_text;           // study deck as read; design cases override it
  std::string deck_name;           // its file name, for messages
  std::string baseline_deck_text;  // BNES removed (baseline_deck.hpp); run as it is
  std::string current_text;        // current file as read
  std::string current_name;        // its file name, for messages
  int current_kind = 2;            // MoorDyn Currents kind: 1 steady, 2 dynamic
  StudySettings settings;
  std::vector<std::string> variable_names;   // spec order
  std::vector<std::string> objective_names;  // J = [abs_E_drag, abs_E_VIV, P2P1, ..., P2PN]
};

inline constexpr const char* kDeckRefBaseline = "baseline";
inline constexpr const char* kDeckRefDesign = "design";

struct CaseDef {
  std::int64_t id = 0;                    // 0 is the baseline; designs are 1..n_designs
  std::map<std::string, double> design;   // variable name -> value; empty for the baseline
  std::vector<Override> overrides;        // applied in order to the deck deck_ref names
  std::string deck_ref = kDeckRefDesign;  // kDeckRefBaseline or kDeckRefDesign

  bool is_baseline() const { return deck_ref == kDeckRefBaseline; }
};

// The objective names of docs/model-equations.md section 6, in J's order, for a study
// with `sensors` P2P sensors: abs_E_drag, abs_E_VIV, P2P1, ..., P2P<sensors>.
std::vector<std::string> objective_names(std::size_t sensors);

// What a stored definition does not keep, named again from what it does: the study's
// name from its spec text (the spec's file name when the text does not parse), and the
// deck and current named after the study, for messages.
void name_stored_definition(StudyDefinition& definition);

}  // namespace vivfarm::study
