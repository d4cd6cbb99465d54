// The objective vector J of docs/model-equations.md section 6, all minimised, and its
// normalisation against the baseline.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "storage/study_records.hpp"

namespace vivfarm::results {

// J = [|E_drag|, |E_VIV|, P2P1, ..., P2PN]: 2 + N values for a study of N sensors
// (study::objective_names gives their names).
using Objectives = std::vector<double>;

Objectives objectives_of(const storage::CaseMetrics& metrics);

// dK = (K - K_ref) / |K_ref| * 100 (percent). NaN when K_ref is 0 or either is not finite.
double normalised_percent(double value, double reference);

}  // namespace vivfarm::results
