// Latin Hypercube sampling of the design variables, with the paper's tiling of
// a smaller set of tuples for some groups (section 4.2: 10,000 stiffness
// triplets, a few distinct mass triplets repeated across them).
//
// The algorithm, fixed so that a seed gives the same ensemble everywhere
// (docs/study-spec.md, "Sampling algorithm"):
// - one UnitRandom(seed) stream, consumed variable by variable in spec order;
// - a variable gets n strata: n = tiles[group] when its group is tiled, else
//   n_designs. Its column is: a permutation p of 0..n-1 (UnitRandom::shuffle of
//   the identity), then for k = 0..n-1 one u = unit() and t_k = (p_k + u) / n,
//   moved one ulp at a time towards the stratum if rounding left floor(t_k n) != p_k;
// - design d (0-based) takes t_{d mod n} of each column: for a tiled group,
//   tuple d mod n, so each tuple recurs every n designs;
// - t maps to the variable's range: linear min + (max - min) t; log10
//   exp(lo + (hi - lo) t) with lo, hi = ln(min), ln(max) (so log10 v is uniform),
//   by portable_math's exp and log, clamped to [min, max].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "study/study_spec.hpp"
#include "study/unit_random.hpp"

namespace vivfarm::study {

// One LHS column on [0, 1): exactly one sample in each stratum [k/n, (k+1)/n).
std::vector<double> lhs_unit_column(UnitRandom& random, std::uint32_t n);

// The variable's value at unit coordinate t in [0, 1).
double map_to_range(const DesignVariable& variable, double t);

struct SampledDesigns {
  std::vector<std::string> names;           // variables, spec order
  std::vector<std::uint32_t> strata;        // per variable: n of its column
  std::vector<std::vector<double>> unit;    // unit[d][v] in [0, 1)
  std::vector<std::vector<double>> values;  // values[d][v], the target field's unit
};

// The ensemble as its columns: each variable's n strata values, from which design d takes
// value d mod n. It holds at most n_designs x variables doubles (a tiled group's columns,
// only its tiles), so a study of 10^6 designs can be built a piece at a time from it.
class SampledColumns {
 public:
  SampledColumns(const StudySpec& spec, std::uint64_t seed);

  std::size_t designs() const { return designs_; }
  std::size_t variables() const { return columns_.size(); }
  std::uint32_t strata(std::size_t v) const { return static_cast<std::uint32_t>(columns_[v].size()); }
  // Design d's unit coordinate of variable v, in [0, 1); d is 0-based.
  double unit(std::size_t d, std::size_t v) const { return columns_[v][d % columns_[v].size()]; }
  // Design d's value of variable v, in the target field's unit.
  double value(std::size_t d, std::size_t v) const;

 private:
  std::vector<DesignVariable> variables_;
  std::vector<std::vector<double>> columns_;  // columns_[v][k], k < strata(v)
  std::size_t designs_ = 0;
};

// The whole ensemble of design points (no baseline here) for `seed`, design by design.
SampledDesigns sample_designs(const StudySpec& spec, std::uint64_t seed);

}  // namespace vivfarm::study
