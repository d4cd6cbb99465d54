// The run's step plan (run/step_plan.hpp): which rule sets the step, the scheme it runs, and
// what it warns of, on the small deck of the deck tests.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/text.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/deck/deck_time_step.hpp"
#include "solver/run/step_plan.hpp"
#include "tests/solver/decks/deck_fixtures.hpp"

namespace vivfarm::run {
namespace {

using integrate::Scheme;
using vivfarm::testing::small_deck_with;

// Without dtM the step is MoorDyn v2's CFL step (MoorDyn2.cpp, Init): CFL times the shortest
// line-segment period 2 pi (L/N) sqrt(w/EA). In the small deck that is a chord: L/N 0.5 m,
// w 1e-6 kg/m, EA 1e6 N, so the period is 2 pi 0.5 1e-6 s; the cable's segments (0.6 m,
// 4.73 kg/m, 9e6 N) take 2.7e-3 s.
constexpr double kChordPeriod = 2.0 * std::numbers::pi * 0.5 * 1e-6;

deck::Deck read_ok(const std::string& text) {
  Expected<deck::Deck> d = deck::read_deck_text(text, "t.dat");
  EXPECT_TRUE(d.ok()) << d.error().message;
  return d.ok() ? *d : deck::Deck{};
}

StepChoice choose_ok(const deck::Deck& deck, const RunSettings& settings) {
  Expected<StepChoice> c = choose_step(deck, settings);
  EXPECT_TRUE(c.ok()) << c.error().message;
  return c.ok() ? std::move(*c) : StepChoice{};
}

RunSettings with_scheme(const std::string& scheme, std::optional<double> dt = std::nullopt) {
  RunSettings s;
  s.scheme = scheme;
  s.dt = dt;
  return s;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(StepPlan, TheDecksDtMAndSchemeStepARunThatGivesNeither) {
  const StepChoice c = choose_ok(read_ok(std::string(vivfarm::testing::kSmallDeck)), RunSettings{});
  EXPECT_EQ(c.scheme, Scheme::Rk2);  // no tScheme: MoorDyn's default
  EXPECT_EQ(c.rule, StepRule::DeckDtM);
  EXPECT_EQ(c.dt, 1e-4);  // line 30
  EXPECT_EQ(c.relaxation.rule, StepRule::DeckDtM);
  EXPECT_EQ(c.relaxation.dt, 1e-4);
  EXPECT_TRUE(c.notes.empty()) << c.notes.front();
}

TEST(StepPlan, AGivenStepWinsUnderAnySchemeAndAutoChoosesItsOwnOtherwise) {
  const deck::Deck d = read_ok(std::string(vivfarm::testing::kSmallDeck));
  for (const char* scheme : {"rk4", "auto", "Lsrk54-Split"}) {
    const StepChoice c = choose_ok(d, with_scheme(scheme, 2e-5));
    EXPECT_EQ(c.rule, StepRule::GivenDt) << scheme;
    EXPECT_EQ(c.dt, 2e-5) << scheme;
    EXPECT_EQ(c.relaxation.dt, 1e-4) << "the relaxation keeps the deck's dtM";
    EXPECT_FALSE(steps_at_deck_step(d, with_scheme(scheme, 2e-5))) << scheme;
  }
  EXPECT_EQ(choose_ok(d, with_scheme("Lsrk54-Split")).scheme, Scheme::Lsrk54Split);  // any case
  const StepChoice a = choose_ok(d, with_scheme("AUTO"));
  EXPECT_EQ(a.scheme, Scheme::Auto);
  EXPECT_EQ(a.rule, StepRule::AutoStable);
  EXPECT_EQ(a.relaxation.rule, StepRule::DeckDtM);
  EXPECT_FALSE(steps_at_deck_step(d, with_scheme("auto")));
  EXPECT_TRUE(steps_at_deck_step(d, with_scheme("rk4")));
  EXPECT_TRUE(steps_at_deck_step(d, RunSettings{}));
  // The deck's own tScheme auto chooses as --scheme auto does.
  const deck::Deck deck_auto = read_ok(small_deck_with("0.0001 dtM\n", "0.0001 dtM\nauto tScheme\n"));
  EXPECT_EQ(choose_ok(deck_auto, RunSettings{}).rule, StepRule::AutoStable);
  EXPECT_FALSE(steps_at_deck_step(deck_auto, RunSettings{}));
}

TEST(StepPlan, WithoutDtMTheStepIsMoorDynsCflStepWithAWarning) {
  const deck::Deck d = read_ok(small_deck_with("0.0001 dtM\n", ""));
  EXPECT_EQ(d.options.given.count("dtM"), 0u);
  EXPECT_TRUE(d.warnings.empty()) << "the reader leaves the step to the run: " << d.warnings.front();
  const StepChoice c = choose_ok(d, with_scheme("rk4"));
  EXPECT_EQ(c.rule, StepRule::CflStep);
  EXPECT_NEAR(c.dt, 0.5 * kChordPeriod, 1e-15 * kChordPeriod);  // CFL's default, 0.5
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_TRUE(has(c.notes[0], "t.dat:29: dtM is not given: the time step is MoorDyn's CFL step, CFL 0.5"))
      << c.notes[0];
  EXPECT_TRUE(has(c.notes[0], "of line 3 = " + text::format_real(c.dt) + " s")) << c.notes[0];
  EXPECT_TRUE(steps_at_deck_step(d, with_scheme("rk4")));
  // Under auto the CFL step steps nothing and is not told.
  const StepChoice a = choose_ok(d, with_scheme("auto"));
  EXPECT_EQ(a.rule, StepRule::AutoStable);
  EXPECT_TRUE(a.notes.empty()) << a.notes.front();

  const deck::Deck c01 = read_ok(small_deck_with("0.0001 dtM\n", "0.1 cfl\n"));  // any case, as MoorDyn
  EXPECT_NEAR(choose_ok(c01, RunSettings{}).dt, 0.1 * kChordPeriod, 1e-15 * kChordPeriod);
  // No OPTIONS section at all: MoorDyn's defaults, the same CFL step, the note at the deck.
  std::string no_options(vivfarm::testing::kSmallDeck);
  no_options.erase(
      no_options.find("---------------------- OPTIONS"),
      no_options.find("---------------------- OUTPUTS") - no_options.find("---------------------- OPTIONS"));
  const StepChoice none = choose_ok(read_ok(no_options), RunSettings{});
  EXPECT_NEAR(none.dt, 0.5 * kChordPeriod, 1e-15 * kChordPeriod);
  ASSERT_EQ(none.notes.size(), 1u);
  EXPECT_EQ(none.notes[0].rfind("t.dat: dtM is not given", 0), 0u) << none.notes[0];
}

TEST(StepPlan, TheCflStepFollowsAnOverrideOfWhatItIsDerivedFrom) {
  deck::Deck d = read_ok(small_deck_with("0.0001 dtM\n", ""));
  // Four times the chord's EA halves its period 2 pi (L/N) sqrt(w/EA).
  ASSERT_TRUE(deck::apply_override(d, "line_type.chord.EA", 4e6).ok());
  const StepChoice c = choose_ok(d, RunSettings{});
  EXPECT_NEAR(c.dt, 0.25 * kChordPeriod, 1e-15 * kChordPeriod);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_TRUE(has(c.notes[0], "= " + text::format_real(c.dt) + " s")) << c.notes[0];
  EXPECT_EQ(deck::cfl_time_step(d)->dt, c.dt);
}

TEST(StepPlan, WithoutDtMTheRelaxationStepsAtTheCflStepOrAutosStableStep) {
  // The dynamic relaxation (ICgenDynamic 1) at the CFL step, as MoorDyn; the static solver
  // (ICgenDynamic 0, the default) at auto's stable step, whatever the run's scheme.
  const deck::Deck dynamic = read_ok(small_deck_with("0.0001 dtM\n", "1 ICgenDynamic\n"));
  for (const char* scheme : {"rk4", "auto"}) {
    const StepChoice c = choose_ok(dynamic, with_scheme(scheme));
    EXPECT_EQ(c.relaxation.rule, StepRule::CflStep) << scheme;
    EXPECT_NEAR(c.relaxation.dt, 0.5 * kChordPeriod, 1e-15 * kChordPeriod) << scheme;
  }
  const deck::Deck stationary = read_ok(small_deck_with("0.0001 dtM\n", ""));
  EXPECT_EQ(choose_ok(stationary, with_scheme("rk4")).relaxation.rule, StepRule::AutoStable);
}

TEST(StepPlan, ADeckHeunIsToldItIsNotMoorDyns) {
  const deck::Deck d = read_ok(small_deck_with("0.0001 dtM\n", "0.0001 dtM\nHeun tScheme\n"));
  const StepChoice c = choose_ok(d, RunSettings{});
  EXPECT_EQ(c.scheme, Scheme::Heun);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_TRUE(has(c.notes[0], "t.dat:31: tScheme heun runs Heun's two-stage method here")) << c.notes[0];
  // Chosen with --scheme it is what was asked for: nothing to tell.
  EXPECT_TRUE(choose_ok(d, with_scheme("heun")).notes.empty());
}

TEST(StepPlan, AnUnknownSchemeIsRefusedWhereItIsWritten) {
  const deck::Deck d = read_ok(small_deck_with("0.0001 dtM\n", "0.0001 dtM\nMidpoint25 tScheme\n"));
  const Expected<StepChoice> from_deck = choose_step(d, RunSettings{});
  ASSERT_FALSE(from_deck.ok());
  EXPECT_EQ(from_deck.error().message,
            "t.dat:31: expected tScheme to be one that vivfarm steps (rk4, rk2, heun, euler, rk4c, lsrk54, "
            "lsrk54-split, lsrk54-damp, auto; MoorDyn's others are not supported), got 'Midpoint25'; or "
            "choose one with --scheme");
  const Expected<StepChoice> given = choose_step(d, with_scheme("rk5"));
  ASSERT_FALSE(given.ok());
  EXPECT_EQ(given.error().message,
            "unknown time scheme 'rk5' (supported: rk4, rk2, heun, euler, rk4c, lsrk54, lsrk54-split, "
            "lsrk54-damp, auto)");
}

}  // namespace
}  // namespace vivfarm::run
