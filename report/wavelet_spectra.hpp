// Morlet wavelet spectra of the re-run series, as the paper draws them (its Figs 8b-c, 9d-f,
// 12b-c): the sensor's y, each BNES mass's x and P_VIV, baseline and selected side by side
// on one colour scale. They are computed by the analysis library (analysis/cwt.hpp); until
// that library is part of the build this gives no figure and a note that says so, and the
// rest of the report is drawn as usual.
#pragma once

#include <string>
#include <vector>

#include "report/bnes_table.hpp"
#include "report/figure.hpp"
#include "report/figures.hpp"

namespace vivfarm::report {

struct WaveletSpectra {
  std::vector<Figure> figures;
  std::string note;  // why there are none, when there are none
};

WaveletSpectra wavelet_spectra_figures(const ComparedRuns& runs, const std::vector<BnesRow>& table);

}  // namespace vivfarm::report
