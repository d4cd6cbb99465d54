// Whole studies from the example specs: the cases, their overrides, the decks
// they rebuild to, and the errors a spec that does not fit its deck gets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>

#include "base/text_file.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "study/case_deck.hpp"
#include "study/case_json.hpp"
#include "study/mass_budget.hpp"
#include "study/settings_codec.hpp"
#include "study/study_builder.hpp"

namespace vivfarm::study {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = VIVFARM_SOURCE_DIR;
const fs::path kStudies = kSource / "examples/studies";

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

double total_mass(const deck::Deck& deck) {
  auto layout = find_bnes(deck, std::nullopt, "case");
  EXPECT_TRUE(layout.ok());
  auto budget = mass_budget(deck, *layout, "case");
  EXPECT_TRUE(budget.ok());
  return budget->total();
}

class DemoStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto created = create_study(kStudies / "demo.toml");
    ASSERT_TRUE(created.ok()) << created.error().message;
    study_ = new Study(std::move(*created));
  }
  static void TearDownTestSuite() {
    delete study_;
    study_ = nullptr;
  }
  static Study* study_;
};
Study* DemoStudy::study_ = nullptr;

TEST_F(DemoStudy, HasTheBaselineFirstThenTheDesigns) {
  const auto& cases = study_->cases;
  ASSERT_EQ(cases.size(), 25u);  // demo.toml: n_designs = 24, plus the baseline
  EXPECT_EQ(cases[0].id, 0);
  EXPECT_TRUE(cases[0].is_baseline());
  EXPECT_TRUE(cases[0].design.empty());
  EXPECT_TRUE(cases[0].overrides.empty());
  for (std::size_t i = 1; i < cases.size(); ++i) {
    EXPECT_EQ(cases[i].id, static_cast<std::int64_t>(i));
    EXPECT_EQ(cases[i].deck_ref, kDeckRefDesign);
    EXPECT_EQ(cases[i].design.size(), 6u);
  }
  EXPECT_EQ(study_->definition.seed, 7u);
  EXPECT_EQ(study_->definition.variable_names,
            (std::vector<std::string>{"M1", "M2", "M3", "EA1", "EA2", "EA3"}));
  EXPECT_EQ(study_->facts.bnes.points, (std::set<int>{3, 4, 5}));
}

TEST_F(DemoStudy, OverridesAreVariablesThenDerivedThenMassMatching) {
  const CaseDef& c = study_->cases[5];
  ASSERT_EQ(c.overrides.size(), 11u);  // 6 variables, 3 derived BA, 2 mass per length
  EXPECT_EQ(c.overrides[0], Override("point.3.mass", c.design.at("M1")));
  EXPECT_EQ(c.overrides[3], Override("line_type.bungee1.EA", c.design.at("EA1")));
  // Paper's rule BA = max(EA / 1e6, 300).
  EXPECT_EQ(c.overrides[6].first, "line_type.bungee1.BA");
  EXPECT_EQ(c.overrides[6].second, std::max(c.design.at("EA1") / 1e6, 300.0));
  EXPECT_EQ(c.overrides[8].second, std::max(c.design.at("EA3") / 1e6, 300.0));
  EXPECT_EQ(c.overrides[9].first, line_type_mass_path("cable"));
  EXPECT_EQ(c.overrides[10].first, rod_type_mass_path("bnesrod"));
  EXPECT_LT(c.overrides[9].second, 4.73);                    // lowered from the deck's 4.73 kg/m
  EXPECT_EQ(c.overrides[9].second, c.overrides[10].second);  // one factor, same 4.73 base
}

TEST_F(DemoStudy, MassTriplesAreTiled) {
  std::set<std::vector<double>> triplets;
  for (std::size_t i = 1; i < study_->cases.size(); ++i) {
    const auto& d = study_->cases[i].design;
    triplets.insert({d.at("M1"), d.at("M2"), d.at("M3")});
  }
  EXPECT_EQ(triplets.size(), 6u);  // demo.toml: [sampling.tiles] mass = 6
}

