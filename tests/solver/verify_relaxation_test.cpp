// The two initial relaxations (docs/model-equations.md section 2.9) on the example
// deck with three BNES (free rods spliced into the cable, masses on sliders and
// chords) in a steady uniform current of 1.5 m/s: the static solver (ICgenDynamic 0,
// kinetic damping) and MoorDyn's dynamic relaxation (ICgenDynamic 1) are different
// paths to the same equilibrium, so both settle and agree on the shape.
#include <gtest/gtest.h>

#include "solver/deck/deck_reader.hpp"
#include "solver/run/initial_condition.hpp"
#include "tests/solver/decks/deck_fixtures.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

struct Relaxed {
  run::RelaxationReport report;
  StateVec positions, start;  // the relaxed and the straight starting positions
};

Relaxed relax(int ic_gen_dynamic) {
  auto deck = deck::read_deck_file(testing::example_deck("p1", "cable_bnes3.dat"));
  EXPECT_TRUE(deck.ok()) << (deck.ok() ? "" : deck.error().message);
  if (!deck) return {};
  deck->options.TmaxIC = 30;
  deck->options.ICgenDynamic = ic_gen_dynamic;
  Rig rig(*deck, current::CurrentField::steady({-25, 0}, {{1.5, 0, 0}, {1.5, 0, 0}}));
  EXPECT_TRUE(rig.ok()) << rig.error();
  Relaxed r;
  r.start = rig.sys().initial_state().head(rig.model().n_pos);
  StateVec x;
  r.report = run::make_initial_state(rig.sys(), rig.deck().options,
                                     {run::StepRule::DeckDtM, rig.deck().options.dtM}, 0.05, x);
  r.positions = x.head(rig.model().n_pos);
  return r;
}

TEST(Relaxation, StaticAndDynamicReachTheSameShapeOfTheBnesCable) {
  const Relaxed stat = relax(0), dyn = relax(1);
  ASSERT_TRUE(stat.report.converged) << "static: residual " << stat.report.residual << " after "
                                     << stat.report.t_used;
  ASSERT_TRUE(dyn.report.converged) << "dynamic: after " << dyn.report.t_used << " s";
  const double moved = (stat.positions - stat.start).cwiseAbs().maxCoeff();
  const double apart = (stat.positions - dyn.positions).cwiseAbs().maxCoeff();
  std::printf(
      "static relaxed in %.2f s (RMS residual %.2e of the start's), dynamic in %.2f s; the shape moved "
      "%.3f m from the straight start, the two %.2e apart (largest position scalar)\n",
      stat.report.t_used, stat.report.residual / stat.report.initial_residual, dyn.report.t_used, moved,
      apart);
  EXPECT_GT(moved, 0.1);  // the current bends the cable: there is a shape to agree on
  // Both stop at threshIC 1e-3, each by its own measure (an RMS acceleration fallen 1000
  // times; tensions steady to 1e-3): agreement to a thousandth of the shape's deflection.
  EXPECT_LT(apart, 1e-3 * moved);
}

// The static solver's stopping rule (residual relative to the start's, capped at g,
// floored at 1e-9 m/s^2) on two edge cases.
run::RelaxationReport relax_text(const std::string& text) {
  Rig rig(text);
  EXPECT_TRUE(rig.ok()) << rig.error();
  if (!rig.ok()) return {};
  StateVec x;
  return run::make_initial_state(rig.sys(), rig.deck().options,
                                 {run::StepRule::DeckDtM, rig.deck().options.dtM}, 0.05, x);
}

TEST(Relaxation, AStartAlreadyAtRestHasConvergedAtOnce) {
  // A taut straight line between fixed points, no gravity, no current: at rest as it stands
  // (its residual is round-off), which a test relative to that residual alone never meets.
  DeckText d;
  d.line_types = {line_type("rope", 0.05, 20, 1e6, -1, 0, 1.2, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -20}, 0, 0, 0, 0), point_row(2, "Fixed", {0, 0, -1}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "rope", "1", "2", 18.9, 10)};
  d.options = {"rk4 tScheme", "1e-4 dtM", "25 WtrDpth", "0 g", "0 Currents", "10 TmaxIC", "0 ICgenDynamic"};
  const auto r = relax_text(d.str());
  EXPECT_TRUE(r.converged) << "residual " << r.residual << " after " << r.t_used << " s";
  EXPECT_EQ(r.t_used, 0.0);
  EXPECT_LT(r.initial_residual, 1e-9);
}

TEST(Relaxation, OneStiffLightScalarDoesNotLoosenTheTest) {
  // A slack cable hanging straight in still water (no static equilibrium: it never settles)
  // beside a 1 kg point on a one-segment line stretched 11 % (1e6 N on the point and the line's
  // end node, ~3 kg: an RMS of 2.9e4 m/s^2 over the 120 position scalars at the start). Relative to that
  // start alone, the cable's residual (~0.1 m/s^2) passed at the first check; capped at g it does not.
  DeckText d;
  d.line_types = {line_type("cable", 0.076, 4.73, 9e6, -1, 71e3, 1.2, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -25}, 0, 0, 0, 0), point_row(2, "Fixed", {0, 0, 0}, 0, 0, 0, 0),
              point_row(3, "Fixed", {5, 0, -10}, 0, 0, 0, 0), point_row(4, "Free", {6, 0, -10}, 1, 0, 0, 0)};
  d.lines = {line_row(1, "cable", "1", "2", 25.5, 40), line_row(2, "cable", "3", "4", 0.9, 1)};
  d.options = {"rk4 tScheme", "1e-4 dtM", "25 WtrDpth", "0 Currents", "1 TmaxIC", "0 ICgenDynamic"};
  const auto r = relax_text(d.str());
  EXPECT_GT(r.initial_residual, 1e4);
  EXPECT_FALSE(r.converged) << "accepted after " << r.t_used << " s at residual " << r.residual;
  EXPECT_NEAR(r.t_used, 1.0, 1e-3);
}

}  // namespace
}  // namespace vivfarm::verify
