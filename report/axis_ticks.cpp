#include "report/axis_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vivfarm::report {

std::pair<double, double> padded_range(const std::vector<double>& values, const std::vector<double>& include,
                                       double pad) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* list : {&values, &include})
    for (double v : *list)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi == lo) {
    const double half = lo == 0 ? 0.5 : std::abs(lo) / 20;
    return {lo - half, hi + half};
  }
  const double w = hi - lo;
  return {lo - pad * w, hi + pad * w};
}

std::vector<double> round_ticks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return {};
  const double raw = (hi - lo) / target;
  // step = m 10^e; a tick k m 10^e is computed as k m / 10^-e when e < 0, so that 3 x 0.2
  // is 0.6 (the double nearest 6/10), not 0.6000000000000001.
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double power = std::pow(10.0, e), inverse = std::pow(10.0, -e);
  double m = 1;
  for (double candidate : {1.0, 2.0, 5.0, 10.0}) {
    m = candidate;
    if (m * power >= raw) break;
  }
  const double step = m * power;
  auto tick = [&](double k) { return e < 0 ? k * m / inverse : k * m * power; };
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9);; k += 1) {
    const double v = tick(k);
    if (v > hi + step * 1e-9) break;
    ticks.push_back(v == 0 ? 0.0 : v);  // no -0
    if (ticks.size() > 100) break;
  }
  return ticks;
}

namespace {

// "2.50e-05" -> "2.5e-5", "1.0e+06" -> "1e6": the exponent without its padding.
std::string short_exponent(std::string s) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  if (mantissa.find('.') != std::string::npos) {
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  const bool negative = !exponent.empty() && exponent[0] == '-';
  if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

}  // namespace

std::vector<std::string> tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> out;
  if (ticks.empty()) return out;
  double largest = 0;
  for (double t : ticks) largest = std::max(largest, std::abs(t));
  const double step = ticks.size() > 1 ? std::abs(ticks[1] - ticks[0]) : std::max(largest, 1e-300);
  const bool exponent = largest > 0 && (largest >= 1e5 || largest < 1e-3);
  char buf[64];
  for (double t : ticks) {
    if (t == 0) {
      out.emplace_back("0");
      continue;
    }
    if (exponent) {
      // Mantissa digits that tell steps apart at this tick's own power of ten.
      const double power = std::pow(10.0, std::floor(std::log10(std::abs(t))));
      const int digits = std::clamp(static_cast<int>(std::ceil(-std::log10(step / power) - 1e-9)), 0, 6);
      std::snprintf(buf, sizeof buf, "%.*e", digits, t);
      out.push_back(short_exponent(buf));
    } else {
      const int decimals = step >= 1 ? 0 : std::min(9, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
      std::snprintf(buf, sizeof buf, "%.*f", decimals, t);
      out.emplace_back(buf);
    }
  }
  return out;
}

}  // namespace vivfarm::report