TEST_F(DemoStudy, EveryDesignDeckWeighsWhatTheBaselineWeighs) {
  auto base = case_deck(study_->definition, study_->cases[0]);
  ASSERT_TRUE(base.ok()) << base.error().message;
  const double baseline_total = total_mass(*base);
  EXPECT_NEAR(baseline_total, 25.5 * 4.73, 1e-9);  // the bare cable: 25.5 m of 4.73 kg/m
  for (std::size_t i = 1; i < study_->cases.size(); ++i) {
    auto deck = case_deck(study_->definition, study_->cases[i]);
    ASSERT_TRUE(deck.ok()) << deck.error().message;
    EXPECT_NEAR(total_mass(*deck), baseline_total, 1e-12 * baseline_total) << "case " << i;
    EXPECT_EQ(*deck::read_field(*deck, "point.4.mass"), study_->cases[i].design.at("M2"));
  }
}

TEST_F(DemoStudy, BaselineCaseRunsTheDeckWithoutBnes) {
  auto base = case_deck(study_->definition, study_->cases[0]);
  ASSERT_TRUE(base.ok()) << base.error().message;
  EXPECT_EQ(base->points.size(), 2u);
  EXPECT_TRUE(base->sliders.empty());
  EXPECT_EQ(base->lines.size(), 4u);
  EXPECT_EQ(base->rods.size(), 3u);
  for (const auto& p : base->points) EXPECT_EQ(p.attachment, deck::Attachment::Fixed);
}

TEST_F(DemoStudy, ACaseRebuildsAloneFromItsStoredJson) {
  const CaseDef& c = study_->cases[17];
  CaseDef stored;
  stored.id = c.id;
  stored.deck_ref = c.deck_ref;
  auto design = design_from_json(design_to_json(c.design));
  auto overrides = overrides_from_json(overrides_to_json(c.overrides));
  ASSERT_TRUE(design.ok() && overrides.ok());
  stored.design = *design;
  stored.overrides = *overrides;
  ASSERT_EQ(stored.overrides.size(), c.overrides.size());
  for (std::size_t k = 0; k < c.overrides.size(); ++k) {
    EXPECT_EQ(stored.overrides[k].first, c.overrides[k].first);
    EXPECT_EQ(bits(stored.overrides[k].second), bits(c.overrides[k].second));  // round trip
  }
  for (const auto& [name, value] : c.design) EXPECT_EQ(bits(stored.design.at(name)), bits(value));
  auto direct = case_deck(study_->definition, c);
  auto rebuilt = case_deck(study_->definition.deck_text, "demo deck", stored.overrides, "case 17");
  ASSERT_TRUE(direct.ok() && rebuilt.ok());
  for (const auto& [path, value] : c.overrides) {
    EXPECT_EQ(bits(*deck::read_field(*rebuilt, path)), bits(*deck::read_field(*direct, path)));
  }
}

TEST_F(DemoStudy, CurrentIsFoundBesideTheDeck) {
  const auto& def = study_->definition;
  EXPECT_EQ(def.current_kind, 2);  // the deck says Currents 2
  auto beside = read_text_file(kSource / "examples/decks/p1/current_profile_dynamic.txt", "t");
  ASSERT_TRUE(beside.ok());
  EXPECT_EQ(def.current_text, *beside);
  auto settings = settings_from_json(settings_to_json(def.settings));
  ASSERT_TRUE(settings.ok());
  EXPECT_EQ(settings->t_end, 2.0);
  EXPECT_EQ(settings->window, (std::array<double, 2>{0, 2}));
  EXPECT_FALSE(settings->dt.has_value());
}

TEST(StudyBuilder, SameSpecGivesTheSameCasesBitForBit) {
  auto a = create_study(kStudies / "demo.toml");
  auto b = create_study(kStudies / "demo.toml");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->cases.size(), b->cases.size());
  for (std::size_t i = 0; i < a->cases.size(); ++i) {
    ASSERT_EQ(a->cases[i].overrides.size(), b->cases[i].overrides.size());
    for (std::size_t k = 0; k < a->cases[i].overrides.size(); ++k) {
      ASSERT_EQ(bits(a->cases[i].overrides[k].second), bits(b->cases[i].overrides[k].second));
    }
  }
  EXPECT_EQ(a->definition.baseline_deck_text, b->definition.baseline_deck_text);
}

