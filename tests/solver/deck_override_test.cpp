// Override paths: each reads the deck's value, writes a new one that reads
// back, and refuses what the reader would refuse.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/deck/deck_writer.hpp"
#include "tests/solver/decks/deck_fixtures.hpp"

namespace vivfarm::deck {
namespace {

using vivfarm::testing::reference_deck;

Deck bnes_deck() {
  Expected<Deck> d = read_deck_file(reference_deck("p1_bnes_ea1e6"));
  EXPECT_TRUE(d.ok()) << d.error().message;
  return d.ok() ? *d : Deck{};
}

double read_ok(const Deck& d, std::string_view path) {
  Expected<double> v = read_field(d, path);
  EXPECT_TRUE(v.ok()) << path << ": " << v.error().message;
  return v.ok() ? *v : -1;
}

std::string override_error(Deck& d, std::string_view path, double value) {
  Status s = apply_override(d, path, value);
  EXPECT_FALSE(s.ok()) << path << " = " << value << " was accepted";
  return s.ok() ? "" : s.error().message;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(DeckOverride, ReadsTheValuesOfTheFile) {
  const Deck d = bnes_deck();
  // p1_bnes_ea1e6.dat: line 7 "bungee 0.0001 1e-6 1e+06 300 ...", line 6 cable Cl 1.2,
  // rod 2 Za -12.000965 (line 16), point 4 mass 4.0 at z -12.5 (line 24), line 2 length
  // 1.024695 (line 30), options dtM 0.0001 and WtrDpth 25.
  EXPECT_EQ(read_ok(d, "line_type.bungee.EA"), 1e6);
  EXPECT_EQ(read_ok(d, "line_type.bungee.BA"), 300);
  EXPECT_EQ(read_ok(d, "line_type.cable.Cl"), 1.2);
  EXPECT_EQ(read_ok(d, "line_type.cable.mass_per_length"), 4.73);
  EXPECT_EQ(read_ok(d, "rod_type.bnesrod.diameter"), 0.076);
  EXPECT_EQ(read_ok(d, "rod.2.za"), -12.000965);
  EXPECT_EQ(read_ok(d, "rod.2.num_segs"), 2);
  EXPECT_EQ(read_ok(d, "point.4.mass"), 4.0);
  EXPECT_EQ(read_ok(d, "point.4.z"), -12.5);
  EXPECT_EQ(read_ok(d, "line.2.unstretched_length"), 1.024695);
  EXPECT_EQ(read_ok(d, "line.2.length"), 1.024695);  // the alias the example studies use
  EXPECT_EQ(read_ok(d, "line.1.num_segs"), 16);
  EXPECT_EQ(read_ok(d, "option.dtM"), 1e-4);
  EXPECT_EQ(read_ok(d, "option.depth"), 25);          // MoorDyn alias of WtrDpth
  EXPECT_EQ(read_ok(d, "option.kb"), 3e6);            // not in the file: MoorDyn's default
  EXPECT_EQ(read_ok(d, "line_type.bungee.ea"), 1e6);  // field names ignore case
}

TEST(DeckOverride, EveryPathWritesAValueThatReadsBack) {
  const Deck original = bnes_deck();
  const std::vector<std::string> paths = override_paths(original);
  // 2 line types x 12 + 1 rod type x 6 + 3 free points x 7 + 2 fixed points x 3 (x, y, z: their
  // mass, volume, CdA and Ca act on nothing) + 10 lines x 2 + 3 rods x 7 + 18 numeric options
  // (deck_options.cpp's table less tScheme).
  EXPECT_EQ(paths.size(), 24u + 6u + 21u + 6u + 20u + 21u + 18u);
  for (const std::string& path : paths) {
    Deck d = original;
    const double before = read_ok(d, path);
    // A value valid for every field: counts and switches take a whole number in range.
    const double value = path.find("num_segs") != std::string::npos                   ? before + 1
                         : path == "option.Currents" || path == "option.ICgenDynamic" ? (before == 0 ? 1 : 0)
                         : path == "option.writeLog"                                  ? before + 1
                                                                                      : before + 0.5;
    Status s = apply_override(d, path, value);
    ASSERT_TRUE(s.ok()) << path << ": " << s.error().message;
    EXPECT_EQ(read_ok(d, path), value) << path;
    // And the written deck carries it.
    Expected<Deck> back = read_deck_text(write_deck(d), "written.dat");
    ASSERT_TRUE(back.ok()) << path << ": " << back.error().message;
    EXPECT_EQ(read_ok(*back, path), value) << path;
  }
}

TEST(DeckOverride, OptionOverrideIsRecordedAsGiven) {
  Deck d = bnes_deck();
  ASSERT_TRUE(apply_override(d, "option.rho", 1000).ok());
  EXPECT_EQ(d.options.WtrDnsty, 1000);
  EXPECT_EQ(d.options.given.at("WtrDnsty"), "1000");
  ASSERT_TRUE(apply_override(d, "option.cBot", 1e4).ok());
  EXPECT_EQ(d.options.cBot, 1e4);
  EXPECT_EQ(d.options.given.count("cBot"), 1u);
}

TEST(DeckOverride, VivCoefficientTurnsVivOn) {
  Deck d = bnes_deck();
  ASSERT_FALSE(d.line_types[1].has_viv);  // bungee: 10 columns
  ASSERT_TRUE(apply_override(d, "line_type.bungee.Cl", 0.8).ok());
  EXPECT_TRUE(d.line_types[1].has_viv);
  EXPECT_EQ(d.line_types[1].Cl, 0.8);
}

TEST(DeckOverride, RefusesWhatTheReaderRefuses) {
  Deck d = bnes_deck();
  const Deck before = d;
  EXPECT_EQ(override_error(d, "line_type.bungee.EA", 0),
            "override path 'line_type.bungee.EA': expected a value > 0, got 0");
  EXPECT_EQ(override_error(d, "line_type.cable.diameter", -0.1),
            "override path 'line_type.cable.diameter': expected a value > 0, got -0.1");
  EXPECT_EQ(override_error(d, "point.3.mass", -1),
            "override path 'point.3.mass': expected a value >= 0, got -1");
  EXPECT_EQ(override_error(d, "line.5.num_segs", 2.5),
            "override path 'line.5.num_segs': expected a whole number >= 1, got 2.5");
  EXPECT_EQ(override_error(d, "line.5.length", 0),
            "override path 'line.5.length': expected a value > 0, got 0");
  EXPECT_TRUE(has(override_error(d, "option.Currents", 3), "must be one of 0, 1, 2, got 3"));
  EXPECT_TRUE(has(override_error(d, "option.dtM", 0), "option dtM (time step) must be a value > 0"));
  EXPECT_TRUE(has(override_error(d, "rod.1.zb", -14.000965), "rod ends A and B would coincide"));
  EXPECT_TRUE(has(override_error(d, "point.3.mass", std::nan("")), "expected a finite value"));
  // Point 1 is the Fixed anchor: its mass would be a design variable without effect.
  EXPECT_EQ(override_error(d, "point.1.mass", 4),
            "override path 'point.1.mass': point 1 is Fixed, so its mass has no effect (only a Free "
            "point's does)");
  EXPECT_EQ(read_ok(d, "point.1.mass"), 0);                                   // reading it is fine
  EXPECT_TRUE(has(override_error(d, "point.2.CDA", 1), "point 2 is Fixed"));  // names ignore case
  EXPECT_EQ(deck_difference(before, d), "");  // refused overrides change nothing
}

TEST(DeckOverride, UnknownPathsSayWhatIsValid) {
  Deck d = bnes_deck();
  EXPECT_EQ(override_error(d, "pointz.3.mass", 1),
            "override path 'pointz.3.mass': expected one of line_type.<name>.<field>, "
            "rod_type.<name>.<field>, point.<id>.<field>, line.<id>.<field>, rod.<id>.<field> "
            "or option.<keyword>");
  EXPECT_EQ(override_error(d, "point.3.mas", 1),
            "override path 'point.3.mas': no field 'mas' on a point; the fields are mass, "
            "volume, CdA, Ca, x, y, z");
  EXPECT_EQ(override_error(d, "point.9.mass", 1),
            "override path 'point.9.mass': no point 9 (point ids run 1..5)");
  EXPECT_EQ(override_error(d, "line_type.bungie.EA", 1),
            "override path 'line_type.bungie.EA': no line type 'bungie' (cable, bungee)");
  EXPECT_EQ(override_error(d, "point.three.mass", 1),
            "override path 'point.three.mass': expected a whole-number point id, got 'three'");
  EXPECT_TRUE(has(override_error(d, "option.tScheme", 1),
                  "expected a numeric option keyword (writeLog, dtM, CFL, WtrDpth"));
  EXPECT_TRUE(has(override_error(d, "option.Frobnicate", 1), "expected a numeric option keyword"));
  EXPECT_TRUE(has(override_error(d, "point.3", 1), "expected one of"));
  Expected<double> r = read_field(d, "rod.4.xa");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "override path 'rod.4.xa': no rod 4 (rod ids run 1..3)");
}

}  // namespace
}  // namespace vivfarm::deck
