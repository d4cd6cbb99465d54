#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "report/axis_ticks.hpp"
#include "report/figure.hpp"

namespace vivfarm::report {
namespace {

// px around a panel's plot area: room for the title, tick labels and axis labels.
constexpr double kLeft = 74, kRight = 14, kTop = 30, kBottom = 44;
constexpr double kFigureTitle = 30;  // px above the panels when the figure has a title
constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  // 12.50 -> 12.5, 12.00 -> 12: shorter files, same drawing.
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

// Data to px along one axis of a plot area.
struct Scale {
  double lo = 0, hi = 1;  // data
  double p0 = 0, p1 = 1;  // px for lo and hi
  double operator()(double v) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

std::pair<double, double> axis_range(const Axis& axis, const std::vector<double>& values) {
  if (axis.range) return *axis.range;
  return padded_range(values, axis.include, 0.04);
}

void gather(const Panel& p, std::vector<double>& xs, std::vector<double>& ys) {
  for (const auto& l : p.lines) {
    xs.insert(xs.end(), l.x.begin(), l.x.end());
    ys.insert(ys.end(), l.y.begin(), l.y.end());
  }
  for (const auto& d : p.dots) {
    xs.insert(xs.end(), d.x.begin(), d.x.end());
    ys.insert(ys.end(), d.y.begin(), d.y.end());
  }
  for (const auto& b : p.bars) {
    for (const auto* v : {&b.x, &b.x_low, &b.x_high}) xs.insert(xs.end(), v->begin(), v->end());
    for (const auto* v : {&b.y, &b.y_low, &b.y_high}) ys.insert(ys.end(), v->begin(), v->end());
  }
  for (const auto& r : p.images) {
    xs.insert(xs.end(), {r.x0, r.x1});
    ys.insert(ys.end(), {r.y0, r.y1});
  }
  for (const auto& c : p.cells) {
    xs.insert(xs.end(), {c.x0, c.x1});
    ys.insert(ys.end(), {c.y0, c.y1});
  }
}

// The indices of a series to draw at this width: per px column its first, lowest, highest
// and last point, in order, so the drawn envelope is the data's.
std::vector<std::size_t> thinned(const std::vector<double>& px, const std::vector<double>& py) {
  std::vector<std::size_t> keep;
  const std::size_t n = std::min(px.size(), py.size());
  std::size_t first = 0, lo = 0, hi = 0, last = 0;
  long column = std::numeric_limits<long>::min();
  auto flush = [&] {
    if (column == std::numeric_limits<long>::min()) return;
    std::size_t idx[4] = {first, lo, hi, last};
    std::sort(idx, idx + 4);
    for (std::size_t k = 0; k < 4; ++k)
      if (keep.empty() || keep.back() != idx[k]) keep.push_back(idx[k]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const long c = static_cast<long>(std::floor(px[i]));
    if (c != column) {
      flush();
      column = c;
      first = lo = hi = last = i;
      continue;
    }
    if (py[i] < py[lo]) lo = i;
    if (py[i] > py[hi]) hi = i;
    last = i;
  }
  flush();
  return keep;
}

void text(std::string& out, double x, double y, const std::string& s, const char* anchor, double size,
          const std::string& extra = "") {
  out += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" text-anchor=\"" + anchor + "\" font-size=\"" +
         num(size) + "\"" + extra + ">" + xml_escape(s) + "</text>\n";
}

// Black or white, whichever reads on `fill` (#rrggbb).
const char* text_colour_on(const std::string& fill) {
  if (fill.size() != 7 || fill[0] != '#') return "#000000";
  const auto channel = [&](int k) {
    return std::stoi(fill.substr(static_cast<std::size_t>(1 + 2 * k), 2), nullptr, 16);
  };
  const double luma = 0.299 * channel(0) + 0.587 * channel(1) + 0.114 * channel(2);
  return luma < 128 ? "#ffffff" : "#000000";
}

void draw_panel(std::string& out, const Panel& p, double ox, double oy, double w, double h) {
  const double ax0 = ox + kLeft, ax1 = ox + w - kRight, ay0 = oy + kTop, ay1 = oy + h - kBottom;
  std::vector<double> xs, ys;
  gather(p, xs, ys);
  const auto [xlo, xhi] = axis_range(p.x, xs);
  const auto [ylo, yhi] = axis_range(p.y, ys);
  const Scale sx{xlo, xhi, ax0, ax1}, sy{ylo, yhi, ay1, ay0};

  out += "<g class=\"panel\" id=\"" + xml_escape(p.id) + "\">\n";
  text(out, ox + kLeft, oy + 18, p.title, "start", 13, " font-weight=\"bold\" class=\"panel-title\"");
  out += "<rect class=\"plot-area\" x=\"" + num(ax0) + "\" y=\"" + num(ay0) + "\" width=\"" + num(ax1 - ax0) +
         "\" height=\"" + num(ay1 - ay0) + "\" fill=\"#ffffff\" stroke=\"none\"/>\n";

  // Ticks, grid and labels.
  out += "<g class=\"axes\" stroke=\"#000000\" stroke-width=\"1\">\n";
  auto ticks_of = [](const Axis& a, double lo, double hi) {
    std::vector<std::pair<double, std::string>> t;
    if (!a.ticks.empty()) {
      for (const auto& tick : a.ticks)
        if (tick.first >= std::min(lo, hi) && tick.first <= std::max(lo, hi)) t.push_back(tick);
      return t;
    }
    const std::vector<double> v = round_ticks(lo, hi, 5);
    const std::vector<std::string> labels = tick_labels(v);
    for (std::size_t k = 0; k < v.size(); ++k) t.emplace_back(v[k], labels[k]);
    return t;
  };
  for (const auto& [v, label] : ticks_of(p.x, xlo, xhi)) {
    const double x = sx(v);
    out += "<line x1=\"" + num(x) + "\" y1=\"" + num(ay0) + "\" x2=\"" + num(x) + "\" y2=\"" + num(ay1) +
           "\" stroke=\"#e6e6e6\"/>\n";
    out += "<line x1=\"" + num(x) + "\" y1=\"" + num(ay1) + "\" x2=\"" + num(x) + "\" y2=\"" + num(ay1 + 4) +
           "\"/>\n";
    text(out, x, ay1 + 16, label, "middle", 11, " stroke=\"none\"");
  }
  for (const auto& [v, label] : ticks_of(p.y, ylo, yhi)) {
    const double y = sy(v);
    out += "<line x1=\"" + num(ax0) + "\" y1=\"" + num(y) + "\" x2=\"" + num(ax1) + "\" y2=\"" + num(y) +
           "\" stroke=\"#e6e6e6\"/>\n";
    out += "<line x1=\"" + num(ax0 - 4) + "\" y1=\"" + num(y) + "\" x2=\"" + num(ax0) + "\" y2=\"" + num(y) +
           "\"/>\n";
    text(out, ax0 - 6, y + 4, label, "end", 11, " stroke=\"none\"");
  }
  out += "</g>\n";
  text(out, (ax0 + ax1) / 2, ay1 + 36, p.x.label, "middle", 12, " class=\"axis-label\"");
  const double ly = (ay0 + ay1) / 2, lx = ox + 16;
  text(out, lx, ly, p.y.label, "middle", 12,
       " class=\"axis-label\" transform=\"rotate(-90 " + num(lx) + " " + num(ly) + ")\"");

  // Marks, clipped to the plot area.
  const std::string clip = p.id + "-clip";
  out += "<clipPath id=\"" + xml_escape(clip) + "\"><rect x=\"" + num(ax0) + "\" y=\"" + num(ay0) +
         "\" width=\"" + num(ax1 - ax0) + "\" height=\"" + num(ay1 - ay0) + "\"/></clipPath>\n";
  out += "<g clip-path=\"url(#" + xml_escape(clip) + ")\">\n";
  for (const RasterImage& r : p.images) {
    const double x0 = std::min(sx(r.x0), sx(r.x1)), y0 = std::min(sy(r.y0), sy(r.y1));
    out += "<image class=\"" + xml_escape(r.css_class) + "\" x=\"" + num(x0) + "\" y=\"" + num(y0) +
           "\" width=\"" + num(std::abs(sx(r.x1) - sx(r.x0))) + "\" height=\"" +
           num(std::abs(sy(r.y1) - sy(r.y0))) + "\" preserveAspectRatio=\"none\" href=\"" + r.href + "\">";
    if (!r.title.empty()) out += "<title>" + xml_escape(r.title) + "</title>";
    out += "</image>\n";
  }
  for (const Cell& c : p.cells) {
    const double x0 = std::min(sx(c.x0), sx(c.x1)), y0 = std::min(sy(c.y0), sy(c.y1));
    const double cw = std::abs(sx(c.x1) - sx(c.x0)), ch = std::abs(sy(c.y1) - sy(c.y0));
    out += "<rect class=\"" + xml_escape(p.cell_class) + "\" x=\"" + num(x0) + "\" y=\"" + num(y0) +
           "\" width=\"" + num(cw) + "\" height=\"" + num(ch) + "\" fill=\"" + c.fill + "\">";
    if (!c.title.empty()) out += "<title>" + xml_escape(c.title) + "</title>";
    out += "</rect>\n";
    if (!c.text.empty())
      text(out, x0 + cw / 2, y0 + ch / 2 + 4, c.text, "middle", 11,
           std::string(" fill=\"") + text_colour_on(c.fill) + "\"");
  }
  for (const ReferenceLine& r : p.references) {
    const bool v = r.vertical;
    const double a = v ? sx(r.at) : sy(r.at);
    out += "<line class=\"reference\" x1=\"" + num(v ? a : ax0) + "\" y1=\"" + num(v ? ay0 : a) + "\" x2=\"" +
           num(v ? a : ax1) + "\" y2=\"" + num(v ? ay1 : a) + "\" stroke=\"" + r.colour +
           "\" stroke-width=\"1\" stroke-dasharray=\"" + r.dash + "\"/>\n";
  }
  for (const ErrorBars& b : p.bars) {
    out += "<g stroke=\"" + b.colour + "\" stroke-width=\"1\">\n";
    for (std::size_t i = 0; i < b.x.size() && i < b.y.size(); ++i) {
      const double x = b.x[i], y = b.y[i];
      auto bar = [&](double x1, double y1, double x2, double y2) {
        if (!std::isfinite(x1) || !std::isfinite(y1) || !std::isfinite(x2) || !std::isfinite(y2)) return;
        out += "<line class=\"" + xml_escape(b.css_class) + "\" x1=\"" + num(sx(x1)) + "\" y1=\"" +
               num(sy(y1)) + "\" x2=\"" + num(sx(x2)) + "\" y2=\"" + num(sy(y2)) + "\"/>\n";
      };
      if (i < b.x_low.size() && i < b.x_high.size()) bar(b.x_low[i], y, b.x_high[i], y);
      if (i < b.y_low.size() && i < b.y_high.size()) bar(x, b.y_low[i], x, b.y_high[i]);
    }
    out += "</g>\n";
  }
  for (const LineSeries& l : p.lines) {
    std::vector<double> px, py;
    std::string points;
    auto emit = [&] {
      if (px.empty()) return;
      for (std::size_t i : thinned(px, py)) points += num(px[i]) + "," + num(py[i]) + " ";
      if (!points.empty()) points.pop_back();
      out += "<polyline class=\"" + xml_escape(l.css_class) + "\" fill=\"none\" stroke=\"" + l.colour +
             "\" stroke-width=\"" + num(l.width) + "\" stroke-linejoin=\"round\"" +
             (l.dash.empty() ? std::string() : " stroke-dasharray=\"" + l.dash + "\"") + " points=\"" +
             points + "\"/>\n";
      px.clear();
      py.clear();
      points.clear();
    };
    for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i) {
      if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) {
        emit();
        continue;
      }
      px.push_back(sx(l.x[i]));
      py.push_back(sy(l.y[i]));
    }
    emit();
  }
  for (const DotSeries& d : p.dots) {
    const bool cross = d.shape == DotShape::cross;
    out += cross ? "<g fill=\"none\" stroke=\"" + d.colour + "\" stroke-width=\"2\">\n"
                 : "<g fill=\"" + d.colour + "\" fill-opacity=\"" + num(d.opacity) + "\" stroke=\"none\">\n";
    for (std::size_t i = 0; i < d.x.size() && i < d.y.size(); ++i) {
      if (!std::isfinite(d.x[i]) || !std::isfinite(d.y[i])) continue;
      const double x = sx(d.x[i]), y = sy(d.y[i]), r = d.radius;
      const std::string title = i < d.titles.size() && !d.titles[i].empty()
                                    ? "<title>" + xml_escape(d.titles[i]) + "</title>"
                                    : std::string();
      if (cross) {
        out += "<path class=\"" + xml_escape(d.css_class) + "\" d=\"M" + num(x - r) + " " + num(y - r) + "L" +
               num(x + r) + " " + num(y + r) + "M" + num(x - r) + " " + num(y + r) + "L" + num(x + r) + " " +
               num(y - r) + "\">" + title + "</path>\n";
      } else {
        out += "<circle class=\"" + xml_escape(d.css_class) + "\" cx=\"" + num(x) + "\" cy=\"" + num(y) +
               "\" r=\"" + num(r) + "\">" + title + "</circle>\n";
      }
    }
    out += "</g>\n";
  }
  out += "</g>\n";
  out += "<rect x=\"" + num(ax0) + "\" y=\"" + num(ay0) + "\" width=\"" + num(ax1 - ax0) + "\" height=\"" +
         num(ay1 - ay0) + "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  if (!p.note.empty())
    text(out, (ax0 + ax1) / 2, (ay0 + ay1) / 2, p.note, "middle", 12, " fill=\"#777777\" class=\"note\"");

