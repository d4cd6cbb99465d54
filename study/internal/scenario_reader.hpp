// Reading the [scenarios] section of a spec (docs/study-spec.md, "Scenarios"). Internal to
// the spec reader: failures throw spec_detail::SpecError as the rest of it does.
#pragma once

#include <string>

#include "study/internal/spec_table.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study::spec_detail {

void read_scenarios(SpecTable& top, StudySpec& spec, const std::string& source);

}  // namespace vivfarm::study::spec_detail
