// The bare cable is a well-posed problem (docs/solver-model.md, "How fast nearby
// runs part"): on the example bare cable under P1, changing the current in its
// twelfth digit moves auto's objectives over 10 s by about 1e-7 (E_VIV 1.2e-7,
// E_drag 1.0e-7, P2P at most 1e-6, measured), where the BNES decks move by 1.5-41 %.
// The bound, 1e-4, is a hundredth of the 1 % the benchmark holds auto to on this
// deck: a model or scheme change that made the bare cable sensitive would break
// that accuracy claim, and this test.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "current/current_reader.hpp"
#include "deck/deck_reader.hpp"
#include "run/simulate.hpp"

namespace vivfarm::verify {
namespace {

std::vector<double> objectives(const deck::Deck& deck, const current::CurrentField& cur) {
  solver::RunSettings s;
  s.t_end = 10.0;
  s.scheme = "auto";
  const auto r = solver::simulate(deck, cur, s);
  EXPECT_TRUE(static_cast<bool>(r));
  if (!r) return {};
  EXPECT_EQ(r->status, solver::RunStatus::Ok);
  return {r->E_VIV, r->E_drag, r->P2P.at(0), r->P2P.at(1), r->P2P.at(2)};
}

TEST(WellPosed, BareCableObjectivesBarelyMoveWhenTheCurrentChangesInItsTwelfthDigit) {
  const auto deck = deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_baseline.dat");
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
    EXPECT_LT(rel, 1e-4) << "objective " << k << ": " << a[k] << " against " << b[k];
    moved = moved || b[k] != a[k];
  }
  // The change reached the run: otherwise the bound above says nothing.
  EXPECT_TRUE(moved);
}

}  // namespace
}  // namespace vivfarm::verify
