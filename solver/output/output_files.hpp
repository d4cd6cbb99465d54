// The files behind open_run_outputs (run_outputs.hpp), one writer each.
// Each opens its file and writes the header rows when made (an Error naming
// the path if it cannot), appends one row per write() and writes the rest in
// close(). File formats: docs/outputs.md.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/metrics/run_metrics.hpp"
#include "solver/model/model.hpp"
#include "solver/output/main_channels.hpp"
#include "solver/physics/system.hpp"
#include "solver/run/sensor_info.hpp"

namespace vivfarm::output {

class OutputFile {
 public:
  virtual ~OutputFile() = default;
  // One row; sys holds the evaluation at (t, x): kinematics, forces, cable power.
  virtual void write(double t, const physics::System& sys, const physics::StateVec& x,
                     const metrics::RunMetrics& metrics) = 0;
  // After the last row; an error names the file that could not be written.
  virtual Status close() = 0;
};

// <deck>.out: Time and the deck's OUTPUTS channels, MoorDyn v2.7.1's layout.
Expected<std::unique_ptr<OutputFile>> open_main_out(const std::filesystem::path& path,
                                                    std::vector<MainChannel> channels);

// The MoorDyn line-output flags of a line that the writer honours, in
// MoorDyn's column order; an Error names a flag MoorDyn knows but this
// writer does not compute (K curvature, b seabed force). Letters MoorDyn
// ignores are ignored. Empty: the line gets no file.
Expected<std::string> line_out_flags(const model::LineModel& line);

// <deck>_Line<n>.out for line index `line` with the flags of line_out_flags().
Expected<std::unique_ptr<OutputFile>> open_line_out(const std::filesystem::path& path,
                                                    const model::Model& model, int line,
                                                    const std::string& flags);

// <deck>_metrics.csv: t, E_VIV, E_drag, P_VIV, P_drag, sensor y, slider s - s_eq.
Expected<std::unique_ptr<OutputFile>> open_metric_series(const std::filesystem::path& path,
                                                         const model::Model& model,
                                                         const std::vector<run::SensorInfo>& sensors);

}  // namespace vivfarm::output
