// portable_exp / portable_log against the C library (accuracy), and against
// values known exactly (so the test does not trust either implementation alone).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "study/portable_math.hpp"

namespace vivfarm::study {
namespace {

// Distance in units in the last place between two positive finite doubles.
double ulps(double a, double b) { return std::fabs(a - b) / (std::nextafter(b, INFINITY) - b); }

TEST(PortableMath, ExactValues) {
  EXPECT_EQ(portable_exp(0.0), 1.0);
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_EQ(portable_log(2.0), 0.6931471805599453);             // ln 2 correctly rounded
  EXPECT_LE(ulps(portable_exp(1.0), 2.718281828459045), 1.0);   // e correctly rounded
  EXPECT_LE(ulps(portable_log(10.0), 2.302585092994046), 1.0);  // ln 10 correctly rounded
}

TEST(PortableMath, WithinAFewUlpsOfTheCLibraryOverTheSamplingRange) {
  std::mt19937_64 engine(1u);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  double worst_exp = 0, worst_log = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = exponent(engine);
    worst_exp = std::max(worst_exp, ulps(portable_exp(x), std::exp(x)));
    const double y = std::exp(x);  // spans 1e-13 .. 1e13
    const double ly = std::log(y);
    if (ly != 0)
      worst_log = std::max(worst_log, std::fabs(portable_log(y) - ly) /
                                          (std::nextafter(std::fabs(ly), INFINITY) - std::fabs(ly)));
  }
  EXPECT_LE(worst_exp, 4.0);  // the documented "few ulps"
  EXPECT_LE(worst_log, 4.0);
}

TEST(PortableMath, DecadesOfTheStudyRangeComeOutAtTheirPowersOfTen) {
  // The paper's EA range: 10^6 .. 10^10 N, reached as exp(k ln 10).
  const double ln10 = portable_log(10.0);
  for (int k = 6; k <= 10; ++k) {
    const double p = std::pow(10.0, k);  // exact for these k
    EXPECT_LE(std::fabs(portable_exp(k * ln10) - p) / p, 1e-14) << k;
    EXPECT_LE(std::fabs(portable_log(p) - k * ln10), 1e-13) << k;
  }
}

}  // namespace
}  // namespace vivfarm::study
