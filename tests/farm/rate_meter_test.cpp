// The live rate and ETA, on a hand-stepped clock.
#include <gtest/gtest.h>

#include "coordinator/rate_meter.hpp"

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

TEST(RateMeter, AStartedMeterMeasuresFromItsStart) {
  // Two outcomes 9.9 s after the start are 0.2 a second, not 2 (one second's worth from the
  // first event, which is what a meter without a start reads).
  RateMeter started(60000);
  started.start(0);
  started.start(5000);  // the first start holds
  started.record(9900, 2);
  EXPECT_DOUBLE_EQ(started.per_second(10000), 0.2);
  RateMeter unstarted(60000);
  unstarted.record(9900, 2);
  EXPECT_DOUBLE_EQ(unstarted.per_second(10000), 2.0);
}

}  // namespace
}  // namespace vivfarm::coordinator
