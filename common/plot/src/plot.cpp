#include <vdr/plot/plot.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vdr::plot {
namespace {

constexpr double kMarginLeft = 72.0;
constexpr double kMarginRight = 20.0;
constexpr double kPanelTop = 30.0;     // space for the panel title
constexpr double kPanelBottom = 46.0;  // space for tick labels and the x label
constexpr double kFigureTitle = 34.0;

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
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

// Fixed-point coordinates with one decimal: enough for a screen, and small.
std::string px(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", value);
  return buffer;
}

std::string tick_label(double value, double step) {
  // As many decimals as the tick step needs, no more.
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals,
                std::abs(value) < 0.5 * step ? 0.0 : value);
  return buffer;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(std::isfinite(lo) && std::isfinite(hi))) {
    throw std::invalid_argument("nice_ticks: the range is not finite");
  }
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    lo -= 1.0;
    hi += 1.0;
  }
  // Of 1, 2, 5 and 10 times the power of ten below the raw step, the one
  // whose tick count comes nearest to the target (the larger on a tie).
  const int intervals = std::max(1, target);
  const double raw = (hi - lo) / intervals;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  int best_distance = std::numeric_limits<int>::max();
  for (const double factor : {1.0, 2.0, 5.0, 10.0}) {
    const double candidate = factor * magnitude;
    const double count = std::ceil(hi / candidate - 1e-9) - std::floor(lo / candidate + 1e-9);
    const int distance = std::abs(static_cast<int>(count) - intervals);
    if (distance <= best_distance) {
      best_distance = distance;
      step = candidate;
    }
  }
  const double first = std::floor(lo / step + 1e-9) * step;
  const double last = std::ceil(hi / step - 1e-9) * step;
  std::vector<double> ticks;
  for (double t = first; t <= last + 0.5 * step; t += step) ticks.push_back(t);
  return ticks;
}

