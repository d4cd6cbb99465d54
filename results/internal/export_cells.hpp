// Internal to results/: the cells every export shares (design values, deck fields).
#pragma once

#include <string>
#include <vector>

#include "storage/study_db.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::results::cells {

// Design values of one case, one cell per study variable ("" when absent).
std::vector<std::string> design_cells(const study::StudyDefinition& d, const study::CaseDef& c);
// The deck fields the cases set, in the order the first case that sets each sets it.
std::vector<std::string> deck_field_paths(const std::vector<storage::CaseRecord>& cases);
// One cell per path: the value the case's overrides give it, "" when none.
std::vector<std::string> deck_field_cells(const std::vector<std::string>& paths, const study::CaseDef& c);
void append(std::vector<std::string>& row, const std::vector<std::string>& more);

}  // namespace vivfarm::results::cells
