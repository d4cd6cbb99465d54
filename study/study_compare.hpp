// Whether a stored study is the one a spec defines today: what `vivfarm run` checks
// before it resumes a database, so that a result is never added to another study.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "study/case_stream.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::study {

// The stored cases a page at a time, ascending id, every round; empty once all are read.
using StoredCasePages = std::function<Expected<std::vector<CaseDef>>()>;

// Whether the stored study's first round (its round-0 cases, in id order) is the cases
// `rebuilt` gives (the spec planned again with the stored seed). It holds one page of each
// at a time, and stops at the first case that differs. Override paths are compared in their
// one spelling (deck::canonical_path), so a study stored before targets were canonical is
// the same study. An error is the stored page's or the rebuilt case's, as it is.
Expected<bool> same_first_round(const StoredCasePages& stored, CaseStream& rebuilt);

// What in the stored definition differs from `now`, and "the cases" unless `same_cases`
// (same_first_round), as words for the user ("the seed, the study deck and the cases");
// empty when they define the same study. The spec's text itself may differ (comments,
// layout). A race's later rounds come from stored results, not from the spec.
std::string study_difference(const StudyDefinition& stored, const StudyDefinition& now, bool same_cases);

}  // namespace vivfarm::study
