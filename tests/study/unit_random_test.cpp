// UnitRandom: the documented bit-level algorithm, recomputed here from the raw
// std::mt19937_64 stream, whose values the C++ standard fixes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "study/unit_random.hpp"

namespace vivfarm::study {
namespace {

TEST(UnitRandom, RawStreamIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64
  // (seed 5489) is 9981545732273789042.
  UnitRandom random(5489u);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = random.raw();
  EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(UnitRandom, UnitIsTheTop53BitsTimesTwoToMinus53) {
  std::mt19937_64 engine(42u);
  UnitRandom random(42u);
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t top = engine() >> 11;
    const double expected = static_cast<double>(top) / 9007199254740992.0;  // 2^53
    const double u = random.unit();
    ASSERT_EQ(u, expected) << "draw " << i;
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(UnitRandom, BelowRejectsTheTopRemainderThenTakesTheModulus) {
  // m = 3: 2^64 mod 3 = 1, so only x = 2^64 - 1 is rejected; no draw of this
  // seed is that value, so below(3) is x % 3 draw for draw.
  std::mt19937_64 engine(7u);
  UnitRandom random(7u);
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = engine();
    ASSERT_NE(x, ~0ull);
    ASSERT_EQ(random.below(3), x % 3) << "draw " << i;
  }
  // A power of two divides 2^64: nothing is rejected, below(8) is the low 3 bits.
  std::mt19937_64 engine2(8u);
  UnitRandom random2(8u);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(random2.below(8), engine2() & 7u);
  // m = 1 is always 0.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(random2.below(1), 0u);
}

TEST(UnitRandom, BelowRejectsDrawsAtOrAboveTheLimit) {
  // m = 2^63 + 1: 2^64 mod m = 2^63 - 1, limit = 2^63 + 1; about half the
  // draws are rejected, and the result is the first accepted draw mod m.
  const std::uint64_t m = (1ull << 63) + 1;
  std::mt19937_64 engine(11u);
  UnitRandom random(11u);
  int rejected = 0;
  for (int i = 0; i < 200; ++i) {
    std::uint64_t x = engine();
    while (x >= m) {
      x = engine();
      ++rejected;
    }
    ASSERT_EQ(random.below(m), x % m);
  }
  EXPECT_GT(rejected, 50);  // about 200 expected; proves the rejection branch ran
}

TEST(UnitRandom, ShuffleIsFisherYatesFromTheBack) {
  std::vector<std::uint32_t> items(100);
  std::iota(items.begin(), items.end(), 0u);
  std::vector<std::uint32_t> expected = items;
  UnitRandom random(2026u);
  random.shuffle(items);

  // The documented algorithm, with the rejection rule written out again.
  std::mt19937_64 engine(2026u);
  auto below = [&](std::uint64_t m) {
    const std::uint64_t rest = (0 - m) % m;
    for (;;) {
      const std::uint64_t x = engine();
      if (rest == 0 || x < 0 - rest) return x % m;
    }
  };
  for (std::size_t i = expected.size() - 1; i >= 1; --i) std::swap(expected[i], expected[below(i + 1)]);
  EXPECT_EQ(items, expected);

  std::vector<std::uint32_t> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < 100; ++k) ASSERT_EQ(sorted[k], k);  // a permutation
  std::vector<std::uint32_t> identity(100);
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_NE(items, identity);
}

}  // namespace
}  // namespace vivfarm::study
