// The [scenarios] section of a spec: what it reads, its defaults, and its refusals, each
// naming the file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "study/spec_reader.hpp"

namespace vivfarm::study {
namespace {

// A minimal valid spec with a [scenarios] section appended.
std::string spec_with(const std::string& scenarios) {
  return "name = \"t\"\nseed = 7\ndeck = \"deck.dat\"\n"
         "[sampling]\nn_designs = 10\n"
         "[[variable]]\nname = \"M1\"\ntarget = \"point.3.mass\"\nmin = 3\nmax = 5\n" +
         scenarios;
}

void expect_error(const Expected<StudySpec>& spec, const std::string& part) {
  ASSERT_FALSE(spec.ok()) << "expected an error containing '" << part << "'";
  EXPECT_NE(spec.error().message.find(part), std::string::npos) << "message: " << spec.error().message;
}

TEST(ScenarioSpec, AStudyWithoutTheSectionHasNoScenarios) {
  auto spec = parse_study_spec(spec_with(""), "t.toml");
  ASSERT_TRUE(spec) << spec.error().message;
  EXPECT_FALSE(spec->scenarios.has_value());
}

TEST(ScenarioSpec, PerturbationsCurrentsAndTheRaceReadAsWritten) {
  auto spec = parse_study_spec(spec_with("[scenarios]\nseed = 5\ncurrent_weight = 2\naggregate = \"cvar\"\n"
                                         "cvar_level = 0.8\n"
                                         "scale = { distribution = \"uniform\", spread = 1e-4 }\n"
                                         "[scenarios.time_shift]\nspread = 0.05\n"
                                         "[[scenarios.current]]\nfile = \"p2.txt\"\nweight = 0.5\n"
                                         "[scenarios.race]\nmin = 4\nmax = 16\nconfidence = 0.9\n"
                                         "tolerance = 0.02\nbudget = 500\nfront = true\n"),
                               "t.toml");
  ASSERT_TRUE(spec) << spec.error().message;
  const ScenarioSpec& s = *spec->scenarios;
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.current_weight, 2.0);
  EXPECT_EQ(s.aggregate, "cvar");
  EXPECT_EQ(s.cvar_level, 0.8);
  EXPECT_TRUE(s.scale.on);
  EXPECT_EQ(s.scale.distribution, Distribution::uniform);
  EXPECT_EQ(s.scale.spread, 1e-4);
  EXPECT_TRUE(s.time_shift.on);
  EXPECT_EQ(s.time_shift.distribution, Distribution::normal);  // the default
  EXPECT_FALSE(s.shear.on);
  ASSERT_EQ(s.currents.size(), 1u);
  EXPECT_EQ(s.currents[0].file, "p2.txt");
  EXPECT_EQ(s.currents[0].weight, 0.5);
  ASSERT_TRUE(s.race.has_value());
  EXPECT_EQ(s.race->min_scenarios, 4);
  EXPECT_EQ(s.race->max_scenarios, 16);
  EXPECT_EQ(s.race->confidence, 0.9);
  EXPECT_EQ(s.race->tolerance, 0.02);
  EXPECT_EQ(s.race->budget, 500);
  EXPECT_TRUE(s.race->keep_front);
}

TEST(ScenarioSpec, ACountOrARaceIsNeededButNotBoth) {
  expect_error(parse_study_spec(spec_with("[scenarios]\n[scenarios.scale]\nspread = 1e-4\n"), "t.toml"),
               "key 'count': is required without [scenarios.race]");
  expect_error(parse_study_spec(spec_with("[scenarios]\ncount = 4\n[scenarios.scale]\nspread = 1e-4\n"
                                          "[scenarios.race]\nmin = 2\n"),
                                "t.toml"),
               "t.toml:12: [scenarios] key 'count': is for a study without [scenarios.race]");
}

TEST(ScenarioSpec, ScenariosThatCannotDifferAreRefused) {
  expect_error(parse_study_spec(spec_with("[scenarios]\ncount = 4\n"), "t.toml"),
               "names no perturbation (scale, time_shift, shear) and no [[scenarios.current]]");
}

TEST(ScenarioSpec, BadValuesNameTheirLine) {
  expect_error(
      parse_study_spec(spec_with("[scenarios]\ncount = 4\n[scenarios.scale]\nspread = -1\n"), "t.toml"),
      "t.toml:14: [scenarios.scale] key 'spread': must be a number > 0");
  expect_error(
      parse_study_spec(spec_with("[scenarios]\ncount = 4\n[scenarios.scale]\ndistribution = \"gauss\"\n"
                                 "spread = 1\n"),
                       "t.toml"),
      "key 'distribution': expected \"normal\" or \"uniform\"");
  expect_error(
      parse_study_spec(spec_with("[scenarios]\n[scenarios.shear]\nspread = 0.1\n[scenarios.race]\nmin = 1\n"),
                       "t.toml"),
      "key 'min': must be at least 2");
  expect_error(
      parse_study_spec(spec_with("[scenarios]\n[scenarios.shear]\nspread = 0.1\n[scenarios.race]\nmin = 8\n"
                                 "max = 4\n"),
                       "t.toml"),
      "key 'max': must be at least min");
  expect_error(parse_study_spec(spec_with("[scenarios]\n[scenarios.shear]\nspread = 0.1\n[scenarios.race]\n"
                                          "confidence = 1.5\n"),
                                "t.toml"),
               "key 'confidence': must lie between 0.5 and 1");
  expect_error(
      parse_study_spec(spec_with("[scenarios]\ncount = 3\naggregate = \"median\"\n[scenarios.shear]\n"
                                 "spread = 0.1\n"),
                       "t.toml"),
      "key 'aggregate': expected \"mean\", \"worst\" or \"cvar\"");
  expect_error(parse_study_spec(spec_with("[scenarios]\ncount = 3\ncvar_level = 0.5\n[scenarios.shear]\n"
                                          "spread = 0.1\n"),
                                "t.toml"),
               "key 'cvar_level': is for aggregate = \"cvar\" only");
  expect_error(
      parse_study_spec(spec_with("[scenarios]\ncount = 3\nspred = 1\n[scenarios.shear]\nspread = 0.1\n"),
                       "t.toml"),
      "spred");
}

}  // namespace
}  // namespace vivfarm::study
