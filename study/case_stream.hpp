// A study's cases a piece at a time, in id order: what a study of 10^6 designs is created
// and checked with, so that memory holds the sampled columns and one piece, never every case.
//
// The cases are those build_ensemble returns whole, bit for bit: the baseline (id 0), then
// designs 1..n_designs, each with its overrides as study_builder.hpp says. In a robust study
// (definition.robust) each of them becomes its first round's scenarios in order, ids from 0
// up design by design, as scenario_cases gives them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "base/expected.hpp"
#include "study/study_definition.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

class CaseStream {
 public:
  // Samples the designs of `spec` with `definition.seed` (robust: `definition.robust` set).
  static Expected<CaseStream> open(const StudySpec& spec, const StudyDefinition& definition);

  CaseStream(CaseStream&&) noexcept;
  CaseStream& operator=(CaseStream&&) noexcept;
  ~CaseStream();

  // The next cases, whole designs (in a robust study, all of a design's scenarios) up to
  // `limit` cases, at least one design; empty once every case is given. An error (a derived
  // field that is not finite, a deck that refuses a value) names the case.
  Expected<std::vector<CaseDef>> next(std::size_t limit);

  std::int64_t total() const;    // cases in all, the baseline's included
  std::int64_t designs() const;  // designs, the baseline not counted

 private:
  struct Impl;
  explicit CaseStream(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// How many cases a piece holds when a study is created or compared: 4096 cases of a few
// overrides each are some MB.
inline constexpr std::size_t kCasePiece = 4096;

}  // namespace vivfarm::study
