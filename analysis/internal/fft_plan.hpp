// Discrete Fourier transforms of one length, planned once and reused for every scale.
// The only file that knows which FFT library the analysis runs on.
//
// FFT library: FFTW 3 (Debian 12's libfftw3-dev, 3.3.10): the reference FFT, exact to
// rounding at any length, packaged in every Debian release and so on every machine the
// install script serves; pocketfft, the other candidate, has no development package in
// Debian 12. FFTW's planner is not thread-safe, so plans are made and destroyed under one
// lock (fft_plan.cpp); FFTW_ESTIMATE plans make the same choice for the same length every
// time, so spectra are reproducible to the bit. FFTW is GPL-2+: a vivfarm binary that is
// distributed carries GPL code with it.
//
// Thread: an FftPlan holds its plan and work buffers; one thread uses it at a time. Plans
// share nothing, so threads with a plan each may transform at once.
#pragma once

#include <complex>
#include <cstddef>
#include <memory>

namespace vivfarm::analysis {

class FftPlan {
 public:
  explicit FftPlan(std::size_t n);
  ~FftPlan();
  FftPlan(const FftPlan&) = delete;
  FftPlan& operator=(const FftPlan&) = delete;

  std::size_t size() const { return n_; }

  // X_k = sum_n x_n exp(-2 pi i k n / N), k = 0..N-1 (the whole spectrum); in and out hold N.
  void forward(const double* in, std::complex<double>* out);
  // x_n = (1 / N) sum_k X_k exp(+2 pi i k n / N); in and out hold N and do not overlap.
  void inverse(const std::complex<double>* in, std::complex<double>* out);

 private:
  struct Impl;
  std::size_t n_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vivfarm::analysis
