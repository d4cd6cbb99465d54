#include "study/study_compare.hpp"

#include "solver/deck/deck_override.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::study {
namespace {

std::vector<Override> canonical(std::vector<Override> overrides) {
  for (auto& [path, value] : overrides) path = deck::canonical_path(path);
  return overrides;
}

bool same_case(const CaseDef& a, const CaseDef& b) {
  return a.id == b.id && a.is_baseline() == b.is_baseline() && a.design == b.design &&
         (a.overrides == b.overrides || canonical(a.overrides) == canonical(b.overrides));
}

}  // namespace

Expected<bool> same_first_round(const StoredCasePages& stored, CaseStream& rebuilt) {
  std::vector<CaseDef> now;
  std::size_t at = 0;  // the next case of `now` to compare
  for (;;) {
    auto page = stored();
    if (!page) return page.error();
    if (page->empty()) break;
    for (const CaseDef& c : *page) {
      if (c.round != 0) continue;
      if (at == now.size()) {
        auto piece = rebuilt.next(kCasePiece);
        if (!piece) return piece.error();
        if (piece->empty()) return false;  // the stored study has more
        now = std::move(*piece);
        at = 0;
      }
      if (!same_case(c, now[at++])) return false;
    }
  }
  if (at < now.size()) return false;
  auto more = rebuilt.next(1);
  if (!more) return more.error();
  return more->empty();
}

std::string study_difference(const StudyDefinition& stored, const StudyDefinition& now, bool same_cases) {
  std::vector<std::string> parts;
  if (stored.seed != now.seed) parts.push_back("the seed");
  if (stored.deck_text != now.deck_text) parts.push_back("the study deck");
  if (stored.baseline_deck_text != now.baseline_deck_text) parts.push_back("the baseline deck");
  if (stored.current_text != now.current_text || stored.current_kind != now.current_kind)
    parts.push_back("the current");
  if (settings_to_json(stored.settings) != settings_to_json(now.settings))
    parts.push_back("the simulation settings");
  if (stored.variable_names != now.variable_names) parts.push_back("the design variables");
  if (stored.objective_names != now.objective_names) parts.push_back("the objectives");
  if (!same_cases) parts.push_back("the cases");
  std::string out;
  for (std::size_t k = 0; k < parts.size(); ++k)
    out += (k == 0 ? "" : k + 1 == parts.size() ? " and " : ", ") + parts[k];
  return out;
}

}  // namespace vivfarm::study
