// Coupled points, rods and bodies (moved by a host program in MoorDyn) are held
// where the deck puts them, since vivfarm runs alone: the run is the same, to
// the last bit, as with Fixed in their place, and the deck reader says so.
#include <gtest/gtest.h>

#include "solver/deck/deck_reader.hpp"
#include "solver/run/simulate.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

// A cable from an anchor to a fairlead whose attachment is `fairlead`, in a
// steady current with a cross-flow part (so the run has drag, motion and P2P).
std::string deck_with_fairlead(const std::string& fairlead) {
  DeckText d;
  d.line_types = {line_type("cable", 0.076, 4.73, 9e6, -1, 71e3, 1.2, 1.0, 0, 0) + " 0.8"};
  d.points = {point_row(1, "Fixed", {0, 0, -25}, 0, 0, 0, 0), point_row(2, fairlead, {1, 0, 0}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "cable", "1", "2", 25.5, 20)};
  d.options = {"rk4 tScheme", "1e-4 dtM", "25 WtrDpth", "1 Currents", "0 TmaxIC"};
  return d.str();
}

run::RunResult run(const std::string& text) {
  auto deck = deck::read_deck_text(text, "c.dat");
  EXPECT_TRUE(deck.ok()) << (deck.ok() ? "" : deck.error().message);
  if (!deck) return {};
  const auto current = current::CurrentField::steady({-25, 0}, {{1.0, 0.3, 0}, {1.0, 0.3, 0}});
  run::RunSettings s;
  s.t_end = 0.5;
  s.window_b = 0.5;
  s.sensor_z = {-10};
  auto r = run::simulate(*deck, current, s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : run::RunResult{};
}

TEST(CoupledObjects, ACoupledFairleadRunsAsAFixedOneAndIsNamedInAWarning) {
  const run::RunResult fixed = run(deck_with_fairlead("Fixed"));
  ASSERT_GT(std::abs(fixed.E_drag), 0.0);  // a run that does something
  ASSERT_GT(fixed.P2P.at(0), 0.0);
  for (const char* word : {"Vessel", "Coupled", "Cpld", "Turbine1"}) {
    const std::string text = deck_with_fairlead(word);
    auto deck = deck::read_deck_text(text, "c.dat");
    ASSERT_TRUE(deck.ok()) << word << ": " << deck.error().message;
    ASSERT_EQ(deck->warnings.size(), 1u) << word;  // the fairlead row is line 11 of DeckText's layout
    EXPECT_NE(deck->warnings[0].find("c.dat:11: point 2 is coupled"), std::string::npos) << deck->warnings[0];
    EXPECT_NE(deck->warnings[0].find("held where the deck puts it"), std::string::npos) << deck->warnings[0];
    const run::RunResult coupled = run(text);
    EXPECT_EQ(coupled.E_drag, fixed.E_drag) << word;
    EXPECT_EQ(coupled.E_VIV, fixed.E_VIV) << word;
    EXPECT_EQ(coupled.P2P, fixed.P2P) << word;
  }
}

// The cable's top end on a body (its point at the body's origin) or on a rod's end A,
// the body or rod being `attachment`.
std::string deck_with_top_on(const std::string& holder, const std::string& attachment) {
  DeckText d;
  d.line_types = {line_type("cable", 0.076, 4.73, 9e6, -1, 71e3, 1.2, 1.0, 0, 0) + " 0.8"};
  d.points = {point_row(1, "Fixed", {0, 0, -25}, 0, 0, 0, 0)};
  if (holder == "body") {
    d.bodies = {"1 " + attachment + " 1 0 0 0 0 0 0 0 0 0 0 0"};
    d.points.push_back(point_row(2, "Body1", {0, 0, 0}, 0, 0, 0, 0));
    d.lines = {line_row(1, "cable", "1", "2", 25.5, 20)};
  } else {
    d.rod_types = {"stub 0.1 10 1 1 0 0"};
    d.rods = {rod_row(1, "stub", attachment, {1, 0, 0}, {1, 0, 1}, 1)};
    d.lines = {line_row(1, "cable", "1", "R1A", 25.5, 20)};
  }
  d.options = {"rk4 tScheme", "1e-4 dtM", "25 WtrDpth", "1 Currents", "0 TmaxIC"};
  return d.str();
}

TEST(CoupledObjects, ACoupledBodyOrRodRunsAsAFixedOne) {
  for (const char* holder : {"body", "rod"}) {
    const run::RunResult fixed = run(deck_with_top_on(holder, "Fixed"));
    ASSERT_GT(std::abs(fixed.E_drag), 0.0) << holder;
    const std::string text = deck_with_top_on(holder, "Coupled");
    auto deck = deck::read_deck_text(text, "c.dat");
    ASSERT_TRUE(deck.ok()) << holder << ": " << deck.error().message;
    ASSERT_EQ(deck->warnings.size(), 1u) << holder;
    EXPECT_NE(deck->warnings[0].find(std::string(holder) + " 1 is coupled"), std::string::npos)
        << deck->warnings[0];
    const run::RunResult coupled = run(text);
    EXPECT_EQ(coupled.E_drag, fixed.E_drag) << holder;
    EXPECT_EQ(coupled.P2P, fixed.P2P) << holder;
  }
  // A body point at the body's origin, the body at (1, 0, 0): the fairlead of the deck above.
  EXPECT_EQ(run(deck_with_top_on("body", "Fixed")).E_drag, run(deck_with_fairlead("Fixed")).E_drag);
}

}  // namespace
}  // namespace vivfarm::verify
