// The report's figures, each drawn as the paper draws its own (the paper's figure numbers
// below), and the two it does not draw that a designer wants. Each returns a Figure whose
// panels say, in their note, what they wait for when the study has not recorded it yet.
#pragma once

#include <string>
#include <vector>

#include "report/bnes_table.hpp"
#include "report/figure.hpp"
#include "report/run_series.hpp"
#include "report/study_digest.hpp"

namespace vivfarm::report {

// Marks' colours, the same in every figure.
inline constexpr const char* kBaselineColour = "#222222";
inline constexpr const char* kSelectedColour = "#d62728";  // red, as the paper marks its selection
inline constexpr const char* kFrontColour = "#1f77b4";
inline constexpr const char* kDesignColour = "#8c8c8c";

// Figs 6, 10, A.1: P2P at each sensor against |E_drag| (top row) and |E_VIV| (bottom row),
// all over the baseline's; every design a dot (circle.design), the front's designs blue
// (circle.design.front, with their intervals as line.errorbar in a robust study), the
// selected design red (circle.design.selected), the baseline a cross at (1, 1).
Figure performance_map_figure(const StudyDigest& digest);

// The two runs the report re-ran: the baseline's and the selected design's (null until
// there is one), and how the legend names them.
struct ComparedRuns {
  const RunSeries* baseline = nullptr;
  const RunSeries* selected = nullptr;
  std::string baseline_label = "baseline";
  std::string selected_label = "selected design";
};

// Figs 7, 11: E_VIV(t) and E_drag(t) over the baseline's at t_end.
Figure energy_figure(const ComparedRuns& runs);
// Fig 8a: the cross-flow displacement y(t) at each sensor.
Figure sensor_displacement_figure(const ComparedRuns& runs);
// Fig 9a-c: each BNES mass's displacement against its rod (the slider's s - s0), selected
// design, devices top first as `table` numbers them.
Figure bnes_displacement_figure(const ComparedRuns& runs, const std::vector<BnesRow>& table);
// Fig 12a: the VIV power input P_VIV(t) to the cable.
Figure viv_power_figure(const ComparedRuns& runs);

// Not in the paper: Spearman's rank correlation of each design variable with each
// objective over the designs with results (rect.cell, one per pair).
Figure rank_correlation_figure(const StudyDigest& digest);
// Not in the paper: a robust study's race, the selected design's norm and its interval at
// each recorded round against the cases run by then (circle.race-round, one per round).
Figure race_figure(const StudyDigest& digest);

// "-5" for -5.0, "-10.5": a depth as the figures and tables print it.
std::string depth_text(double z);

}  // namespace vivfarm::report
