#include "report/wavelet_spectra.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include "analysis/frequency_grid.hpp"
#include "analysis/morlet.hpp"
#include "analysis/morlet_cwt.hpp"
#include "analysis/sampled_signal.hpp"
#include "report/raster_png.hpp"

namespace vivfarm::report {
namespace {

constexpr double kMaxFrequency = 25;  // Hz: above the example cables' VIV and the BNES's harmonics
constexpr int kVoices = 16;
constexpr std::size_t kColumns = 600;       // time columns of a spectrum's raster, at most
constexpr double kWide = 450, kTall = 250;  // px, a spectrum panel

// |W| of one signal on the report's grid, or why not.
struct Amplitude {
  analysis::WaveletPower power;  // power holds |W|^2
  double max = 0;                // largest |W| outside the cone
};

const analysis::MorletWavelet kWavelet{};  // cmor1.5-1.0, `vivfarm wavelet`'s default

// The series' samples as a uniform record: the last row (at t_end) is dropped when it is
// closer than one output step to the one before (docs/outputs.md).
Expected<analysis::SampledSignal> record_of(const std::vector<double>& t, const std::vector<double>& v,
                                            const std::string& what) {
  auto s = analysis::make_sampled_signal(t, v, what);
  if (s || t.size() < 3) return s;
  return analysis::make_sampled_signal(std::span(t).first(t.size() - 1), std::span(v).first(v.size() - 1),
                                       what);
}

Expected<Amplitude> amplitude(const std::vector<double>& t, const std::vector<double>& v,
                              const std::string& what) {
  auto signal = record_of(t, v, what);
  if (!signal) return signal.error();
  const double record = signal->t_end() - signal->t0;
  const double fmin = 4.0 * std::sqrt(kWavelet.bandwidth) * kWavelet.centre / record;
  const double fmax = std::min(kMaxFrequency, 0.25 / signal->dt);
  if (!(fmin < fmax))
    return Error{what + ": a record of " + std::to_string(record) + " s is too short for a spectrum below " +
                 std::to_string(fmax) + " Hz (it needs fmin = 4 sqrt(B) C / T below that)"};
  auto grid = analysis::log_frequency_grid(fmin, fmax, kVoices);
  if (!grid) return grid.error();
  const std::size_t stride = std::max<std::size_t>(1, signal->values.size() / kColumns);
  auto power = analysis::wavelet_power(*signal, *grid, kWavelet, {}, stride);
  if (!power) return power.error();
  Amplitude a{std::move(*power), 0.0};
  for (std::size_t k = 0; k < a.power.frequencies.size(); ++k)
    for (std::size_t j = 0; j < a.power.n_times; ++j)
      if (!a.power.in_cone(k, j)) a.max = std::max(a.max, std::sqrt(a.power.at(k, j)));
  return a;
}

// Viridis, by its eight anchor colours (matplotlib's), interpolated.
std::array<std::uint8_t, 3> viridis(double f) {
  static const double anchors[8][3] = {{68, 1, 84},    {70, 50, 127},  {54, 92, 141},  {39, 127, 142},
                                       {31, 161, 135}, {74, 194, 109}, {159, 218, 58}, {253, 231, 37}};
  f = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0) * 7;
  const int i = std::min(6, static_cast<int>(f));
  const double u = f - i;
  std::array<std::uint8_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[static_cast<std::size_t>(k)] =
        static_cast<std::uint8_t>(std::lround(anchors[i][k] + u * (anchors[i + 1][k] - anchors[i][k])));
  return c;
}

std::string number(double v, const char* unit) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g %s", v, unit);
  return buf;
}

// A spectrum panel: |W| / scale as colour, the cone paler; y is log10(f), x the run's `span`.
Expected<Panel> spectrum_panel(const Amplitude& a, double scale, std::pair<double, double> span,
                               const std::string& id, const std::string& title, const char* unit) {
  const auto& p = a.power;
  const int w = static_cast<int>(p.n_times), h = static_cast<int>(p.frequencies.size());
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int row = 0; row < h; ++row) {
    const std::size_t k = static_cast<std::size_t>(h - 1 - row);  // the highest frequency on top
    for (int j = 0; j < w; ++j) {
      auto c = viridis(scale > 0 ? std::sqrt(p.at(k, static_cast<std::size_t>(j))) / scale : 0.0);
      if (p.in_cone(k, static_cast<std::size_t>(j)))
        for (auto& ch : c) ch = static_cast<std::uint8_t>((ch + 2 * 255) / 3);
      std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<std::ptrdiff_t>(row) * w + j) * 3);
    }
  }
  auto href = png_data_uri(rgb, w, h);
  if (!href) return href.error();
  Panel panel;
  panel.id = id;
  panel.title = title;
  panel.x.label = "t (s)";
  panel.y.label = "f (Hz)";
  const double half_row =
      0.5 * std::log10(p.frequencies.size() > 1 ? p.frequencies[1] / p.frequencies[0] : 2.0);
  const double y0 = std::log10(p.frequencies.front()) - half_row,
               y1 = std::log10(p.frequencies.back()) + half_row;
  const double x0 = p.t0 - 0.5 * p.dt, x1 = p.t0 + (static_cast<double>(p.n_times) - 0.5) * p.dt;
  panel.x.range = span;  // the run's whole time, the same for the panels compared
  panel.y.range = std::pair{y0, y1};
  for (double f : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    char label[16];
    std::snprintf(label, sizeof label, "%g", f);
    panel.y.ticks.emplace_back(std::log10(f), label);
  }
  RasterImage image;
  image.x0 = x0;
  image.x1 = x1;
  image.y0 = y0;
  image.y1 = y1;
  image.href = std::move(*href);
  image.css_class = "spectrum";
  image.title = title + ": |W| up to " + number(a.max, unit) + " outside the cone; colour scale 0 to " +
                number(scale, unit);
  panel.images.push_back(std::move(image));
  return panel;
}

