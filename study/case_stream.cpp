#include "study/case_stream.hpp"

#include <map>
#include <optional>
#include <string>
#include <utility>

#include "solver/deck/deck_reader.hpp"
#include "study/bnes_layout.hpp"
#include "study/derived_fields.hpp"
#include "study/internal/spec_targets.hpp"
#include "study/latin_hypercube.hpp"
#include "study/mass_budget.hpp"

namespace vivfarm::study {

using spec_detail::apply_at_lines;

struct CaseStream::Impl {
  StudySpec spec;
  std::string study_name;
  deck::Deck deck;  // the study deck, before any override
  BnesLayout layout;
  double baseline_mass = 0;  // kg, what a mass-matched design weighs
  std::optional<DerivedEvaluator> derived;
  SampledColumns sampled;
  std::vector<Override> fixed;
  std::map<std::string, SpecLoc> written_at;
  std::int64_t scenarios = 0;   // a robust study's first round; 0 for a plain study
  std::size_t next_design = 0;  // 0 the baseline, d + 1 design d

  Impl(const StudySpec& s, const StudyDefinition& def, deck::Deck d, BnesLayout l, double mass,
       DerivedEvaluator e)
      : spec(s),
        study_name(def.name),
        deck(std::move(d)),
        layout(std::move(l)),
        baseline_mass(mass),
        derived(std::move(e)),
        sampled(s, def.seed),
        fixed(spec_detail::fixed_overrides(s)),
        written_at(spec_detail::target_lines(s)),
        scenarios(def.robust ? def.robust->first_round_scenarios() : 0) {}

  Expected<CaseDef> design_case(std::size_t d);
};

Expected<CaseDef> CaseStream::Impl::design_case(std::size_t d) {
  CaseDef c;
  c.id = static_cast<std::int64_t>(d) + 1;
  c.design_id = c.id;
  const std::string context = "study " + study_name + " case " + std::to_string(c.id);
  c.overrides = fixed;
  for (std::size_t v = 0; v < spec.variables.size(); ++v) {
    const double value = sampled.value(d, v);
    c.design[spec.variables[v].name] = value;
    c.overrides.emplace_back(spec.variables[v].target, value);
  }
  auto values = derived->evaluate(c.design);
  if (!values) return Error{context + ": " + values.error().message};
  for (std::size_t f = 0; f < spec.derived.size(); ++f) {
    c.overrides.emplace_back(spec.derived[f].target, (*values)[f]);
  }
  deck::Deck design = deck;
  if (Status applied = apply_at_lines(spec, written_at, design, c.overrides, context); !applied)
    return applied.error();
  if (spec.mass_matching) {
    auto match = match_mass(design, layout, baseline_mass, context);
    if (!match) return Error{spec.source + ": " + match.error().message};
    c.overrides.insert(c.overrides.end(), match->overrides.begin(), match->overrides.end());
  }
  return c;
}

Expected<CaseStream> CaseStream::open(const StudySpec& spec, const StudyDefinition& def) {
  auto deck = deck::read_deck_text(def.deck_text, def.deck_name);
  if (!deck) return deck.error();
  auto baseline = deck::read_deck_text(def.baseline_deck_text, def.deck_name + " (baseline)");
  if (!baseline) return baseline.error();
  auto layout = find_bnes(*deck, spec.bnes_points, def.deck_name);
  if (!layout) return layout.error();
  auto baseline_mass = mass_budget(*baseline, BnesLayout{}, def.deck_name + " (baseline)");
  if (!baseline_mass) return baseline_mass.error();
  auto derived = DerivedEvaluator::compile(spec.derived, def.variable_names);
  if (!derived) return derived.error();
  return CaseStream(std::make_unique<Impl>(spec, def, std::move(*deck), std::move(*layout),
                                           baseline_mass->total(), std::move(*derived)));
}

CaseStream::CaseStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CaseStream::CaseStream(CaseStream&&) noexcept = default;
CaseStream& CaseStream::operator=(CaseStream&&) noexcept = default;
CaseStream::~CaseStream() = default;

std::int64_t CaseStream::designs() const { return static_cast<std::int64_t>(impl_->sampled.designs()); }

std::int64_t CaseStream::total() const {
  const std::int64_t plain = designs() + 1;
  return impl_->scenarios > 0 ? plain * impl_->scenarios : plain;
}

Expected<std::vector<CaseDef>> CaseStream::next(std::size_t limit) {
  Impl& s = *impl_;
  const std::size_t per_design = s.scenarios > 0 ? static_cast<std::size_t>(s.scenarios) : 1;
  std::vector<CaseDef> out;
  while (s.next_design <= s.sampled.designs() && (out.empty() || out.size() + per_design <= limit)) {
    CaseDef plain;
    if (s.next_design == 0) {
      plain.id = 0;
      plain.deck_ref = kDeckRefBaseline;
    } else {
      auto made = s.design_case(s.next_design - 1);
      if (!made) return made.error();
      plain = std::move(*made);
    }
    ++s.next_design;
    if (s.scenarios == 0) {
      out.push_back(std::move(plain));
      continue;
    }
    // As scenario_cases: a design's scenarios in order, ids from 0 up across designs.
    const std::int64_t first_id = plain.design_id * s.scenarios;
    for (std::int64_t k = 0; k < s.scenarios; ++k) {
      CaseDef c = plain;
      c.id = first_id + k;
      c.scenario = k;
      c.round = 0;
      out.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace vivfarm::study
