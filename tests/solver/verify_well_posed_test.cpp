// On the bare cable a tiny change of the current barely moves the objectives. That is what
// makes the accuracy bar for it (every metric within 1 % of the converged value) a
// measurement and not a draw (docs/solver-model.md, "How fast nearby runs part"). Under a
// change of one part in 1e12, over 10 s of P1, measured: auto (this test) 1.2e-7 (E_VIV),
// 1.0e-7 (E_drag) and at most 1.0e-6 (P2P); RK4 as MoorDyn steps it (1e-4 s) at most 3.4e-5;
// the fine reference (rk4c at 2.5e-5 s) at most 2.1e-4 (P2P3). The slider decks' fine
// reference moves by 1.5-41 % under the same change. Bound 1e-3, a tenth of the 1 % bar:
// a sensitivity above it would make that bar's check a draw.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/run/simulate.hpp"

namespace vivfarm::verify {
namespace {

std::vector<double> objectives(const deck::Deck& deck, const current::CurrentField& cur) {
  run::RunSettings s;
  s.t_end = 10.0;
  s.scheme = "auto";
  const auto r = run::simulate(deck, cur, s);
  EXPECT_TRUE(static_cast<bool>(r));
  if (!r) return {};
  EXPECT_EQ(r->status, run::RunStatus::Ok);
  return {r->E_VIV, r->E_drag, r->P2P.at(0), r->P2P.at(1), r->P2P.at(2)};
}

TEST(WellPosed, BareCableObjectivesBarelyMoveWhenTheCurrentChangesByOnePartIn1e12) {
  const auto deck =
      deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_baseline.dat");
  ASSERT_TRUE(static_cast<bool>(deck));
  const auto cur = current::read_deck_current(*deck);
  ASSERT_TRUE(static_cast<bool>(cur));
  const auto a = objectives(*deck, *cur);
  const auto b = objectives(*deck, cur->scaled(1 + 1e-12));
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  bool moved = false;
  for (size_t k = 0; k < a.size(); ++k) {
    const double rel = std::abs(b[k] - a[k]) / std::abs(a[k]);
    EXPECT_LT(rel, 1e-3) << "objective " << k << ": " << a[k] << " against " << b[k];
    moved = moved || b[k] != a[k];
  }
  // The change reached the run: otherwise the bound above says nothing.
  EXPECT_TRUE(moved);
}

}  // namespace
}  // namespace vivfarm::verify
