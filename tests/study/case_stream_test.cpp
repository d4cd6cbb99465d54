// A study's cases a piece at a time (study/case_stream.hpp) are the cases the study had when
// they were built whole: checked against the ensemble built here as it was before pieces,
// design by design from sample_designs' rows and, for a robust study, scenario_cases.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "study/case_json.hpp"
#include "study/case_stream.hpp"
#include "study/derived_fields.hpp"
#include "study/latin_hypercube.hpp"
#include "study/mass_budget.hpp"
#include "study/robust_plan.hpp"
#include "study/spec_reader.hpp"
#include "study/study_builder.hpp"

namespace vivfarm::study {
namespace {

namespace fs = std::filesystem;
const fs::path kStudies = fs::path(VIVFARM_SOURCE_DIR) / "examples/studies";

// The ensemble as it was built whole: every design's row of sample_designs, its fixed,
// variable, derived and mass-matching overrides in that order; a robust study's first round
// by scenario_cases over the plain cases.
std::vector<CaseDef> whole_ensemble(const StudySpec& spec, const StudyDefinition& def) {
  auto deck = deck::read_deck_text(def.deck_text, def.deck_name);
  auto baseline = deck::read_deck_text(def.baseline_deck_text, def.deck_name);
  EXPECT_TRUE(deck.ok() && baseline.ok());
  auto layout = find_bnes(*deck, spec.bnes_points, def.deck_name);
  auto baseline_mass = mass_budget(*baseline, BnesLayout{}, def.deck_name);
  auto derived = DerivedEvaluator::compile(spec.derived, def.variable_names);
  EXPECT_TRUE(layout.ok() && baseline_mass.ok() && derived.ok());
  const SampledDesigns sampled = sample_designs(spec, def.seed);
  std::vector<CaseDef> cases(1);
  cases[0].deck_ref = kDeckRefBaseline;
  for (std::size_t d = 0; d < sampled.values.size(); ++d) {
    CaseDef c;
    c.id = static_cast<std::int64_t>(d) + 1;
    c.design_id = c.id;
    for (const FixedField& f : spec.fixed) c.overrides.emplace_back(f.target, f.value);
    for (std::size_t v = 0; v < spec.variables.size(); ++v) {
      c.design[spec.variables[v].name] = sampled.values[d][v];
      c.overrides.emplace_back(spec.variables[v].target, sampled.values[d][v]);
    }
    auto values = derived->evaluate(c.design);
    EXPECT_TRUE(values.ok());
    for (std::size_t f = 0; f < spec.derived.size(); ++f)
      c.overrides.emplace_back(spec.derived[f].target, (*values)[f]);
    deck::Deck design = *deck;
    EXPECT_TRUE(apply_overrides(design, c.overrides, "case").ok());
    if (spec.mass_matching) {
      auto match = match_mass(design, *layout, baseline_mass->total(), "case");
      EXPECT_TRUE(match.ok());
      c.overrides.insert(c.overrides.end(), match->overrides.begin(), match->overrides.end());
    }
    cases.push_back(std::move(c));
  }
  if (!def.robust) return cases;
  return scenario_cases(cases, 0, def.robust->first_round_scenarios(), 0, 0);
}

// Every case of the stream, `limit` at a time, and the size of each piece.
std::vector<CaseDef> drain(CaseStream& stream, std::size_t limit, std::vector<std::size_t>& sizes) {
  std::vector<CaseDef> out;
  for (;;) {
    auto piece = stream.next(limit);
    EXPECT_TRUE(piece.ok()) << piece.error().message;
    if (!piece.ok() || piece->empty()) return out;
    sizes.push_back(piece->size());
    out.insert(out.end(), piece->begin(), piece->end());
  }
}

// The same cases to the bit: ids, references, scenario, round, and the JSON texts stored.
void expect_same_cases(const std::vector<CaseDef>& got, const std::vector<CaseDef>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    SCOPED_TRACE("case " + std::to_string(want[k].id));
    EXPECT_EQ(got[k].id, want[k].id);
    EXPECT_EQ(got[k].deck_ref, want[k].deck_ref);
    EXPECT_EQ(got[k].design_id, want[k].design_id);
    EXPECT_EQ(got[k].scenario, want[k].scenario);
    EXPECT_EQ(got[k].round, want[k].round);
    EXPECT_EQ(design_to_json(got[k].design), design_to_json(want[k].design));
    EXPECT_EQ(overrides_to_json(got[k].overrides), overrides_to_json(want[k].overrides));
  }
}

void expect_pieces_are_the_whole_ensemble(const fs::path& spec_file) {
  auto spec = read_study_spec(spec_file);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto plan = plan_study(spec_file);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  const std::vector<CaseDef> want = whole_ensemble(*spec, plan->definition);
  ASSERT_GT(want.size(), 2u);
  EXPECT_EQ(plan->cases.total(), static_cast<std::int64_t>(want.size()));
  const std::size_t per_design =
      plan->definition.robust ? static_cast<std::size_t>(plan->definition.robust->first_round_scenarios())
                              : 1;
  // 1 and 7 cut a robust study's designs (whole designs still come); kCasePiece holds it all.
  for (const std::size_t limit : {std::size_t{1}, std::size_t{7}, kCasePiece}) {
    SCOPED_TRACE("pieces of " + std::to_string(limit));
    auto again = plan_study(spec_file);
    ASSERT_TRUE(again.ok());
    std::vector<std::size_t> sizes;
    expect_same_cases(drain(again->cases, limit, sizes), want);
    for (const std::size_t n : sizes) {
      EXPECT_EQ(n % per_design, 0u);  // whole designs
      EXPECT_LE(n, std::max(limit, per_design));
    }
  }
  auto whole = create_study(spec_file);
  ASSERT_TRUE(whole.ok());
  expect_same_cases(whole->cases, want);
}

TEST(CaseStream, APlainStudysPiecesAreItsWholeEnsemble) {
  expect_pieces_are_the_whole_ensemble(kStudies / "demo.toml");
}

TEST(CaseStream, TiledMassMatchedPiecesAreTheWholeEnsemble) {
  expect_pieces_are_the_whole_ensemble(kStudies / "p1.toml");  // 10,000 designs, mass tiles of 100
}

TEST(CaseStream, ARobustStudysPiecesAreItsFirstRoundDesignByDesign) {
  expect_pieces_are_the_whole_ensemble(kStudies / "demo_robust.toml");
}

}  // namespace
}  // namespace vivfarm::study