  // Legend, top right inside the plot area.
  struct Entry {
    std::string label, colour;
    bool dot;
    DotShape shape;
    std::string dash;
  };
  std::vector<Entry> entries;
  for (const auto& l : p.lines)
    if (!l.label.empty()) entries.push_back({l.label, l.colour, false, DotShape::circle, l.dash});
  for (const auto& d : p.dots)
    if (!d.label.empty()) entries.push_back({d.label, d.colour, true, d.shape, ""});
  if (!entries.empty()) {
    std::size_t longest = 0;
    for (const auto& e : entries) longest = std::max(longest, e.label.size());
    const double lw = 34 + 6.4 * static_cast<double>(longest),
                 lh = 6 + 16 * static_cast<double>(entries.size());
    // The corner whose box covers the fewest marks, top right on a tie.
    double lx0 = ax1 - lw - 6, ly0 = ay0 + 6;
    std::size_t least = static_cast<std::size_t>(-1);
    for (const auto& corner : {std::pair{ax1 - lw - 6, ay0 + 6}, std::pair{ax0 + 6, ay0 + 6},
                               std::pair{ax1 - lw - 6, ay1 - lh - 6}, std::pair{ax0 + 6, ay1 - lh - 6}}) {
      // Named copies, not a structured binding: the lambda below captures them.
      const double cx = corner.first, cy = corner.second;
      std::size_t covered = 0;
      auto inside = [&](double x, double y) {
        if (!std::isfinite(x) || !std::isfinite(y)) return;
        const double px = sx(x), py = sy(y);
        covered += px >= cx && px <= cx + lw && py >= cy && py <= cy + lh;
      };
      for (const auto& d : p.dots)
        for (std::size_t i = 0; i < d.x.size() && i < d.y.size(); ++i) inside(d.x[i], d.y[i]);
      for (const auto& l : p.lines) {
        const std::size_t stride = std::max<std::size_t>(1, l.x.size() / 2000);
        for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); i += stride) inside(l.x[i], l.y[i]);
      }
      if (covered < least) {
        least = covered;
        lx0 = cx;
        ly0 = cy;
      }
    }
    out += "<g class=\"legend\">\n<rect x=\"" + num(lx0) + "\" y=\"" + num(ly0) + "\" width=\"" + num(lw) +
           "\" height=\"" + num(lh) + "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n";
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const Entry& e = entries[k];
      const double y = ly0 + 13 + 16 * static_cast<double>(k);
      if (!e.dot) {
        out += "<line x1=\"" + num(lx0 + 6) + "\" y1=\"" + num(y - 4) + "\" x2=\"" + num(lx0 + 26) +
               "\" y2=\"" + num(y - 4) + "\" stroke=\"" + e.colour + "\" stroke-width=\"2\"" +
               (e.dash.empty() ? std::string() : " stroke-dasharray=\"" + e.dash + "\"") + "/>\n";
      } else if (e.shape == DotShape::cross) {
        out += "<path d=\"M" + num(lx0 + 12) + " " + num(y - 8) + "L" + num(lx0 + 20) + " " + num(y) + "M" +
               num(lx0 + 12) + " " + num(y) + "L" + num(lx0 + 20) + " " + num(y - 8) + "\" stroke=\"" +
               e.colour + "\" stroke-width=\"2\"/>\n";
      } else {
        out += "<circle cx=\"" + num(lx0 + 16) + "\" cy=\"" + num(y - 4) + "\" r=\"4\" fill=\"" + e.colour +
               "\"/>\n";
      }
      text(out, lx0 + 30, y, e.label, "start", 11);
    }
    out += "</g>\n";
  }
  out += "</g>\n";
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string figure_svg(const Figure& f) {
  const int columns = std::max(1, f.columns);
  const std::size_t n = f.panels.size();
  const int rows = static_cast<int>((std::max<std::size_t>(n, 1) + columns - 1) / columns);
  const double top = f.title.empty() ? 0 : kFigureTitle;
  const double width = columns * f.panel_width, height = top + rows * f.panel_height;
  std::string out;
  out.reserve(4096);
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure\" id=\"" + xml_escape(f.id) +
         "\" width=\"" + num(width) + "\" height=\"" + num(height) + "\" viewBox=\"0 0 " + num(width) + " " +
         num(height) + "\" font-family=\"" + kFont + "\">\n";
  out += "<rect width=\"" + num(width) + "\" height=\"" + num(height) + "\" fill=\"#ffffff\"/>\n";
  if (!f.title.empty())
    text(out, width / 2, 21, f.title, "middle", 15, " font-weight=\"bold\" class=\"figure-title\"");
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t row = k / columns, column = k % columns;  // panels fill the rows in turn
    const double ox = static_cast<double>(column) * f.panel_width;
    const double oy = top + static_cast<double>(row) * f.panel_height;
    draw_panel(out, f.panels[k], ox, oy, f.panel_width, f.panel_height);
  }
  out += "</svg>\n";
  return out;
}

}  // namespace vivfarm::report
