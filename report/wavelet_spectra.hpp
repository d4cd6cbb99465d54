// Morlet wavelet spectra of the re-run series, as the paper draws them (its Figs 8b-c, 9d-f,
// 12b-c): the y of each sensor and the VIV power P_VIV, baseline and selected design side by
// side on one colour scale per signal, and each BNES mass's x, the selected design's, on
// one scale for the three. The transform is the analysis library's (analysis/morlet_cwt.hpp)
// with the defaults of `vivfarm wavelet`: cmor1.5-1.0, 16 voices per octave, from
// 4 sqrt(B) C / T (a quarter of the record outside the cone) up to min(25 Hz, Nyquist / 2).
// Colour is the amplitude |W| (the signal's unit; a tone of amplitude A shows A / 2 on its
// frequency), inside the cone of influence drawn paler.
#pragma once

#include <string>
#include <vector>

#include "report/bnes_table.hpp"
#include "report/figure.hpp"
#include "report/figures.hpp"

namespace vivfarm::report {

struct WaveletSpectra {
  std::vector<Figure> figures;  // spectra_sensors, spectra_bnes, spectra_power (those there is data for)
  std::string note;             // what could not be drawn and why; "" when all were
};

WaveletSpectra wavelet_spectra_figures(const ComparedRuns& runs, const std::vector<BnesRow>& table);

}  // namespace vivfarm::report
