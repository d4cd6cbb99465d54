// The two initial relaxations (docs/model-equations.md section 2.9) on the example
// deck with three BNES (free rods spliced into the cable, masses on sliders and
// chords) in a steady uniform current of 1.5 m/s: the static solver (ICgenDynamic 0,
// kinetic damping) and MoorDyn's dynamic relaxation (ICgenDynamic 1) are different
// paths to the same equilibrium, so both settle and agree on the shape.
#include <gtest/gtest.h>

#include "decks/deck_fixtures.hpp"
#include "deck/deck_reader.hpp"
#include "run/initial_condition.hpp"
#include "verify_support.hpp"

namespace vivfarm::verify {
namespace {

struct Relaxed {
  solver::RelaxationReport report;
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
  r.report = solver::make_initial_state(rig.sys(), rig.deck().options, rig.deck().options.dtM, 0.05, x);
  r.positions = x.head(rig.model().n_pos);
  return r;
}

TEST(Relaxation, StaticAndDynamicReachTheSameShapeOfTheBnesCable) {
  const Relaxed stat = relax(0), dyn = relax(1);
  ASSERT_TRUE(stat.report.converged) << "static: residual " << stat.report.residual << " after " << stat.report.t_used;
  ASSERT_TRUE(dyn.report.converged) << "dynamic: after " << dyn.report.t_used << " s";
  const double moved = (stat.positions - stat.start).cwiseAbs().maxCoeff();
  const double apart = (stat.positions - dyn.positions).cwiseAbs().maxCoeff();
  std::printf("static relaxed in %.2f s (RMS residual %.2e of the start's), dynamic in %.2f s; the shape moved "
              "%.3f m from the straight start, the two %.2e apart (largest position scalar)\n",
              stat.report.t_used, stat.report.residual / stat.report.initial_residual, dyn.report.t_used, moved, apart);
  EXPECT_GT(moved, 0.1);  // the current bends the cable: there is a shape to agree on
  // Both stop at threshIC 1e-3, each by its own measure (an RMS acceleration fallen 1000
  // times; tensions steady to 1e-3): agreement to a thousandth of the shape's deflection.
  EXPECT_LT(apart, 1e-3 * moved);
}

}  // namespace
}  // namespace vivfarm::verify
