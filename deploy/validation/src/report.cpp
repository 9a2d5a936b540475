#include <vdr/validation/report.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vdr::validation {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

const char* const kReferenceColor = "#222222";
const char* const kPaperColor = "#1f77b4";
const char* const kExactColor = "#d62728";

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string csv_number(double value) { return fmt("%.8g", value); }

std::string variant_title(const Variant& v) {
  return std::string(v.mode == force::DeformationMode::kPaper ? "paper (eq. 2)" : "exact") +
         (v.inertial ? ", m = 0.1 kg" : ", m = 0");
}

std::size_t variant_index(force::DeformationMode mode, bool inertial) {
  for (std::size_t v = 0; v < kVariantCount; ++v) {
    if (variants()[v].mode == mode && variants()[v].inertial == inertial) return v;
  }
  throw std::logic_error("variant_index: no such variant");
}

// The contact window with a margin, so the plots show the touch and the
// release rather than the free motion.
struct Window {
  double begin_s;
  double end_s;
  bool contains(double t) const { return t >= begin_s - 1e-12 && t <= end_s + 1e-12; }
};

Window plot_window(const ExperimentResult& r) {
  const double span = r.contact_end_s - r.contact_begin_s;
  const double margin = std::max(0.1 * span, 5.0 * r.config.step_s);
  return {std::max(0.0, r.contact_begin_s - margin),
          std::min(r.config.duration_s, r.contact_end_s + margin)};
}

plot::Panel panel(std::string title, std::string x_label, std::string y_label) {
  plot::Panel p;
  p.title = std::move(title);
  p.x_label = std::move(x_label);
  p.y_label = std::move(y_label);
  return p;
}

template <typename Fn>
plot::Series series(const ExperimentResult& r, const Window& w, std::string label,
                    std::string color, bool dashed, Fn value) {
  plot::Series s;
  s.label = std::move(label);
  s.color = std::move(color);
  s.dashed = dashed;
  for (const Sample& sample : r.samples) {
    if (!w.contains(sample.time_s)) continue;
    s.x.push_back(sample.time_s);
    s.y.push_back(value(sample));
  }
  return s;
}

plot::Figure force_figure(const ExperimentResult& r, bool total) {
  const Window w = plot_window(r);
  const std::size_t paper = variant_index(force::DeformationMode::kPaper, true);
  const std::size_t exact = variant_index(force::DeformationMode::kExact, true);
  const auto pick = [total](const VirtualForce& f) {
    return total ? f.total_force_n : f.normal_force_n;
  };
  const auto reference = [total](const Sample& s) {
    return total ? s.reference_total_n : s.reference_normal_n;
  };
  plot::Figure figure;
  figure.title = total ? "Fig. 8: contact force including friction, F = f / cos θ"
                       : "Fig. 7: contact force without friction, f";
  plot::Panel forces = panel(total ? "total force F, virtual (m = 0.1 kg) and reference"
                                   : "normal force f, virtual (m = 0.1 kg) and reference (IMPACT)",
                             "time (s)", total ? "F (N)" : "f (N)");
  forces.series.push_back(
      series(r, w, "reference (ADAMS-style IMPACT)", kReferenceColor, false, reference));
  forces.series.back().width_px = 3.0;
  forces.series.push_back(series(r, w, "virtual, paper mode (eq. 2)", kPaperColor, false,
                                 [&](const Sample& s) { return pick(s.virtual_force[paper]); }));
  forces.series.push_back(series(r, w, "virtual, exact mode", kExactColor, true,
                                 [&](const Sample& s) { return pick(s.virtual_force[exact]); }));
  if (total) {
    // For scale: how much the friction adds to the normal force of Fig. 7.
    forces.series.push_back(series(r, w, "reference normal force f (Fig. 7)", "#999999", true,
                                   [](const Sample& s) { return s.reference_normal_n; }));
    forces.series.back().width_px = 1.0;
  }
  plot::Panel errors = panel("error, virtual − reference (contact samples; 0 outside)", "time (s)",
                             total ? "F error (N)" : "f error (N)");
  const char* const colors[kVariantCount] = {kPaperColor, "#7fb2dd", kExactColor, "#f0a0a0"};
  for (std::size_t v = 0; v < kVariantCount; ++v) {
    errors.series.push_back(series(r, w, variant_title(variants()[v]), colors[v],
                                   !variants()[v].inertial, [&](const Sample& s) {
                                     return s.contact ? pick(s.virtual_force[v]) - reference(s)
                                                      : 0.0;
                                   }));
  }
  figure.panels.push_back(std::move(forces));
  figure.panels.push_back(std::move(errors));
  return figure;
}

