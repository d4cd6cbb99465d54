// Checks shared by the farm tests: the Pareto front computed the slow way
// (every result against every other), independent of storage's archive.
#pragma once

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "storage/study_db.hpp"

namespace vivfarm::farm_test {

using ObjectiveVector = std::vector<double>;

// J = [|E_drag|, |E_VIV|, P2P1, ..., P2PN] (docs/model-equations.md section 6).
inline ObjectiveVector objectives(const storage::CaseMetrics& m) {
  ObjectiveVector j{std::abs(m.e_drag), std::abs(m.e_viv)};
  j.insert(j.end(), m.p2p.begin(), m.p2p.end());
  return j;
}

// a dominates b under minimisation: no worse anywhere, better somewhere.
inline bool brute_dominates(const ObjectiveVector& a, const ObjectiveVector& b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    if (a[k] < b[k]) better = true;
  }
  return better;
}

// The design cases no other design result dominates (the baseline is the
// reference, not a candidate).
inline std::set<std::int64_t> brute_force_front(const std::vector<storage::CaseRecord>& cases,
                                                const std::vector<storage::CaseResult>& results) {
  std::set<std::int64_t> baseline;
  for (const auto& c : cases) {
    if (c.definition.is_baseline()) baseline.insert(c.definition.id);
  }
  std::vector<std::pair<std::int64_t, ObjectiveVector>> designs;
  for (const auto& r : results) {
    if (baseline.count(r.case_id) == 0) designs.emplace_back(r.case_id, objectives(r.metrics));
  }
  std::set<std::int64_t> front;
  for (const auto& [id, j] : designs) {
    bool finite = true;
    for (double v : j) finite = finite && std::isfinite(v);
    if (!finite) continue;
    bool dominated = false;
    for (const auto& [other, k] : designs) dominated = dominated || brute_dominates(k, j);
    if (!dominated) front.insert(id);
  }
  return front;
}

}  // namespace vivfarm::farm_test
