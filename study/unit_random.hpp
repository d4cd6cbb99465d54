// Random numbers that are the same bits on every machine and compiler.
//
// The engine is std::mt19937_64, whose output sequence the C++ standard fixes.
// The standard distributions are not used: their algorithms are left to each
// library. Instead (docs/study-spec.md, "Sampling algorithm"):
//   unit():      u = (x >> 11) * 2^-53, x one raw 64-bit output; u in [0, 1),
//                exact (53 bits fit a double's significand).
//   below(m):    rejection on raw outputs: with limit = 2^64 - (2^64 mod m),
//                draw x until x < limit, return x mod m. Unbiased.
//   shuffle(v):  Fisher-Yates from the back: for i = n-1 down to 1,
//                swap(v[i], v[below(i + 1)]).
//   normal():    Marsaglia's polar method: a = 2 unit() - 1, b = 2 unit() - 1 until
//                0 < s = a^2 + b^2 < 1, then a sqrt(-2 ln s / s), with portable_log
//                (portable_math.hpp) and the correctly rounded sqrt; the second
//                normal of the pair is not kept.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace vivfarm::study {

class UnitRandom {
 public:
  explicit UnitRandom(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t raw() { return engine_(); }
  double unit();
  std::uint64_t below(std::uint64_t m);  // m >= 1
  void shuffle(std::vector<std::uint32_t>& items);
  double normal();  // standard normal

 private:
  std::mt19937_64 engine_;
};

}  // namespace vivfarm::study
