// Turning a spec's [scenarios] into a robust study (docs/robust-studies.md): the scenario
// currents, drawn and written once when the study is created and stored with it, and the
// cases, one per design and scenario, that each round of the study adds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "study/study_definition.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

// The plan of `spec` (which has [scenarios]) for the study `def` defines: the extra current
// files read beside the spec, the scenarios drawn from the scenario seed.
Expected<RobustPlan> plan_robust(const StudySpec& spec, const std::filesystem::path& spec_dir,
                                 const StudyDefinition& def);

// The cases of `designs` (each a plain case: its id is its design's id) under scenarios
// [from, to), ids from `first_id` on, design by design in the order given, each design's
// scenarios in order.
std::vector<CaseDef> scenario_cases(const std::vector<CaseDef>& designs, std::int64_t from, std::int64_t to,
                                    int round, std::int64_t first_id);

// The plan as the study database keeps it beside the scenarios' own rows: everything but
// the scenarios (JSON, numbers in shortest round-trip form).
std::string robust_plan_to_json(const RobustPlan& plan);
Expected<RobustPlan> robust_plan_from_json(std::string_view text);

}  // namespace vivfarm::study
