// The OPTIONS keywords vivfarm reads: canonical MoorDyn names, the aliases
// MoorDyn (C and F) accepts for them, their value kind and valid range.
// One table serves the reader, the writer and study overrides.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

struct OptionSpec {
  enum class Kind { Real, Integer, Text };
  std::string_view name;                  // canonical, as Options::given keys it
  std::vector<std::string_view> aliases;  // matched case-insensitively, with name
  Kind kind = Kind::Real;
  double Options::*real = nullptr;       // Kind::Real
  int Options::*integer = nullptr;       // Kind::Integer
  std::string Options::*text = nullptr;  // Kind::Text
  double min = 0;                        // valid: value >= min (> min if min_exclusive)
  bool min_exclusive = false;
  bool has_min = true;
  std::vector<int> allowed;  // Kind::Integer: if non-empty, the values allowed
  std::string_view meaning;  // for messages, e.g. "coupling time step"
};

// Every option vivfarm reads, in the order the writer emits them.
std::span<const OptionSpec> option_table();

// Case-insensitive lookup by canonical name or alias; nullptr if none.
const OptionSpec* find_option(std::string_view keyword);

// Why `value` is invalid for `spec` ("" when valid), e.g. "a value > 0".
std::string option_value_problem(const OptionSpec& spec, double value);

double option_number(const Options& options, const OptionSpec& spec);  // Real/Integer only
// Sets a Real/Integer option and records it in Options::given; checks the range.
Status set_option_number(Options& options, const OptionSpec& spec, double value);

// The option's current value as deck text ("0.0001", "rk4", "2").
std::string option_text(const Options& options, const OptionSpec& spec);

// MoorDyn options vivfarm knows but does not use (a warning, not an error), and
// why; empty if `keyword` is not one of them.
std::string_view ignored_option_reason(std::string_view keyword);

}  // namespace vivfarm::deck
