#include "analysis/morlet.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "base/text.hpp"

namespace vivfarm::analysis {

namespace {
// B C^2 below which psihat(0) = exp(-pi^2 B C^2) exceeds 1 %: ln(100) / pi^2.
const double kMinShape = std::log(100.0) / (std::numbers::pi * std::numbers::pi);
}  // namespace

Expected<MorletWavelet> make_morlet(double bandwidth, double centre) {
  if (!std::isfinite(bandwidth) || bandwidth <= 0)
    return Error{"Morlet wavelet: bandwidth B must be a finite number > 0, got " +
                 text::format_real(bandwidth)};
  if (!std::isfinite(centre) || centre <= 0)
    return Error{"Morlet wavelet: centre frequency C must be a finite number > 0, got " +
                 text::format_real(centre)};
  if (bandwidth * centre * centre < kMinShape)
    return Error{"Morlet wavelet cmor" + text::format_real(bandwidth) + "-" + text::format_real(centre) +
                 ": B C^2 = " + text::format_real(bandwidth * centre * centre) +
                 " is below 0.467, where the wavelet's response to a constant, exp(-pi^2 B C^2), passes 1 %"
                 " and frequency = C / scale no longer holds; raise B or C"};
  return MorletWavelet{bandwidth, centre};
}

std::complex<double> morlet_wavelet(const MorletWavelet& w, double u) {
  const double envelope = std::exp(-u * u / w.bandwidth) / std::sqrt(std::numbers::pi * w.bandwidth);
  return std::polar(envelope, 2.0 * std::numbers::pi * w.centre * u);
}

double morlet_fourier(const MorletWavelet& w, double v) {
  const double d = v - w.centre;
  return std::exp(-std::numbers::pi * std::numbers::pi * w.bandwidth * d * d);
}

double scale_of_frequency(const MorletWavelet& w, double frequency) { return w.centre / frequency; }
double frequency_of_scale(const MorletWavelet& w, double scale) { return w.centre / scale; }

double relative_bandwidth(const MorletWavelet& w) {
  return 1.0 / (2.0 * std::numbers::pi * w.centre * std::sqrt(w.bandwidth));
}

namespace {
// Whether the time-averaged power of two unit tones at 1 Hz and r Hz, as a function of the
// scale a, P(a) = g(a) + g(r a) with g(v) = psihat(v)^2, has two maxima: its slope changes
// sign three times between the tones' scales C / r and C.
bool two_maxima(const MorletWavelet& w, double r) {
  const double k = 2.0 * std::numbers::pi * std::numbers::pi * w.bandwidth;
  const double c = w.centre;
  auto slope = [&](double a) {
    const double d1 = a - c;
    const double d2 = r * a - c;
    return -2.0 * k * d1 * std::exp(-k * d1 * d1) - 2.0 * k * r * d2 * std::exp(-k * d2 * d2);
  };
  const int n = 20000;
  const double lo = c / r;
  const double hi = c;
  int changes = 0;
  double previous = slope(lo);
  for (int i = 1; i <= n; ++i) {
    const double s = slope(lo + (hi - lo) * i / n);
    if ((s > 0) != (previous > 0)) ++changes;
    previous = s;
  }
  return changes >= 3;
}
}  // namespace

double resolvable_frequency_ratio(const MorletWavelet& w) {
  double lo = 1.0;  // one maximum
  double hi = 1.0;  // two maxima
  while (!two_maxima(w, hi)) hi = 1.0 + 2.0 * (hi - 1.0) + 0.1;
  for (int i = 0; i < 40 && hi - lo > 1e-5; ++i) {
    const double mid = 0.5 * (lo + hi);
    (two_maxima(w, mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace vivfarm::analysis