std::string verdict(bool passed) { return passed ? "pass" : "**FAIL**"; }

}  // namespace

std::string samples_csv(const ExperimentResult& r) {
  std::ostringstream out;
  out << "time_s,mcp_rad,pip_rad,dip_rad,contact,x_exact_m,x_paper_m,xdot_exact_mps,"
         "xdot_fd_mps,theta_exact_rad,f_ref_n,F_ref_n";
  for (const Variant& v : variants()) {
    out << ",x_" << v.label << "_m,xdot_" << v.label << "_mps,f_" << v.label << "_n,F_" << v.label
        << "_n";
  }
  out << '\n';
  for (const Sample& s : r.samples) {
    out << csv_number(s.time_s) << ',' << csv_number(s.mcp_rad) << ',' << csv_number(s.pip_rad)
        << ',' << csv_number(s.dip_rad) << ',' << (s.contact ? 1 : 0) << ','
        << csv_number(s.depth_exact_m) << ',' << csv_number(s.depth_paper_m) << ','
        << csv_number(s.depth_rate_mps) << ',' << csv_number(s.depth_rate_fd_mps) << ','
        << csv_number(s.theta_exact_rad) << ',' << csv_number(s.reference_normal_n) << ','
        << csv_number(s.reference_total_n);
    for (const VirtualForce& f : s.virtual_force) {
      out << ',' << csv_number(f.x_m) << ',' << csv_number(f.xdot_mps) << ','
          << csv_number(f.normal_force_n) << ',' << csv_number(f.total_force_n);
    }
    out << '\n';
  }
  return out.str();
}

