// Scenario currents: the perturbations do what they say on the table's own numbers, and
// the draws are reproducible, independent of how many scenarios are made.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "base/text_file.hpp"
#include "solver/current/current_reader.hpp"
#include "study/scenario_current.hpp"
#include "study/scenarios.hpp"

namespace vivfarm::study {
namespace {

const std::filesystem::path kP1 =
    std::filesystem::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/current_profile_dynamic.txt";

std::string p1_text() { return *read_text_file(kP1, "P1 current"); }

current::CurrentField field_of(const std::string& text) { return *current::read_current_text(text, 2, "t"); }

TEST(ScenarioCurrent, TheIdentityIsTheTextItself) {
  const std::string text = p1_text();
  auto same = perturbed_current(text, 2, "P1", CurrentPerturbation{}, "note");
  ASSERT_TRUE(same) << same.error().message;
  EXPECT_EQ(*same, text);
}

TEST(ScenarioCurrent, AScaleMultipliesEveryTableValueExactly) {
  const std::string text = p1_text();
  CurrentPerturbation p;
  p.scale = 1.0 + 1e-4;
  auto scaled = perturbed_current(text, 2, "P1", p, "scenario 3");
  ASSERT_TRUE(scaled) << scaled.error().message;
  const auto a = field_of(text), b = field_of(*scaled);
  ASSERT_EQ(a.times(), b.times());
  ASSERT_EQ(a.z_levels(), b.z_levels());
  for (double t : {0.05, 2.0, 7.35, 10.5})
    for (double z : a.z_levels()) {
      // At a table node the reader returns the node: the written value is u * scale, exactly.
      EXPECT_EQ(b.velocity(z, t)[0], a.velocity(z, t)[0] * p.scale) << "t " << t << " z " << z;
    }
  EXPECT_NE(scaled->find("[scenario 3]"), std::string::npos);  // the note, on the first header line
}

TEST(ScenarioCurrent, AShearTiltsTheProfileAboutItsMiddleDepth) {
  const std::string text = p1_text();
  CurrentPerturbation p;
  p.shear = 0.1;
  const auto a = field_of(text), b = field_of(*perturbed_current(text, 2, "P1", p, ""));
  // z from -25 to 0: at the surface the factor is 1 + 0.1 * (0 - (-12.5)) / 25 = 1.05,
  // at the bottom 0.95.
  EXPECT_NEAR(b.velocity(0, 5.0)[0], 1.05 * a.velocity(0, 5.0)[0], 1e-15);
  EXPECT_NEAR(b.velocity(-25, 5.0)[0], 0.95 * a.velocity(-25, 5.0)[0], 1e-15);
}

TEST(ScenarioCurrent, ATimeShiftDelaysTheCurrent) {
  const std::string text = p1_text();
  CurrentPerturbation p;
  p.time_shift = 0.05;  // one row spacing of the P1 file
  const auto a = field_of(text), b = field_of(*perturbed_current(text, 2, "P1", p, ""));
  for (double t : {0.1, 1.0, 4.95}) EXPECT_EQ(b.velocity(-3, t)[0], a.velocity(-3, t - 0.05)[0]) << t;
  EXPECT_EQ(b.velocity(-3, 0.0)[0], a.velocity(-3, 0.0)[0]);  // before the first row: the first row
}

TEST(ScenarioCurrent, ASteadyProfileHasNoTimeToShift) {
  const std::string steady = "header\nheader\nheader\n-25 1.0\n0 2.0\n";
  CurrentPerturbation p;
  p.time_shift = 0.1;
  auto refused = perturbed_current(steady, 1, "steady.txt", p, "");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("needs a dynamic current"), std::string::npos);
  p = CurrentPerturbation{};
  p.scale = 2.0;
  const auto b = *current::read_current_text(*perturbed_current(steady, 1, "steady.txt", p, ""), 1, "t");
  EXPECT_EQ(b.velocity(0, 0)[0], 4.0);
}

ScenarioSpec scaled_spec() {
  ScenarioSpec s;
  s.scale = {true, Distribution::normal, 1e-4, {}};
  s.shear = {true, Distribution::uniform, 0.05, {}};
  return s;
}

TEST(Scenarios, TheFirstScenariosDoNotDependOnHowManyAreMade) {
  const std::vector<ScenarioSource> sources{{"P1", p1_text(), 1.0}};
  auto four = make_scenarios(scaled_spec(), 99, sources, 2, 4);
  auto eight = make_scenarios(scaled_spec(), 99, sources, 2, 8);
  ASSERT_TRUE(four && eight);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ((*four)[k].current_text, (*eight)[k].current_text) << k;
    EXPECT_EQ((*four)[k].perturbation.scale, (*eight)[k].perturbation.scale) << k;
  }
  EXPECT_NE((*eight)[4].perturbation.scale, (*eight)[5].perturbation.scale);
}

TEST(Scenarios, DrawsAreTheSameBitsForTheSameSeedAndDifferForAnother) {
  const ScenarioSpec s = scaled_spec();
  for (std::int64_t k = 0; k < 20; ++k) {
    EXPECT_EQ(draw_perturbation(s, 5, k).scale, draw_perturbation(s, 5, k).scale);
    EXPECT_NE(draw_perturbation(s, 5, k).scale, draw_perturbation(s, 6, k).scale);
  }
}

TEST(Scenarios, ScaleDrawsHaveTheirStatedSpread) {
  // 2,000 normal draws of spread 1e-4: their mean within 3 standard errors of 0, their SD
  // within 5 % of 1e-4 (the SD of a sample SD of n normals is sd / sqrt(2 (n - 1)) = 1.6 %).
  const ScenarioSpec s = scaled_spec();
  const int n = 2000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double e = draw_perturbation(s, 1, k).scale - 1.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 3 * 1e-4 / std::sqrt(n));
  EXPECT_NEAR(sd, 1e-4, 0.05e-4);
  // Uniform shear within +- 0.05.
  for (int k = 0; k < 200; ++k) EXPECT_LE(std::abs(draw_perturbation(s, 1, k).shear), 0.05);
}

TEST(Scenarios, CurrentsTakeTurnsAndCarryTheirWeights) {
  const std::string text = p1_text();
  ScenarioSpec s;
  const std::vector<ScenarioSource> sources{{"P1", text, 1.0}, {"P1 again", text, 3.0}};
  auto scenarios = make_scenarios(s, 1, sources, 2, 4);
  ASSERT_TRUE(scenarios);
  EXPECT_EQ((*scenarios)[0].source, 0);
  EXPECT_EQ((*scenarios)[1].source, 1);
  EXPECT_EQ((*scenarios)[2].source, 0);
  EXPECT_EQ((*scenarios)[1].weight, 3.0);
  EXPECT_EQ((*scenarios)[0].current_text, text);  // no perturbation: the file itself
}

}  // namespace
}  // namespace vivfarm::study
