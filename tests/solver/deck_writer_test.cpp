// write_deck -> read_deck_text gives back the same deck, for the reference
// decks, a deck with sliders and one using every attachment form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/deck/deck_time_step.hpp"
#include "solver/deck/deck_writer.hpp"
#include "tests/solver/decks/deck_fixtures.hpp"

namespace vivfarm::deck {
namespace {

using vivfarm::testing::example_deck;
using vivfarm::testing::kSmallDeck;
using vivfarm::testing::reference_deck;

Deck read_file_ok(const std::filesystem::path& p) {
  Expected<Deck> d = read_deck_file(p);
  EXPECT_TRUE(d.ok()) << d.error().message;
  return d.ok() ? *d : Deck{};
}

// The deck written and read back, and what differs.
std::string round_trip_difference(const Deck& d) {
  const std::string text = write_deck(d);
  Expected<Deck> back = read_deck_text(text, "written.dat");
  if (!back) return "the written deck does not read: " + back.error().message + "\n" + text;
  // The same warnings as the original (coupled objects held), with the new file name.
  const auto after_location = [](const std::string& w) {
    const std::size_t at = w.find(": ");
    return at == std::string::npos ? w : w.substr(at);
  };
  if (back->warnings.size() != d.warnings.size())
    return "the written deck warns: " + (back->warnings.empty() ? "nothing" : back->warnings.front());
  for (std::size_t i = 0; i < d.warnings.size(); ++i)
    if (after_location(back->warnings[i]) != after_location(d.warnings[i]))
      return "the written deck warns: " + back->warnings[i];
  return deck_difference(d, *back);
}

class ReferenceRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(ReferenceRoundTrip, ReadsBackEqual) {
  const Deck d = read_file_ok(reference_deck(GetParam()));
  ASSERT_FALSE(d.lines.empty());
  EXPECT_EQ(round_trip_difference(d), "");
}

INSTANTIATE_TEST_SUITE_P(Decks, ReferenceRoundTrip,
                         ::testing::Values("steady_uniform", "p1_baseline", "p1_bnes_ea1e6"));

TEST(DeckWriter, DeckWithSlidersRoundTrips) {
  Deck d = read_file_ok(example_deck("p1", "cable_bnes3.dat"));
  ASSERT_EQ(d.sliders.size(), 3u);
  d.sliders[2].ref_dir = {0.25, 1, -0.5};  // a general direction is written as a vector
  EXPECT_EQ(round_trip_difference(d), "");
  EXPECT_NE(write_deck(d).find("SLIDERS"), std::string::npos);
}

TEST(DeckWriter, NoSlidersNoSlidersSection) {
  const Deck d = read_file_ok(reference_deck("p1_bnes_ea1e6"));
  EXPECT_EQ(write_deck(d).find("SLIDERS"), std::string::npos);
}

TEST(DeckWriter, EveryAttachmentFormRoundTrips) {
  const std::string text =
      "--- MoorDyn Input File ---\n"
      "attachments\n"
      "--- LINE TYPES ---\nh\nu\n"
      "cable 0.1 1 1e6 0 0 1 1 0 0 0.5\n"
      "--- ROD TYPES ---\nh\nu\n"
      "r 0.1 1 1 1 0 0\n"
      "--- BODIES ---\nh\nu\n"
      "1 Fixed 0 0 -5 0 0 90 10 0|0|-1 5|6|7 0.1 1 0.5\n"
      "2 Coupled 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "3 CoupledPinned 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "4 Free 0 0 -3 0 0 0 1 0 1 0 0 0\n"
      "--- RODS ---\nh\nu\n"
      "1 r Body1Pinned 0 0 0 0 0 1 1 -\n"
      "2 r Body2 0 0 0 1 0 0 1 p\n"
      "3 r Pinned 0 0 -10 0 0 -9 2 -\n"
      "4 r Free 0 0 -8 0 0 -7 2 -\n"
      "5 r Coupled 0 0 -6 0 0 -5 1 -\n"
      "6 r Turbine2 0 0 -6 0 0 -5 1 -\n"
      "7 r Fixed 0 0 -6 0 0 -5 1 -\n"
      "--- POINTS ---\nh\nu\n"
      "1 Fixed 0 0 -20 0 0 0 0\n"
      "2 Free 0 0 -15 1 0.5 0.2 1\n"
      "3 Coupled 0 0 0 0 0 0 0\n"
      "4 Body1 1 0 0 0 0 0 0\n"
      "5 Turbine3 0 0 0 0 0 0 0\n"
      "--- LINES ---\nh\nu\n"
      "1 cable 1 2 5 5 -\n"
      "2 cable 2 R4A 5 5 -\n"
      "3 cable R4B 3 5 5 pv\n"
      "--- OPTIONS ---\n"
      "0.001 dtM\n"
      "0.3 FrictionCoefficient\n"
      "--- OUTPUTS ---\n"
      "--- need this line ---\n";
  Expected<Deck> d = read_deck_text(text, "all.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(round_trip_difference(*d), "");
}

TEST(DeckWriter, NumbersKeepEveryBit) {
  Expected<Deck> r = read_deck_text(std::string(kSmallDeck), "small.dat");
  ASSERT_TRUE(r.ok()) << r.error().message;
  Deck d = *r;
  // Values with no short decimal form: all 17 significant digits must survive.
  d.points[2].mass = 0.1 + 0.2;  // 0.30000000000000004
  d.points[2].pos[1] = 1.0 / 3.0;
  d.line_types[0].EA = 9e6 * (1 + 1e-15);
  d.options.dtM = 2.0 / 3.0 * 1e-4;
  d.options.kBot = 1e-300;
  const std::string text = write_deck(d);
  Expected<Deck> back = read_deck_text(text, "written.dat");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->points[2].mass, 0.1 + 0.2);
  EXPECT_EQ(back->points[2].pos[1], 1.0 / 3.0);
  EXPECT_EQ(back->line_types[0].EA, 9e6 * (1 + 1e-15));
  EXPECT_EQ(back->options.dtM, 2.0 / 3.0 * 1e-4);
  EXPECT_EQ(back->options.kBot, 1e-300);  // changed from the default, so written
  EXPECT_EQ(deck_difference(d, *back), "");
}

TEST(DeckWriter, OverriddenDeckWritesTheNewValues) {
  Deck d = read_file_ok(reference_deck("p1_bnes_ea1e6"));
  ASSERT_TRUE(apply_override(d, "line_type.bungee.EA", 2.5e7).ok());
  ASSERT_TRUE(apply_override(d, "option.dtM", 5e-5).ok());
  Expected<Deck> back = read_deck_text(write_deck(d), "written.dat");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->line_types[1].EA, 2.5e7);
  EXPECT_EQ(back->options.dtM, 5e-5);
}

TEST(DeckWriter, AStepFromCflIsDerivedAgainFromTheWrittenLineTypes) {
  // Without dtM the step is CFL x 2 pi (L/N) sqrt(w/EA) of the stiffest segment
  // (deck_reader_test): a chord, L/N 0.5 m, w 1e-6 kg/m. At EA 1e8 instead of 1e6
  // it is ten times shorter, so the written deck must not carry the old step.
  std::string text(kSmallDeck);
  text.erase(text.find("0.0001 dtM\n"), 11);
  Expected<Deck> d = read_deck_text(text, "t.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_TRUE(apply_override(*d, "line_type.chord.EA", 1e8).ok());
  const double period = 2.0 * std::numbers::pi * 0.5 * std::sqrt(1e-6 / 1e8);
  // In memory too (a worker overrides the stored deck and runs it unwritten).
  EXPECT_NEAR(cfl_time_step(*d)->dt, 0.5 * period, 1e-15 * period);
  const std::string written = write_deck(*d);
  EXPECT_EQ(written.find("dtM"), std::string::npos) << written;
  Expected<Deck> back = read_deck_text(written, "written.dat");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->options.given.count("dtM"), 0u);
  EXPECT_NEAR(cfl_time_step(*back)->dt, 0.5 * period, 1e-15 * period);
  // So does an override of CFL itself, and a massless chord is refused as the reader refuses it.
  ASSERT_TRUE(apply_override(*d, "option.CFL", 0.1).ok());
  EXPECT_NEAR(cfl_time_step(*d)->dt, 0.1 * period, 1e-15 * period);
  const Status massless = apply_override(*d, "line_type.chord.mass_per_length", 0);
  ASSERT_FALSE(massless.ok());
  EXPECT_NE(massless.error().message.find("line 3 (type chord, Mass/m 0) makes that step 0"),
            std::string::npos)
      << massless.error().message;
  // With dtM given, an override leaves it alone.
  Expected<Deck> given = read_deck_text(std::string(kSmallDeck), "t.dat");
  ASSERT_TRUE(given.ok());
  ASSERT_TRUE(apply_override(*given, "line_type.chord.EA", 1e8).ok());
  EXPECT_EQ(given->options.dtM, 1e-4);
}

TEST(DeckDifference, SeesEachKindOfChange) {
  const Deck d = read_file_ok(reference_deck("p1_bnes_ea1e6"));
  // The edits below index into the deck: stop here if it did not read.
  ASSERT_GE(d.line_types.size(), 2u);
  ASSERT_GE(d.lines.size(), 5u);
  ASSERT_FALSE(d.points.empty());
  ASSERT_FALSE(d.outputs.empty());
  ASSERT_FALSE(d.rods.empty());
  Deck e = d;
  e.line_types[1].EA = 2e6;
  EXPECT_EQ(deck_difference(d, e), "line_types[1].EA: 1e+06 vs 2e+06");
  e = d;
  e.lines[4].end_b.id = 4;
  EXPECT_EQ(deck_difference(d, e), "lines[4].end_b: 3 vs 4");
  e = d;
  e.points.pop_back();
  EXPECT_EQ(deck_difference(d, e), "points: 5 vs 4 entries");
  e = d;
  e.options.given.erase("WtrDnsty");  // given as 1025, MoorDyn's default
  EXPECT_EQ(deck_difference(d, e), "options.given.WtrDnsty: true vs false");
  e = d;
  e.options.given.erase("dtOut");  // 0.001, not the default: still set
  EXPECT_EQ(deck_difference(d, e), "");
  e = d;
  e.outputs[0] = "FAIRTEN1";
  EXPECT_EQ(deck_difference(d, e), "outputs[0].name: 'FAIRTEN4' vs 'FAIRTEN1'");
  e = d;
  e.rods[0].attachment = Attachment::Fixed;
  EXPECT_EQ(deck_difference(d, e), "rods[0].attachment: Free vs Fixed");
}

}  // namespace
}  // namespace vivfarm::deck
