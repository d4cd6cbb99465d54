// What simulate() refuses before it runs, and the window it reports. On the example bare cable
// (examples/decks/p1/cable_baseline.dat: a vertical cable from the anchor, a fixed point at
// z = -25 m, to the fairlead, a fixed point at z = 0, 40 segments): a sensor outside that span,
// or nearest one of its fixed ends, would report a P2P of 0 whatever the cable does; a window
// that starts at or after the run's end would report 0 too.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/run/simulate.hpp"

namespace vivfarm::run {
namespace {

class RunSettingsCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    auto d = deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_baseline.dat");
    ASSERT_TRUE(d.ok()) << d.error().message;
    deck_ = *d;
    auto c = current::read_deck_current(deck_);
    ASSERT_TRUE(c.ok()) << c.error().message;
    current_ = *c;
    settings_.t_end = 0.01;  // 100 steps of the deck's dtM
  }
  // The error simulate() returns, or "" when it runs.
  std::string refusal() {
    const auto r = simulate(deck_, current_, settings_);
    return r ? std::string() : r.error().message;
  }
  deck::Deck deck_;
  current::CurrentField current_;
  RunSettings settings_;
};

TEST_F(RunSettingsCheck, TheDefaultsRun) { EXPECT_EQ(refusal(), ""); }

TEST_F(RunSettingsCheck, SensorAboveTheFairleadIsRefusedWithTheCablesSpan) {
  settings_.sensor_z = {5.0, -10.0, -19.0};
  const std::string why = refusal();
  EXPECT_NE(why.find("sensor at z = 5 m"), std::string::npos) << why;
  EXPECT_NE(why.find("spans z = -25 to 0 m"), std::string::npos) << why;
}

TEST_F(RunSettingsCheck, SensorNearestTheAnchorIsRefusedAsFixed) {
  settings_.sensor_z = {-5.0, -10.0, -24.9};  // the anchor is 0.1 m away, the next node farther
  const std::string why = refusal();
  EXPECT_NE(why.find("line 1 node 0"), std::string::npos) << why;
  EXPECT_NE(why.find("held fixed"), std::string::npos) << why;
}

TEST_F(RunSettingsCheck, WhenAllowedASensorThatMeasuresNothingIsAWarningAndItsP2PIsZero) {
  settings_.sensor_z = {-5.0, -10.0, -25.0};  // the anchor's depth
  settings_.sensors_must_measure = false;
  const auto r = simulate(deck_, current_, settings_);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("held fixed"), std::string::npos) << r->warnings[0];
  EXPECT_EQ(r->P2P.at(2), 0.0);  // a fixed node's y does not move
  EXPECT_GT(r->P2P.at(0), 0.0);
  // The study's check sees the same, before any run.
  const auto problems = sensor_problems(deck_, current_, settings_);
  ASSERT_TRUE(problems.ok()) << problems.error().message;
  EXPECT_EQ(*problems, r->warnings);
}

TEST_F(RunSettingsCheck, NonFiniteNumbersAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  settings_.sensor_z = {nan, -10.0, -19.0};
  EXPECT_NE(refusal().find("sensor depth"), std::string::npos);
  settings_.sensor_z = {-5.0, -10.0, -19.0};
  settings_.dt = nan;
  EXPECT_NE(refusal().find("time step"), std::string::npos);
  settings_.dt.reset();
  settings_.t_end = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal().find("t_end"), std::string::npos);
}

TEST_F(RunSettingsCheck, ARunOfMoreThan1e12StepsIsRefusedAndAShortOneTakesOneStep) {
  // 1e19 s at the deck's dtM of 1e-4 s is 1e23 steps: refused, by simulate and by the study's
  // check, rather than run as 0 steps (t_end / dt overflowed the step count).
  settings_.t_end = 1e19;
  EXPECT_NE(refusal().find("steps, more than 1e+12"), std::string::npos) << refusal();
  EXPECT_NE(refusal().find("cable_baseline.dat:19: t_end 1e+19 s at dtM 0.0001 s"), std::string::npos)
      << "named at the deck's dtM row (line 19): " << refusal();
  const auto problems = sensor_problems(deck_, current_, settings_);
  ASSERT_FALSE(problems.ok());
  EXPECT_NE(problems.error().message.find("shorten t_end"), std::string::npos);
  // A run far shorter than dtM is one step of t_end (not 0 steps at an infinite step).
  settings_.t_end = 1e-13;
  settings_.window_b = 1e-13;
  const auto r = simulate(deck_, current_, settings_);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->steps, 1);
  EXPECT_EQ(r->dt, 1e-13);
}

TEST_F(RunSettingsCheck, ARelaxationOfMoreThan1e12StepsIsRefusedAtTheTmaxICRow) {
  deck_.options.TmaxIC = 1e308;  // at dtM 1e-4 s: 1e312 steps, which never end
  const std::string why = refusal();
  EXPECT_NE(why.find("TmaxIC 1e+308 s at the relaxation's step of 0.0001 s takes more than 1e+12 steps"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("cable_baseline.dat:"), std::string::npos) << why;
  // Without dtM the static solver steps at auto's stable step (6.8e-4 s on this cable), not
  // at the CFL step (0.5 x 2 pi (25.5/40) sqrt(4.73/9e6) = 1.45190893e-3 s, which the run
  // steps at): 1e9 s of it is 1.5e12 steps.
  deck_.options.given.erase("dtM");
  deck_.options.ICgenDynamic = 0;
  deck_.options.TmaxIC = 1e9;
  const std::string auto_why = refusal();
  EXPECT_NE(auto_why.find("takes more than 1e+12 steps"), std::string::npos) << auto_why;
  EXPECT_EQ(auto_why.find("step of 0.00145190893 s"), std::string::npos) << auto_why;
}

TEST_F(RunSettingsCheck, WindowsThatMeasureNothingAreRefused) {
  settings_.window_a = 0.01;  // starts at the run's end
  settings_.window_b = 1.0;
  EXPECT_NE(refusal().find("not before the run ends"), std::string::npos);
  settings_.window_a = 0.005;  // empty
  settings_.window_b = 0.005;
  EXPECT_NE(refusal().find("0 <= TA < TB"), std::string::npos);
  settings_.window_a = -1.0;
  settings_.window_b = 0.005;
  EXPECT_NE(refusal().find("0 <= TA < TB"), std::string::npos);
}

TEST_F(RunSettingsCheck, TheReportedWindowAndEndAreTheOnesApplied) {
  // The default window, 0 to 10 s, on a run of 0.01 s: cut at the run's end. The step, 1e-4 s,
  // sums to 0.01 only to rounding; the time asked for is reported.
  const auto r = simulate(deck_, current_, settings_);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->t_end, 0.01);
  EXPECT_EQ(r->window_a, 0.0);
  EXPECT_EQ(r->window_b, 0.01);
  EXPECT_EQ(r->steps, 100);
  EXPECT_TRUE(r->warnings.empty());
}

}  // namespace
}  // namespace vivfarm::run
