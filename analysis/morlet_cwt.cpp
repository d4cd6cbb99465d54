#include "analysis/morlet_cwt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <string>

#include "analysis/cone_of_influence.hpp"
#include "analysis/internal/fft_plan.hpp"
#include "base/text.hpp"

namespace vivfarm::analysis {

namespace {

// Wrap-around bound: the wavelet's envelope exp(-u^2 / B) is exp(-36) at u = 6 sqrt(B).
constexpr double kPadEnvelopes = 6.0;
// psihat below exp(-60) (9e-27 of its peak) is taken as zero.
constexpr double kBandExponent = 60.0;

// Derived quantities in messages: four significant digits say enough.
std::string brief(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

std::size_t next_power_of_two(std::size_t n) {
  std::size_t m = 1;
  while (m < n) m <<= 1;
  return m;
}

// The FFT length: the record and 6 e-folding times of the longest wavelet after it, up to a
// power of two.
std::size_t padded_length(const SampledSignal& signal, std::span<const double> frequencies,
                          const MorletWavelet& wavelet) {
  const double a_max = scale_of_frequency(wavelet, *std::min_element(frequencies.begin(), frequencies.end()));
  const auto pad =
      static_cast<std::size_t>(std::ceil(kPadEnvelopes * std::sqrt(wavelet.bandwidth) * a_max / signal.dt));
  return next_power_of_two(signal.values.size() + pad);
}

// FFTW takes an int length.
constexpr std::size_t kMaxPaddedLength = std::size_t{1} << 30;

std::vector<double> cone_frequencies(const SampledSignal& signal, const MorletWavelet& wavelet,
                                     std::size_t stride) {
  const std::size_t n = signal.values.size();
  std::vector<double> out;
  out.reserve((n - 1) / stride + 1);
  for (std::size_t i = 0; i < n; i += stride)
    out.push_back(cone_frequency(wavelet, signal.dt * static_cast<double>(std::min(i, n - 1 - i))));
  return out;
}

// Calls row(k, W_k) for each frequency k in order; W_k holds signal.values.size() coefficients.
template <class Row>
void for_each_row(const SampledSignal& signal, std::span<const double> frequencies,
                  const MorletWavelet& wavelet, const CwtOptions& options, Row&& row) {
  const std::size_t n = signal.values.size();
  const std::size_t m = padded_length(signal, frequencies, wavelet);

  std::vector<double> padded(m, 0.0);
  const double mean = options.subtract_mean
                          ? std::accumulate(signal.values.begin(), signal.values.end(), 0.0) / double(n)
                          : 0.0;
  for (std::size_t i = 0; i < n; ++i) padded[i] = signal.values[i] - mean;

  FftPlan plan(m);
  std::vector<std::complex<double>> spectrum(m);
  plan.forward(padded.data(), spectrum.data());

  // nu_j in Hz: j / (m dt) for j < m / 2, (j - m) / (m dt) above; m / 2 is Nyquist.
  const double dnu = 1.0 / (double(m) * signal.dt);
  const double pi2b = std::numbers::pi * std::numbers::pi * wavelet.bandwidth;
  std::vector<std::complex<double>> product(m);
  std::vector<std::complex<double>> coefficients(m);
  for (std::size_t k = 0; k < frequencies.size(); ++k) {
    const double a = scale_of_frequency(wavelet, frequencies[k]);
    for (std::size_t j = 0; j < m; ++j) {
      const double nu = (j < m / 2 ? double(j) : double(j) - double(m)) * dnu;
      const double d = a * nu - wavelet.centre;
      const double exponent = pi2b * d * d;
      product[j] = exponent < kBandExponent ? spectrum[j] * std::exp(-exponent) : std::complex<double>(0.0);
    }
    const double nyquist = 0.5 / signal.dt;
    product[m / 2] = spectrum[m / 2] *
                     (0.5 * (morlet_fourier(wavelet, a * nyquist) + morlet_fourier(wavelet, -a * nyquist)));
    plan.inverse(product.data(), coefficients.data());
    row(k, std::span<const std::complex<double>>(coefficients.data(), n));
  }
}

}  // namespace

Status check_frequencies(const SampledSignal& signal, std::span<const double> frequencies,
                         const MorletWavelet& wavelet) {
  using text::format_real;
  if (frequencies.empty()) return Error{"wavelet transform: no frequencies to compute"};
  const double nyquist = 0.5 / signal.dt;
  const double record = signal.t_end() - signal.t0;
  for (std::size_t k = 0; k < frequencies.size(); ++k) {
    const double f = frequencies[k];
    if (!std::isfinite(f) || f <= 0)
      return Error{"wavelet transform: frequency " + std::to_string(k) + " is " + format_real(f) +
                   ", expected a finite number > 0 Hz"};
    if (f > nyquist)
      return Error{"wavelet transform: frequency " + format_real(f) + " Hz is above the Nyquist frequency " +
                   brief(nyquist) + " Hz of samples " + brief(signal.dt) + " s apart"};
    const ConeBounds outside = cone_bounds(wavelet, f, signal.dt, signal.values.size());
    if (outside.first == outside.last)
      return Error{"wavelet transform: at " + format_real(f) +
                   " Hz the wavelet's e-folding time sqrt(B) C / f = " + brief(efolding_time(wavelet, f)) +
                   " s is more than half of the record's " + brief(record) +
                   " s, so the cone of influence covers every sample; the lowest frequency with samples "
                   "outside it is about " +
                   brief(2.0 * std::sqrt(wavelet.bandwidth) * wavelet.centre / record) + " Hz"};
  }
  if (const std::size_t m = padded_length(signal, frequencies, wavelet); m > kMaxPaddedLength)
    return Error{"wavelet transform: " + std::to_string(signal.values.size()) + " samples padded for " +
                 format_real(*std::min_element(frequencies.begin(), frequencies.end())) +
                 " Hz make an FFT of " + std::to_string(m) + " points, more than " +
                 std::to_string(kMaxPaddedLength) + "; analyse a shorter window or a coarser step"};
  return ok_status();
}

Expected<Scalogram> wavelet_transform(const SampledSignal& signal, std::span<const double> frequencies,
                                      const MorletWavelet& wavelet, const CwtOptions& options) {
  if (Status ok = check_frequencies(signal, frequencies, wavelet); !ok) return ok.error();
  Scalogram out;
  out.frequencies.assign(frequencies.begin(), frequencies.end());
  out.t0 = signal.t0;
  out.dt = signal.dt;
  out.n_times = signal.values.size();
  out.coefficients.resize(frequencies.size() * out.n_times);
  out.cone_frequency = cone_frequencies(signal, wavelet, 1);
  for_each_row(signal, frequencies, wavelet, options,
               [&](std::size_t k, std::span<const std::complex<double>> w) {
                 std::copy(w.begin(), w.end(),
                           out.coefficients.begin() + static_cast<std::ptrdiff_t>(k * out.n_times));
               });
  return out;
}

Expected<WaveletPower> wavelet_power(const SampledSignal& signal, std::span<const double> frequencies,
                                     const MorletWavelet& wavelet, const CwtOptions& options,
                                     std::size_t stride) {
  if (stride < 1) return Error{"wavelet power: stride must be at least 1 sample"};
  if (Status ok = check_frequencies(signal, frequencies, wavelet); !ok) return ok.error();
  WaveletPower out;
  out.frequencies.assign(frequencies.begin(), frequencies.end());
  out.t0 = signal.t0;
  out.dt = signal.dt * double(stride);
  out.n_times = (signal.values.size() - 1) / stride + 1;
  out.power.resize(frequencies.size() * out.n_times);
  out.cone_frequency = cone_frequencies(signal, wavelet, stride);
  for_each_row(signal, frequencies, wavelet, options,
               [&](std::size_t k, std::span<const std::complex<double>> w) {
                 double* row = out.power.data() + k * out.n_times;
                 for (std::size_t j = 0; j < out.n_times; ++j) row[j] = std::norm(w[j * stride]);
               });
  return out;
}

}  // namespace vivfarm::analysis
