// The scenarios of a robust study (docs/robust-studies.md, "Scenarios"): scenario k runs
// current file k mod J (the study's own first, then each [[scenarios.current]]), perturbed
// by draws that depend on the scenario seed and k alone. So scenario k is the same current
// for every design and the baseline (common random numbers), the first n scenarios do not
// depend on how many more a race later asks for, and every draw is the same bits on every
// machine (study/unit_random.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "study/scenario_current.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

struct Scenario {
  std::int64_t index = 0;
  int source = 0;           // 0: the study's current; j >= 1: the j-th [[scenarios.current]]
  std::string source_name;  // that file, for messages and exports
  double weight = 1.0;      // the source's weight
  CurrentPerturbation perturbation;
  std::string current_text;  // what the cases of this scenario run
};

// A current a robust study's scenarios draw from.
struct ScenarioSource {
  std::string name;  // file name, for messages
  std::string text;
  double weight = 1.0;
};

// The perturbation scenario `index` draws (the spec's kinds; the others stay identity).
CurrentPerturbation draw_perturbation(const ScenarioSpec& spec, std::uint64_t seed, std::int64_t index);

// Scenarios 0..count-1 over `sources` (the study's current first), of current kind `kind`.
Expected<std::vector<Scenario>> make_scenarios(const ScenarioSpec& spec, std::uint64_t seed,
                                               const std::vector<ScenarioSource>& sources, int kind,
                                               std::int64_t count);

// The seed of the scenario draws: the spec's [scenarios] seed, else one derived from the
// study's seed (so the scenarios do not reuse the design sampling's stream).
std::uint64_t scenario_seed(const ScenarioSpec& spec, std::uint64_t study_seed);

}  // namespace vivfarm::study
