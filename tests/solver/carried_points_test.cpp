// Which BNES masses the split carries on their rods (physics/carried_points.hpp):
// free points with mass whose lines are all one-segment chords from the ends
// of one free rod, and nothing else.
#include <gtest/gtest.h>

#include <string>

#include "solver/deck/deck_reader.hpp"
#include "solver/physics/carried_points.hpp"
#include "tests/solver/verify_free_bnes.hpp"

namespace vivfarm::verify {
namespace {

TEST(CarriedPoints, TheExampleDeckWithoutSlidersCarriesItsThreeMasses) {
  auto d = deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_bnes3.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  deck::Deck deck = *d;
  {
    Rig with_sliders(deck);
    ASSERT_TRUE(with_sliders.ok()) << with_sliders.error();
    EXPECT_TRUE(physics::find_carried_points(with_sliders.model()).empty());  // sliders are their own flow
  }
  deck.sliders.clear();
  Rig rig(deck);
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const auto carried = physics::find_carried_points(m);
  ASSERT_EQ(carried.size(), 3u);
  for (const auto& cp : carried) {
    // Points 3, 4, 5 of the deck on rods 1, 2, 3: two chords each, one to each end.
    ASSERT_EQ(cp.lines.size(), 2u);
    EXPECT_EQ(m.points[static_cast<size_t>(cp.point)].mass, 4.0);
    const double half = 0.5 * m.rods[static_cast<size_t>(cp.rod)].length;
    EXPECT_DOUBLE_EQ(cp.arms[0] * cp.arms[1], -half * half);
  }
}

TEST(CarriedPoints, HeldRodsMasslessPointsAndOtherLinesAreNotCarried) {
  {
    DeckText held = free_bnes(false);
    held.rods = {rod_row(1, "bnesrod", "Fixed", {0, 0, kZc + kL}, {0, 0, kZc - kL}, 2)};
    Rig rig(held.str());
    ASSERT_TRUE(rig.ok()) << rig.error();
    EXPECT_TRUE(physics::find_carried_points(rig.model()).empty());
  }
  {
    // No mass of its own; the chords' 1 g/m (the model asks a free point for some mass).
    DeckText massless = free_bnes(false);
    massless.line_types = {line_type("chord", 0.0001, 1e-3, kEA, 0, 0, 0, 0, 0, 0)};
    massless.points = {point_row(1, "Free", {0, 0.045, kZc}, 0, 0, 0, 0)};
    Rig rig(massless.str());
    ASSERT_TRUE(rig.ok()) << rig.error();
    EXPECT_TRUE(physics::find_carried_points(rig.model()).empty());
  }
  {
    // A third line from the mass to an anchor: not a BNES on its rod alone.
    DeckText tied = free_bnes(false);
    tied.points.push_back(point_row(2, "Fixed", {0, 1.0, kZc}, 0, 0, 0, 0));
    tied.lines.push_back(line_row(3, "chord", "1", "2", 1.0, 1));
    Rig rig(tied.str());
    ASSERT_TRUE(rig.ok()) << rig.error();
    EXPECT_TRUE(physics::find_carried_points(rig.model()).empty());
  }
  {
    DeckText free = free_bnes(false);
    Rig rig(free.str());
    ASSERT_TRUE(rig.ok()) << rig.error();
    EXPECT_EQ(physics::find_carried_points(rig.model()).size(), 1u);  // the control
  }
}

}  // namespace
}  // namespace vivfarm::verify
