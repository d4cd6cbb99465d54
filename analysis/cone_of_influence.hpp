// The cone of influence: the samples whose wavelet coefficient at a frequency is set in
// part by the record's ends (the zero padding beyond them), as Torrence and Compo (1998,
// section 3g) define it for the Morlet wavelet.
//
// A step at an edge, seen through the wavelet at scale a, gives power that falls off as
// |psi((t - edge) / a)|^2 ~ exp(-2 (t - edge)^2 / (B a^2)), by e^-2 at the e-folding time
//
//   tau(a) = sqrt(B) a = sqrt(B) C / f   (s),
//
// which for Torrence and Compo's Morlet (B = 2) is their sqrt(2) a. A sample at distance d
// from the nearer end is in the cone at frequency f when d < tau, that is when f is below
// the cone's frequency sqrt(B) C / d at that time; outside it, the edges' contribution to
// the power is below e^-2 of theirs. PyWavelets defines no cone.
#pragma once

#include <cstddef>

#include "analysis/morlet.hpp"

namespace vivfarm::analysis {

// tau(a) above, s.
double efolding_time(const MorletWavelet& w, double frequency);

// sqrt(B) C / d, Hz: at a distance d (s) from the nearer end of the record, the
// frequencies below this are in the cone (+infinity at d = 0, the ends themselves).
double cone_frequency(const MorletWavelet& w, double distance);

// Sample n of a record of n_samples, dt apart, is in the cone at `frequency`: frequency <
// cone_frequency(w, min(n, n_samples - 1 - n) dt). Every other cone test here is this one.
bool in_cone(const MorletWavelet& w, double frequency, double dt, std::size_t n, std::size_t n_samples);

// The samples n of a record of `n_samples` at t0 + n dt that lie outside the cone at
// `frequency`: first <= n < last (empty, first == last, when the cone covers the record).
struct ConeBounds {
  std::size_t first = 0;
  std::size_t last = 0;
  bool contains(std::size_t n) const { return n < first || n >= last; }  // n is in the cone
};

ConeBounds cone_bounds(const MorletWavelet& w, double frequency, double dt, std::size_t n_samples);

}  // namespace vivfarm::analysis
