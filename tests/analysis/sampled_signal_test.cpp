// The signal a transform accepts: enough samples, finite, increasing, evenly spaced times.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "analysis/sampled_signal.hpp"

namespace vivfarm::analysis {
namespace {

std::vector<double> grid(std::size_t n, double t0, double dt) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + dt * double(i);
  return t;
}

std::string refusal(const std::vector<double>& t, const std::vector<double>& x) {
  const auto s = make_sampled_signal(t, x, "series.csv column y");
  return s.ok() ? std::string("accepted") : s.error().message;
}

TEST(SampledSignal, TakesStepAndStartFromTheTimes) {
  const auto t = grid(100, 2.5, 0.01);
  const std::vector<double> x(100, 1.0);
  const auto s = make_sampled_signal(t, x, "y");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_DOUBLE_EQ(s->t0, 2.5);
  EXPECT_NEAR(s->dt, 0.01, 1e-15);
  EXPECT_NEAR(s->t_end(), 3.49, 1e-12);
}

TEST(SampledSignal, AcceptsTimesPrintedToTenDigits) {
  // The metric series prints t with %.10g: at t ~ 100 s the rounding is 5e-9 s, 5e-6 of a
  // 1 ms step.
  std::vector<double> t = grid(1000, 99.0, 1e-3);
  for (double& v : t) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", v);
    v = std::strtod(text, nullptr);
  }
  const std::vector<double> x(t.size(), 0.0);
  EXPECT_EQ(refusal(t, x), "accepted");
}

TEST(SampledSignal, RefusesTooFewSamples) {
  const auto t = grid(kMinSamples - 1, 0, 0.1);
  const std::vector<double> x(t.size(), 0.0);
  EXPECT_NE(refusal(t, x).find("at least 8"), std::string::npos) << refusal(t, x);
}

TEST(SampledSignal, RefusesNonFiniteTimesAndValuesNamingTheSample) {
  auto t = grid(20, 0, 0.1);
  std::vector<double> x(20, 0.0);
  x[7] = std::nan("");
  EXPECT_NE(refusal(t, x).find("sample 7 at t = 0.7"), std::string::npos) << refusal(t, x);
  x[7] = 0;
  t[19] = INFINITY;
  EXPECT_NE(refusal(t, x).find("sample 19"), std::string::npos) << refusal(t, x);
}

TEST(SampledSignal, RefusesTimesThatDoNotIncrease) {
  auto t = grid(20, 0, 0.1);
  const std::vector<double> x(20, 0.0);
  t[5] = t[4];
  EXPECT_NE(refusal(t, x).find("sample 5"), std::string::npos) << refusal(t, x);
  EXPECT_NE(refusal(t, x).find("increase"), std::string::npos) << refusal(t, x);
}

TEST(SampledSignal, RefusesUnevenTimesBeyondATenthOfAPercentOfAStep) {
  auto t = grid(20, 0, 0.1);
  const std::vector<double> x(20, 0.0);
  t[9] += 0.5e-3 * 0.1;  // within 0.1 % of a step
  EXPECT_EQ(refusal(t, x), "accepted");
  t[9] += 1e-3 * 0.1;  // 0.15 %
  EXPECT_NE(refusal(t, x).find("sample 9"), std::string::npos) << refusal(t, x);
  EXPECT_NE(refusal(t, x).find("evenly spaced"), std::string::npos) << refusal(t, x);
}

TEST(SampledSignal, RefusesColumnsOfDifferentLengths) {
  const auto t = grid(20, 0, 0.1);
  const std::vector<double> x(19, 0.0);
  EXPECT_NE(refusal(t, x).find("20 times but 19 values"), std::string::npos) << refusal(t, x);
}

}  // namespace
}  // namespace vivfarm::analysis
