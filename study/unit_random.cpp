#include "study/unit_random.hpp"

#include <cmath>
#include <utility>

#include "study/portable_math.hpp"

namespace vivfarm::study {

double UnitRandom::unit() {
  constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;  // 2^-53, exact
  return static_cast<double>(raw() >> 11) * kTwoPowMinus53;
}

std::uint64_t UnitRandom::below(std::uint64_t m) {
  // 2^64 mod m computed in 64-bit arithmetic: (2^64 - m) mod m == 2^64 mod m.
  const std::uint64_t rest = (0 - m) % m;
  const std::uint64_t limit = 0 - rest;  // 2^64 - rest, or 0 meaning 2^64 when rest == 0
  for (;;) {
    std::uint64_t x = raw();
    if (rest == 0 || x < limit) return x % m;
  }
}

void UnitRandom::shuffle(std::vector<std::uint32_t>& items) {
  for (std::size_t i = items.size(); i > 1; --i) {
    std::size_t j = static_cast<std::size_t>(below(i));
    std::swap(items[i - 1], items[j]);
  }
}

double UnitRandom::normal() {
  for (;;) {
    const double a = 2.0 * unit() - 1.0;
    const double b = 2.0 * unit() - 1.0;
    const double s = a * a + b * b;
    if (s > 0.0 && s < 1.0) return a * std::sqrt(-2.0 * portable_log(s) / s);
  }
}

}  // namespace vivfarm::study
