#pragma once
// A small SVG plot writer: stacked panels of lines with axes, ticks, grid,
// labels and a legend, as standalone SVG text. A point may be missing (NaN:
// the line breaks there), carry a bar (a spread, such as min to max over
// repeats) and a marker. Used by vdr-validate-force and vdr-experiment.

#include <string>
#include <vector>

namespace vdr::plot {

struct Series {
  std::string label;
  std::string color;      // any SVG colour, e.g. "#1f77b4"
  std::vector<double> x;  // finite
  std::vector<double> y;  // same size as x; NaN: no point, the line breaks there
  // Empty, or both the size of x: a bar from low to high at each x (NaN: no bar).
  std::vector<double> y_low;
  std::vector<double> y_high;
  bool dashed{false};
  bool markers{false};  // a dot at each point
  double width_px{1.6};
};

struct Panel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  // Fixed y range when y_min < y_max; otherwise taken from the data.
  double y_min{0.0};
  double y_max{0.0};
  // With the range from the data: zero joins it when the data are all of one
  // sign and near it (within half the largest magnitude), for figures that
  // read against zero (overshoots, rates).
  bool zero_in_view{false};
};

struct Figure {
  std::string title;
  double width_px{760.0};
  double panel_height_px{300.0};
  std::vector<Panel> panels;  // stacked top to bottom, sharing no axes
};

// "Nice" tick positions (1, 2 or 5 times a power of ten) covering [lo, hi]
// with about `target` intervals; the first and last ticks enclose the range.
// lo == hi gives a range of 2 around them. std::invalid_argument for a range
// that is not finite.
std::vector<double> nice_ticks(double lo, double hi, int target);

// Renders the figure. A panel without a single finite y still renders (axes,
// "no data"). Throws std::invalid_argument for a figure without panels, a
// series whose vectors differ in size, a non-finite x or an infinite y.
std::string render_svg(const Figure& figure);

}  // namespace vdr::plot
