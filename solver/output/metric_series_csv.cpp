#include <array>
#include <charconv>

#include "solver/output/fixed_width.hpp"
#include "solver/output/output_files.hpp"
#include "solver/output/text_sink.hpp"

namespace vivfarm::output {
namespace {

// "y_z-5", "y_z-10.5": the sensor's requested depth, as the reference
// sensors.csv names its columns.
std::string sensor_column(const run::SensorInfo& s) {
  std::array<char, 32> buf;
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), s.z_target);
  return "y_z" + std::string(buf.data(), res.ptr);
}

class MetricSeriesCsv final : public OutputFile {
 public:
  MetricSeriesCsv(TextSink sink, const model::Model& model, const std::vector<run::SensorInfo>& sensors)
      : sink_(std::move(sink)), n_sensors_(sensors.size()) {
    std::string header = "t,E_VIV,E_drag,P_VIV,P_drag";
    for (const auto& s : sensors) {
      header += ',';
      header += sensor_column(s);
      // The sensor's y is read from the row's own state (the metrics hold the
      // previous step's sample).
      int line = -1;
      for (std::size_t k = 0; k < model.lines.size(); ++k)
        if (model.lines[k].deck_id == s.line_id) line = static_cast<int>(k);
      sensor_nodes_.emplace_back(line, s.node);
    }
    for (const auto& s : model.sliders) {
      header += ",s_rel_";
      header += std::to_string(s.deck_id);
      s_eq_.push_back(s.s0);
    }
    sink_.append(header + '\n');
  }

  void write(double t, const physics::System& sys, const physics::StateVec& x,
             const metrics::RunMetrics& metrics) override {
    const physics::CablePower p = sys.cable_power();
    row_.clear();
    append_csv_time(row_, t);
    for (double v : {metrics.E_VIV(), metrics.E_drag(), p.viv, p.drag}) {
      row_ += ',';
      append_csv_value(row_, v);
    }
    for (std::size_t k = 0; k < n_sensors_; ++k) {
      row_ += ',';
      const auto [line, node] = sensor_nodes_[k];
      append_csv_value(
          row_,
          line < 0 ? 0.0 : sys.lines()[static_cast<std::size_t>(line)].r[static_cast<std::size_t>(node)].y());
    }
    for (std::size_t k = 0; k < s_eq_.size(); ++k) {
      row_ += ',';
      append_csv_value(row_, sys.slider_offset(x, static_cast<int>(k)) - s_eq_[k]);
    }
    row_ += '\n';
    sink_.append(row_);
  }

  Status close() override { return sink_.close(); }

 private:
  TextSink sink_;
  std::size_t n_sensors_;
  std::vector<std::pair<int, int>> sensor_nodes_;  // (line index, node) of each sensor
  std::vector<double> s_eq_;                       // m, initial slider offsets s0
  std::string row_;
};

}  // namespace

Expected<std::unique_ptr<OutputFile>> open_metric_series(const std::filesystem::path& path,
                                                         const model::Model& model,
                                                         const std::vector<run::SensorInfo>& sensors) {
  auto sink = TextSink::open(path);
  if (!sink) return sink.error();
  return std::unique_ptr<OutputFile>(std::make_unique<MetricSeriesCsv>(std::move(*sink), model, sensors));
}

}  // namespace vivfarm::output
