// Derived deck fields: muparser expressions over the design variables of a case
// (the paper's damping rule BA = max(EA / 1e6, 300)). muparser's built-ins are
// available (min, max, abs, sqrt, exp, log10, ^, ...); names are the variables'.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

// Compiles the expressions once and evaluates them for many cases. Not
// thread-safe (muparser keeps the variable bindings inside the parser).
class DerivedEvaluator {
 public:
  // Every name an expression uses must be one of `variable_names`.
  static Expected<DerivedEvaluator> compile(const std::vector<DerivedField>& fields,
                                            const std::vector<std::string>& variable_names);

  DerivedEvaluator(DerivedEvaluator&&) noexcept;
  DerivedEvaluator& operator=(DerivedEvaluator&&) noexcept;
  ~DerivedEvaluator();

  // Values in field order for one case; `design` holds every variable. A
  // non-finite result is an error naming the field and the design.
  Expected<std::vector<double>> evaluate(const std::map<std::string, double>& design);

 private:
  struct Impl;
  explicit DerivedEvaluator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vivfarm::study
