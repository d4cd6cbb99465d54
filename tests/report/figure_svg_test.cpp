// The figures' SVG and PNG: marks as countable elements, ticks at round numbers, series
// thinned to the envelope a pixel column can show, and the PNG the SVG's own drawing.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>

#include "report/axis_ticks.hpp"
#include "report/figure.hpp"
#include "report/svg_to_png.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/report/report_study.hpp"

namespace vivfarm::report {
namespace {

using report_test::count_matches;

TEST(AxisTicks, AreRoundNumbersInsideTheRange) {
  EXPECT_EQ(round_ticks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_EQ(round_ticks(0.93, 1.17, 5),
            (std::vector<double>{0.95, 1.0, 1.05, 1.1, 1.15}));  // step 0.24 / 5 -> 0.05
  EXPECT_EQ(round_ticks(-3, 7, 5), (std::vector<double>{-2, 0, 2, 4, 6}));
  EXPECT_EQ(tick_labels({0, 0.2, 0.4}), (std::vector<std::string>{"0", "0.2", "0.4"}));
  EXPECT_EQ(tick_labels({1.0, 1.05, 1.1}), (std::vector<std::string>{"1.00", "1.05", "1.10"}));
  EXPECT_EQ(tick_labels({0, 1e6, 2e6}), (std::vector<std::string>{"0", "1e6", "2e6"}));
  EXPECT_EQ(tick_labels({-4e-5, -2e-5, 0}), (std::vector<std::string>{"-4e-5", "-2e-5", "0"}));
  EXPECT_EQ(tick_labels({2e-5, 2.5e-5, 3e-5}), (std::vector<std::string>{"2e-5", "2.5e-5", "3e-5"}));
  const auto [lo, hi] = padded_range({2, 3}, {1}, 0.1);  // 1 included: [1, 3] padded by 0.2
  EXPECT_DOUBLE_EQ(lo, 0.8);
  EXPECT_DOUBLE_EQ(hi, 3.2);
}

Figure two_panels() {
  Figure f;
  f.id = "test_figure";
  f.title = "A <test> & figure";
  f.columns = 2;
  Panel a;
  a.id = "dots";
  DotSeries d;
  d.css_class = "design";
  d.x = {1, 2, 3, NAN, 5};  // the NaN point is not drawn
  d.y = {1, 4, 9, 16, 25};
  d.titles = {"one", "two", "three", "four", "five"};
  a.dots.push_back(d);
  ErrorBars b;
  b.x = {1};
  b.y = {1};
  b.x_low = {0.5};
  b.x_high = {1.5};
  b.y_low = {NAN};  // no y bar
  b.y_high = {NAN};
  a.bars.push_back(b);
  Panel l;
  l.id = "lines";
  LineSeries s;
  for (int i = 0; i <= 100000; ++i) {
    s.x.push_back(i * 1e-4);
    s.y.push_back(std::sin(2 * M_PI * 50 * i * 1e-4));
  }
  s.label = "sine";
  l.lines.push_back(s);
  f.panels = {a, l};
  return f;
}

TEST(FigureSvg, DrawsEachMarkAsAnElementWithItsClass) {
  const std::string svg = figure_svg(two_panels());
  EXPECT_EQ(count_matches(svg, "<circle class=\"design\""), 4u);
  EXPECT_EQ(count_matches(svg, "<title>"), 4u);
  EXPECT_EQ(count_matches(svg, "<line class=\"errorbar\""), 1u);
  EXPECT_EQ(count_matches(svg, "class=\"panel\""), 2u);
  EXPECT_NE(svg.find("A &lt;test&gt; &amp; figure"), std::string::npos);
  // 100,001 samples on a plot about 300 px wide: at most four points per pixel column
  // (first, lowest, highest, last) are kept, and the sine's extremes are among them.
  const std::size_t line = svg.find("<polyline class=\"series\"");
  ASSERT_NE(line, std::string::npos);
  const std::size_t from = svg.find(" points=\"", line);
  ASSERT_NE(from, std::string::npos);
  const std::size_t begin = from + std::string(" points=\"").size();
  const std::string points = svg.substr(begin, svg.find('"', begin) - begin);
  const std::size_t n = static_cast<std::size_t>(std::count(points.begin(), points.end(), ','));
  EXPECT_LE(n, 4u * 320u);
  EXPECT_GT(n, 2u * 250u);
}

TEST(FigureSvg, ItsPngIsItsDrawingAtTheScaleAsked) {
  farm_test::TempDir dir;
  Figure f;
  f.id = "red";
  f.panel_width = 200;
  f.panel_height = 100;
  Panel p;
  p.id = "red-panel";
  p.x.range = std::pair<double, double>{0, 1};
  p.y.range = std::pair<double, double>{0, 1};
  Cell c;
  c.x0 = 0;
  c.x1 = 1;
  c.y0 = 0;
  c.y1 = 1;
  c.fill = "#ff0000";
  p.cells.push_back(c);
  f.panels.push_back(p);
  const auto png = dir.path() / "red.png";
  ASSERT_TRUE(write_png_from_svg(figure_svg(f), png, 2.0));
  cairo_surface_t* image = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image), 400);
  EXPECT_EQ(cairo_image_surface_get_height(image), 200);
  // The middle of the plot area (66 + (200 - 80) / 2 = 126, 30 + (100 - 74) / 2 = 43 px) is
  // the cell's red; the corner is the figure's white. ARGB32, native-endian words.
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  auto pixel = [&](int x, int y) {
    return *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
  };
  EXPECT_EQ(pixel(2 * 126, 2 * 43), 0xffff0000u);
  EXPECT_EQ(pixel(1, 1), 0xffffffffu);
  cairo_surface_destroy(image);
  // A document that is not SVG is an error naming the file, not a crash.
  const auto bad = write_png_from_svg("<svg", dir.path() / "bad.png", 1.0);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad.png"), std::string::npos);
}

}  // namespace
}  // namespace vivfarm::report
