// Reading MoorDyn v2 decks: the reference decks as MoorDyn v2.7.1 read them,
// MoorDyn's aliases, and every class of bad input with its file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/deck/deck_reader.hpp"
#include "solver/deck/deck_time_step.hpp"
#include "tests/solver/decks/deck_fixtures.hpp"

namespace vivfarm::deck {
namespace {

using vivfarm::testing::example_deck;
using vivfarm::testing::kSmallDeck;
using vivfarm::testing::reference_deck;
using vivfarm::testing::small_deck_with;
using vivfarm::testing::small_deck_with_slider;

Deck read_ok(const std::string& text) {
  Expected<Deck> d = read_deck_text(text, "t.dat");
  EXPECT_TRUE(d.ok()) << d.error().message;
  return d.ok() ? *d : Deck{};
}

// The error message, which the caller expects to fail.
std::string read_error(const std::string& text) {
  Expected<Deck> d = read_deck_text(text, "t.dat");
  EXPECT_FALSE(d.ok()) << "the deck was accepted";
  return d.ok() ? "" : d.error().message;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---- the reference decks ---------------------------------------------------

TEST(DeckReaderReference, SteadyUniformMatchesTheFile) {
  Expected<Deck> r = read_deck_file(reference_deck("steady_uniform"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Deck& d = *r;
  EXPECT_EQ(d.path, reference_deck("steady_uniform"));
  EXPECT_EQ(d.title, "steady_uniform: vertical cable 25.5 m, depth 25 m, U1.5");  // line 2
  ASSERT_EQ(d.line_types.size(), 1u);
  // Line 6: cable 0.076 4.73 9e6 -1 71e3 1.2 1.0 0.0 0.0 1.2 0.08 0.18 (13 columns).
  const LineType& c = d.line_types[0];
  EXPECT_EQ(c.name, "cable");
  EXPECT_EQ(c.loc.line, 6);
  EXPECT_DOUBLE_EQ(c.diameter, 0.076);
  EXPECT_DOUBLE_EQ(c.mass_per_length, 4.73);
  EXPECT_DOUBLE_EQ(c.EA, 9e6);
  EXPECT_DOUBLE_EQ(c.BA, -1);
  EXPECT_DOUBLE_EQ(c.EI, 71e3);
  EXPECT_DOUBLE_EQ(c.Cd, 1.2);
  EXPECT_DOUBLE_EQ(c.Ca, 1.0);
  EXPECT_DOUBLE_EQ(c.CdAx, 0.0);
  EXPECT_DOUBLE_EQ(c.CaAx, 0.0);
  EXPECT_TRUE(c.has_viv);
  EXPECT_DOUBLE_EQ(c.Cl, 1.2);
  EXPECT_DOUBLE_EQ(c.dF, 0.08);
  EXPECT_DOUBLE_EQ(c.cF, 0.18);
  // POINTS, lines 10-11: fixed anchor at z = -25, fixed fairlead at z = 0.
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[0].attachment, Attachment::Fixed);
  EXPECT_EQ(d.points[0].pos, (Vec3{0, 0, -25}));
  EXPECT_EQ(d.points[1].pos, (Vec3{0, 0, 0}));
  EXPECT_EQ(d.points[1].loc.line, 11);
  // LINES, line 15: 1 cable 1 2 25.5 40 pvVD.
  ASSERT_EQ(d.lines.size(), 1u);
  const Line& l = d.lines[0];
  EXPECT_EQ(l.type, "cable");
  EXPECT_EQ(l.end_a.kind, LineEnd::Kind::Point);
  EXPECT_EQ(l.end_a.id, 1);
  EXPECT_EQ(l.end_b.id, 2);
  EXPECT_DOUBLE_EQ(l.unstretched_length, 25.5);
  EXPECT_EQ(l.num_segs, 40);
  EXPECT_EQ(l.outputs, "pvVD");
  EXPECT_EQ(l.loc.line, 15);
  // OPTIONS, lines 17-29.
  const Options& o = d.options;
  EXPECT_EQ(o.writeLog, 2);
  EXPECT_EQ(o.tScheme, "rk4");
  EXPECT_DOUBLE_EQ(o.dtM, 1e-4);
  EXPECT_DOUBLE_EQ(o.WtrDpth, 25.0);
  EXPECT_DOUBLE_EQ(o.WtrDnsty, 1025);
  EXPECT_DOUBLE_EQ(o.g, 9.81);
  EXPECT_EQ(o.Currents, 1);
  EXPECT_DOUBLE_EQ(o.CdScaleIC, 1.0);
  EXPECT_EQ(o.ICgenDynamic, 1);
  EXPECT_DOUBLE_EQ(o.dtIC, 1.0);
  EXPECT_DOUBLE_EQ(o.TmaxIC, 30);
  EXPECT_DOUBLE_EQ(o.threshIC, 0.001);
  EXPECT_DOUBLE_EQ(o.dtOut, 0.001);
  EXPECT_EQ(o.given.size(), 13u);  // thirteen option rows
  EXPECT_EQ(o.given.at("dtM"), "0.0001");
  // Not in the file: MoorDyn's defaults.
  EXPECT_DOUBLE_EQ(o.kBot, 3.0e6);
  EXPECT_DOUBLE_EQ(o.cBot, 3.0e5);
  EXPECT_EQ(d.outputs, (std::vector<std::string>{"FAIRTEN1", "ANCHTEN1"}));
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  EXPECT_TRUE(d.sliders.empty());
  EXPECT_TRUE(d.rods.empty());
}

TEST(DeckReaderReference, P1BaselineIsTheDynamicCurrentVariant) {
  Expected<Deck> r = read_deck_file(reference_deck("p1_baseline"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  // The file differs from steady_uniform.dat in Currents (2) and TmaxIC (0) only.
  EXPECT_EQ(r->options.Currents, 2);
  EXPECT_DOUBLE_EQ(r->options.TmaxIC, 0);
  EXPECT_EQ(r->lines.at(0).num_segs, 40);
  EXPECT_TRUE(r->warnings.empty());
}

TEST(DeckReaderReference, P1BnesMatchesTheFile) {
  Expected<Deck> r = read_deck_file(reference_deck("p1_bnes_ea1e6"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Deck& d = *r;
  ASSERT_EQ(d.line_types.size(), 2u);
  // Line 7: bungee 0.0001 1e-6 1e+06 300 0 0 0 0 0 (10 columns: no VIV, default dF cF).
  const LineType& b = d.line_types[1];
  EXPECT_EQ(b.name, "bungee");
  EXPECT_FALSE(b.has_viv);
  EXPECT_DOUBLE_EQ(b.EA, 1e6);
  EXPECT_DOUBLE_EQ(b.BA, 300);
  EXPECT_DOUBLE_EQ(b.mass_per_length, 1e-6);
  EXPECT_DOUBLE_EQ(b.Cl, 0);
  EXPECT_DOUBLE_EQ(b.dF, 0.08);
  EXPECT_DOUBLE_EQ(b.cF, 0.18);
  ASSERT_EQ(d.rod_types.size(), 1u);
  EXPECT_EQ(d.rod_types[0].name, "bnesrod");
  EXPECT_DOUBLE_EQ(d.rod_types[0].Ca, 1.0);
  // RODS, lines 15-17.
  ASSERT_EQ(d.rods.size(), 3u);
  EXPECT_EQ(d.rods[0].attachment, Attachment::Free);
  EXPECT_EQ(d.rods[0].end_a, (Vec3{0, 0, -14.000965}));
  EXPECT_EQ(d.rods[0].end_b, (Vec3{0, 0, -14.999035}));
  EXPECT_EQ(d.rods[2].end_a[2], -6.000965);
  EXPECT_EQ(d.rods[1].num_segs, 2);
  EXPECT_EQ(d.rods[1].outputs, "pv");
  // POINTS, lines 21-25: three free 4 kg masses at y = 0.031049457.
  ASSERT_EQ(d.points.size(), 5u);
  for (int i = 2; i < 5; ++i) {
    EXPECT_EQ(d.points[i].attachment, Attachment::Free);
    EXPECT_DOUBLE_EQ(d.points[i].mass, 4.0);
    EXPECT_DOUBLE_EQ(d.points[i].pos[1], 0.031049457);
  }
  EXPECT_DOUBLE_EQ(d.points[3].pos[2], -12.5);
  // LINES, lines 29-38.
  ASSERT_EQ(d.lines.size(), 10u);
  EXPECT_EQ(d.lines[0].end_b.kind, LineEnd::Kind::RodB);  // 1 cable 1 R1B
  EXPECT_EQ(d.lines[0].end_b.id, 1);
  EXPECT_EQ(d.lines[1].end_a.kind, LineEnd::Kind::RodA);  // 2 cable R1A R2B
  EXPECT_EQ(d.lines[1].end_b.kind, LineEnd::Kind::RodB);
  EXPECT_EQ(d.lines[1].end_b.id, 2);
  EXPECT_DOUBLE_EQ(d.lines[1].unstretched_length, 1.024695);
  EXPECT_EQ(d.lines[3].end_b.kind, LineEnd::Kind::Point);  // 4 cable R3A 2
  EXPECT_EQ(d.lines[9].type, "bungee");
  EXPECT_EQ(d.lines[9].outputs, "-");
  EXPECT_EQ(d.lines[9].loc.line, 38);
  EXPECT_EQ(d.outputs.size(), 11u);  // FAIRTEN4 ANCHTEN1 and nine POINTnPx channels
  EXPECT_EQ(d.outputs.back(), "POINT5PZ");
  EXPECT_TRUE(d.warnings.empty());
}

TEST(DeckReaderReference, ExampleDeckWithSliders) {
  Expected<Deck> r = read_deck_file(example_deck("p1", "cable_bnes3.dat"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->sliders.size(), 3u);  // SLIDERS rows: 1 3 1 y / 2 4 2 y / 3 5 3 y
  EXPECT_EQ(r->sliders[1].point_id, 4);
  EXPECT_EQ(r->sliders[1].rod_id, 2);
  EXPECT_EQ(r->sliders[1].ref_dir, (Vec3{0, 1, 0}));
  EXPECT_EQ(r->line_types.size(), 4u);
}

TEST(DeckReaderReference, MissingFileNamesIt) {
  Expected<Deck> r = read_deck_file("/nonexistent/deck.dat");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has(r.error().message, "/nonexistent/deck.dat")) << r.error().message;
  EXPECT_TRUE(has(r.error().message, "no such file")) << r.error().message;
}

// ---- forms MoorDyn accepts -------------------------------------------------

TEST(DeckReaderForms, SectionAliasesCaseAndComments) {
  std::string text = small_deck_with("LINE TYPES ---", "line dictionary ---");
  text.replace(text.find("ROD TYPES"), 9, "Rod Dictionary");
  text.replace(text.find("POINTS"), 6, "NODE PROPERTIES");
  text.replace(text.find("- LINES"), 7, "- LINE PROPERTIES");
  text.replace(text.find("OPTIONS"), 7, "SOLVER OPTIONS");
  text.replace(text.find("1 cable 1 R1B 12.5 20 pvVD"), 26, "1 cable 1 R1B 12.5 20 pvVD ! anchor side");
  const Deck d = read_ok(text);
  EXPECT_EQ(d.line_types.size(), 2u);
  EXPECT_EQ(d.rod_types.size(), 1u);
  EXPECT_EQ(d.points.size(), 3u);
  ASSERT_EQ(d.lines.size(), 4u);
  EXPECT_EQ(d.lines[0].outputs, "pvVD");  // the comment is not a column
}

TEST(DeckReaderForms, AttachmentWordsAndAliases) {
  // Bodies, body points, pinned and body rods, and the other words of MoorDyn v2.
  const std::string text =
      "--- MoorDyn Input File ---\n"
      "aliases\n"
      "--- LINE TYPES ---\nh\nu\n"
      "cable 0.1 1 1e6 0 0 1 1 0 0\n"
      "--- ROD TYPES ---\nh\nu\n"
      "r 0.1 1 1 1 0 0\n"
      "--- BODIES ---\nh\nu\n"
      "1 fixed 0 0 -5 0 0 90 10 0|0|-1 5 0.1 1|2 0.5|0.6|0.7\n"
      "2 Vessel 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "--- RODS ---\nh\nu\n"
      "1 r Body1Pinned 0 0 0 0 0 1 1 -\n"
      "2 r body2 0 0 0 1 0 0 1 p\n"
      "3 r pin 0 0 -10 0 0 -9 2 -\n"
      "4 r Connect 0 0 -8 0 0 -7 2 -\n"
      "5 r Vessel 0 0 -6 0 0 -5 1 -\n"
      "--- POINTS ---\nh\nu\n"
      "1 Anchor 0 0 -20 0 0 0 0\n"
      "2 connect 0 0 -15 1 0.5 0.2 1\n"
      "3 Fairlead 0 0 0 0 0 0 0\n"
      "4 Body1 1 0 0 0 0 0 0\n"
      "5 Turbine3 0 0 0 0 0 0 0\n"
      "6 Point 0 0 -12 0 0 0 0 0 0 0\n"
      "--- LINES ---\nh\nu\n"
      "1 cable P1 point2 5 5 -\n"
      "2 cable C2 r4a 5 5 -\n"
      "3 cable Rod4B CON3 5 5 -\n"
      "--- OPTIONS ---\n"
      "0.001 DT\n"
      "30 depth\n"
      "1000 rho\n"
      "9.8 gravity\n"
      "1e6 kb\n"
      "1e5 cb\n"
      "2 ICDfac\n"
      "0.5 ICdt\n"
      "10 ICTmax\n"
      "0.01 ICthresh\n"
      "0.3 FrictionCoefficient\n"
      "100 fricdamp\n"
      "1.5 StatDynFricScale\n"
      "0 WaveKin\n"
      "RK2 TSCHEME time scheme name\n"
      "--- OUTPUTS ---\n"
      "FairTen1 AnchTen2\n"
      "POINT2PX L1N3PZ LINE2N5FX ROD4NAPZ BODY1RX line3tenb\n"
      "END\n"
      "--- need this line ---\n";
  const Deck d = read_ok(text);
  ASSERT_EQ(d.bodies.size(), 2u);
  EXPECT_EQ(d.bodies[0].attachment, Attachment::Fixed);
  EXPECT_EQ(d.bodies[0].pose[5], 90);
  EXPECT_EQ(d.bodies[0].cg, (Vec3{0, 0, -1}));
  EXPECT_EQ(d.bodies[0].inertia, (Vec3{5, 5, 5}));  // one value: all three
  EXPECT_EQ(d.bodies[0].CdA, (Vec3{1, 1, 1}));      // 1|2: translational 1
  EXPECT_EQ(d.bodies[0].Ca, (Vec3{0.5, 0.6, 0.7}));
  EXPECT_EQ(d.bodies[1].attachment, Attachment::Coupled);
  ASSERT_EQ(d.rods.size(), 5u);
  EXPECT_EQ(d.rods[0].attachment, Attachment::Pinned);
  EXPECT_EQ(d.rods[0].body_id, 1);
  EXPECT_EQ(d.rods[1].attachment, Attachment::Body);
  EXPECT_EQ(d.rods[1].body_id, 2);
  EXPECT_EQ(d.rods[2].attachment, Attachment::Pinned);
  EXPECT_EQ(d.rods[2].body_id, 0);
  EXPECT_EQ(d.rods[3].attachment, Attachment::Free);
  EXPECT_EQ(d.rods[4].attachment, Attachment::Coupled);
  ASSERT_EQ(d.points.size(), 6u);
  EXPECT_EQ(d.points[0].attachment, Attachment::Fixed);
  EXPECT_EQ(d.points[1].attachment, Attachment::Free);
  EXPECT_DOUBLE_EQ(d.points[1].volume, 0.5);
  EXPECT_DOUBLE_EQ(d.points[1].CdA, 0.2);
  EXPECT_EQ(d.points[2].attachment, Attachment::Coupled);
  EXPECT_EQ(d.points[3].attachment, Attachment::Body);
  EXPECT_EQ(d.points[3].body_id, 1);
  EXPECT_EQ(d.points[4].attachment, Attachment::Coupled);  // a FAST.Farm turbine
  EXPECT_EQ(d.points[4].body_id, 3);
  EXPECT_EQ(d.points[5].attachment, Attachment::Free);  // 12 columns, zero forces
  ASSERT_EQ(d.lines.size(), 3u);
  EXPECT_EQ(d.lines[0].end_b.kind, LineEnd::Kind::Point);
  EXPECT_EQ(d.lines[0].end_b.id, 2);
  EXPECT_EQ(d.lines[1].end_b.kind, LineEnd::Kind::RodA);
  EXPECT_EQ(d.lines[2].end_a.kind, LineEnd::Kind::RodB);
  EXPECT_EQ(d.lines[2].end_b.id, 3);
  const Options& o = d.options;
  EXPECT_DOUBLE_EQ(o.dtM, 0.001);
  EXPECT_DOUBLE_EQ(o.WtrDpth, 30);
  EXPECT_DOUBLE_EQ(o.WtrDnsty, 1000);
  EXPECT_DOUBLE_EQ(o.g, 9.8);
  EXPECT_DOUBLE_EQ(o.kBot, 1e6);
  EXPECT_DOUBLE_EQ(o.cBot, 1e5);
  EXPECT_DOUBLE_EQ(o.CdScaleIC, 2);
  EXPECT_DOUBLE_EQ(o.dtIC, 0.5);
  EXPECT_DOUBLE_EQ(o.TmaxIC, 10);
  EXPECT_DOUBLE_EQ(o.threshIC, 0.01);
  EXPECT_DOUBLE_EQ(o.FrictionCoefficient, 0.3);
  EXPECT_DOUBLE_EQ(o.FricDamp, 100);
  EXPECT_DOUBLE_EQ(o.StatDynFricScale, 1.5);
  EXPECT_EQ(o.tScheme, "RK2");
  EXPECT_EQ(o.given.count("WtrDpth"), 1u);  // canonical names, whatever alias was used
  EXPECT_EQ(d.outputs.size(), 8u);
  // The one kind of warning here: each coupled object (body 2, rod 5, points 3 and 5)
  // is held where the deck puts it.
  ASSERT_EQ(d.warnings.size(), 4u);
  for (const std::string& w : d.warnings) EXPECT_TRUE(has(w, "is coupled (moved by a host program")) << w;
}

TEST(DeckReaderForms, LineTypeColumnCounts) {
  // 10 columns: no VIV; 11: Cl, default dF cF; 13: all three.
  const Deck ten = read_ok(std::string(kSmallDeck));
  EXPECT_FALSE(ten.line_types[0].has_viv);
  const Deck eleven = read_ok(small_deck_with("71e3 1.2 1.0 0.0 0.0", "71e3 1.2 1.0 0.0 0.0 0.9"));
  EXPECT_TRUE(eleven.line_types[0].has_viv);
  EXPECT_DOUBLE_EQ(eleven.line_types[0].Cl, 0.9);
  EXPECT_DOUBLE_EQ(eleven.line_types[0].dF, 0.08);  // docs/model-equations.md section 1 default
  EXPECT_DOUBLE_EQ(eleven.line_types[0].cF, 0.18);
  const Deck thirteen = read_ok(small_deck_with("71e3 1.2 1.0 0.0 0.0", "71e3 1.2 1.0 0.0 0.0 0.9 0.1 0.2"));
  EXPECT_DOUBLE_EQ(thirteen.line_types[0].dF, 0.1);
  EXPECT_DOUBLE_EQ(thirteen.line_types[0].cF, 0.2);
  const std::string e = read_error(small_deck_with("71e3 1.2 1.0 0.0 0.0", "71e3 1.2 1.0 0.0 0.0 0.9 0.1"));
  EXPECT_TRUE(has(e, "t.dat:6: expected 10, 11 or 13 columns")) << e;
}

TEST(DeckReaderForms, NumberForms) {
  const Deck d = read_ok(small_deck_with("cable 0.076 4.73 9e6 -1 71e3 1.2 1.0 0.0 0.0",
                                         "cable .076 +4.73 9E+06 -1. 71e3 1.2 1 0 0"));
  EXPECT_DOUBLE_EQ(d.line_types[0].diameter, 0.076);
  EXPECT_DOUBLE_EQ(d.line_types[0].mass_per_length, 4.73);
  EXPECT_DOUBLE_EQ(d.line_types[0].EA, 9e6);
  EXPECT_DOUBLE_EQ(d.line_types[0].BA, -1);
  for (const char* bad : {"nan", "inf", "1,5", "0x10", "1e", "--1", "+-1", "1.2.3"}) {
    const std::string e =
        read_error(small_deck_with("cable 0.076 4.73 9e6", std::string("cable 0.076 4.73 ") + bad));
    EXPECT_TRUE(has(e, "t.dat:6: expected axial stiffness EA as a number")) << bad << ": " << e;
    EXPECT_TRUE(has(e, std::string("got '") + bad + "'")) << e;
  }
}

TEST(DeckReaderForms, UnknownOptionIsAWarning) {
  const Deck d = read_ok(small_deck_with("25 WtrDpth\n", "25 WtrDpth\n0.1 dtWave\n7 Frobnicate\n"));
  ASSERT_EQ(d.warnings.size(), 2u);
  EXPECT_TRUE(has(d.warnings[0], "t.dat:32: option 'dtWave' is not used by vivfarm")) << d.warnings[0];
  EXPECT_TRUE(has(d.warnings[1], "t.dat:33: unknown option keyword 'Frobnicate'")) << d.warnings[1];
  EXPECT_EQ(d.options.unknown.count("Frobnicate"), 1u);
  EXPECT_EQ(d.options.unknown.at("dtWave").line, 32);
}

// Without dtM the step is MoorDyn v2's CFL step (MoorDyn2.cpp, Init): CFL times the
// shortest line-segment period 2 pi (L/N) sqrt(w/EA). In the small deck that is a
// chord: L/N 0.5 m, w 1e-6 kg/m, EA 1e6 N, so the period is 2 pi 0.5 1e-6 s; the
// cable's segments (0.6 m, 4.73 kg/m, 9e6 N) take 2.7e-3 s.
constexpr double kChordPeriod = 2.0 * std::numbers::pi * 0.5 * 1e-6;

TEST(DeckReaderTimeStep, WithoutDtMTheReaderRecordsThatAndTheCflStepComesFromTheDeck) {
  // The run chooses its step (run/step_plan.hpp, step_plan_test.cpp); the reader leaves dtM as
  // the deck gives it, here not at all, and says nothing of a step no run has chosen yet.
  const Deck d = read_ok(small_deck_with("0.0001 dtM\n", ""));
  EXPECT_EQ(d.options.given.count("dtM"), 0u);
  EXPECT_EQ(d.options.dtM, Options{}.dtM);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  EXPECT_EQ(d.options.section_at.file, "t.dat");
  EXPECT_EQ(d.options.section_at.line, 29);
  Expected<CflStep> step = cfl_time_step(d);
  ASSERT_TRUE(step.ok()) << step.error().message;
  EXPECT_NEAR(step->dt, 0.5 * kChordPeriod, 1e-15 * kChordPeriod);  // CFL's default, 0.5
  EXPECT_EQ(step->line->id, 3);

  const Deck c = read_ok(small_deck_with("0.0001 dtM\n", "0.1 cfl\n"));  // any case, as MoorDyn
  EXPECT_NEAR(cfl_time_step(c)->dt, 0.1 * kChordPeriod, 1e-15 * kChordPeriod);
}

TEST(DeckReaderTimeStep, DtMWinsOverCflWithAWarning) {
  const Deck d = read_ok(small_deck_with("0.0001 dtM\n", "0.0001 dtM\n0.2 CFL\n"));
  EXPECT_EQ(d.options.dtM, 1e-4);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_TRUE(has(d.warnings[0], "t.dat:31: option CFL is ignored: dtM sets the time step")) << d.warnings[0];
  EXPECT_TRUE(
      has(read_error(small_deck_with("0.0001 dtM\n", "0 CFL\n")),
          "t.dat:30: expected option CFL (Courant factor for the time step) to be a value > 0, got '0'"));
}

TEST(DeckReaderTimeStep, AMasslessLineWithoutDtMIsRefused) {
  // MoorDyn's CFL step would be 0 and it would hang (docs/model-equations.md section 9).
  std::string deck = small_deck_with("0.0001 dtM\n", "");
  deck.replace(deck.find("chord 0.0001 1e-6"), 17, "chord 0.0001 0");
  EXPECT_TRUE(has(read_error(deck),
                  "t.dat:29: expected option dtM (time step) in OPTIONS: without it the step is MoorDyn's "
                  "CFL step, and line 3 (type chord, Mass/m 0) makes that step 0"))
      << read_error(deck);
}

TEST(DeckReaderForms, RepeatedOptionWarnsAndTheLaterWins) {
  const Deck d = read_ok(small_deck_with("25 WtrDpth\n", "25 WtrDpth\n30 depth\n"));
  EXPECT_DOUBLE_EQ(d.options.WtrDpth, 30);  // MoorDyn assigns in order
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_TRUE(has(d.warnings[0], "t.dat:32: option WtrDpth is given more than once"));
}

TEST(DeckReaderForms, UnknownOutputChannelIsDroppedWithAWarning) {
  const Deck d = read_ok(small_deck_with("ANCHTEN1\n", "ANCHTEN1 POINT3QQ XYZ\n"));
  EXPECT_EQ(d.outputs, (std::vector<std::string>{"FAIRTEN2", "ANCHTEN1"}));
  ASSERT_EQ(d.warnings.size(), 2u);
  EXPECT_TRUE(has(d.warnings[0], "t.dat:35: output channel 'POINT3QQ'")) << d.warnings[0];
}

TEST(DeckReaderForms, WaterDepthReachesTheLowestPointAsInMoorDyn) {
  // Point 1 at z = -25 (line 19); WtrDpth 20 given on line 31.
  const Deck raised = read_ok(small_deck_with("25 WtrDpth", "20 WtrDpth"));
  EXPECT_DOUBLE_EQ(raised.options.WtrDpth, 25);
  ASSERT_EQ(raised.warnings.size(), 1u);
  EXPECT_TRUE(has(raised.warnings[0], "t.dat:19: point 1 lies below WtrDpth 20")) << raised.warnings[0];
  const Deck unset = read_ok(small_deck_with("25 WtrDpth\n", ""));
  EXPECT_DOUBLE_EQ(unset.options.WtrDpth, 25);  // not given: the lowest point's depth
  EXPECT_TRUE(unset.warnings.empty());
  EXPECT_DOUBLE_EQ(read_ok(small_deck_with("25 WtrDpth", "40 WtrDpth")).options.WtrDpth, 40);
}

TEST(DeckReaderForms, Sliders) {
  const Deck d = read_ok(small_deck_with_slider("1 3 1"));
  ASSERT_EQ(d.sliders.size(), 1u);
  EXPECT_EQ(d.sliders[0].ref_dir, (Vec3{0, 1, 0}));  // default +y
  EXPECT_EQ(d.sliders[0].loc.line, 32);
  EXPECT_EQ(read_ok(small_deck_with_slider("1 P3 R1 -x")).sliders[0].ref_dir, (Vec3{-1, 0, 0}));
  EXPECT_EQ(read_ok(small_deck_with_slider("1 3 1 0,2,0.5")).sliders[0].ref_dir, (Vec3{0, 2, 0.5}));
}

// ---- bad input: each class, with its line ----------------------------------

struct BadDeck {
  const char* from;
  const char* to;
  const char* message;  // the start of what the reader must say
};

class DeckReaderErrors : public ::testing::TestWithParam<BadDeck> {};

TEST_P(DeckReaderErrors, NamesFileLineAndWhat) {
  const BadDeck& b = GetParam();
  const std::string e = read_error(small_deck_with(b.from, b.to));
  EXPECT_TRUE(has(e, b.message)) << "got: " << e;
}

INSTANTIATE_TEST_SUITE_P(
    Classes, DeckReaderErrors,
    ::testing::Values(
        BadDeck{"- RODS -", "- WIDGETS -", "t.dat:12: expected a section line naming one of"},
        BadDeck{"- OPTIONS -", "- FAILURE -", "t.dat:29: the MoorDyn FAILURE section is not supported"},
        BadDeck{"- OUTPUTS -", "- LINE TYPES -",
                "t.dat:33: expected one LINE TYPES section (the first is at line 3)"},
        BadDeck{"cable 1 R1B 12.5 20 pvVD", "cable 1 R1B 12.5 20", "t.dat:25: expected 7 columns"},
        BadDeck{"3 Free 0 0.031049457 -12.5 4 0 0 0", "3 Free 0 0.031049457 -12.5 4 0 0",
                "t.dat:21: expected 9 or 12 columns"},
        BadDeck{"bnesrod 0.076 4.73 1.2 1.0 0.0 0.0", "bnesrod 0.076 4.73 1.2 1.0 0.0",
                "t.dat:11: expected 7 columns"},
        BadDeck{"-12.000965 0 0 -12.999035 2 pv", "-12.000965 0 0 -12.999035 2",
                "t.dat:15: expected 11 columns"},
        BadDeck{"3 Free 0 0.031049457 -12.5 4", "3 Free 0 0.031049457 -12.5 four",
                "t.dat:21: expected point mass as a number, got 'four'"},
        BadDeck{"2 cable R1A 2 12.0 20", "2 cable R1A 2 12.0 twenty",
                "t.dat:26: expected line NumSegs as an integer, got 'twenty'"},
        BadDeck{"2 cable R1A", "2 cabel R1A",
                "t.dat:26: expected a line type from LINE TYPES (cable, chord), got 'cabel'"},
        BadDeck{"3 chord R1A 3", "3 chord R1A 7",
                "t.dat:27: expected a point from POINTS (3 points defined), got '7'"},
        BadDeck{"4 chord R1B 3", "4 chord R2B 3",
                "t.dat:28: expected a rod from RODS (1 rod defined), got 'R2B'"},
        BadDeck{"1 bnesrod Free", "1 rodtype Free",
                "t.dat:15: expected a rod type from ROD TYPES (bnesrod), got 'rodtype'"},
        BadDeck{"3 chord R1A 3", "2 chord R1A 3",
                "t.dat:27: expected a unique line id (line 2 is already defined at line 26), got '2'"},
        BadDeck{"3 Free 0 0.031049457", "5 Free 0 0.031049457",
                "t.dat:21: expected point id 3 (ids run 1, 2, 3..."},
        BadDeck{"3 chord R1A 3 0.5 1", "3 chord R1A 3 0.5 0",
                "t.dat:27: expected line NumSegs >= 1, got '0'"},
        BadDeck{"-12.999035 2 pv", "-12.999035 0 pv", "t.dat:15: expected rod NumSegs >= 1, got '0'"},
        BadDeck{"3 chord R1A 3 0.5", "3 chord R1A 3 -0.5",
                "t.dat:27: expected unstretched length UnstrLen > 0, got '-0.5'"},
        BadDeck{"cable 0.076", "cable -0.076", "t.dat:6: expected line diameter Diam > 0, got '-0.076'"},
        BadDeck{"bnesrod 0.076", "bnesrod -0.076", "t.dat:11: expected rod diameter Diam >= 0, got '-0.076'"},
        BadDeck{"chord 0.0001 1e-6 1e6", "chord 0.0001 1e-6 0",
                "t.dat:7: expected axial stiffness EA > 0, got '0'"},
        BadDeck{"chord 0.0001 1e-6 1e6", "chord 0.0001 1e-6 1e6|2e6",
                "t.dat:7: expected axial stiffness EA as a number (tabulated curves"},
        BadDeck{"chord 0.0001", "cable 0.0001",
                "t.dat:7: expected a unique line type name ('cable' is already defined at line 6)"},
        BadDeck{"3 Free 0", "3 Floating 0", "t.dat:21: expected a point attachment (Fixed/Anchor"},
        BadDeck{"1 bnesrod Free", "1 bnesrod Body2",
                "t.dat:15: expected a body from BODIES (0 bodies defined), got 'Body2'"},
        BadDeck{"1 cable 1 R1B", "1 cable 1 R1C",
                "t.dat:25: expected a line end: a point id (3, P3, Point3, C3) or a rod end (R1A, R1B) for "
                "AttachB, got 'R1C'"},
        BadDeck{"3 chord R1A 3", "3 chord 3 3", "t.dat:27: expected AttachB different from AttachA, got '3'"},
        BadDeck{"0 0 -12.000965 0 0 -12.999035", "0 0 -12 0 0 -12",
                "t.dat:15: expected rod ends A and B at different positions"},
        BadDeck{"0.0001 dtM", "0 dtM",
                "t.dat:30: expected option dtM (time step) to be a value > 0, got '0'"},
        BadDeck{"25 WtrDpth", "deep WtrDpth",
                "t.dat:31: expected option WtrDpth (water depth) as a number, got 'deep'"},
        BadDeck{"25 WtrDpth", "WtrDpth", "t.dat:31: expected an option row 'value keyword', got 'WtrDpth'"},
        BadDeck{"2 Currents", "3 Currents",
                "t.dat:32: expected option Currents (current mode (0 none, 1 steady profile, 2 dynamic "
                "profile)) to be one of 0, 1, 2, got '3'"},
        BadDeck{"2 Currents", "1.5 Currents", "to be an integer, got '1.5'"},
        BadDeck{"2 Currents", "1 WaveKin",
                "t.dat:32: expected WaveKin 0 (vivfarm simulates currents only, no waves), got '1'"},
        BadDeck{"2 Currents", "bathy.txt SeafloorFile", "t.dat:32: expected a flat seabed"},
        BadDeck{"FAIRTEN2", "FAIRTEN7",
                "t.dat:34: expected an output channel naming an existing line (there are 4), got 'FAIRTEN7'"},
        BadDeck{"FAIRTEN2", "LINE1N21PX",
                "t.dat:34: expected a node number from 0 to 20 (line 1 has 20 segments), got 'LINE1N21PX'"},
        BadDeck{"------------------------- need this line ------------------------------------\n", "",
                "t.dat:35: expected the closing dashed line after the last section (OUTPUTS), got the end of "
                "the file"},
        // Without its units row, the first line row is taken for it (as MoorDyn does).
        BadDeck{"(#) (name) (ID) (ID) (m) (-) (-)\n", "", "t.dat:25: expected line id 1 (ids run 1, 2, 3..."},
        BadDeck{"ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs\n(#) (name) (ID) (ID) (m) (-) (-)\n"
                "1 cable 1 R1B 12.5 20 pvVD\n2 cable R1A 2 12.0 20 pvVD\n3 chord R1A 3 0.5 1 -\n4 chord R1B "
                "3 0.5 1 -\n",
                "", "t.dat:23: expected two header rows (column names, units) after the LINES line"}));

TEST(DeckReaderErrors, MissingSections) {
  // A LINES section without rows.
  std::string no_lines(kSmallDeck);
  const std::size_t a = no_lines.find("1 cable 1 R1B"), b = no_lines.find("-------------------- OPTIONS");
  no_lines.erase(a, b - a - 2);
  EXPECT_TRUE(has(read_error(no_lines), "t.dat:22: expected a LINES section with at least one line"))
      << read_error(no_lines);
  EXPECT_TRUE(has(read_error(""), "t.dat: expected MoorDyn sections"));
}

TEST(DeckReaderErrors, Sliders) {
  // The SLIDERS section adds lines 29-32; the row is line 32.
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 1 1")),
                  "t.dat:32: expected a Free point for the slider (point 1 is Fixed), got '1'"));
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 3 2")),
                  "t.dat:32: expected a rod from RODS (1 rod defined), got '2'"));
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 3 1 w")),
                  "t.dat:32: expected a slider RefDir: x, y, z, -x, -y, -z or a vector like 0,1,0"));
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 3 1 0,0,0")), "got '0,0,0'"));
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 3 1 z")),
                  "t.dat:32: expected a slider RefDir not parallel to rod 1's axis"));
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 3 1\n2 3 1")),
                  "t.dat:33: expected a point not held by another slider"));
  EXPECT_TRUE(has(read_error(small_deck_with_slider("1 3 1 y extra")),
                  "t.dat:32: expected 3 or 4 columns (ID Point Rod [RefDir])"));
  // A slider on a Fixed rod is the paper's BNES on a still rod (Eqs. 2-3): read,
  // and built into a model with its one degree of freedom; a Coupled rod is not.
  const auto slider_on = [&](const std::string& rod_word) {
    std::string d = small_deck_with("1 bnesrod Free", "1 bnesrod " + rod_word);
    d.replace(d.find("---------------------- OPTIONS"), 30,
              "--- SLIDERS ---\nh\nu\n1 3 1\n---------------------- OPTIONS");
    return d;
  };
  Expected<Deck> on_fixed = read_deck_text(slider_on("Fixed"), "t.dat");
  ASSERT_TRUE(on_fixed.ok()) << on_fixed.error().message;
  EXPECT_EQ(on_fixed->sliders.size(), 1u);
  EXPECT_TRUE(
      has(read_error(slider_on("Coupled")), "expected a Free or Fixed rod for the slider (rod 1 is Coupled)"))
      << read_error(slider_on("Coupled"));
}

