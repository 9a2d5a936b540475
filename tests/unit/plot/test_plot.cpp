// The SVG plots of the validation and the experiment: ticks, gaps, bars,
// markers and refused input.

#include <vdr/plot/plot.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vdr::plot {
namespace {

const double kNaN = std::nan("");

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlot, NiceTicksCoverTheRange) {
  const std::vector<double> ticks = nice_ticks(0.13, 14.7, 6);
  ASSERT_GE(ticks.size(), 2u);
  EXPECT_LE(ticks.front(), 0.13);
  EXPECT_GE(ticks.back(), 14.7);
  // 2 gives 8 intervals (0 .. 16), 5 would give 3: 2 is nearer to 6.
  EXPECT_NEAR(ticks[1] - ticks[0], 2.0, 1e-12);
  const std::vector<double> small = nice_ticks(-0.031, 0.012, 5);
  EXPECT_NEAR(small[1] - small[0], 0.01, 1e-15);
  EXPECT_EQ(nice_ticks(0.0, 3.5, 7), (std::vector<double>{0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5}));
  const auto flat = nice_ticks(2.0, 2.0, 5);
  EXPECT_LE(flat.front(), 1.0);
  EXPECT_GE(flat.back(), 3.0);
  EXPECT_THROW(nice_ticks(0.0, std::nan(""), 5), std::invalid_argument);
}

TEST(SvgPlot, RefusesMalformedSeries) {
  Figure figure;
  EXPECT_THROW(render_svg(figure), std::invalid_argument);
  Panel panel;
  Series s;
  s.label = "a < b";
  s.color = "#000";
  s.x = {0.0, 1.0};
  s.y = {1.0};
  panel.series.push_back(s);
  figure.panels.push_back(panel);
  EXPECT_THROW(render_svg(figure), std::invalid_argument);
  figure.panels[0].series[0].y = {1.0, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(render_svg(figure), std::invalid_argument);
  figure.panels[0].series[0].y = {1.0, 2.0};
  figure.panels[0].series[0].x = {0.0, kNaN};
  EXPECT_THROW(render_svg(figure), std::invalid_argument);
  figure.panels[0].series[0].x = {0.0, 1.0};
  figure.panels[0].series[0].y_low = {0.5, 1.5};
  EXPECT_THROW(render_svg(figure), std::invalid_argument) << "bars without their high ends";
  figure.panels[0].series[0].y_low.clear();
  const std::string svg = render_svg(figure);
  EXPECT_NE(svg.find("a &lt; b"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 1u);
}

TEST(SvgPlot, MissingPointsBreakTheLineAndBarsSpanTheirRange) {
  Figure figure;
  figure.title = "t & <x>";
  Panel panel;
  Series s;
  s.label = "direct";
  s.color = "#d62728";
  s.markers = true;
  s.x = {0.0, 0.5, 1.0, 1.5};
  s.y = {1.0, kNaN, 3.0, 4.0};
  s.y_low = {0.5, kNaN, 2.5, 4.0};
  s.y_high = {1.5, kNaN, 3.5, 4.0};
  panel.series.push_back(s);
  figure.panels.push_back(panel);
  const std::string svg = render_svg(figure);
  EXPECT_NE(svg.find("t &amp; &lt;x&gt;"), std::string::npos);
  // Three markers and the legend's; the line restarts after the gap: a lone
  // first point, then the run of the last two.
  EXPECT_EQ(count(svg, "<circle"), 3u + 1u);
  EXPECT_EQ(count(svg, "<polyline"), 2u);
  const auto second = svg.find("points=\"", svg.find("points=\"") + 1);
  const std::string run = svg.substr(second, svg.find('"', second + 8) - second);
  EXPECT_EQ(std::count(run.begin(), run.end(), ','), 2) << run;
  EXPECT_EQ(count(svg, " h8 M"), 3u) << "one bar per point with a spread";
  EXPECT_EQ(svg.find("no data"), std::string::npos);
}

TEST(SvgPlot, ZeroJoinsARangeNearItAndEmptyPanelsSaySo) {
  Figure figure;
  Panel panel;
  panel.zero_in_view = true;
  panel.series.push_back({"s", "#000", {0.0, 1.0}, {1.0, 5.0}, {}, {}, false, false, 1.6});
  figure.panels.push_back(panel);
  // 1 .. 5 is within half of 5 from zero: the y ticks start at 0.
  EXPECT_NE(render_svg(figure).find("text-anchor=\"end\">0</text>"), std::string::npos);
  figure.panels[0].zero_in_view = false;
  EXPECT_EQ(render_svg(figure).find("text-anchor=\"end\">0</text>"), std::string::npos);

  Figure empty;
  empty.panels.push_back({});
  empty.panels[0].series.push_back({"local", "#1f77b4", {0.0}, {kNaN}, {}, {}, false, true, 2.0});
  EXPECT_NE(render_svg(empty).find("no data"), std::string::npos);
}

}  // namespace
}  // namespace vdr::plot
