// BNES detection, the baseline deck and mass matching on the example decks
// (examples/decks/p1/cable_bnes3.dat, the paper's cable with three BNES).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "study/baseline_deck.hpp"
#include "study/bnes_layout.hpp"
#include "study/case_overrides.hpp"
#include "study/mass_budget.hpp"

namespace vivfarm::study {
namespace {

const std::string kDecks = std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/";

deck::Deck read(const std::string& name) {
  auto deck = deck::read_deck_file(kDecks + name);
  EXPECT_TRUE(deck.ok()) << deck.error().message;
  return deck.ok() ? *deck : deck::Deck{};
}

TEST(BnesLayout, DetectsTheThreeMassesTheirChordsAndSliders) {
  const deck::Deck deck = read("cable_bnes3.dat");
  auto layout = find_bnes(deck, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok()) << layout.error().message;
  // The deck: points 3, 4, 5 on rods 1, 2, 3; chords 5-10; sliders 1-3.
  EXPECT_EQ(layout->points, (std::set<int>{3, 4, 5}));
  EXPECT_EQ(layout->chord_lines, (std::set<int>{5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(layout->sliders, (std::set<int>{1, 2, 3}));
  EXPECT_EQ(layout->chord_line_types, (std::set<std::string>{"bungee1", "bungee2", "bungee3"}));
  EXPECT_EQ(layout->cable_line_types, (std::set<std::string>{"cable"}));
  ASSERT_EQ(layout->devices.size(), 3u);
  EXPECT_EQ(layout->devices[0].rods, (std::set<int>{1}));
  EXPECT_EQ(layout->devices[2].chord_lines, (std::vector<int>{9, 10}));
}

TEST(BnesLayout, ExplicitListIsCheckedAndLimitsTheDevices) {
  const deck::Deck deck = read("cable_bnes3.dat");
  auto two = find_bnes(deck, std::vector<int>{3, 5}, "cable_bnes3.dat");
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two->points, (std::set<int>{3, 5}));
  EXPECT_EQ(two->chord_lines, (std::set<int>{5, 6, 9, 10}));
  // Point 1 is the anchor: Fixed, not a BNES mass.
  auto anchor = find_bnes(deck, std::vector<int>{1}, "cable_bnes3.dat");
  ASSERT_FALSE(anchor.ok());
  EXPECT_NE(anchor.error().message.find("bnes point 1 is not a BNES mass: it is not a Free point"),
            std::string::npos)
      << anchor.error().message;
  auto missing = find_bnes(deck, std::vector<int>{9}, "cable_bnes3.dat");
  ASSERT_FALSE(missing.ok());
}

TEST(BnesLayout, BareCableHasNone) {
  auto layout = find_bnes(read("cable_baseline.dat"), std::nullopt, "cable_baseline.dat");
  ASSERT_TRUE(layout.ok());
  EXPECT_TRUE(layout->devices.empty());
}

TEST(BaselineDeck, HasNoFreePointsChordsOrSlidersAndKeepsTheRods) {
  const deck::Deck deck = read("cable_bnes3.dat");
  auto layout = find_bnes(deck, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok());
  const deck::Deck base = make_baseline_deck(deck, *layout);
  for (const auto& p : base.points) EXPECT_NE(p.attachment, deck::Attachment::Free) << p.id;
  EXPECT_EQ(base.points.size(), 2u);  // anchor and fairlead
  EXPECT_TRUE(base.sliders.empty());
  ASSERT_EQ(base.lines.size(), 4u);  // the four cable lines between the rods
  for (const auto& line : base.lines) {
    EXPECT_EQ(line.type, "cable");
    EXPECT_GT(line.num_segs, 1);
  }
  EXPECT_EQ(base.rods.size(), 3u);
  ASSERT_EQ(base.line_types.size(), 1u);
  EXPECT_EQ(base.line_types[0].name, "cable");
  // POINT3PY..POINT5PY named removed masses; the line channels stay.
  EXPECT_EQ(base.outputs, (std::vector<std::string>{"FAIRTEN4", "ANCHTEN1"}));
  auto again = find_bnes(base, std::nullopt, "baseline");
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->devices.empty());
}

TEST(BaselineDeck, RenumbersWhatFollowsARemovedPoint) {
  // Move the masses to the front (ids 1-3): the anchor and fairlead become 4, 5.
  deck::Deck deck = read("cable_bnes3.dat");
  auto renumber = [](int id) { return id >= 3 ? id - 2 : id + 3; };
  for (auto& p : deck.points) p.id = renumber(p.id);
  for (auto& line : deck.lines) {
    for (deck::LineEnd* end : {&line.end_a, &line.end_b}) {
      if (end->kind == deck::LineEnd::Kind::Point) end->id = renumber(end->id);
    }
  }
  for (auto& s : deck.sliders) s.point_id = renumber(s.point_id);
  deck.outputs = {"FAIRTEN4", "ANCHTEN1", "POINT1PY", "Point4PX"};
  auto layout = find_bnes(deck, std::nullopt, "reordered");
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->points, (std::set<int>{1, 2, 3}));
  const deck::Deck base = make_baseline_deck(deck, *layout);
  ASSERT_EQ(base.points.size(), 2u);
  EXPECT_EQ(base.points[0].id, 1);
  EXPECT_EQ(base.points[0].pos[2], -25.0);  // the anchor, once id 4
  EXPECT_EQ(base.lines[0].end_a.id, 1);     // line 1 starts at the anchor
  EXPECT_EQ(base.lines[3].end_b.id, 2);     // line 4 ends at the fairlead
  EXPECT_EQ(base.outputs, (std::vector<std::string>{"FAIRTEN4", "ANCHTEN1", "Point1PX"}));
}

TEST(MassBudget, ExampleDeckWeighsWhatTheGeometrySays) {
  const deck::Deck deck = read("cable_bnes3.dat");
  auto layout = find_bnes(deck, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok());
  auto budget = mass_budget(deck, *layout, "cable_bnes3.dat");
  ASSERT_TRUE(budget.ok());
  // Cable lines: 10.2282 + 1.024695 + 5.11558 + 6.137315 = 22.50579 m of 4.73 kg/m.
  EXPECT_NEAR(budget->cable_lines, 22.50579 * 4.73, 1e-9);
  // Rods: 3 x 0.99807 m of 4.73 kg/m (ends at z_c +- 0.499035).
  EXPECT_NEAR(budget->rods, 3 * 0.99807 * 4.73, 1e-9);
  EXPECT_EQ(budget->bnes_masses, 12.0);                // 3 x 4 kg
  EXPECT_NEAR(budget->chords, 6 * 0.5 * 1e-6, 1e-18);  // six 0.5 m chords of 1e-6 kg/m
  EXPECT_EQ(budget->other_points, 0.0);
}

TEST(MassBudget, BaselineWeighsWhatTheBareCableWeighs) {
  // The baseline keeps the rods as splices: 22.50579 m of line + 2.99421 m of
  // rod = the bare cable's 25.5 m, all at 4.73 kg/m.
  const deck::Deck deck = read("cable_bnes3.dat");
  auto layout = find_bnes(deck, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok());
  auto base = mass_budget(make_baseline_deck(deck, *layout), BnesLayout{}, "baseline");
  auto bare = mass_budget(read("cable_baseline.dat"), BnesLayout{}, "cable_baseline.dat");
  ASSERT_TRUE(base.ok() && bare.ok());
  EXPECT_NEAR(bare->total(), 25.5 * 4.73, 1e-12);
  EXPECT_NEAR(base->total(), bare->total(), 1e-9);
}

TEST(MassMatching, ConservesTheBaselineTotalForRandomDesigns) {
  const deck::Deck deck = read("cable_bnes3.dat");
  auto layout = find_bnes(deck, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok());
  auto base = mass_budget(make_baseline_deck(deck, *layout), BnesLayout{}, "baseline");
  ASSERT_TRUE(base.ok());
  std::mt19937_64 engine(3u);
  std::uniform_real_distribution<double> mass(3.0, 5.0);  // kg, the paper's range
  for (int trial = 0; trial < 200; ++trial) {
    deck::Deck design = deck;
    const double m[3] = {mass(engine), mass(engine), mass(engine)};
    for (int j = 0; j < 3; ++j) {
      ASSERT_TRUE(deck::apply_override(design, "point." + std::to_string(3 + j) + ".mass", m[j]).ok());
    }
    auto match = match_mass(design, *layout, base->total(), "trial");
    ASSERT_TRUE(match.ok()) << match.error().message;
    // f = (M_base - sum M_j - chords) / M_cable, from the budget definitions.
    const double expected_f = (base->total() - (m[0] + m[1] + m[2]) - 3e-6) / (25.5 * 4.73);
    EXPECT_NEAR(match->factor, expected_f, 1e-12);
    ASSERT_EQ(match->overrides.size(), 2u);  // line type "cable", rod type "bnesrod"
    EXPECT_EQ(match->overrides[0].first, line_type_mass_path("cable"));
    EXPECT_EQ(match->overrides[1].first, rod_type_mass_path("bnesrod"));
    ASSERT_TRUE(apply_overrides(design, match->overrides, "trial").ok());
    auto after = mass_budget(design, *layout, "trial");
    ASSERT_TRUE(after.ok());
    EXPECT_NEAR(after->total(), base->total(), 1e-12 * base->total()) << "trial " << trial;
    EXPECT_LT(after->cable(), base->total() - 9.0);  // lighter by at least 3 x 3 kg
  }
}

TEST(MassMatching, RefusesWhenTheBnesOutweighTheCable) {
  deck::Deck design = read("cable_bnes3.dat");
  auto layout = find_bnes(design, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok());
  ASSERT_TRUE(deck::apply_override(design, "point.3.mass", 500.0).ok());
  auto match = match_mass(design, *layout, 120.615, "study t case 9");
  ASSERT_FALSE(match.ok());
  EXPECT_NE(match.error().message.find("study t case 9: mass matching impossible"), std::string::npos)
      << match.error().message;
}

TEST(MassMatching, RefusesChordsThatShareTheCablesLineType) {
  deck::Deck design = read("cable_bnes3.dat");
  auto layout = find_bnes(design, std::nullopt, "cable_bnes3.dat");
  ASSERT_TRUE(layout.ok());
  for (auto& line : design.lines) {
    if (line.id == 5) line.type = "cable";
  }
  BnesLayout shared = *layout;
  shared.cable_line_types.insert("cable");
  auto match = match_mass(design, shared, 120.615, "t");
  ASSERT_FALSE(match.ok());
  EXPECT_NE(match.error().message.find("chord line 5 uses the cable's line type"), std::string::npos)
      << match.error().message;
}

}  // namespace
}  // namespace vivfarm::study
