#include "study/portable_math.hpp"

#include <cmath>

namespace vivfarm::study {
namespace {

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^20 (kLn2Hi has 32
// significant bits): the classic Cody-Waite reduction.
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000
constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kSqrtHalf = 0.70710678118654752440;

}  // namespace

double portable_exp(double x) {
  if (x > 709.8) return HUGE_VAL;
  if (x < -745.2) return 0.0;
  // x = k ln2 + r with |r| <= ln2 / 2 (up to rounding).
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // e^r by its Taylor series to r^20 / 20!: the truncation is below 1e-25.
  double sum = 1.0;
  for (int n = 20; n >= 1; --n) sum = 1.0 + sum * r / n;
  return std::ldexp(sum, static_cast<int>(k));
}

double portable_log(double x) {
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    e -= 1;
  }
  // m in [sqrt(1/2), sqrt(2)): ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.172.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double series = 0.0;  // sum of s^(2j) / (2j + 1), j = 0..20: truncation below 1e-31
  for (int j = 20; j >= 0; --j) series = 1.0 / (2 * j + 1) + s2 * series;
  const double ln_m = 2.0 * s * series;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (de * kLn2Lo + ln_m);
}

}  // namespace vivfarm::study
