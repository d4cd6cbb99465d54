// The objective vector J of docs/model-equations.md section 6, all minimised, and its
// normalisation against the baseline.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "study_records.hpp"

namespace vivfarm::storage {

inline constexpr std::size_t kObjectiveCount = 5;
using Objectives = std::array<double, kObjectiveCount>;

// J = [|E_drag|, |E_VIV|, P2P1, P2P2, P2P3]: "abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3".
const std::vector<std::string>& default_objective_names();

Objectives objectives_of(const CaseMetrics& metrics);

// dK = (K - K_ref) / |K_ref| * 100 (percent). NaN when K_ref is 0 or either is not finite.
double normalised_percent(double value, double reference);

}  // namespace vivfarm::storage
