// A study as it is stored and run (spec/farm.md, "A study"): the texts
// and settings every case shares, and the cases. A case's deck is one of the
// two stored deck texts with the case's overrides applied, so any case re-runs
// alone from what is stored; nothing is sampled again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "study/case_overrides.hpp"
#include "study/scenarios.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

// What a robust study adds (docs/robust-studies.md): every design runs under scenarios,
// its objectives aggregated over them, and a race may decide how many.
struct RobustPlan {
  std::string aggregate = "mean";  // mean | worst | cvar
  double cvar_level = 0.9;
  std::int64_t count = 0;                // without a race: scenarios every design runs
  std::optional<RaceSpec> race;          // the race's settings, if the study races
  std::int64_t scenarios_per_block = 1;  // one scenario of each current: the study's and the extra ones
  std::uint64_t scenario_seed = 0;
  std::vector<Scenario> scenarios;  // every scenario a case may run: count, or the race's max
  // Scenarios every design runs in the first round: count, or the race's min (whole blocks).
  std::int64_t first_round_scenarios() const;
};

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
  std::optional<RobustPlan> robust;          // unset: one run per design under the study's current
};

inline constexpr const char* kDeckRefBaseline = "baseline";
inline constexpr const char* kDeckRefDesign = "design";

struct CaseDef {
  std::int64_t id = 0;                    // 0 is the baseline; designs are 1..n_designs
  std::map<std::string, double> design;   // variable name -> value; empty for the baseline
  std::vector<Override> overrides;        // applied in order to the deck deck_ref names
  std::string deck_ref = kDeckRefDesign;  // kDeckRefBaseline or kDeckRefDesign
  // A robust study's case is one design under one scenario: the design's id (0 the
  // baseline), the scenario's index and the race round that created it. A plain study's
  // case is its design: design_id is the case's id, no scenario, round 0.
  std::int64_t design_id = 0;
  std::optional<std::int64_t> scenario;
  int round = 0;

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