std::string summary_markdown(const ExperimentResult& r) {
  const ExperimentConfig& c = r.config;
  const Eigen::Vector3d centre_mm = r.T_world_object.translation() * 1e3;
  const Eigen::Vector3d a = r.approach_world;
  std::ostringstream out;
  out << "# Force validation (paper section 7.1): summary\n\n"
      << "| quantity | value |\n|---|---|\n"
      << "| sampling step t | " << fmt("%g", c.step_s) << " s, " << r.samples.size()
      << " samples |\n"
      << "| trajectory | " << c.finger << " MCP " << fmt("%.3f", c.mcp_rest_rad) << " → "
      << fmt("%.3f", c.mcp_peak_rad) << " rad, PIP " << fmt("%.3f", c.pip_rest_rad) << " → "
      << fmt("%.3f", c.pip_peak_rad)
      << " rad (DIP = 0.8 PIP) and back, raised cosine over T = " << fmt("%g", c.duration_s)
      << " s |\n"
      << "| sphere | R_o = D_o = " << fmt("%g", r.object_radius_m * 1e3) << " mm, centre ("
      << fmt("%.3f", centre_mm.x()) << ", " << fmt("%.3f", centre_mm.y()) << ", "
      << fmt("%.3f", centre_mm.z()) << ") mm in the palm frame |\n"
      << "| approach at the peak (palm frame) | (" << fmt("%.4f", a.x()) << ", "
      << fmt("%.4f", a.y()) << ", " << fmt("%.4f", a.z()) << "); object +x tilted "
      << fmt("%g", c.paper_axis_tilt_rad * kDeg) << "° from it |\n"
      << "| contact | " << r.contact_samples << " samples, " << fmt("%.2f", r.contact_begin_s)
      << " s to " << fmt("%.2f", r.contact_end_s) << " s |\n"
      << "| peak penetration | " << fmt("%.4f", r.peak_depth_m * 1e3) << " mm at "
      << fmt("%.2f", r.peak_depth_time_s) << " s |\n"
      << "| largest penetration rate | " << fmt("%.3f", r.max_approach_speed_mps * 1e3)
      << " mm/s |\n"
      << "| peak reference force f | " << fmt("%.3f", r.peak_reference_normal_n) << " N |\n"
      << "| friction angle θ (exact) | up to " << fmt("%.2f", r.max_theta_exact_rad * kDeg)
      << "° (cone: atan μ = " << fmt("%.2f", std::atan(c.force.mu) * kDeg) << "°) |\n"
      << "| reference law | IMPACT, k = " << fmt("%g", c.impact.stiffness_n_per_m)
      << " N/m, e = " << fmt("%g", c.impact.exponent)
      << ", c_max = " << fmt("%g", c.impact.max_damping_n_s_per_m)
      << " N·s/m, d_max = " << fmt("%g", c.impact.full_damping_depth_m * 1e3) << " mm |\n"
      << "| virtual law | eq. (1)-(6), m = " << fmt("%g", c.force.mass_kg)
      << " kg or 0, b = " << fmt("%g", c.force.damping_n_s_per_m)
      << " N·s/m, k = " << fmt("%g", c.force.stiffness_n_per_m)
      << " N/m, R_f = " << fmt("%g", c.force.fingertip_radius_m * 1e3)
      << " mm, μ = " << fmt("%g", c.force.mu) << " |\n"
      << "| Jacobian check | max ‖J q̇ − ṗ_fd‖ = " << fmt("%.2e", r.max_jacobian_check_error_mps)
      << " m/s; max \\|ẋ − ẋ_fd\\| = " << fmt("%.2e", r.max_rate_check_error_mps) << " m/s |\n"
      << "| reference outside contact | max " << fmt("%g", r.max_reference_outside_contact_n)
      << " N |\n\n";

  out << "| mode | m (kg) | contact samples | largest \\|x − x_exact\\| (mm) "
         "| mean \\|f error\\| (N) | largest \\|f error\\| (N) at t (s) "
         "| mean \\|F error\\| (N) | largest \\|F error\\| (N) "
         "| bar on the means |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const VariantSummary& s : r.summaries) {
    const bool paper = s.variant.mode == force::DeformationMode::kPaper;
    out << "| " << mode_name(s.variant.mode) << " | "
        << (s.variant.inertial ? fmt("%g", c.force.mass_kg) : std::string("0")) << " | "
        << s.normal.samples << " | " << fmt("%.2e", s.max_depth_error_m * 1e3) << " | "
        << fmt("%.4f", s.normal.mean_abs_n) << " | " << fmt("%.4f", s.normal.max_abs_n) << " at "
        << fmt("%.2f", s.normal.max_abs_time_s) << " | " << fmt("%.4f", s.total.mean_abs_n) << " | "
        << fmt("%.4f", s.total.max_abs_n) << " | "
        << (paper ? "< " + fmt("%g", kPaperModeMeanBarN) : "≤ " + fmt("%g", kExactModeMeanBarN))
        << " N |\n";
  }
  out << "\n| bar | value (N) | limit (N) | verdict |\n|---|---|---|---|\n";
  for (const Bar& bar : evaluate_bars(r)) {
    std::string what = bar.what;
    for (std::size_t pos = what.find('|'); pos != std::string::npos;
         pos = what.find('|', pos + 2)) {
      what.replace(pos, 1, "\\|");
    }
    out << "| " << what << " | " << fmt("%.4f", bar.value_n) << " | "
        << (bar.inclusive ? "≤ " : "< ") << fmt("%g", bar.limit_n) << " | " << verdict(bar.passed)
        << " |\n";
  }
  return out.str();
}

plot::Figure normal_force_figure(const ExperimentResult& result) {
  return force_figure(result, false);
}

plot::Figure total_force_figure(const ExperimentResult& result) {
  return force_figure(result, true);
}

plot::Figure trajectory_figure(const ExperimentResult& r) {
  const Window w{0.0, r.config.duration_s};
  plot::Figure figure;
  figure.title = "Experiment: " + r.config.finger + " finger presses on the 10 mm sphere";
  figure.panel_height_px = 250.0;
  plot::Panel joints =
      panel("joint angles (abduction 0; DIP = 0.8 PIP)", "time (s)", "angle (rad)");
  joints.series.push_back(
      series(r, w, "MCP", "#2ca02c", false, [](const Sample& s) { return s.mcp_rad; }));
  joints.series.push_back(
      series(r, w, "PIP", "#9467bd", false, [](const Sample& s) { return s.pip_rad; }));
  joints.series.push_back(
      series(r, w, "DIP", "#8c564b", true, [](const Sample& s) { return s.dip_rad; }));
  plot::Panel depth = panel("penetration (negative: clearance)", "time (s)", "x (mm)");
  depth.series.push_back(series(r, w, "exact, R_f + R_o − |c_tip − c_o|", kReferenceColor, false,
                                [](const Sample& s) { return s.depth_exact_m * 1e3; }));
  depth.series.push_back(series(r, w, "eq. (2), R_f + D_o − T_x", kPaperColor, true,
                                [](const Sample& s) { return s.depth_paper_m * 1e3; }));
  plot::Panel rate =
      panel("penetration rate: exact (Jacobian) and the virtual model's backward difference",
            "time (s)", "ẋ (mm/s)");
  rate.series.push_back(series(r, w, "exact, −n·(J q̇)", kReferenceColor, false,
                               [](const Sample& s) { return s.depth_rate_mps * 1e3; }));
  const std::size_t exact = variant_index(force::DeformationMode::kExact, true);
  rate.series.push_back(series(
      r, Window{r.contact_begin_s, r.contact_end_s}, "virtual, eq. (5), exact mode", kExactColor,
      true, [exact](const Sample& s) { return s.virtual_force[exact].xdot_mps * 1e3; }));
  figure.panels.push_back(std::move(joints));
  figure.panels.push_back(std::move(depth));
  figure.panels.push_back(std::move(rate));
  return figure;
}

