// Where a spec writes each deck target, and applying overrides so that a refusal names that
// line. Internal to study/: shared by the checks of a new study (study_builder.cpp) and the
// building of its cases (case_stream.cpp).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "base/text.hpp"
#include "solver/deck/deck_override.hpp"
#include "study/case_overrides.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study::spec_detail {

// "file:line" of a key of the spec, or the spec's name when the line is not known.
inline std::string where(const StudySpec& spec, const SpecLoc& loc) {
  return loc.file.empty() ? spec.source : loc.where();
}

// Where the spec writes each target ([[variable]], [[derived]] or [[fixed]]).
inline std::map<std::string, SpecLoc> target_lines(const StudySpec& spec) {
  std::map<std::string, SpecLoc> written_at;
  for (const auto& v : spec.variables) written_at[v.target] = v.loc;
  for (const auto& f : spec.derived) written_at[f.target] = f.loc;
  for (const auto& f : spec.fixed) written_at[f.target] = f.loc;
  return written_at;
}

// Applies `overrides` in order; one the deck refuses is named at the spec line that writes
// its target (`written_at`, from target_lines), with the value `who` gave it.
inline Status apply_at_lines(const StudySpec& spec, const std::map<std::string, SpecLoc>& written_at,
                             deck::Deck& deck, const std::vector<Override>& overrides,
                             const std::string& who) {
  for (const auto& [path, value] : overrides) {
    if (Status applied = deck::apply_override(deck, path, value); !applied) {
      const auto at = written_at.find(path);
      return Error{(at != written_at.end() ? where(spec, at->second) : spec.source) + ": " + who + " sets '" +
                   path + "' to " + text::format_real(value) +
                   ", which the deck refuses: " + applied.error().message};
    }
  }
  return ok_status();
}

inline std::vector<Override> fixed_overrides(const StudySpec& spec) {
  std::vector<Override> out;
  for (const FixedField& f : spec.fixed) out.emplace_back(f.target, f.value);
  return out;
}

}  // namespace vivfarm::study::spec_detail
