#include "analysis/internal/fft_plan.hpp"

#include <fftw3.h>

#include <algorithm>
#include <mutex>
#include <new>

namespace vivfarm::analysis {

namespace {
// FFTW's planner (plan creation and destruction) is not thread-safe; fftw_execute on
// distinct plans is. Every plan is made and destroyed under this lock.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

template <class T>
T* fftw_buffer(std::size_t n) {
  auto* p = static_cast<T*>(fftw_malloc(sizeof(T) * n));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

// FFTW_ESTIMATE: the plan is chosen by heuristics, not by timing trial transforms
// (FFTW_MEASURE), so the same length always gets the same algorithm and the spectra are
// bit-reproducible from run to run and machine load to machine load.
struct FftPlan::Impl {
  std::size_t n;
  double* real_in;               // n
  fftw_complex* half_spectrum;   // n / 2 + 1: the r2c output
  fftw_complex* complex_buffer;  // n: the c2c inverse's input and output (in place)
  fftw_plan forward;
  fftw_plan inverse;

  explicit Impl(std::size_t size) : n(size) {
    const std::lock_guard<std::mutex> lock(planner_mutex());
    real_in = fftw_buffer<double>(n);
    half_spectrum = fftw_buffer<fftw_complex>(n / 2 + 1);
    complex_buffer = fftw_buffer<fftw_complex>(n);
    const int len = static_cast<int>(n);
    forward = fftw_plan_dft_r2c_1d(len, real_in, half_spectrum, FFTW_ESTIMATE);
    inverse = fftw_plan_dft_1d(len, complex_buffer, complex_buffer, FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  ~Impl() {
    const std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(forward);
    fftw_destroy_plan(inverse);
    fftw_free(real_in);
    fftw_free(half_spectrum);
    fftw_free(complex_buffer);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

FftPlan::FftPlan(std::size_t n) : n_(n), impl_(std::make_unique<Impl>(n)) {}
FftPlan::~FftPlan() = default;

void FftPlan::forward(const double* in, std::complex<double>* out) {
  std::copy(in, in + n_, impl_->real_in);
  fftw_execute(impl_->forward);
  // A real record's spectrum is Hermitian: X_(N-k) = conj(X_k) fills the negative bins.
  const fftw_complex* half = impl_->half_spectrum;
  for (std::size_t k = 0; k <= n_ / 2; ++k) out[k] = {half[k][0], half[k][1]};
  for (std::size_t k = n_ / 2 + 1; k < n_; ++k) out[k] = std::conj(out[n_ - k]);
}

void FftPlan::inverse(const std::complex<double>* in, std::complex<double>* out) {
  fftw_complex* buffer = impl_->complex_buffer;
  for (std::size_t k = 0; k < n_; ++k) {
    buffer[k][0] = in[k].real();
    buffer[k][1] = in[k].imag();
  }
  fftw_execute(impl_->inverse);  // unnormalised: the 1 / N is applied here
  const double scale = 1.0 / static_cast<double>(n_);
  for (std::size_t k = 0; k < n_; ++k) out[k] = {buffer[k][0] * scale, buffer[k][1] * scale};
}

}  // namespace vivfarm::analysis