std::vector<Variation> sensitivity_variations(const ExperimentConfig& baseline) {
  std::vector<Variation> out;
  const auto add = [&out, &baseline](std::string name, std::string options, auto change) {
    Variation v{std::move(name), std::move(options), baseline};
    change(v.config);
    out.push_back(std::move(v));
  };
  add("baseline", "", [](ExperimentConfig&) {});
  add("reference d_max = 0.1 mm", "--d-max 0.1",
      [](ExperimentConfig& c) { c.impact.full_damping_depth_m = 1e-4; });
  for (const double tilt_deg : {2.0, 5.0, 10.0}) {
    add("object +x " + fmt("%g", tilt_deg) + "° off the approach", "--tilt " + fmt("%g", tilt_deg),
        [tilt_deg](ExperimentConfig& c) { c.paper_axis_tilt_rad = tilt_deg / kDeg; });
  }
  for (const double duration_s : {4.0, 3.0, 2.0, 1.0}) {
    add("faster: T = " + fmt("%g", duration_s) + " s", "--duration " + fmt("%g", duration_s),
        [duration_s](ExperimentConfig& c) { c.duration_s = duration_s; });
  }
  for (const double depth_mm : {1.0, 2.0}) {
    add("peak penetration " + fmt("%g", depth_mm) + " mm",
        "--peak-penetration " + fmt("%g", depth_mm),
        [depth_mm](ExperimentConfig& c) { c.peak_penetration_m = depth_mm * 1e-3; });
  }
  for (const double step_s : {0.005, 0.02}) {
    add("step t = " + fmt("%g", step_s) + " s", "--step " + fmt("%g", step_s),
        [step_s](ExperimentConfig& c) { c.step_s = step_s; });
  }
  return out;
}

std::string sensitivity_markdown(const std::vector<std::pair<Variation, ExperimentResult>>& runs) {
  std::ostringstream out;
  out << "| variation | options | contact samples | largest \\|ẋ\\| (mm/s) "
         "| paper: mean / largest \\|f error\\| (N) | paper: mean \\|F error\\| (N) "
         "| exact: mean / largest \\|f error\\| (N) | exact: mean \\|F error\\| (N) | bars met |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  const std::size_t paper = variant_index(force::DeformationMode::kPaper, true);
  const std::size_t exact = variant_index(force::DeformationMode::kExact, true);
  for (const auto& [variation, r] : runs) {
    const std::vector<Bar> bars = evaluate_bars(r);
    std::size_t met = 0;
    for (const Bar& bar : bars) met += bar.passed ? 1 : 0;
    out << "| " << variation.name << " | "
        << (variation.options.empty() ? "" : "`" + variation.options + "`") << " | "
        << r.contact_samples << " | " << fmt("%.2f", r.max_approach_speed_mps * 1e3) << " | "
        << fmt("%.4f", r.summaries[paper].normal.mean_abs_n) << " / "
        << fmt("%.3f", r.summaries[paper].normal.max_abs_n) << " | "
        << fmt("%.4f", r.summaries[paper].total.mean_abs_n) << " | "
        << fmt("%.4f", r.summaries[exact].normal.mean_abs_n) << " / "
        << fmt("%.3f", r.summaries[exact].normal.max_abs_n) << " | "
        << fmt("%.4f", r.summaries[exact].total.mean_abs_n) << " | " << met << " / " << bars.size()
        << " |\n";
  }
  return out.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << text;
  file.close();
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace vdr::validation