// Every truncation of the deck, and every field of it replaced by junk, gives
// either a deck or an error naming the file: never a crash, never a NaN.
TEST(DeckReaderErrors, DamagedDecksFailCleanly) {
  const std::string deck(kSmallDeck);
  auto check = [](const std::string& text, const std::string& what) {
    Expected<Deck> d = read_deck_text(text, "t.dat");
    if (!d) {
      EXPECT_EQ(d.error().message.rfind("t.dat", 0), 0u) << what << ": " << d.error().message;
      return;
    }
    for (const LineType& t : d->line_types) EXPECT_TRUE(std::isfinite(t.EA + t.diameter)) << what;
    for (const Point& p : d->points) EXPECT_TRUE(std::isfinite(p.pos[2] + p.mass)) << what;
    for (const Line& l : d->lines) EXPECT_GT(l.unstretched_length, 0) << what;
  };
  for (std::size_t cut = deck.find('\n'); cut != std::string::npos; cut = deck.find('\n', cut + 1))
    check(deck.substr(0, cut + 1), "cut at " + std::to_string(cut));
  std::size_t fields = 0;
  for (std::size_t i = 0; i < deck.size(); ++i) {
    if (deck[i] == ' ' || deck[i] == '\n' || (i > 0 && deck[i - 1] != ' ' && deck[i - 1] != '\n')) continue;
    const std::size_t end = deck.find_first_of(" \n", i);
    for (const char* junk : {"x", "-1", "0", "1e999", "R9A"}) {
      std::string damaged = deck;
      damaged.replace(i, end - i, junk);
      check(damaged, "field at " + std::to_string(i) + " -> " + junk);
    }
    ++fields;
  }
  EXPECT_EQ(fields, 225u);  // every whitespace-separated field of the 36 lines was tried
}

}  // namespace
}  // namespace vivfarm::deck
