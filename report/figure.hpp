// A figure as the report draws it: a grid of panels, each with two axes and its marks
// (lines, dots, error bars, reference lines, coloured cells), written as one SVG document.
// Every mark is an element of its own with a class (circle.design, polyline.series,
// line.errorbar, rect.cell, ...) and, where it helps, a <title> a browser shows on hover, so
// that a test, a browser or a reader's script can find and count what is drawn. The PNG is
// this SVG rendered (svg_to_png.hpp), so the two forms cannot differ.
//
// Units: panel sizes in CSS pixels (1/96 in); data in the axes' own units.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vivfarm::report {

struct Axis {
  std::string label;                               // with its unit, "t (s)"
  std::optional<std::pair<double, double>> range;  // unset: the data's, padded
  std::vector<double> include;                     // values the automatic range must hold (1: the baseline)
  std::vector<std::pair<double, std::string>> ticks;  // given: these ticks and labels, no others
};

struct LineSeries {
  std::vector<double> x, y;
  std::string colour = "#000000";
  double width = 1.2;  // px
  std::string dash;    // stroke-dasharray, "" solid
  std::string label;   // legend entry, "" none
  std::string css_class = "series";
};

enum class DotShape { circle, cross };

struct DotSeries {
  std::vector<double> x, y;
  std::vector<std::string> titles;  // none, or one per dot (shown on hover)
  std::string colour = "#000000";
  double radius = 2.0;  // px
  double opacity = 1.0;
  DotShape shape = DotShape::circle;
  std::string css_class = "dot";  // every dot of the series carries it
  std::string label;              // legend entry, "" none
};

// Bars around points: NaN where a side has none.
struct ErrorBars {
  std::vector<double> x, y, x_low, x_high, y_low, y_high;
  std::string colour = "#000000";
  std::string css_class = "errorbar";
};

struct ReferenceLine {
  bool vertical = false;  // x = at; else y = at
  double at = 0;
  std::string colour = "#555555";
  std::string dash = "4 3";
};

// A coloured rectangle in data coordinates, with an optional centred text.
struct Cell {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  std::string fill;
  std::string text;
  std::string title;
};

// A raster (a spectrum) spanning [x0, x1] x [y0, y1] in data coordinates, as an <image> of a
// PNG data: URI (raster_png.hpp), stretched to it.
struct RasterImage {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  std::string href;  // data:image/png;base64,...
  std::string css_class = "raster";
  std::string title;
};

struct Panel {
  std::string id;     // unique in the page: "performance-map-drag-p2p1"
  std::string title;  // "(a) P2P at z = -5 m against |E_drag|"
  Axis x, y;
  std::vector<RasterImage> images;
  std::vector<Cell> cells;
  std::vector<ReferenceLine> references;
  std::vector<ErrorBars> bars;
  std::vector<LineSeries> lines;
  std::vector<DotSeries> dots;  // drawn in order: the last on top
  std::string note;             // shown in the middle when the panel has nothing to draw
  std::string cell_class = "cell";
};

struct Figure {
  std::string id;     // the files' stem and the SVG element's id: "performance_map"
  std::string title;  // above the panels
  int columns = 1;
  double panel_width = 380;   // px
  double panel_height = 270;  // px
  std::vector<Panel> panels;  // row by row
};

// The whole figure as a standalone SVG document (also valid inline in HTML).
std::string figure_svg(const Figure& figure);

// Text safe inside XML (and HTML) elements and attributes.
std::string xml_escape(const std::string& text);

}  // namespace vivfarm::report
