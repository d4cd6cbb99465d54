// Study spec files: the examples parse to what they say, and mistakes are
// reported with the file, the line and the key.
#include <gtest/gtest.h>

#include <string>

#include "study/spec_reader.hpp"

namespace vivfarm::study {
namespace {

const std::string kExamples = std::string(VIVFARM_SOURCE_DIR) + "/examples/studies/";

// A minimal valid spec; tests append or replace lines to make it wrong.
std::string minimal(const std::string& extra = "") {
  return "name = \"t\"\n"         // line 1
         "seed = 7\n"             // line 2
         "deck = \"deck.dat\"\n"  // line 3
         + extra +
         "[sampling]\n"
         "n_designs = 10\n"
         "[[variable]]\n"
         "name = \"M1\"\n"
         "target = \"point.3.mass\"\n"
         "min = 3\n"
         "max = 5\n";
}

void expect_error(const Expected<StudySpec>& spec, const std::string& part) {
  ASSERT_FALSE(spec.ok()) << "expected an error containing '" << part << "'";
  EXPECT_NE(spec.error().message.find(part), std::string::npos)
      << "message: " << spec.error().message << "\nexpected to contain: " << part;
}

TEST(SpecReader, PaperStudyP1ReadsAsWritten) {
  auto spec = read_study_spec(kExamples + "p1.toml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->name, "p1");
  EXPECT_EQ(spec->seed, 20260101u);
  EXPECT_EQ(spec->deck, "../decks/p1/cable_bnes3.dat");
  EXPECT_TRUE(spec->mass_matching);
  ASSERT_TRUE(spec->bnes_points.has_value());
  EXPECT_EQ(*spec->bnes_points, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(spec->n_designs, 10000);
  EXPECT_EQ(spec->tiles.at("mass"), 100);
  EXPECT_EQ(spec->settings.t_end, 10.0);
  EXPECT_FALSE(spec->settings.dt.has_value());
  EXPECT_EQ(spec->settings.scheme, "auto");
  EXPECT_EQ(spec->settings.sensor_z, (std::vector<double>{-5, -10, -19}));
  EXPECT_EQ(spec->settings.window, (std::array<double, 2>{0, 10}));
  ASSERT_EQ(spec->variables.size(), 6u);
  EXPECT_EQ(spec->variables[0].name, "M1");
  EXPECT_EQ(spec->variables[0].target, "point.3.mass");
  EXPECT_EQ(spec->variables[0].group, "mass");
  EXPECT_EQ(spec->variables[3].scale, Scale::Log10);
  EXPECT_EQ(spec->variables[3].min, 1e6);
  EXPECT_EQ(spec->variables[3].max, 1e10);
  ASSERT_EQ(spec->derived.size(), 3u);
  EXPECT_EQ(spec->derived[1].expr, "max(EA2/1e6, 300)");
  EXPECT_GT(spec->derived[1].loc.line, 0);
  EXPECT_FALSE(spec->fixed.empty());
}

TEST(SpecReader, AllExampleStudiesRead) {
  for (const char* name : {"p1.toml", "p2.toml", "p3.toml", "demo.toml"}) {
    auto spec = read_study_spec(kExamples + name);
    ASSERT_TRUE(spec.ok()) << name << ": " << spec.error().message;
    EXPECT_EQ(spec->variables.size(), 6u) << name;
  }
}

TEST(SpecReader, DefaultsApplyWhenSectionsAreLeftOut) {
  auto spec = parse_study_spec(minimal(), "t.toml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->settings.t_end, 10.0);
  EXPECT_EQ(spec->settings.scheme, "auto");
  EXPECT_EQ(spec->settings.window, (std::array<double, 2>{0, 10}));
  EXPECT_FALSE(spec->mass_matching);
  EXPECT_FALSE(spec->bnes_points.has_value());
  EXPECT_EQ(spec->variables[0].scale, Scale::Linear);
}

TEST(SpecReader, UnknownKeyIsNamedWithItsLine) {
  // "mas_matching" on line 4: a typo must not silently turn mass matching off.
  expect_error(parse_study_spec(minimal("mas_matching = true\n"), "t.toml"),
               "t.toml:4: unknown key 'mas_matching'");
}

TEST(SpecReader, MissingRequiredKeyIsNamed) {
  std::string text = minimal();
  text.erase(text.find("deck = "), std::string("deck = \"deck.dat\"\n").size());
  expect_error(parse_study_spec(text, "t.toml"), "key 'deck': missing");
}

TEST(SpecReader, WrongTypeIsNamedWithItsLine) {
  std::string text = minimal();
  text.replace(text.find("min = 3"), 7, "min = \"3\"");
  // Line 9 holds min in minimal().
  expect_error(parse_study_spec(text, "t.toml"), "t.toml:9: [[variable]] #1 key 'min': expected a number");
}

TEST(SpecReader, BadScaleAndEmptyRangeAreRefused) {
  std::string text = minimal() + "scale = \"log\"\n";
  expect_error(parse_study_spec(text, "t.toml"), "expected \"linear\" or \"log10\"");
  std::string flat = minimal();
  flat.replace(flat.find("max = 5"), 7, "max = 3");
  expect_error(parse_study_spec(flat, "t.toml"), "must be greater than min");
  std::string log0 = minimal() + "scale = \"log10\"\n";
  log0.replace(log0.find("min = 3"), 7, "min = 0");
  expect_error(parse_study_spec(log0, "t.toml"), "must be > 0 for scale \"log10\"");
}

TEST(SpecReader, TomlSyntaxErrorGivesLineAndColumn) {
  expect_error(parse_study_spec("name = \"t\"\nseed = = 3\n", "t.toml"), "t.toml:2:");
}

TEST(SpecReader, OneWriterPerDeckField) {
  std::string text = minimal() +
                     "[[fixed]]\n"
                     "target = \"point.3.mass\"\n"
                     "value = 4\n";
  expect_error(parse_study_spec(text, "t.toml"), "target 'point.3.mass' is already set at t.toml:");
}

TEST(SpecReader, DerivedExpressionIsCheckedAgainstTheVariables) {
  std::string text = minimal() +
                     "[[derived]]\n"
                     "target = \"line_type.bungee1.BA\"\n"
                     "expr = \"max(EA1/1e6, 300)\"\n";
  expect_error(parse_study_spec(text, "t.toml"), "EA1");
}

TEST(SpecReader, WindowMustLieWithinTheRun) {
  std::string text = minimal("[simulation]\nt_end = 2\n[metrics]\nwindow = [0, 10]\n");
  expect_error(parse_study_spec(text, "t.toml"), "key 'window'");
  expect_error(parse_study_spec(text, "t.toml"), "<= t_end (2 s)");  // t_end as written, not 2.000000
  std::string fine = minimal("[simulation]\nt_end = 2\n");
  auto spec = parse_study_spec(fine, "t.toml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->settings.window, (std::array<double, 2>{0, 2}));  // default clipped to t_end
}

TEST(SpecReader, UnknownSchemeIsNamedWithItsLine) {
  // Line 5: "[simulation]" is line 4. Caught here, not by every case failing at run time.
  expect_error(parse_study_spec(minimal("[simulation]\nscheme = \"rk5\"\n"), "t.toml"),
               "t.toml:5: [simulation] key 'scheme': unknown time scheme 'rk5'");
  EXPECT_TRUE(parse_study_spec(minimal("[simulation]\nscheme = \"RK4\"\n"), "t.toml").ok());
}

TEST(SpecReader, TileGroupMustBeUsedAndNotLargerThanTheEnsemble) {
  // Line 12: minimal() is 10 lines, then the table's header.
  expect_error(parse_study_spec(minimal() + "[sampling.tiles]\nmas = 5\n", "t.toml"),
               "t.toml:12: [sampling.tiles] group 'mas' is not the group of any");
  std::string text = minimal();
  text.insert(text.find("[[variable]]"), "[sampling.tiles]\nmass = 11\n");
  expect_error(parse_study_spec(text + "group = \"mass\"\n", "t.toml"), "between 1 and n_designs (10)");
}

TEST(SpecReader, AnEmptyCurrentPathIsRefused) {
  expect_error(parse_study_spec(minimal("current = \"\"\n"), "t.toml"), "t.toml:4: key 'current'");
}

TEST(SpecReader, MoreThanAMillionDesignsAreRefused) {
  // 500,000 took over 20 s and 860 MB to create; 1e8, the old bound, ran out of memory.
  std::string text = minimal();
  text.replace(text.find("n_designs = 10"), 14, "n_designs = 1000001");
  expect_error(parse_study_spec(text, "t.toml"), "n_designs");
  text.replace(text.find("n_designs = 1000001"), 19, "n_designs = 1000000");
  EXPECT_TRUE(parse_study_spec(text, "t.toml").ok());
}

TEST(SpecReader, TwoSpellingsOfOneTargetAreOneTarget) {
  // Field names match in any case and ids parse as integers, so point.03.MASS is point.3.mass:
  // a second variable on it is refused as a second writer (it overwrote the first's value).
  for (const std::string other : {"point.03.mass", "point.3.MASS", "point.+3.Mass"}) {
    const std::string text =
        minimal() + "[[variable]]\nname = \"M2\"\ntarget = \"" + other + "\"\nmin = 3\nmax = 5\n";
    expect_error(parse_study_spec(text, "t.toml"), "target 'point.3.mass' is already set at t.toml:");
  }
  auto spec = parse_study_spec(minimal("[[fixed]]\ntarget = \"line.5.UnstrLen\"\nvalue = 25.5\n"), "t.toml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->fixed.at(0).target, "line.5.unstretched_length");  // an alias, stored in its one spelling
}

}  // namespace
}  // namespace vivfarm::study
