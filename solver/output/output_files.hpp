// The observers behind make_run_outputs (run_outputs.hpp), one per file.
// Each opens its file and writes the header rows when made (an Error naming
// the path if it cannot), appends one row per on_sample() and writes the
// rest in finish(). File formats: docs/outputs.md.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/model/model.hpp"
#include "solver/output/main_channels.hpp"
#include "solver/run/simulate.hpp"
#include "solver/run/step_observer.hpp"

namespace vivfarm::output {

// <deck>.out: Time and the deck's OUTPUTS channels, MoorDyn v2.7.1's layout.
Expected<std::unique_ptr<run::StepObserver>> open_main_out(const std::filesystem::path& path,
                                                           std::vector<MainChannel> channels);

// The MoorDyn line-output flags of a line that the writer honours, in
// MoorDyn's column order; an Error names a flag MoorDyn knows but this
// writer does not compute (K curvature, b seabed force). Letters MoorDyn
// ignores are ignored. Empty: the line gets no file.
Expected<std::string> line_out_flags(const model::LineModel& line);

// <deck>_Line<n>.out for line index `line` with the flags of line_out_flags().
Expected<std::unique_ptr<run::StepObserver>> open_line_out(const std::filesystem::path& path,
                                                           const model::Model& model, int line,
                                                           const std::string& flags);

// <deck>_metrics.csv: t, E_VIV, E_drag, P_VIV, P_drag, sensor y, slider s - s_eq.
Expected<std::unique_ptr<run::StepObserver>> open_metric_series(const std::filesystem::path& path,
                                                                const model::Model& model,
                                                                const std::vector<run::SensorInfo>& sensors);

}  // namespace vivfarm::output