TEST(StudyBuilder, PaperStudyP1HasTenThousandDesignsOnAHundredMassTriplets) {
  auto study = create_study(kStudies / "p1.toml");
  ASSERT_TRUE(study.ok()) << study.error().message;
  ASSERT_EQ(study->cases.size(), 10001u);
  std::set<std::vector<double>> masses, stiffnesses;
  for (std::size_t i = 1; i < study->cases.size(); ++i) {
    const auto& d = study->cases[i].design;
    masses.insert({d.at("M1"), d.at("M2"), d.at("M3")});
    stiffnesses.insert({d.at("EA1"), d.at("EA2"), d.at("EA3")});
  }
  EXPECT_EQ(masses.size(), 100u);
  EXPECT_EQ(stiffnesses.size(), 10000u);
  // p1.toml pins the six chord lengths first: [[fixed]] come before the variables.
  const CaseDef& c = study->cases[1];
  ASSERT_EQ(c.overrides.size(), 6u + 6u + 3u + 2u);
  EXPECT_EQ(c.overrides[0].second, 0.5);
  EXPECT_EQ(c.overrides[6].first, "point.3.mass");
}

fs::path scratch_dir() {
  return fs::temp_directory_path() / ("vivfarm_study_test_" + std::to_string(::getpid()));
}

// Removes the specs the error-case tests write.
struct ScratchCleanup : ::testing::Environment {
  void TearDown() override { fs::remove_all(scratch_dir()); }
};
[[maybe_unused]] const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// A spec that names the example deck by its absolute path, for the error cases.
fs::path write_spec(const std::string& name, const std::string& body) {
  const fs::path dir = scratch_dir();
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << "name = \"t\"\nseed = 1\ndeck = \""
                      << (kSource / "examples/decks/p1/cable_bnes3.dat").string() << "\"\n"
                      << body;
  return file;
}

// The error create_study gives for `spec` ("" when it succeeds, which fails the test).
std::string create_error(const fs::path& spec) {
  auto study = create_study(spec);
  EXPECT_FALSE(study.ok()) << spec << " was accepted";
  return study.ok() ? std::string() : study.error().message;
}

// A [sampling] of 4 designs and one [[variable]] on `target`, min 3, max 5 (its target on
// the spec's sixth line when nothing comes before it).
std::string one_variable(const std::string& name, const std::string& target) {
  return "[sampling]\nn_designs = 4\n[[variable]]\nname = \"" + name + "\"\ntarget = \"" + target +
         "\"\nmin = 3\nmax = 5\n";
}

TEST(StudyBuilder, TargetMissingFromTheDeckIsNamedWithTheSpecLine) {
  const std::string why = create_error(write_spec("missing.toml", one_variable("M9", "point.9.mass")));
  EXPECT_NE(why.find("missing.toml:6: [[variable]] target 'point.9.mass'"), std::string::npos) << why;
}

TEST(StudyBuilder, AValueACaseDrawsThatTheDeckRefusesIsNamedAtItsSpecLine) {
  // A mass range below 0: every draw is refused by the deck (mass >= 0). The error named
  // neither the spec file nor the line of the variable.
  std::string body = one_variable("M1", "point.3.mass");
  body.replace(body.find("min = 3"), 7, "min = -5");
  body.replace(body.find("max = 5"), 7, "max = -3");
  const std::string why = create_error(write_spec("negative.toml", body));
  EXPECT_NE(why.find("negative.toml:6: study t case 1 sets 'point.3.mass' to -"), std::string::npos) << why;
  EXPECT_NE(why.find("expected a value >= 0"), std::string::npos) << why;
  // A [[fixed]] value the deck refuses, at its line.
  const std::string fixed = create_error(
      write_spec("fixed.toml", "[[fixed]]\ntarget = \"line.1.unstretched_length\"\nvalue = -0.5\n" +
                                   one_variable("M1", "point.3.mass")));
  EXPECT_NE(fixed.find("fixed.toml:4: [[fixed]] sets 'line.1.unstretched_length' to -0.5"), std::string::npos)
      << fixed;
}

