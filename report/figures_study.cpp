// The figures of a study's recorded results: the performance maps, the rank correlations
// and the race.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/figures.hpp"
#include "report/rank_correlation.hpp"

namespace vivfarm::report {
namespace {

// Dots with hover titles only up to this many designs: beyond, the titles would make the
// map's file several times larger for points no one hovers one by one.
constexpr std::size_t kTitledDesigns = 2000;

std::string percent(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// K / K_ref from the exported change, so the dot sits where export's d_ column puts it.
double ratio(const DesignPoint& p, std::size_t k) {
  return k < p.d_pct.size() ? 1 + p.d_pct[k] / 100 : std::nan("");
}
double ratio_of(const std::vector<double>& pct, std::size_t k) {
  return k < pct.size() ? 1 + pct[k] / 100 : std::nan("");
}

// 10000 -> "10,000".
std::string thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

std::string design_title(const StudyDigest& d, const DesignPoint& p) {
  std::string t = "design " + std::to_string(p.design_id) +
                  (p.selected   ? " (selected)"
                   : p.on_front ? " (front)"
                                : "");
  for (std::size_t k = 0; k < p.d_pct.size() && k < d.objective_names.size(); ++k)
    t += "; " + d.objective_names[k] + " " + percent(p.d_pct[k]);
  return t;
}

// Diverging blue - white - red for -1 .. 1.
std::string diverging(double v) {
  if (!std::isfinite(v)) return "#dddddd";
  v = std::clamp(v, -1.0, 1.0);
  const double a[3] = {33, 102, 172}, w[3] = {247, 247, 247}, b[3] = {178, 24, 43};
  const double* end = v < 0 ? a : b;
  const double f = std::abs(v);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(w[0] + f * (end[0] - w[0]))),
                static_cast<int>(std::lround(w[1] + f * (end[1] - w[1]))),
                static_cast<int>(std::lround(w[2] + f * (end[2] - w[2]))));
  return buf;
}

std::string objective_label(const StudyDigest& d, std::size_t k) {
  if (k == 0) return "|E_drag|";
  if (k == 1) return "|E_VIV|";
  const std::size_t sensor = k - 2;
  return "P2P" + std::to_string(sensor + 1) +
         (sensor < d.sensor_z.size() ? " (z " + depth_text(d.sensor_z[sensor]) + " m)" : "");
}

}  // namespace

std::string depth_text(double z) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", z);
  return buf;
}

Figure performance_map_figure(const StudyDigest& d) {
  Figure f;
  f.id = "performance_map";
  f.title = "Performance maps: every design against the baseline (" + thousands(d.designs.size()) +
            (d.designs.size() == 1 ? " design" : " designs") + ")";
  const std::size_t sensors = d.sensor_z.size();
  f.columns = static_cast<int>(std::max<std::size_t>(sensors, 1));
  const bool titled = d.designs.size() <= kTitledDesigns;
  const char* letters = "abcdefghijklmnopqrstuvwxyz";
  std::size_t letter = 0;
  for (int row = 0; row < 2; ++row) {
    const std::size_t xk = row == 0 ? 0 : 1;  // |E_drag|, |E_VIV|
    for (std::size_t m = 0; m < sensors; ++m) {
      const std::size_t yk = 2 + m;
      Panel p;
      p.id = std::string("performance-map-") + (row == 0 ? "drag" : "viv") + "-p2p" + std::to_string(m + 1);
      p.title = std::string("(") + letters[letter++ % 26] + ") P2P at z " + depth_text(d.sensor_z[m]) +
                " m against " + (row == 0 ? "|E_drag|" : "|E_VIV|");
      p.x.label = std::string(row == 0 ? "|E_drag|" : "|E_VIV|") + " / baseline";
      p.y.label = "P2P" + std::to_string(m + 1) + " / baseline";
      p.x.include = p.y.include = {1.0};
      if (!d.baseline) {
        p.note = "waiting for the baseline's result";
        f.panels.push_back(std::move(p));
        continue;
      }
      p.references.push_back({true, 1.0});
      p.references.push_back({false, 1.0});
      DotSeries others, front, selected;
      others.colour = kDesignColour;
      others.opacity = 0.55;
      others.css_class = "design";
      others.label = "design";
      front.colour = kFrontColour;
      front.radius = 3.2;
      front.css_class = "design front";
      front.label = "Pareto front";
      selected.colour = kSelectedColour;
      selected.radius = 5.5;
      selected.css_class = "design front selected";
      selected.label = "selected";
      ErrorBars bars;
      bars.colour = kFrontColour;
      for (const DesignPoint& point : d.designs) {
        DotSeries& s = point.selected ? selected : point.on_front ? front : others;
        s.x.push_back(ratio(point, xk));
        s.y.push_back(ratio(point, yk));
        if (titled || point.on_front) s.titles.push_back(design_title(d, point));
        if (!point.low_pct.empty()) {
          bars.x.push_back(ratio(point, xk));
          bars.y.push_back(ratio(point, yk));
          bars.x_low.push_back(ratio_of(point.low_pct, xk));
          bars.x_high.push_back(ratio_of(point.high_pct, xk));
          bars.y_low.push_back(ratio_of(point.low_pct, yk));
          bars.y_high.push_back(ratio_of(point.high_pct, yk));
        }
      }
      if (!titled) others.titles.clear();
      if (!bars.x.empty()) p.bars.push_back(std::move(bars));
      DotSeries baseline;
      baseline.x = {1.0};
      baseline.y = {1.0};
      baseline.colour = kBaselineColour;
      baseline.radius = 5;
      baseline.shape = DotShape::cross;
      baseline.css_class = "baseline";
      baseline.label = "baseline";
      baseline.titles = {"baseline"};
      if (others.x.empty()) others.label.clear();
      if (front.x.empty()) front.label.clear();
      if (selected.x.empty()) selected.label.clear();
      p.dots = {std::move(others), std::move(front), std::move(selected), std::move(baseline)};
      if (d.designs.empty()) p.note = "no design has a result yet";
      f.panels.push_back(std::move(p));
    }
  }
  return f;
}

