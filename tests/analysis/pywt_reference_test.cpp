// Against PyWavelets (Debian's python3-pywt, 1.1.1 on Debian 12): its cmorB-C wavelet is
// the one analysis/morlet.hpp defines, its frequency for a scale is C / (s dt), and its
// cwt's moduli are sqrt(s) |W| (its 1 / sqrt(scale) normalisation) up to its own
// integration scheme, its phases W's up to a shift of less than one sample; the complex
// coefficients equal the definition summed term by term in the time domain (numpy, in the
// same script). docs/wavelets.md, "Against PyWavelets".
//
// Without python3-pywt the test is skipped with the reason, unless VIVFARM_REQUIRE_PYWT is
// set (CI sets it, .ci/run): there a missing reference is a failure. VIVFARM_PYWT_PYTHON
// names another interpreter than the one found at configure time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/cone_of_influence.hpp"
#include "analysis/frequency_grid.hpp"
#include "analysis/morlet_cwt.hpp"
#include "tests/analysis/scratch_files.hpp"
#include "tests/analysis/test_signals.hpp"

namespace vivfarm::analysis {
namespace {

using analysis_test::ScratchDir;
constexpr double kPi = std::numbers::pi;

struct Reference {
  double psi_difference = -1;
  std::vector<double> frequencies;
  std::vector<std::vector<std::complex<double>>> pywt, direct;
};

Reference read_reference(const std::string& path, std::size_t n_freq) {
  Reference r;
  r.frequencies.resize(n_freq);
  r.pywt.resize(n_freq);
  r.direct.resize(n_freq);
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string kind;
    words >> kind;
    if (kind == "psi") {
      words >> r.psi_difference;
      continue;
    }
    std::size_t k = 0;
    words >> k;
    if (k >= n_freq) continue;
    if (kind == "freq") {
      words >> r.frequencies[k];
    } else {
      auto& row = kind == "pywt" ? r.pywt[k] : r.direct[k];
      double re = 0, im = 0;
      while (words >> re >> im) row.emplace_back(re, im);
    }
  }
  return r;
}

// Runs tests/analysis/pywt_cwt.py on x at the frequencies f; skips (or fails, when
// VIVFARM_REQUIRE_PYWT is set) without PyWavelets.
std::optional<Reference> pywt_reference(const ScratchDir& dir, const SampledSignal& x,
                                        const std::vector<double>& f, std::string& why_not) {
  // The interpreter found at configure time (tests/analysis/CMakeLists.txt), or another.
  const char* chosen = std::getenv("VIVFARM_PYWT_PYTHON");
  const std::string python = chosen != nullptr ? chosen : VIVFARM_PYWT_PYTHON;
  if (const auto probe = analysis_test::run_shell(dir.path(), python + " -c 'import pywt, numpy'");
      probe.code != 0) {
    why_not =
        python +
        " cannot import pywt (Debian: apt-get install python3-pywt, as scripts/install-deps.sh does): " +
        probe.err;
    return std::nullopt;
  }
  {
    std::ofstream signal(dir.path() / "signal.txt");
    signal.precision(17);
    for (double v : x.values) signal << v << '\n';
  }
  std::string list;
  for (double v : f) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    if (!list.empty()) list += ',';
    list += text;
  }
  char dt_text[40];
  std::snprintf(dt_text, sizeof dt_text, "%.17g", x.dt);
  const std::string script = std::string(VIVFARM_SOURCE_DIR) + "/tests/analysis/pywt_cwt.py";
  const auto run = analysis_test::run_shell(
      dir.path(), python + " '" + script + "' '" + (dir.path() / "signal.txt").string() + "' '" +
                      (dir.path() / "reference.txt").string() + "' 1.5 1.0 " + dt_text + " " + list);
  if (run.code != 0) {
    ADD_FAILURE() << "pywt_cwt.py failed (exit " << run.code << "):\n" << run.err;
    return std::nullopt;
  }
  return read_reference((dir.path() / "reference.txt").string(), f.size());
}

#define PYWT_REFERENCE_OR_SKIP(ref, dir, x, f)                               \
  std::string why_not;                                                       \
  /* NOLINTNEXTLINE(bugprone-macro-parentheses): ref is the name declared */ \
  const std::optional<Reference> ref = pywt_reference(dir, x, f, why_not);   \
  if (!(ref)) {                                                              \
    if (why_not.empty()) return;                                             \
    if (std::getenv("VIVFARM_REQUIRE_PYWT") != nullptr) FAIL() << why_not;   \
    GTEST_SKIP() << why_not;                                                 \
  }