TEST(StudyBuilder, AFixedPointsMassIsNoDesignVariable) {
  // cable_bnes3.dat: point 1 is the Fixed anchor; its mass acts on nothing.
  const std::string why = create_error(write_spec("inert.toml", one_variable("M0", "point.1.mass")));
  EXPECT_NE(why.find("inert.toml:6: [[variable]] target 'point.1.mass'"), std::string::npos) << why;
  EXPECT_NE(why.find("point 1 is Fixed"), std::string::npos) << why;
}

// Under auto, or with a [simulation] dt, the deck's dtM is only the relaxation step: a design
// over it varied nothing the run measured. With a MoorDyn scheme and no dt it is the step.
TEST(StudyBuilder, ADesignOverDtMIsRefusedWhenTheStudyChoosesItsOwnStep) {
  std::string dtm =
      "[sampling]\nn_designs = 4\n[[variable]]\nname = \"h\"\ntarget = \"option.DT\"\nmin = 5e-5\nmax = "
      "1e-4\n";
  const std::string under_auto = create_error(write_spec("dtm_auto.toml", dtm));
  EXPECT_NE(
      under_auto.find(
          "dtm_auto.toml:6: [[variable]] target 'option.dtM': the study steps at the auto scheme's own step"),
      std::string::npos)
      << under_auto;
  // The scheme's name in any case: "Auto" runs as auto.
  const std::string under_auto_cap =
      create_error(write_spec("dtm_auto_cap.toml", "[simulation]\nscheme = \"Auto\"\n" + dtm));
  EXPECT_NE(under_auto_cap.find("the study steps at the auto scheme's own step"), std::string::npos)
      << under_auto_cap;
  // CFL beside the deck's dtM sets nothing, under any scheme (cable_bnes3.dat gives dtM 1e-4).
  std::string cfl = dtm;
  cfl.replace(cfl.find("option.DT"), 9, "option.cfl");
  cfl.replace(cfl.find("min = 5e-5"), 10, "min = 0.1");
  cfl.replace(cfl.find("max = 1e-4"), 10, "max = 0.5");
  const std::string beside = create_error(write_spec("cfl.toml", "[simulation]\nscheme = \"rk4\"\n" + cfl));
  EXPECT_NE(beside.find("target 'option.CFL': the case decks give dtM"), std::string::npos) << beside;
  EXPECT_NE(beside.find("CFL sets nothing under any scheme"), std::string::npos) << beside;
  // Under auto it says the same (not "sets only the relaxation step", which sent users to rk4).
  const std::string beside_auto = create_error(write_spec("cfl_auto.toml", cfl));
  EXPECT_NE(beside_auto.find("CFL sets nothing under any scheme"), std::string::npos) << beside_auto;
  // A dtM the spec itself gives ([[fixed]]) counts as the deck's would.
  std::string deck_text = *read_text_file(kSource / "examples/decks/p1/cable_bnes3.dat", "deck");
  deck_text.erase(deck_text.find("0.0001   dtM\n"), 13);
  const fs::path no_dtm_deck = scratch_dir() / "no_dtm.dat";
  std::ofstream(no_dtm_deck) << deck_text;
  fs::copy_file(kSource / "examples/decks/p1/current_profile_dynamic.txt",
                scratch_dir() / "current_profile_dynamic.txt", fs::copy_options::overwrite_existing);
  const fs::path fixed_dtm = scratch_dir() / "cfl_fixed.toml";
  std::ofstream(fixed_dtm)
      << "name = \"t\"\nseed = 1\ndeck = \"no_dtm.dat\"\n[simulation]\nscheme = \"rk4\"\n"
      << "[[fixed]]\ntarget = \"option.dtM\"\nvalue = 1e-4\n"
      << cfl;
  const std::string with_fixed = create_error(fixed_dtm);
  EXPECT_NE(with_fixed.find("CFL sets nothing under any scheme"), std::string::npos) << with_fixed;
  // Without any dtM, under rk4, CFL is the step's: allowed.
  const fs::path cfl_steps = scratch_dir() / "cfl_steps.toml";
  std::ofstream(cfl_steps)
      << "name = \"t\"\nseed = 1\ndeck = \"no_dtm.dat\"\n[simulation]\nscheme = \"rk4\"\n"
      << cfl;
  auto stepped_by_cfl = create_study(cfl_steps);
  EXPECT_TRUE(stepped_by_cfl.ok()) << stepped_by_cfl.error().message;
  const std::string under_dt =
      create_error(write_spec("dtm_dt.toml", "[simulation]\ndt = 2e-5\nscheme = \"rk4\"\n" + dtm));
  EXPECT_NE(under_dt.find("[simulation] dt = 2e-05 s"), std::string::npos) << under_dt;
  auto stepped = create_study(write_spec("dtm_rk4.toml", "[simulation]\nscheme = \"rk4\"\n" + dtm));
  ASSERT_TRUE(stepped.ok()) << stepped.error().message;
  EXPECT_EQ(stepped->cases.size(), 5u);  // n_designs 4 and the baseline
  // A [[fixed]] dtM under auto sets the relaxation step, and stays allowed.
  auto fixed =
      create_study(write_spec("dtm_fixed.toml", "[[fixed]]\ntarget = \"option.dtM\"\nvalue = 5e-5\n" +
                                                    one_variable("M1", "point.3.mass")));
  EXPECT_TRUE(fixed.ok()) << fixed.error().message;
}