std::string render_svg(const Figure& figure) {
  if (figure.panels.empty()) throw std::invalid_argument("render_svg: the figure has no panels");
  const double width = figure.width_px;
  const double height =
      kFigureTitle + figure.panel_height_px * static_cast<double>(figure.panels.size());
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << px(width) << "\" height=\""
      << px(height) << "\" viewBox=\"0 0 " << px(width) << ' ' << px(height)
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << px(width / 2) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\" "
      << "font-weight=\"bold\">" << escape(figure.title) << "</text>\n";

  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    double x_lo = std::numeric_limits<double>::infinity();
    double x_hi = -x_lo;
    double y_lo = x_lo;
    double y_hi = -x_lo;
    for (const Series& s : panel.series) {
      if (s.x.size() != s.y.size()) {
        throw std::invalid_argument("render_svg: series '" + s.label + "' has " +
                                    std::to_string(s.x.size()) + " x and " +
                                    std::to_string(s.y.size()) + " y values");
      }
      if (s.y_low.size() != s.y_high.size() || (!s.y_low.empty() && s.y_low.size() != s.x.size())) {
        throw std::invalid_argument("render_svg: series '" + s.label +
                                    "': its bars (y_low, y_high) are not one per x");
      }
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || std::isinf(s.y[i])) {
          throw std::invalid_argument("render_svg: series '" + s.label + "' value " +
                                      std::to_string(i) + " is not finite");
        }
        x_lo = std::min(x_lo, s.x[i]);
        x_hi = std::max(x_hi, s.x[i]);
        const bool bar = !s.y_low.empty();
        for (const double v : {s.y[i], bar ? s.y_low[i] : s.y[i], bar ? s.y_high[i] : s.y[i]}) {
          if (!std::isfinite(v)) continue;
          y_lo = std::min(y_lo, v);
          y_hi = std::max(y_hi, v);
        }
      }
    }
    const bool has_data = std::isfinite(y_lo);
    if (!std::isfinite(x_lo)) {
      x_lo = 0.0;
      x_hi = 1.0;
    }
    if (!has_data) {
      y_lo = 0.0;
      y_hi = 1.0;
    }
    if (panel.y_min < panel.y_max) {
      y_lo = panel.y_min;
      y_hi = panel.y_max;
    } else if (panel.zero_in_view) {
      if (y_lo > 0.0 && y_lo < 0.5 * y_hi) y_lo = 0.0;
      if (y_hi < 0.0 && y_hi > 0.5 * y_lo) y_hi = 0.0;
    }
    const std::vector<double> x_ticks = nice_ticks(x_lo, x_hi, 8);
    const std::vector<double> y_ticks = nice_ticks(y_lo, y_hi, 6);
    const double x0 = x_ticks.front();
    const double x1 = x_ticks.back();
    const double y0 = y_ticks.front();
    const double y1 = y_ticks.back();

    const double top = kFigureTitle + figure.panel_height_px * static_cast<double>(p) + kPanelTop;
    const double bottom =
        kFigureTitle + figure.panel_height_px * static_cast<double>(p + 1) - kPanelBottom;
    const double left = kMarginLeft;
    const double right = width - kMarginRight;
    const auto sx = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
    const auto sy = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };

    svg << "<g>\n<text x=\"" << px((left + right) / 2) << "\" y=\"" << px(top - 10)
        << "\" text-anchor=\"middle\" font-size=\"13\">" << escape(panel.title) << "</text>\n";
    // Grid and ticks.
    const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
    const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
    for (const double t : x_ticks) {
      svg << "<line x1=\"" << px(sx(t)) << "\" y1=\"" << px(top) << "\" x2=\"" << px(sx(t))
          << "\" y2=\"" << px(bottom) << "\" stroke=\"#e4e4e4\"/>\n"
          << "<text x=\"" << px(sx(t)) << "\" y=\"" << px(bottom + 16)
          << "\" text-anchor=\"middle\">" << tick_label(t, x_step) << "</text>\n";
    }
    for (const double t : y_ticks) {
      svg << "<line x1=\"" << px(left) << "\" y1=\"" << px(sy(t)) << "\" x2=\"" << px(right)
          << "\" y2=\"" << px(sy(t)) << "\" stroke=\"#e4e4e4\"/>\n"
          << "<text x=\"" << px(left - 6) << "\" y=\"" << px(sy(t) + 4) << "\" text-anchor=\"end\">"
          << tick_label(t, y_step) << "</text>\n";
    }
    svg << "<rect x=\"" << px(left) << "\" y=\"" << px(top) << "\" width=\"" << px(right - left)
        << "\" height=\"" << px(bottom - top) << "\" fill=\"none\" stroke=\"#333\"/>\n"
        << "<text x=\"" << px((left + right) / 2) << "\" y=\"" << px(bottom + 36)
        << "\" text-anchor=\"middle\">" << escape(panel.x_label) << "</text>\n"
        << "<text x=\"" << px(left - 50) << "\" y=\"" << px((top + bottom) / 2)
        << "\" text-anchor=\"middle\" transform=\"rotate(-90 " << px(left - 50) << ' '
        << px((top + bottom) / 2) << ")\">" << escape(panel.y_label) << "</text>\n";
    // Data, clipped to the plot area.
    const std::string clip = "clip" + std::to_string(p);
    svg << "<clipPath id=\"" << clip << "\"><rect x=\"" << px(left) << "\" y=\"" << px(top)
        << "\" width=\"" << px(right - left) << "\" height=\"" << px(bottom - top)
        << "\"/></clipPath>\n";
    if (!has_data) {
      svg << "<text x=\"" << px((left + right) / 2) << "\" y=\"" << px((top + bottom) / 2)
          << "\" text-anchor=\"middle\" fill=\"#999\">no data</text>\n";
    }
    for (const Series& s : panel.series) {
      const std::string color = escape(s.color);
      for (std::size_t i = 0; i < s.y_low.size(); ++i) {
        if (!std::isfinite(s.y_low[i]) || !std::isfinite(s.y_high[i])) continue;
        const double x = sx(s.x[i]);
        svg << "<path clip-path=\"url(#" << clip << ")\" d=\"M" << px(x) << ' '
            << px(sy(s.y_low[i])) << " V" << px(sy(s.y_high[i])) << " M" << px(x - 4) << ' '
            << px(sy(s.y_low[i])) << " h8 M" << px(x - 4) << ' ' << px(sy(s.y_high[i]))
            << " h8\" stroke=\"" << color << "\" stroke-width=\"1.2\" fill=\"none\"/>\n";
      }
      // One polyline per run of points without a gap.
      for (std::size_t i = 0; i < s.x.size();) {
        if (std::isnan(s.y[i])) {
          ++i;
          continue;
        }
        svg << "<polyline clip-path=\"url(#" << clip << ")\" fill=\"none\" stroke=\"" << color
            << "\" stroke-width=\"" << px(s.width_px) << "\" stroke-linejoin=\"round\""
            << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
        for (const std::size_t first = i; i < s.x.size() && !std::isnan(s.y[i]); ++i) {
          svg << (i > first ? " " : "") << px(sx(s.x[i])) << ',' << px(sy(s.y[i]));
        }
        svg << "\"/>\n";
      }
      if (!s.markers) continue;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (std::isnan(s.y[i])) continue;
        svg << "<circle clip-path=\"url(#" << clip << ")\" cx=\"" << px(sx(s.x[i])) << "\" cy=\""
            << px(sy(s.y[i])) << "\" r=\"3.5\" fill=\"" << color << "\"/>\n";
      }
    }
    // Legend, top right inside the plot area, on a light backing so that
    // curves passing underneath do not hide it.
    double legend_y = top + 16;
    if (!panel.series.empty()) {
      svg << "<rect x=\"" << px(right - 256) << "\" y=\"" << px(top + 4)
          << "\" width=\"250\" height=\""
          << px(16.0 * static_cast<double>(panel.series.size()) + 4.0)
          << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#cccccc\"/>\n";
    }
    for (const Series& s : panel.series) {
      const double lx = right - 250;
      svg << "<line x1=\"" << px(lx) << "\" y1=\"" << px(legend_y - 4) << "\" x2=\"" << px(lx + 28)
          << "\" y2=\"" << px(legend_y - 4) << "\" stroke=\"" << escape(s.color)
          << "\" stroke-width=\"" << px(s.width_px + 0.4) << "\""
          << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
      if (s.markers) {
        svg << "<circle cx=\"" << px(lx + 14) << "\" cy=\"" << px(legend_y - 4)
            << "\" r=\"3.5\" fill=\"" << escape(s.color) << "\"/>\n";
      }
      svg << "<text x=\"" << px(lx + 34) << "\" y=\"" << px(legend_y) << "\">" << escape(s.label)
          << "</text>\n";
      legend_y += 16;
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace vdr::plot