Figure rank_correlation_figure(const StudyDigest& d) {
  Figure f;
  f.id = "rank_correlation";
  f.title = "Design variables against objectives: rank correlation over " + thousands(d.designs.size()) +
            (d.designs.size() == 1 ? " design" : " designs");
  const std::size_t nv = d.variable_names.size(), no = d.objective_names.size();
  f.panel_width = std::max(700.0, 120.0 * static_cast<double>(no) + 120);
  f.panel_height = std::max(240.0, 34.0 * static_cast<double>(nv) + 110);
  Panel p;
  p.id = "rank-correlation";
  p.title = "Spearman's rho; > 0: a larger value goes with a larger (worse) objective";
  p.x.label = "objective";
  p.y.label = "design variable";
  p.x.range = std::pair<double, double>{0.0, static_cast<double>(no)};
  p.y.range = std::pair<double, double>{0.0, static_cast<double>(nv)};
  for (std::size_t k = 0; k < no; ++k)
    p.x.ticks.emplace_back(static_cast<double>(k) + 0.5, objective_label(d, k));
  for (std::size_t v = 0; v < nv; ++v)
    p.y.ticks.emplace_back(static_cast<double>(nv - v) - 0.5, d.variable_names[v]);
  if (d.designs.size() < 3) {
    p.note = "needs at least three designs with results";
  } else {
    for (std::size_t v = 0; v < nv; ++v) {
      std::vector<double> values;
      for (const DesignPoint& point : d.designs) {
        const auto it = point.design.find(d.variable_names[v]);
        values.push_back(it == point.design.end() ? std::nan("") : it->second);
      }
      for (std::size_t k = 0; k < no; ++k) {
        std::vector<double> objective;
        for (const DesignPoint& point : d.designs)
          objective.push_back(k < point.objectives.size() ? point.objectives[k] : std::nan(""));
        const double rho = spearman(values, objective);
        Cell c;
        c.x0 = static_cast<double>(k);
        c.x1 = c.x0 + 1;
        c.y1 = static_cast<double>(nv - v);
        c.y0 = c.y1 - 1;
        c.fill = diverging(rho);
        c.text = std::isfinite(rho) ? fixed(rho, 2) : "n/a";
        c.title = d.variable_names[v] + " with " + d.objective_names[k] + ": rho " + c.text;
        p.cells.push_back(std::move(c));
      }
    }
  }
  f.panels.push_back(std::move(p));
  return f;
}

Figure race_figure(const StudyDigest& d) {
  Figure f;
  f.id = "race";
  f.title = "The race: the selected design's norm and its interval at each round";
  f.panel_width = 760;
  f.panel_height = 320;
  Panel p;
  p.id = "race-rounds";
  p.title = "||J / J_baseline|| of the design selected at each round (" + fixed(100 * d.confidence, 0) +
            " % interval)";
  p.x.label = "cases run (baseline included)";
  p.y.label = "norm of J / J_baseline";
  p.x.include = {0.0};
  DotSeries rounds;
  rounds.colour = kSelectedColour;
  rounds.radius = 4;
  rounds.css_class = "race-round";
  LineSeries path;
  path.colour = kSelectedColour;
  path.width = 1;
  path.css_class = "race-path";
  ErrorBars bars;
  bars.colour = kSelectedColour;
  for (const RaceRound& r : d.race) {
    const double x = static_cast<double>(r.cases_run);
    rounds.x.push_back(x);
    rounds.y.push_back(r.norm);
    rounds.titles.push_back("round " + std::to_string(r.round) + ": design " +
                            (r.selected ? std::to_string(*r.selected) : std::string("none")) + ", norm " +
                            fixed(r.norm, 4) + ", " + std::to_string(r.designs_racing) + " designs racing, " +
                            std::to_string(r.cases_run) + " cases run");
    path.x.push_back(x);
    path.y.push_back(r.norm);
    bars.x.push_back(x);
    bars.y.push_back(r.norm);
    bars.y_low.push_back(r.low);
    bars.y_high.push_back(r.high);
    bars.x_low.push_back(std::nan(""));
    bars.x_high.push_back(std::nan(""));
  }
  if (d.race.empty()) p.note = d.races ? "no round has ended yet" : "this study has no race";
  p.bars.push_back(std::move(bars));
  p.lines.push_back(std::move(path));
  p.dots.push_back(std::move(rounds));
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace vivfarm::report
