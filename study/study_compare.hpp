// Whether a stored study is the one a spec defines today: what `vivfarm run` checks
// before it resumes a database, so that a result is never added to another study.
#pragma once

#include <string>
#include <vector>

#include "study/study_builder.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::study {

// What in the stored study (its definition and cases, in id order) differs from
// `rebuilt` (the spec built again with the stored seed), as words for the user ("the
// seed, the study deck and the cases"); empty when they define the same study. The
// spec's text itself may differ (comments, layout). Override paths are compared in their
// one spelling (deck::canonical_path), so a study stored before targets were canonical
// is the same study.
std::string study_difference(const StudyDefinition& stored, const std::vector<CaseDef>& stored_cases,
                             const Study& rebuilt);

}  // namespace vivfarm::study
