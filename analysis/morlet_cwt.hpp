// The continuous wavelet transform of a sampled signal with the complex Morlet wavelet
// (morlet.hpp, PyWavelets' cmorB-C; default cmor1.5-1.0), computed by FFT: one forward FFT
// of the padded record, then per frequency one product with the wavelet's Fourier transform
// and one inverse FFT (FFTW 3, analysis/internal/fft_plan.hpp says why).
//
// Use: a SampledSignal (make_sampled_signal: uniform dt), frequencies in Hz (any order;
// log_frequency_grid makes the usual log-spaced set; for scales a in s pass C / a), a
// MorletWavelet (make_morlet(B, C) checks it) -> wavelet_power: |W|^2 per (frequency, time)
// and the cone of influence per time; wavelet_transform keeps the complex W instead.
//
// Definition. At frequency f (scale a = C / f, s) and time b,
//
//   W(f, b) = (1 / a) integral x(t) conj(psi((t - b) / a)) dt
//           = integral X(nu) psihat(a nu) exp(2 pi i nu b) dnu,
//
// computed on the sample times b = t0 + n dt as W_n = IDFT_n[ X_k psihat(a nu_k) ], X the
// DFT of the padded record and nu_k its bin frequencies in Hz (signed; the Nyquist bin of a
// real record takes the mean of psihat at +nu and -nu). psihat is evaluated in closed form,
// so no wavelet is sampled in time; frequencies above Nyquist are refused, and near Nyquist
// the wavelet's band is cut at it (f up to Nyquist / 2 loses less than psihat(2 C) of it).
//
// Normalisation 1 / a (L1), not PyWavelets' 1 / sqrt(a) (L2): a tone A cos(2 pi f0 t) gives
// |W| = A / 2 at f = f0 at every frequency, so power |W|^2 = A^2 / 4 does not grow with the
// scale and the ridge (ridge.hpp) sits on the tone (Liu, Liang and Weisberg 2007 rectify
// L2 power the same way, |W_L2|^2 / a). The two differ by a real factor:
//
//   W_pywt(scale s in samples) = sqrt(s) W,   s = a / dt,
//
// up to PyWavelets' own integration scheme (docs/wavelets.md, "Against PyWavelets").
//
// Padding: by default the record less its mean, then zeros after it, to a power of two at
// least N + 6 sqrt(B) a_max / dt samples, so that the circular convolution's wrap-around is
// below exp(-36) = 2e-16 of the wavelet's peak: the transform is that of the record with
// zeros beyond both ends, as a direct convolution (PyWavelets' included) computes it.
// Zeros, not a reflection: a reflected record has kinks and phase jumps at the ends that the
// wavelet reads as signal, while zeros make the edge effect the one the cone of influence
// (cone_of_influence.hpp) is defined for. The mean is taken out first so that the zeros
// make no step at the ends (psihat(0) = exp(-pi^2 B C^2) keeps it out of the interior
// anyway: 3.8e-7 for cmor1.5-1.0).
//
// Cost: O(M log M) per frequency, M the padded length; memory M complex numbers plus the
// result (wavelet_power keeps only the power map).
//
// Thread: the functions share no state; calls may run in parallel (each plans its own FFT).
// Results are reproducible to the bit on one machine: the same input gives the same bits
// on every call (FFTW plans by heuristics, not by timing).
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "analysis/morlet.hpp"
#include "analysis/sampled_signal.hpp"
#include "base/expected.hpp"

namespace vivfarm::analysis {

struct CwtOptions {
  bool subtract_mean = true;  // transform x - mean(x) (see Padding above); false: x itself
};

// Complex coefficients, frequencies by row in the order given, times by column.
struct Scalogram {
  std::vector<double> frequencies;                 // Hz
  double t0 = 0;                                   // s, time of column 0
  double dt = 0;                                   // s, between columns
  std::size_t n_times = 0;                         // columns
  std::vector<std::complex<double>> coefficients;  // signal unit, [k * n_times + n]
  std::vector<double> cone_frequency;              // Hz, per column: below it, in the cone

  std::complex<double> at(std::size_t k, std::size_t n) const { return coefficients[k * n_times + n]; }
  // Whether (frequency k, column n) is in the cone of influence (cone_of_influence.hpp).
  bool in_cone(std::size_t k, std::size_t n) const { return frequencies[k] < cone_frequency[n]; }
};

// Power |W|^2 on every `stride`-th sample (columns at t0 + j stride dt).
struct WaveletPower {
  std::vector<double> frequencies;     // Hz
  double t0 = 0;                       // s, time of column 0
  double dt = 0;                       // s, between columns (stride times the signal's step)
  std::size_t n_times = 0;             // columns
  std::vector<double> power;           // signal unit squared, [k * n_times + j]
  std::vector<double> cone_frequency;  // Hz, per column: below it, in the cone (inf at the ends)

  double at(std::size_t k, std::size_t j) const { return power[k * n_times + j]; }
  // Whether (frequency k, column j) is in the cone of influence (cone_of_influence.hpp).
  bool in_cone(std::size_t k, std::size_t j) const { return frequencies[k] < cone_frequency[j]; }
};

// Errors: no frequencies; a frequency not finite or <= 0; above the Nyquist frequency
// 1 / (2 dt); or so low that the cone of influence covers the whole record (the wavelet's
// e-folding time sqrt(B) C / f above half of it). The message names the frequency and the
// limit.
Status check_frequencies(const SampledSignal& signal, std::span<const double> frequencies,
                         const MorletWavelet& wavelet);

Expected<Scalogram> wavelet_transform(const SampledSignal& signal, std::span<const double> frequencies,
                                      const MorletWavelet& wavelet, const CwtOptions& options = {});

// As wavelet_transform, keeping only the power on every stride-th sample (stride >= 1): a
// row's coefficients live only while it is computed, so memory is the power map's.
Expected<WaveletPower> wavelet_power(const SampledSignal& signal, std::span<const double> frequencies,
                                     const MorletWavelet& wavelet, const CwtOptions& options = {},
                                     std::size_t stride = 1);

}  // namespace vivfarm::analysis
