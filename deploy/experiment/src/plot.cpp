#include <vdr/experiment/plot.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vdr::experiment {
namespace {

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

std::string tick_label(double v, double step) {
  std::ostringstream out;
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  out.setf(std::ios::fixed);
  out.precision(std::max(0, decimals));
  out << (std::abs(v) < step * 1e-9 ? 0.0 : v);
  return out.str();
}

}  // namespace

std::vector<double> chart_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || target < 1) {
    throw std::invalid_argument("chart_ticks: non-finite range or target < 1");
  }
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = std::floor(lo / step + 1e-9) * step;
  const double last = std::ceil(hi / step - 1e-9) * step;
  for (double t = first; t <= last + step * 1e-9; t += step) ticks.push_back(t);
  return ticks;
}

std::string render_chart_svg(const Chart& chart) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : chart.series) {
    if (s.mean.size() != s.x.size() || s.min.size() != s.x.size() || s.max.size() != s.x.size()) {
      throw std::invalid_argument("render_chart_svg: series '" + s.label +
                                  "': x, mean, min and max differ in size");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i])) {
        throw std::invalid_argument("render_chart_svg: series '" + s.label + "': x not finite");
      }
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      for (const double v : {s.mean[i], s.min[i], s.max[i]}) {
        if (!std::isfinite(v)) continue;
        y_lo = std::min(y_lo, v);
        y_hi = std::max(y_hi, v);
      }
    }
  }
  const bool has_x = std::isfinite(x_lo);
  const bool has_y = std::isfinite(y_lo);
  if (!has_x) x_lo = 0.0, x_hi = 1.0;
  if (!has_y) y_lo = 0.0, y_hi = 1.0;
  // Zero in view when the data are all of one sign and near it: overshoots
  // and rates read against zero.
  if (y_lo > 0.0 && y_lo < 0.5 * y_hi) y_lo = 0.0;
  if (y_hi < 0.0 && y_hi > 0.5 * y_lo) y_hi = 0.0;
  const std::vector<double> xt = chart_ticks(x_lo, x_hi, 7);
  const std::vector<double> yt = chart_ticks(y_lo, y_hi, 6);
  const double x0 = xt.front(), x1 = xt.back(), y0 = yt.front(), y1 = yt.back();
  // The legend has a row of its own between the title and the plot, so that
  // it never hides a point.
  const double left = 72.0, right = 24.0, top = 64.0, bottom = 56.0;
  const double w = chart.width_px - left - right, h = chart.height_px - top - bottom;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * w; };
  const auto py = [&](double y) { return top + (1.0 - (y - y0) / (y1 - y0)) * h; };

  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(2);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << chart.width_px << "\" height=\""
      << chart.height_px << "\" viewBox=\"0 0 " << chart.width_px << ' ' << chart.height_px
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << chart.width_px / 2 << "\" y=\"24\" text-anchor=\"middle\" "
      << "font-size=\"15\">" << escape(chart.title) << "</text>\n";
  const double step_x = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double step_y = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (const double t : yt) {
    svg << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << py(t) << "\" y2=\""
        << py(t) << "\" stroke=\"" << (std::abs(t) < step_y * 1e-9 ? "#999" : "#e5e5e5")
        << "\"/>\n";
    svg << "<text x=\"" << left - 6 << "\" y=\"" << py(t) + 4 << "\" text-anchor=\"end\">"
        << tick_label(t, step_y) << "</text>\n";
  }
  for (const double t : xt) {
    svg << "<line x1=\"" << px(t) << "\" x2=\"" << px(t) << "\" y1=\"" << top << "\" y2=\""
        << top + h << "\" stroke=\"#e5e5e5\"/>\n";
    svg << "<text x=\"" << px(t) << "\" y=\"" << top + h + 18 << "\" text-anchor=\"middle\">"
        << tick_label(t, step_x) << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << h
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  svg << "<text x=\"" << left + w / 2 << "\" y=\"" << chart.height_px - 14
      << "\" text-anchor=\"middle\">" << escape(chart.x_label) << "</text>\n";
  svg << "<text transform=\"translate(18 " << top + h / 2 << ") rotate(-90)\" "
      << "text-anchor=\"middle\">" << escape(chart.y_label) << "</text>\n";
  if (!has_y) {
    svg << "<text x=\"" << left + w / 2 << "\" y=\"" << top + h / 2
        << "\" text-anchor=\"middle\" fill=\"#999\">no data</text>\n";
  }

  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const ChartSeries& s = chart.series[k];
    const std::string color = escape(s.color);
    // Bars, then the line through the means (broken at missing points), then markers.
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.min[i]) || !std::isfinite(s.max[i])) continue;
      const double x = px(s.x[i]);
      svg << "<path d=\"M" << x << ' ' << py(s.min[i]) << " V" << py(s.max[i]) << " M" << x - 4
          << ' ' << py(s.min[i]) << " h8 M" << x - 4 << ' ' << py(s.max[i]) << " h8\" stroke=\""
          << color << "\" stroke-width=\"1.2\" fill=\"none\"/>\n";
    }
    std::ostringstream path;
    path.setf(std::ios::fixed);
    path.precision(2);
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.mean[i])) {
        pen_down = false;
        continue;
      }
      path << (pen_down ? " L" : " M") << px(s.x[i]) << ' ' << py(s.mean[i]);
      pen_down = true;
    }
    if (!path.str().empty()) {
      svg << "<path d=\"" << path.str().substr(1) << "\" stroke=\"" << color
          << "\" stroke-width=\"2\" fill=\"none\"/>\n";
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.mean[i])) continue;
      svg << "<circle cx=\"" << px(s.x[i]) << "\" cy=\"" << py(s.mean[i]) << "\" r=\"3.5\" fill=\""
          << color << "\"/>\n";
    }
    const double lx = left + 140.0 * static_cast<double>(k), ly = 44.0;
    svg << "<line x1=\"" << lx << "\" x2=\"" << lx + 24 << "\" y1=\"" << ly << "\" y2=\"" << ly
        << "\" stroke=\"" << color << "\" stroke-width=\"2\"/>\n";
    svg << "<circle cx=\"" << lx + 12 << "\" cy=\"" << ly << "\" r=\"3.5\" fill=\"" << color
        << "\"/>\n";
    svg << "<text x=\"" << lx + 30 << "\" y=\"" << ly + 4 << "\">" << escape(s.label)
        << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace vdr::experiment
