#include "report/run_series.hpp"

namespace vivfarm::report {
namespace {

class SeriesRecorder final : public run::StepObserver {
 public:
  explicit SeriesRecorder(RunSeries& series) : s_(series) {}

  Status on_start(const run::RunStart& start, std::vector<std::string>&) override {
    s_ = RunSeries{};
    for (const auto& sensor : start.sensors) {
      int line = -1;
      for (std::size_t k = 0; k < start.model.lines.size(); ++k)
        if (start.model.lines[k].deck_id == sensor.line_id) line = static_cast<int>(k);
      nodes_.emplace_back(line, sensor.node);
      s_.sensor_z.push_back(sensor.z_target);
      s_.sensor_z0.push_back(sensor.z0);
    }
    s_.sensor_y.resize(start.sensors.size());
    for (const auto& slider : start.model.sliders) {
      s_.slider_ids.push_back(slider.deck_id);
      s_.slider_points.push_back(start.model.points[static_cast<std::size_t>(slider.point)].deck_id);
      s0_.push_back(slider.s0);
    }
    s_.slider_rel.resize(start.model.sliders.size());
    return ok_status();
  }

  // As the metrics CSV takes them: the sensor's y from this row's own state, the energies
  // from the run's metrics, the power of this evaluation.
  void on_sample(double t, const physics::System& sys, const physics::StateVec& x,
                 const metrics::RunMetrics& metrics) override {
    const physics::CablePower p = sys.cable_power();
    s_.t.push_back(t);
    s_.e_viv.push_back(metrics.E_VIV());
    s_.e_drag.push_back(metrics.E_drag());
    s_.p_viv.push_back(p.viv);
    s_.p_drag.push_back(p.drag);
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      const auto [line, node] = nodes_[k];
      s_.sensor_y[k].push_back(
          line < 0 ? 0.0 : sys.lines()[static_cast<std::size_t>(line)].r[static_cast<std::size_t>(node)].y());
    }
    for (std::size_t k = 0; k < s0_.size(); ++k)
      s_.slider_rel[k].push_back(sys.slider_offset(x, static_cast<int>(k)) - s0_[k]);
  }

 private:
  RunSeries& s_;
  std::vector<std::pair<int, int>> nodes_;  // (line index, node) of each sensor
  std::vector<double> s0_;                  // m, initial slider offsets
};

}  // namespace

std::unique_ptr<run::StepObserver> record_series(RunSeries& series) {
  return std::make_unique<SeriesRecorder>(series);
}

}  // namespace vivfarm::report
