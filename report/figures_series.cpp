// The figures of the two re-run cases' time series: energies, displacements, power.
#include <cmath>
#include <cstdio>

#include "report/figures.hpp"

namespace vivfarm::report {
namespace {

constexpr double kWide = 900, kTall = 240;  // px, a time-history panel

LineSeries trace(const std::vector<double>& t, const std::vector<double>& v, bool baseline,
                 const std::string& label) {
  LineSeries l;
  l.x = t;
  l.y = v;
  l.colour = baseline ? kBaselineColour : kSelectedColour;
  l.width = baseline ? 1.1 : 1.3;
  l.label = label;
  l.css_class = baseline ? "series baseline" : "series selected";
  return l;
}

std::vector<double> over(const std::vector<double>& v, double reference) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v) out.push_back(reference != 0 && std::isfinite(reference) ? x / reference : std::nan(""));
  return out;
}

std::string letter(std::size_t k) { return std::string("(") + static_cast<char>('a' + k % 26) + ") "; }

Figure series_figure(std::string id, std::string title, int columns, double w, double h) {
  Figure f;
  f.id = std::move(id);
  f.title = std::move(title);
  f.columns = columns;
  f.panel_width = w;
  f.panel_height = h;
  return f;
}

std::string percent_change(double now, double ref) {
  if (!std::isfinite(now) || !std::isfinite(ref) || ref == 0) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.1f %%", (std::abs(now) - std::abs(ref)) / std::abs(ref) * 100);
  return buf;
}

}  // namespace

Figure energy_figure(const ComparedRuns& r) {
  Figure f = series_figure("energy_cumulative",
                           "Cumulative energies of the cable, over the baseline's at t_end", 2, 450, 300);
  for (int k = 0; k < 2; ++k) {
    const bool viv = k == 0;
    Panel p;
    p.id = viv ? "energy-viv" : "energy-drag";
    p.x.label = "t (s)";
    p.y.label = viv ? "E_VIV(t) / E_VIV,baseline(t_end)" : "E_drag(t) / E_drag,baseline(t_end)";
    p.title = letter(static_cast<std::size_t>(k)) + (viv ? "VIV energy input E_VIV" : "drag energy E_drag");
    p.x.include = {0.0};
    p.y.include = {0.0, 1.0};
    if (!r.baseline || r.baseline->size() == 0) {
      p.note = "no baseline run";
      f.panels.push_back(std::move(p));
      continue;
    }
    const auto& b = viv ? r.baseline->e_viv : r.baseline->e_drag;
    const double ref = b.back();
    p.references.push_back({false, 1.0});
    p.lines.push_back(trace(r.baseline->t, over(b, ref), true, r.baseline_label));
    if (r.selected && r.selected->size() > 0) {
      const auto& s = viv ? r.selected->e_viv : r.selected->e_drag;
      const std::string change = percent_change(s.back(), ref);
      p.lines.push_back(trace(r.selected->t, over(s, ref), false,
                              r.selected_label + (change.empty() ? "" : " (" + change + ")")));
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure sensor_displacement_figure(const ComparedRuns& r) {
  Figure f = series_figure("sensor_displacement", "Cross-flow displacement y(t) of the cable at the sensors",
                           1, kWide, kTall);
  const std::size_t sensors = r.baseline ? r.baseline->sensor_y.size() : 0;
  for (std::size_t m = 0; m < sensors; ++m) {
    Panel p;
    p.id = "sensor-displacement-" + std::to_string(m + 1);
    p.title = letter(m) + "sensor " + std::to_string(m + 1) + ", z " + depth_text(r.baseline->sensor_z[m]) +
              " m (node at z0 " + depth_text(r.baseline->sensor_z0[m]) + " m)";
    p.x.label = "t (s)";
    p.y.label = "y (m)";
    p.references.push_back({false, 0.0, "#999999", ""});
    p.lines.push_back(trace(r.baseline->t, r.baseline->sensor_y[m], true, r.baseline_label));
    if (r.selected && m < r.selected->sensor_y.size())
      p.lines.push_back(trace(r.selected->t, r.selected->sensor_y[m], false, r.selected_label));
    f.panels.push_back(std::move(p));
  }
  if (f.panels.empty()) {
    Panel p;
    p.id = "sensor-displacement-1";
    p.note = "no baseline run";
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure bnes_displacement_figure(const ComparedRuns& r, const std::vector<BnesRow>& table) {
  Figure f = series_figure("bnes_displacement",
                           "Each BNES mass's displacement relative to the cable (its rod), selected design",
                           1, kWide, kTall);
  if (r.selected) {
    std::size_t k = 0;
    for (const BnesRow& row : table) {
      std::size_t slider = r.selected->slider_points.size();
      for (std::size_t s = 0; s < r.selected->slider_points.size(); ++s)
        if (r.selected->slider_points[s] == row.point_id) slider = s;
      if (slider == r.selected->slider_points.size()) continue;
      Panel p;
      p.id = "bnes-displacement-" + std::to_string(row.number);
      p.title = letter(k++) + "BNES " + std::to_string(row.number) + " at z " + depth_text(row.depth_m) +
                " m (point " + std::to_string(row.point_id) + ", slider " +
                std::to_string(r.selected->slider_ids[slider]) + ")";
      p.x.label = "t (s)";
      p.y.label = "x = s - s0 (m)";
      p.references.push_back({false, 0.0, "#999999", ""});
      p.lines.push_back(trace(r.selected->t, r.selected->slider_rel[slider], false, r.selected_label));
      f.panels.push_back(std::move(p));
    }
  }
  if (f.panels.empty()) {
    Panel p;
    p.id = "bnes-displacement-1";
    p.note = r.selected ? "the selected design's masses are on no slider" : "no selected design yet";
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure viv_power_figure(const ComparedRuns& r) {
  Figure f = series_figure("viv_power", "VIV power input to the cable", 1, kWide, 300);
  Panel p;
  p.id = "viv-power";
  p.title = "(a) P_VIV(t) = sum over cable nodes of F_VIV,y v_y";
  p.x.label = "t (s)";
  p.y.label = "P_VIV (W)";
  if (!r.baseline) {
    p.note = "no baseline run";
  } else {
    p.references.push_back({false, 0.0, "#999999", ""});
    p.lines.push_back(trace(r.baseline->t, r.baseline->p_viv, true, r.baseline_label));
    if (r.selected) p.lines.push_back(trace(r.selected->t, r.selected->p_viv, false, r.selected_label));
  }
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace vivfarm::report