TEST(StudyBuilder, ASensorThatMeasuresNothingIsRefusedBeforeAnyCaseRuns) {
  // cable_bnes3.dat spans z = -25 (the anchor) to 0 (the fairlead): -30 m lies below it.
  const std::string why = create_error(write_spec(
      "sensors.toml", "[metrics]\nsensors_z = [-5, -10, -30]\n" + one_variable("M1", "point.3.mass")));
  EXPECT_NE(why.find("sensors.toml:5: [metrics] sensors_z: sensor at z = -30 m: outside the cable"),
            std::string::npos)
      << why;
}

TEST(StudyBuilder, AMissingCurrentFileIsNamedAtTheSpecLineThatChoseIt) {
  // current_kind 1 asks for current_profile.txt beside the deck, which examples/decks/p1 has not.
  const std::string why =
      create_error(write_spec("kind1.toml", "current_kind = 1\n" + one_variable("M1", "point.3.mass")));
  EXPECT_NE(why.find("kind1.toml:4: current: "), std::string::npos) << why;
  EXPECT_NE(why.find("current_profile.txt"), std::string::npos) << why;
}

TEST(StudyBuilder, MassMatchingOwnsTheCableMassPerLength) {
  const std::string why = create_error(write_spec(
      "owned.toml", "mass_matching = true\n" + one_variable("W", "line_type.cable.mass_per_length")));
  EXPECT_NE(why.find("which mass_matching sets"), std::string::npos) << why;
}

TEST(StudyBuilder, MissingDeckIsNamed) {
  const fs::path dir = write_spec("x.toml", "").parent_path();
  std::ofstream(dir / "nodeck.toml") << "name = \"t\"\ndeck = \"absent.dat\"\n[sampling]\n"
                                        "n_designs = 2\n[[variable]]\nname = \"a\"\n"
                                        "target = \"point.3.mass\"\nmin = 1\nmax = 2\n";
  auto study = create_study(dir / "nodeck.toml");
  ASSERT_FALSE(study.ok());
  // Named with the spec's line, resolved beside the spec (an absolute folder here).
  EXPECT_NE(study.error().message.find("nodeck.toml:2: deck: deck " +
                                       (dir / "absent.dat").lexically_normal().string() + ": no such file"),
            std::string::npos)
      << study.error().message;
}

