// The live rate and ETA, on a hand-stepped clock.
#include <gtest/gtest.h>

#include "rate_meter.hpp"

namespace vivfarm::coordinator {
namespace {

TEST(RateMeter, RateOverTheWindowAndEta) {
  RateMeter meter(10000);
  EXPECT_EQ(meter.per_second(0), 0.0);
  EXPECT_EQ(meter.eta_s(0, 5), -1.0);  // no rate yet: unknown
  // 10 outcomes a second for 10 s.
  for (TimeMs t = 0; t < 10000; t += 100) meter.record(t);
  EXPECT_NEAR(meter.per_second(10000), 10.0, 1.0);  // +-1: one bucket at the window's edge
  EXPECT_NEAR(meter.eta_s(10000, 50), 5.0, 0.6);
  // 30 s later with nothing recorded, the window is empty.
  EXPECT_EQ(meter.per_second(40000), 0.0);
  EXPECT_EQ(meter.eta_s(40000, 0), 0.0);  // nothing left: done
}

}  // namespace
}  // namespace vivfarm::coordinator
