// The log-spaced frequency grid: its ends, its voices, and its refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/frequency_grid.hpp"

namespace vivfarm::analysis {
namespace {

TEST(FrequencyGrid, WholeOctavesGiveExactlyTheVoiceRatio) {
  const auto f = log_frequency_grid(0.5, 8.0, 32);  // 4 octaves: 128 intervals
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->size(), 129u);
  EXPECT_EQ(f->front(), 0.5);
  EXPECT_EQ(f->back(), 8.0);
  for (std::size_t k = 1; k < f->size(); ++k) EXPECT_NEAR((*f)[k] / (*f)[k - 1], std::exp2(1.0 / 32), 1e-13);
  EXPECT_NEAR((*f)[32], 1.0, 1e-14);
}

TEST(FrequencyGrid, OtherRangesKeepBothEndsAndAtLeastTheVoices) {
  const auto f = log_frequency_grid(0.1, 10.0, 32);  // 32 log2(100) = 212.6: 213 intervals
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->size(), 214u);
  EXPECT_EQ(f->front(), 0.1);
  EXPECT_EQ(f->back(), 10.0);
  const double ratio = std::pow(100.0, 1.0 / 213);
  EXPECT_LT(ratio, std::exp2(1.0 / 32));
  for (std::size_t k = 1; k < f->size(); ++k) EXPECT_NEAR((*f)[k] / (*f)[k - 1], ratio, 1e-13);
}

TEST(FrequencyGrid, ANarrowRangeStillHasBothEnds) {
  const auto f = log_frequency_grid(1.0, 1.001, 1);
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(f->size(), 2u);
  EXPECT_EQ((*f)[1], 1.001);
}

TEST(FrequencyGrid, RefusesBadRanges) {
  EXPECT_FALSE(log_frequency_grid(0.0, 1.0, 8).ok());
  EXPECT_FALSE(log_frequency_grid(-1.0, 1.0, 8).ok());
  EXPECT_FALSE(log_frequency_grid(std::nan(""), 1.0, 8).ok());
  const auto equal = log_frequency_grid(2.0, 2.0, 8);
  ASSERT_FALSE(equal.ok());
  EXPECT_NE(equal.error().message.find("fmax"), std::string::npos) << equal.error().message;
  EXPECT_FALSE(log_frequency_grid(3.0, 2.0, 8).ok());
  EXPECT_FALSE(log_frequency_grid(1.0, INFINITY, 8).ok());
  EXPECT_FALSE(log_frequency_grid(1.0, 2.0, 0).ok());
  EXPECT_FALSE(log_frequency_grid(1.0, 2.0, kMaxVoices + 1).ok());
  const auto many = log_frequency_grid(1e-6, 1e6, 1024);  // 40 octaves x 1024
  ASSERT_FALSE(many.ok());
  EXPECT_NE(many.error().message.find("more than"), std::string::npos) << many.error().message;
}

}  // namespace
}  // namespace vivfarm::analysis
