#pragma once
// A small SVG chart for the sweep: one line per series through its means,
// a marker at each, and a bar from min to max. Unlike the line plots of the
// force validation (tests/validation/force), a point may be missing (NaN:
// the line breaks there) and each point carries a spread.

#include <string>
#include <vector>

namespace vdr::experiment {

struct ChartSeries {
  std::string label;
  std::string color;  // an SVG colour, e.g. "#1f77b4"
  std::vector<double> x;
  std::vector<double> mean;  // same size as x; NaN: no point
  std::vector<double> min;   // same size as x; NaN: no bar
  std::vector<double> max;
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<ChartSeries> series;
  double width_px{720.0};
  double height_px{420.0};
};

// "Nice" ticks (1, 2 or 5 times a power of ten) enclosing [lo, hi], about
// `target` intervals. lo == hi gives a unit-wide range around them.
std::vector<double> chart_ticks(double lo, double hi, int target);

// Throws std::invalid_argument when a series' vectors differ in size or an x
// is not finite. A chart without a single finite value still renders (axes,
// "no data").
std::string render_chart_svg(const Chart& chart);

}  // namespace vdr::experiment