Figure spectra_figure(std::string id, std::string title, int columns) {
  Figure f;
  f.id = std::move(id);
  f.title = std::move(title);
  f.columns = columns;
  f.panel_width = kWide;
  f.panel_height = kTall;
  return f;
}

std::pair<double, double> span(const RunSeries& r) { return {r.t.front(), r.t.back()}; }

std::string letter(std::size_t k) { return std::string("(") + static_cast<char>('a' + k % 26) + ") "; }

}  // namespace

WaveletSpectra wavelet_spectra_figures(const ComparedRuns& runs, const std::vector<BnesRow>& table) {
  WaveletSpectra out;
  std::vector<std::string> skipped;
  auto note = [&](const Error& e) { skipped.push_back(e.message); };
  if (!runs.baseline) {
    out.note = "no baseline run to draw spectra of";
    return out;
  }
  const RunSeries& b = *runs.baseline;
  const RunSeries* s = runs.selected;

  // Figs. 8b-c: each sensor's y, baseline and selected on one scale.
  Figure sensors = spectra_figure(
      "spectra_sensors", "Wavelet spectra |W| of the cross-flow displacement y at the sensors", s ? 2 : 1);
  std::size_t n = 0;
  for (std::size_t m = 0; m < b.sensor_y.size(); ++m) {
    const std::string where = "z " + depth_text(b.sensor_z[m]) + " m";
    auto base = amplitude(b.t, b.sensor_y[m], "the baseline's y at " + where);
    if (!base) {
      note(base.error());
      continue;
    }
    std::optional<Amplitude> sel;
    if (s && m < s->sensor_y.size()) {
      auto a = amplitude(s->t, s->sensor_y[m], "the selected design's y at " + where);
      if (a)
        sel = std::move(*a);
      else
        note(a.error());
    }
    const double scale = std::max(base->max, sel ? sel->max : 0.0);
    auto p = spectrum_panel(*base, scale, span(b), "spectrum-sensor-" + std::to_string(m + 1) + "-baseline",
                            letter(n++) + runs.baseline_label + ", y at " + where, "m");
    if (p) sensors.panels.push_back(std::move(*p));
    if (sel) {
      auto q = spectrum_panel(*sel, scale, span(*s), "spectrum-sensor-" + std::to_string(m + 1) + "-selected",
                              letter(n++) + runs.selected_label + ", y at " + where, "m");
      if (q) sensors.panels.push_back(std::move(*q));
    }
  }
  if (!sensors.panels.empty()) out.figures.push_back(std::move(sensors));

  // Figs. 9d-f: each BNES mass's x, the selected design's, one scale for the three.
  if (s) {
    Figure bnes = spectra_figure(
        "spectra_bnes", "Wavelet spectra |W| of each BNES mass's displacement x against the cable", 1);
    bnes.panel_width = 900;
    std::vector<std::pair<const BnesRow*, Amplitude>> found;
    for (const BnesRow& row : table)
      for (std::size_t k = 0; k < s->slider_points.size(); ++k)
        if (s->slider_points[k] == row.point_id) {
          auto a = amplitude(s->t, s->slider_rel[k], "BNES " + std::to_string(row.number) + "'s x");
          if (a)
            found.emplace_back(&row, std::move(*a));
          else
            note(a.error());
        }
    double scale = 0;
    for (const auto& [row, a] : found) scale = std::max(scale, a.max);
    std::size_t k = 0;
    for (const auto& [row, a] : found) {
      auto p = spectrum_panel(a, scale, span(*s), "spectrum-bnes-" + std::to_string(row->number),
                              letter(k++) + "BNES " + std::to_string(row->number) + " at z " +
                                  depth_text(row->depth_m) + " m, " + runs.selected_label,
                              "m");
      if (p) bnes.panels.push_back(std::move(*p));
    }
    if (!bnes.panels.empty()) out.figures.push_back(std::move(bnes));
  }

  // Figs. 12b-c: the VIV power, baseline and selected on one scale.
  Figure power =
      spectra_figure("spectra_power", "Wavelet spectra |W| of the VIV power input P_VIV", s ? 2 : 1);
  auto base = amplitude(b.t, b.p_viv, "the baseline's P_VIV");
  std::optional<Amplitude> sel;
  if (s) {
    auto a = amplitude(s->t, s->p_viv, "the selected design's P_VIV");
    if (a)
      sel = std::move(*a);
    else
      note(a.error());
  }
  if (base) {
    const double scale = std::max(base->max, sel ? sel->max : 0.0);
    if (auto p = spectrum_panel(*base, scale, span(b), "spectrum-power-baseline",
                                "(a) " + runs.baseline_label, "W"))
      power.panels.push_back(std::move(*p));
    if (sel)
      if (auto q = spectrum_panel(*sel, scale, span(*s), "spectrum-power-selected",
                                  "(b) " + runs.selected_label, "W"))
        power.panels.push_back(std::move(*q));
  } else {
    note(base.error());
  }
  if (!power.panels.empty()) out.figures.push_back(std::move(power));

  if (!skipped.empty()) {
    out.note = "Some wavelet spectra are not drawn: " + skipped.front();
    if (skipped.size() > 1) out.note += " (and " + std::to_string(skipped.size() - 1) + " more like it)";
  }
  return out;
}

}  // namespace vivfarm::report