TEST(AgainstPyWavelets, CmorModuliAgreeWithPywtCwtAndCoefficientsWithTheDirectSum) {
  const MorletWavelet w{1.5, 1.0};
  const double dt = 0.01;
  // Two tones, a linear chirp from 0.4 to 3.4 Hz and an offset; 30 s.
  const auto x = analysis_test::sampled(0.0, dt, 3000, [](double t) {
    return std::sin(2 * kPi * 1.3 * t) + 0.5 * std::cos(2 * kPi * 4.1 * t + 0.3) +
           0.3 * std::sin(2 * kPi * (0.4 * t + 0.05 * t * t)) + 0.2;
  });
  // Up to a quarter of Nyquist: there the sampled wavelet of the direct sum and the
  // band-limited one of the FFT differ by psihat(a f_Nyquist) = exp(-pi^2 B 9) = 1e-58.
  const auto f = log_frequency_grid(0.3, 12.5, 4);
  ASSERT_TRUE(f.ok());
  CwtOptions as_is;
  as_is.subtract_mean = false;  // PyWavelets transforms the record as it is, zeros beyond
  const auto ours = wavelet_transform(x, *f, w, as_is);
  ASSERT_TRUE(ours.ok()) << ours.error().message;

  ScratchDir dir;
  PYWT_REFERENCE_OR_SKIP(ref, dir, x, *f);

  // The wavelet: pywt's psi for cmor1.5-1.0 on its own grid is the closed form.
  EXPECT_GE(ref->psi_difference, 0);
  EXPECT_LT(ref->psi_difference, 1e-12);

  double peak = 0;  // max |W| over the whole map: the scale of every difference below
  for (const auto& z : ours->coefficients) peak = std::max(peak, std::abs(z));
  double worst_direct = 0, worst_modulus = 0, worst_f = 0, worst_t = 0;
  for (std::size_t k = 0; k < f->size(); ++k) {
    // pywt.cwt reports C / (s dt) for s = C / (f dt): scale and frequency agree.
    EXPECT_NEAR(ref->frequencies[k] / (*f)[k], 1.0, 1e-12) << (*f)[k] << " Hz";
    ASSERT_EQ(ref->pywt[k].size(), x.values.size());
    ASSERT_EQ(ref->direct[k].size(), x.values.size());
    const double s = scale_of_frequency(w, (*f)[k]) / dt;
    for (std::size_t n = 0; n < x.values.size(); ++n) {
      worst_direct = std::max(worst_direct, std::abs(ours->at(k, n) - ref->direct[k][n]) / peak);
      if (ours->in_cone(k, n)) continue;
      const double d = std::abs(std::abs(ref->pywt[k][n]) / std::sqrt(s) - std::abs(ours->at(k, n))) / peak;
      if (d > worst_modulus) {
        worst_modulus = d;
        worst_f = (*f)[k];
        worst_t = dt * double(n);
      }
    }
  }
  std::printf("against the direct sum: max |W - W_direct| = %.2e of the peak |W| %.4f\n", worst_direct, peak);
  std::printf("against pywt.cwt: max ||W_pywt| / sqrt(s) - |W|| = %.2e of the peak, at %.4g Hz, t = %.2f s\n",
              worst_modulus, worst_f, worst_t);
  // The same sum in another order: rounding only.
  EXPECT_LT(worst_direct, 1e-9);
  // pywt 1.1.1 samples the integral of psi on 1024 points over [-8, 8] and takes each
  // kernel tap at the grid point below the true one (PyWavelets issues #531, #570): a tap's
  // width jitters by up to one grid step, 16 / 1023 in units of the scale, which is 36 % of
  // a sample at 2.3 Hz here; its kernel is psi averaged over one sample (a factor
  // sinc(f dt) on a component at f: 0.997 at 4.1 Hz); and it is centred up to a sample
  // off (PyWavelets issue #535), which moves phases, not moduli. Together 9.3e-3 of the
  // peak modulus on this signal, the largest at 2.29 Hz; 1e-2 bounds that, while a wrong
  // normalisation (a factor sqrt(s), 2.8 to 18 here) or a wrong scale for a frequency (a
  // voice off is 19 %) breaks it many times over.
  EXPECT_LT(worst_modulus, 1e-2);
}

TEST(AgainstPyWavelets, CmorPhaseOfAToneIsOursShiftedByLessThanOneSample) {
  // The same conjugation: on cos(2 pi f0 t + phi) at f = f0 both give (A / 2)
  // exp(i (2 pi f0 t + phi)) with one fixed offset: pywt's kernel is centred up to a sample
  // off (PyWavelets issue #535: measured -0.39 to +0.91 samples at these four tones), so the phase
  // difference is a constant 2 pi f0 delta dt with |delta| < 1. The opposite conjugation
  // would turn the difference at 4 pi f0 rad/s, over every angle in 2 s.
  const MorletWavelet w{1.5, 1.0};
  const double dt = 0.01;
  ScratchDir dir;
  for (double f0 : {0.7, 1.7, 4.1, 9.0}) {
    const auto x =
        analysis_test::sampled(0.0, dt, 2000, [&](double t) { return analysis_test::tone(1.0, f0, 0.4, t); });
    const auto ours = wavelet_transform(x, std::vector<double>{f0}, w);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    PYWT_REFERENCE_OR_SKIP(ref, dir, x, std::vector<double>{f0});
    double least = 1e9, most = -1e9;  // rad
    for (std::size_t n = 0; n < x.values.size(); ++n) {
      if (ours->in_cone(0, n)) continue;
      const double lag = -std::arg(ref->pywt[0][n] / ours->at(0, n));
      least = std::min(least, lag);
      most = std::max(most, lag);
    }
    const double per_sample = 2 * kPi * f0 * dt;  // rad
    std::printf("tone %.2f Hz: pywt's phase lags ours by %.3f to %.3f samples (spread %.1e rad)\n", f0,
                least / per_sample, most / per_sample, most - least);
    EXPECT_LT(std::max(std::abs(least), std::abs(most)), per_sample) << f0 << " Hz";
    // 0.01 rad: the jitter of pywt's taps (PyWavelets issue #531) moves the phase by 4e-3 rad at
    // most at these tones.
    EXPECT_LT(most - least, 0.01) << f0 << " Hz";
  }
}

}  // namespace
}  // namespace vivfarm::analysis
