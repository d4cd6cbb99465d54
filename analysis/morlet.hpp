// The complex Morlet wavelet, PyWavelets' `cmorB-C`, and how its scale maps to a frequency.
//
// Definition (time u in units of the scale, B the bandwidth, C the centre frequency):
//
//   psi(u)    = (pi B)^(-1/2) exp(2 pi i C u) exp(-u^2 / B)
//   psihat(v) = integral psi(u) exp(-2 pi i v u) du = exp(-pi^2 B (v - C)^2)
//
// PyWavelets names this wavelet "cmorB-C" (cmor1.5-1.0 is the default here); Torrence and
// Compo's Morlet with omega0 = 6 has the same shape as B = 2, C = 6 / (2 pi). Only B C^2
// sets the shape: the number of oscillations under the envelope.
//
// Scale and frequency: at scale a (s) the wavelet psi(t / a) oscillates at C / a Hz, and
// psihat(a f) peaks at f = C / a, so scale a analyses the frequency f = C / a; this is
// PyWavelets' scale2frequency for cmor (C / scale, scale in samples, divided by the
// sampling period).
//
// Resolution: |psihat(a f)|^2 = exp(-2 pi^2 B C^2 (f / f_a - 1)^2) about f_a = C / a, a
// Gaussian of relative standard deviation 1 / (2 pi C sqrt(B)) (13 % for cmor1.5-1.0); in
// time the power envelope exp(-2 u^2 / B) falls by e^-2 at |t| = sqrt(B) a (the e-folding
// time of the cone of influence, cone_of_influence.hpp).
#pragma once

#include <complex>

#include "base/expected.hpp"

namespace vivfarm::analysis {

struct MorletWavelet {
  double bandwidth = 1.5;  // B, dimensionless: the envelope is exp(-u^2 / B)
  double centre = 1.0;     // C, cycles per unit of scale: f = C / a
};

// B and C finite and > 0, and psihat(0) = exp(-pi^2 B C^2) at most 1 % (B C^2 >= 0.467):
// below that the wavelet responds to a signal's mean and the relation f = C / a no longer
// holds (the ridge moves off the tone).
Expected<MorletWavelet> make_morlet(double bandwidth, double centre);

// psi(u) above, u in units of the scale.
std::complex<double> morlet_wavelet(const MorletWavelet& w, double u);

// psihat(v) above: the wavelet's Fourier transform at v cycles per unit of scale (real, > 0).
double morlet_fourier(const MorletWavelet& w, double v);

// Hz -> s and back: a = C / f.
double scale_of_frequency(const MorletWavelet& w, double frequency);
double frequency_of_scale(const MorletWavelet& w, double scale);

// Relative standard deviation of |psihat(a f)|^2 about its peak: 1 / (2 pi C sqrt(B)).
double relative_bandwidth(const MorletWavelet& w);

// Two equal tones f1 < f2 make a global wavelet spectrum with two maxima only when f2 / f1
// exceeds this ratio (the threshold of the sum of the two Gaussians |psihat|^2, solved
// numerically; 1.326 for cmor1.5-1.0, to 1e-4; docs/wavelets.md).
double resolvable_frequency_ratio(const MorletWavelet& w);

}  // namespace vivfarm::analysis
