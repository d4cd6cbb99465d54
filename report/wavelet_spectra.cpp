#include "report/wavelet_spectra.hpp"

namespace vivfarm::report {

WaveletSpectra wavelet_spectra_figures(const ComparedRuns&, const std::vector<BnesRow>&) {
  return {{},
          "The wavelet spectra (the paper's Figs 8b-c, 9d-f and 12b-c) need the analysis library "
          "(analysis/), which this build does not have yet. The series they are computed from are drawn "
          "above, and `vivfarm case series` writes them to a CSV."};
}

}  // namespace vivfarm::report