// The example deck with three BNES, as text to edit.
std::string example_bnes_deck() {
  return *read_text_file(kSource / "examples/decks/p1/cable_bnes3.dat", "deck");
}

// `deck` written as NAME.dat beside the P1 current, and a spec NAME.toml of one variable on it.
fs::path spec_for_deck(const std::string& name, const std::string& deck) {
  const fs::path dir = write_spec("x.toml", "").parent_path();
  std::ofstream(dir / (name + ".dat")) << deck;
  fs::copy_file(kSource / "examples/decks/p1/current_profile_dynamic.txt",
                dir / "current_profile_dynamic.txt", fs::copy_options::overwrite_existing);
  std::ofstream(dir / (name + ".toml")) << "name = \"t\"\nseed = 1\ndeck = \"" << name << ".dat\"\n"
                                        << one_variable("M1", "point.3.mass");
  return dir / (name + ".toml");
}

TEST(StudyBuilder, TheStudyDecksWarningsReachTheUser) {
  // The example deck with a CFL row beside its dtM: the reader warns (CFL is ignored), and
  // create_study hands the warning on for `study create` and `run` to print.
  std::string deck = example_bnes_deck();
  deck.replace(deck.find("dtM"), 3, "dtM\n0.5 CFL");
  auto study = create_study(spec_for_deck("cfl", deck));
  ASSERT_TRUE(study.ok()) << study.error().message;
  ASSERT_EQ(study->facts.deck_warnings.size(), 1u);
  EXPECT_NE(study->facts.deck_warnings[0].find("cfl.dat:"), std::string::npos)
      << study->facts.deck_warnings[0];
  EXPECT_NE(study->facts.deck_warnings[0].find("option CFL is ignored"), std::string::npos)
      << study->facts.deck_warnings[0];
  // The example deck itself reads without a warning.
  auto plain = create_study(write_spec("plain.toml", one_variable("M1", "point.3.mass")));
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_TRUE(plain->facts.deck_warnings.empty()) << plain->facts.deck_warnings.front();
}

TEST(StudyBuilder, AnInitialRelaxationThatStopsShortIsToldAtCreation) {
  // The example deck with TmaxIC 0.5 s: its slack cable in still water at t = 0 has no static
  // equilibrium, so every case's relaxation would stop at TmaxIC. Said once, at creation, for
  // the study deck and for the baseline, rather than never (the workers keep no warnings).
  std::string deck = example_bnes_deck();
  const std::size_t at = deck.find("TmaxIC");
  deck.replace(deck.rfind('\n', at) + 1, at - deck.rfind('\n', at) - 1, "0.5      ");
  auto study = create_study(spec_for_deck("relax", deck));
  ASSERT_TRUE(study.ok()) << study.error().message;
  const auto& w = study->facts.deck_warnings;
  ASSERT_EQ(w.size(), 2u) << (w.empty() ? "" : w.front());
  EXPECT_EQ(w[0].rfind("study deck: the initial relaxation", 0), 0u) << w[0];
  EXPECT_EQ(w[1].rfind("baseline deck: the initial relaxation", 0), 0u) << w[1];
  EXPECT_NE(w[0].find("reached TmaxIC = 0.5 s"), std::string::npos) << w[0];
}

TEST(StudyBuilder, SeedIsDrawnWhenTheSpecHasNone) {
  const fs::path spec = write_spec("noseed.toml",
                                   "[sampling]\nn_designs = 3\n[[variable]]\nname = \"M1\"\n"
                                   "target = \"point.3.mass\"\nmin = 3\nmax = 5\n");
  std::string text = *read_text_file(spec, "t");
  text.erase(text.find("seed = 1\n"), 9);
  std::ofstream(spec) << text;
  auto study = create_study(spec);
  ASSERT_TRUE(study.ok()) << study.error().message;
  EXPECT_TRUE(study->facts.seed_drawn);
  EXPECT_LT(study->definition.seed, 1ull << 63);  // fits a TOML integer
}

}  // namespace
}  // namespace vivfarm::study
