// The paper's table of a design's BNES, read from the example deck (examples/README.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "report/bnes_table.hpp"
#include "solver/deck/deck_reader.hpp"

namespace vivfarm::report {
namespace {

TEST(BnesTable, ListsTheExampleDecksDevicesTopFirstWithTheirGeometry) {
  auto deck =
      deck::read_deck_file(std::filesystem::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat");
  ASSERT_TRUE(deck) << deck.error().message;
  // A design's values, as a case's overrides set them.
  deck->find_point(4)->mass = 4.09;
  deck->find_line_type("bungee2")->EA = 3.81e9;
  deck->find_line_type("bungee2")->BA = 3.81e3;
  auto rows = bnes_table(*deck, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), 3u);
  const double depth[] = {-6.5, -12.5, -14.5};
  for (std::size_t k = 0; k < 3; ++k) {
    const BnesRow& r = (*rows)[k];
    EXPECT_EQ(r.number, static_cast<int>(k) + 1);
    EXPECT_EQ(r.point_id, static_cast<int>(k) + 3);
    EXPECT_EQ(r.chord_type, "bungee" + std::to_string(k + 1));
    // Rod centres: the mean of the rod's ends, -6.000965 and -6.999035 for the top one.
    EXPECT_NEAR(r.depth_m, depth[k], 1e-12);
    // The mass 0.031049457 m off the rod's centre, the rod's half-length 0.499035 m.
    EXPECT_NEAR(r.phi0_deg, std::atan(0.031049457 / 0.499035) * 180 / M_PI, 1e-12);
    EXPECT_NEAR(r.phi0_deg, 3.5603, 1e-4);
  }
  EXPECT_EQ((*rows)[0].mass_kg, 4.0);
  EXPECT_EQ((*rows)[1].mass_kg, 4.09);
  EXPECT_EQ((*rows)[1].ea_n, 3.81e9);
  EXPECT_EQ((*rows)[1].ba_ns, 3.81e3);
  EXPECT_EQ((*rows)[2].ea_n, 1e6);
  EXPECT_EQ((*rows)[2].ba_ns, 300);
}

TEST(BnesTable, IsEmptyForADeckWithoutBnes) {
  auto deck = deck::read_deck_file(std::filesystem::path(VIVFARM_SOURCE_DIR) /
                                   "examples/decks/p1/cable_baseline.dat");
  ASSERT_TRUE(deck) << deck.error().message;
  auto rows = bnes_table(*deck, std::nullopt, "cable_baseline.dat");
  ASSERT_TRUE(rows) << rows.error().message;
  EXPECT_TRUE(rows->empty());
}

}  // namespace
}  // namespace vivfarm::report
