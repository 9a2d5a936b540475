#include <vdr/validation/mujoco_validation.hpp>

#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/robot/press_sim.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace vdr::validation {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

struct Accumulator {
  double sum_abs{0.0};
  double sum_sq{0.0};
  ErrorStats stats;
  void add(double error_n, double time_s) {
    const double e = std::abs(error_n);
    ++stats.samples;
    sum_abs += e;
    sum_sq += e * e;
    if (e > stats.max_abs_n) {
      stats.max_abs_n = e;
      stats.max_abs_time_s = time_s;
    }
  }
  ErrorStats finish() const {
    ErrorStats out = stats;
    if (out.samples > 0) {
      out.mean_abs_n = sum_abs / static_cast<double>(out.samples);
      out.rms_n = std::sqrt(sum_sq / static_cast<double>(out.samples));
    }
    return out;
  }
};

std::size_t variant_of(force::DeformationMode mode) {
  for (std::size_t v = 0; v < kVariantCount; ++v) {
    if (variants()[v].mode == mode && variants()[v].inertial) return v;
  }
  return 0;
}

int q_index_of(const model::Model& hand, const std::string& joint) {
  const int j = hand.joint_index(joint);
  if (j < 0 || hand.joints()[static_cast<std::size_t>(j)].q_index < 0) {
    throw ValidationError(hand.source() + ": no actuated joint '" + joint + "'");
  }
  return hand.joints()[static_cast<std::size_t>(j)].q_index;
}

}  // namespace

MujocoResult run_mujoco_validation(const ExperimentConfig& config, const MujocoConfig& mujoco,
                                   const std::function<void(const std::string&)>& progress) {
  const auto report = [&progress](const std::string& line) {
    if (progress) progress(line);
  };
  const auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finite_positive(mujoco.timestep_s) || mujoco.timestep_s > config.step_s) {
    throw ValidationError("MuJoCo validation config: timestep_s must be > 0 and at most step_s (" +
                          fmt("%g", config.step_s) + " s), got " + fmt("%g", mujoco.timestep_s));
  }
  const double per_sample = config.step_s / mujoco.timestep_s;
  if (std::abs(per_sample - std::round(per_sample)) > 1e-9 * per_sample) {
    throw ValidationError("MuJoCo validation config: step_s (" + fmt("%g", config.step_s) +
                          " s) must be a whole number of MuJoCo steps of " +
                          fmt("%g", mujoco.timestep_s) + " s");
  }
  for (const auto& [name, value] : {std::pair{"stiffness_n_per_m", mujoco.stiffness_n_per_m},
                                    std::pair{"damping_n_s_per_m", mujoco.damping_n_s_per_m}}) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      throw ValidationError(std::string("MuJoCo validation config: ") + name +
                            " must be >= 0 (0: the force parameters'), got " + fmt("%g", value));
    }
  }
  if (!(std::isfinite(mujoco.contact_inertia_kg) && mujoco.contact_inertia_kg >= 0.0)) {
    throw ValidationError("MuJoCo validation config: contact_inertia_kg must be >= 0, got " +
                          fmt("%g", mujoco.contact_inertia_kg));
  }

  MujocoResult result;
  result.mujoco = mujoco;
  result.force = run_force_validation(config, progress);
  const ExperimentResult& f = result.force;

  // The same hand, finger, joints and trajectory as run_force_validation.
  const model::Model hand = model::Model::from_urdf_file(config.hand_urdf);
  const model::Model object = model::Model::from_urdf_file(config.object_urdf);
  const model::HandDescription description = model::find_hand_description(hand);
  const model::Fingertip* tip = description.fingertip_of_finger(config.finger);
  if (tip == nullptr) throw ValidationError("no fingertip of finger '" + config.finger + "'");
  const int tip_index = hand.link_index(tip->link);
  const int mcp_q =
      q_index_of(hand, config.mcp_joint.empty() ? config.finger + "_mcp" : config.mcp_joint);
  const int pip_q =
      q_index_of(hand, config.pip_joint.empty() ? config.finger + "_pip" : config.pip_joint);
  Eigen::VectorXd q_rest = Eigen::VectorXd::Zero(hand.num_positions());
  Eigen::VectorXd q_peak = q_rest;
  q_rest[mcp_q] = config.mcp_rest_rad;
  q_rest[pip_q] = config.pip_rest_rad;
  q_peak[mcp_q] = config.mcp_peak_rad;
  q_peak[pip_q] = config.pip_peak_rad;
  const FlexTrajectory trajectory(q_rest, q_peak, config.duration_s);
  const double T = config.duration_s;
  const auto acceleration = [&](double t) -> Eigen::VectorXd {
    return (q_peak - q_rest) * (2.0 * kPi * kPi / (T * T) * std::cos(2.0 * kPi * t / T));
  };

  robot::PressParameters p;
  p.timestep_s = mujoco.timestep_s;
  p.stiffness_n_per_m =
      mujoco.stiffness_n_per_m > 0.0 ? mujoco.stiffness_n_per_m : config.force.stiffness_n_per_m;
  p.damping_n_s_per_m =
      mujoco.damping_n_s_per_m > 0.0 ? mujoco.damping_n_s_per_m : config.force.damping_n_s_per_m;
  p.contact_inertia_kg = mujoco.contact_inertia_kg;
  p.tracking_frequency_rad_s = mujoco.tracking_frequency_rad_s;
  const auto start = std::chrono::steady_clock::now();
  robot::PressSim sim(hand, tip->link, object, f.T_world_object, q_rest, p);
  result.impedance = sim.contact_impedance();
  result.diag_approx = sim.contact_diag_approx();
  result.solref_stiffness = sim.contact_solref_stiffness();
  result.solref_damping = sim.contact_solref_damping();
  report("MuJoCo: contact impedance " + fmt("%.6f", result.impedance) + " (row inverse inertia " +
         fmt("%.4g", result.diag_approx) + " 1/kg), step " + fmt("%g", mujoco.timestep_s) + " s");

  kinematics::Workspace ws(hand);
  const double k = p.stiffness_n_per_m;
  const double b = p.damping_n_s_per_m;
  Accumulator to_reference, to_reference_after, to_paper, to_exact, to_law;
  const std::size_t paper = variant_of(force::DeformationMode::kPaper);
  const std::size_t exact = variant_of(force::DeformationMode::kExact);
  bool first_contact_seen = false;
  const int total_steps = static_cast<int>(std::llround(T / mujoco.timestep_s));
  int step = 0;
  for (const Sample& s : f.samples) {
    // Advance MuJoCo to this sample's instant, the joints' reference set at
    // the start of every step.
    const int target_step = static_cast<int>(std::llround(s.time_s / mujoco.timestep_s));
    while (step < target_step && step < total_steps) {
      const double t = step * mujoco.timestep_s;
      sim.set_joint_reference(trajectory.position(t), trajectory.velocity(t), acceleration(t));
      sim.step();
      ++step;
    }
    sim.set_joint_reference(trajectory.position(s.time_s), trajectory.velocity(s.time_s),
                            acceleration(s.time_s));
    const robot::PressContact c = sim.contact();
    MujocoSample m;
    m.time_s = s.time_s;
    m.contact = c.active;
    if (c.active) {
      m.depth_m = c.depth_m;
      m.depth_rate_mps = c.depth_rate_mps;
      m.normal_force_n = c.normal_force_n;
      m.inertial_force_n = c.inertial_force_n;
      result.law_stiffness_n_per_m = c.law_stiffness_n_per_m;
      result.law_damping_n_s_per_m = c.law_damping_n_s_per_m;
      result.law_inertia_kg = c.law_inertia_kg;
      ++result.contact_samples;
    }
    kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(),
                                   trajectory.position(s.time_s), ws);
    m.tip_error_m = (sim.tip_centre_world() -
                     ws.T_world_link[static_cast<std::size_t>(tip_index)].translation())
                        .norm();
    result.max_tip_error_m = std::max(result.max_tip_error_m, m.tip_error_m);
    result.peak_normal_force_n = std::max(result.peak_normal_force_n, m.normal_force_n);
    result.max_inertial_force_n =
        std::max(result.max_inertial_force_n, std::abs(m.inertial_force_n));
    if (s.contact || m.contact) {
      ++result.compared_samples;
      to_reference.add(m.normal_force_n - s.reference_normal_n, s.time_s);
      if (first_contact_seen)
        to_reference_after.add(m.normal_force_n - s.reference_normal_n, s.time_s);
      first_contact_seen = true;
      to_paper.add(m.normal_force_n - s.virtual_force[paper].normal_force_n, s.time_s);
      to_exact.add(m.normal_force_n - s.virtual_force[exact].normal_force_n, s.time_s);
      const double law = m.contact ? std::max(0.0, k * m.depth_m + b * m.depth_rate_mps) : 0.0;
      to_law.add(m.normal_force_n - law, s.time_s);
      const double exact_depth = std::max(0.0, s.depth_exact_m);
      result.max_depth_error_m =
          std::max(result.max_depth_error_m, std::abs(m.depth_m - exact_depth));
      if (s.contact && m.contact) {
        result.max_rate_error_mps =
            std::max(result.max_rate_error_mps, std::abs(m.depth_rate_mps - s.depth_rate_mps));
      }
    }
    result.samples.push_back(m);
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.vs_reference = to_reference.finish();
  result.vs_reference_after = to_reference_after.finish();
  result.vs_paper = to_paper.finish();
  result.vs_exact = to_exact.finish();
  result.vs_own_law = to_law.finish();
  report("MuJoCo: contact over " + std::to_string(result.contact_samples) +
         " samples; mean |f - f_ref| " + fmt("%.4f", result.vs_reference.mean_abs_n) + " N");
  return result;
}

bool mujoco_bar_met(const MujocoResult& r) {
  return r.vs_reference.samples > 0 && r.vs_reference.mean_abs_n <= kMujocoMeanBarN;
}

std::vector<MujocoVariation> mujoco_sensitivity_variations(const ExperimentConfig& baseline,
                                                           const MujocoConfig& mujoco) {
  std::vector<MujocoVariation> out;
  const auto add = [&](std::string name, std::string options, auto change) {
    MujocoVariation v{std::move(name), std::move(options), baseline, mujoco};
    change(v.config, v.mujoco);
    out.push_back(std::move(v));
  };
  add("baseline", "", [](ExperimentConfig&, MujocoConfig&) {});
  for (const double step_ms : {0.5, 2.0}) {
    add("MuJoCo step " + fmt("%g", step_ms) + " ms", "--mujoco-step " + fmt("%g", step_ms),
        [step_ms](ExperimentConfig&, MujocoConfig& m) { m.timestep_s = step_ms * 1e-3; });
  }
  for (const double inertia_kg : {0.1, 1.0}) {
    add("1/R = " + fmt("%g", inertia_kg) + " kg", "--mujoco-inertia " + fmt("%g", inertia_kg),
        [inertia_kg](ExperimentConfig&, MujocoConfig& m) { m.contact_inertia_kg = inertia_kg; });
  }
  for (const double d_max_mm : {1e-5, 0.1}) {
    add("IMPACT d_max = " + fmt("%g", d_max_mm) + " mm", "--d-max " + fmt("%g", d_max_mm),
        [d_max_mm](ExperimentConfig& c, MujocoConfig&) {
          c.impact.full_damping_depth_m = d_max_mm * 1e-3;
        });
  }
  for (const double duration_s : {2.0, 1.0}) {
    add("faster: T = " + fmt("%g", duration_s) + " s", "--duration " + fmt("%g", duration_s),
        [duration_s](ExperimentConfig& c, MujocoConfig&) { c.duration_s = duration_s; });
  }
  add("object +x 5° off the approach", "--tilt 5",
      [](ExperimentConfig& c, MujocoConfig&) { c.paper_axis_tilt_rad = 5.0 * kPi / 180.0; });
  add("peak penetration 2 mm", "--peak-penetration 2",
      [](ExperimentConfig& c, MujocoConfig&) { c.peak_penetration_m = 2e-3; });
  return out;
}

std::string mujoco_sensitivity_markdown(
    const std::vector<std::pair<MujocoVariation, MujocoResult>>& runs) {
  std::ostringstream out;
  out << "| variation | options | mean / RMS / largest \\|MuJoCo − f_ref\\| (N) | largest after "
         "the "
         "first sample (N) | largest \\|f − (k x + b ẋ)\\| (N) | mean \\|MuJoCo − virtual, "
         "paper\\| (N) | bar |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [v, r] : runs) {
    out << "| " << v.name << " | `--mujoco" << (v.options.empty() ? "" : " " + v.options) << "` | "
        << fmt("%.4f", r.vs_reference.mean_abs_n) << " / " << fmt("%.4f", r.vs_reference.rms_n)
        << " / " << fmt("%.3f", r.vs_reference.max_abs_n) << " | "
        << fmt("%.3f", r.vs_reference_after.max_abs_n) << " | "
        << fmt("%.3f", r.vs_own_law.max_abs_n) << " | " << fmt("%.4f", r.vs_paper.mean_abs_n)
        << " | " << (mujoco_bar_met(r) ? "pass" : "fail") << " |\n";
  }
  return out.str();
}

std::string mujoco_samples_csv(const MujocoResult& r) {
  std::ostringstream out;
  out << "time_s,contact_exact,contact_mujoco,x_exact_m,x_mujoco_m,xdot_exact_mps,"
         "xdot_mujoco_mps,f_ref_n,f_paper_m_n,f_exact_m_n,f_mujoco_n,f_mujoco_inertial_n,"
         "tip_error_m\n";
  const std::size_t paper = variant_of(force::DeformationMode::kPaper);
  const std::size_t exact = variant_of(force::DeformationMode::kExact);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const Sample& s = r.force.samples[i];
    const MujocoSample& m = r.samples[i];
    out << fmt("%.8g", s.time_s) << ',' << (s.contact ? 1 : 0) << ',' << (m.contact ? 1 : 0) << ','
        << fmt("%.8g", s.depth_exact_m) << ',' << fmt("%.8g", m.depth_m) << ','
        << fmt("%.8g", s.depth_rate_mps) << ',' << fmt("%.8g", m.depth_rate_mps) << ','
        << fmt("%.8g", s.reference_normal_n) << ','
        << fmt("%.8g", s.virtual_force[paper].normal_force_n) << ','
        << fmt("%.8g", s.virtual_force[exact].normal_force_n) << ','
        << fmt("%.8g", m.normal_force_n) << ',' << fmt("%.8g", m.inertial_force_n) << ','
        << fmt("%.8g", m.tip_error_m) << '\n';
  }
  return out.str();
}

std::string mujoco_summary_markdown(const MujocoResult& r) {
  const double peak = r.force.peak_reference_normal_n;
  std::ostringstream out;
  out << "# Force validation: MuJoCo reference\n\n"
      << "MuJoCo step " << fmt("%g", r.mujoco.timestep_s) << " s, samples every "
      << fmt("%g", r.force.config.step_s) << " s; contact solref = ("
      << fmt("%.6g", -r.solref_stiffness) << ", " << fmt("%.6g", -r.solref_damping)
      << "), constant impedance " << fmt("%.6f", r.impedance) << " (row inverse inertia "
      << fmt("%.5g", r.diag_approx) << " 1/kg); joint tracking "
      << fmt("%g", r.mujoco.tracking_frequency_rad_s) << " rad/s.\n\n"
      << "| check | value |\n|---|---|\n"
      << "| law read back from MuJoCo's constraint row: K I / R, B / R, 1 / R | "
      << fmt("%.6g", r.law_stiffness_n_per_m) << " N/m, " << fmt("%.6g", r.law_damping_n_s_per_m)
      << " N s/m, " << fmt("%.6g", r.law_inertia_kg) << " kg |\n"
      << "| contact samples, exact geometry / MuJoCo / compared (either) | "
      << r.force.contact_samples << " / " << r.contact_samples << " / " << r.compared_samples
      << " |\n"
      << "| largest tip-centre difference, MuJoCo − vdr kinematics | "
      << fmt("%.3g", r.max_tip_error_m * 1e6) << " µm |\n"
      << "| largest \\|x_MuJoCo − δ\\| / \\|ẋ_MuJoCo − δ̇\\| | "
      << fmt("%.3g", r.max_depth_error_m * 1e6) << " µm / "
      << fmt("%.3g", r.max_rate_error_mps * 1e6) << " µm/s |\n"
      << "| largest inertial part (1/R) ẍ of MuJoCo's force | "
      << fmt("%.3g", r.max_inertial_force_n) << " N |\n"
      << "| peak force, MuJoCo / reference | " << fmt("%.3f", r.peak_normal_force_n) << " / "
      << fmt("%.3f", peak) << " N |\n\n";
  out << "| MuJoCo f against | samples | mean \\|error\\| (N) | RMS (N) | RMS / peak | largest "
         "\\|error\\| (N) at t |\n|---|---|---|---|---|---|\n";
  const auto row = [&](const char* name, const ErrorStats& e) {
    out << "| " << name << " | " << e.samples << " | " << fmt("%.4f", e.mean_abs_n) << " | "
        << fmt("%.4f", e.rms_n) << " | " << fmt("%.2f", 100.0 * e.rms_n / peak) << " % | "
        << fmt("%.3f", e.max_abs_n) << " at " << fmt("%.2f", e.max_abs_time_s) << " s |\n";
  };
  row("IMPACT reference f_ref", r.vs_reference);
  row("IMPACT reference, first contact sample left out", r.vs_reference_after);
  row("virtual f, paper mode (m = 0.1 kg)", r.vs_paper);
  row("virtual f, exact mode (m = 0.1 kg)", r.vs_exact);
  row("its own law k x + b ẋ on its own x, ẋ", r.vs_own_law);
  out << "\nBar: mean |MuJoCo f − f_ref| ≤ " << fmt("%.2f", kMujocoMeanBarN)
      << " N: " << (mujoco_bar_met(r) ? "pass" : "FAIL") << " ("
      << fmt("%.4f", r.vs_reference.mean_abs_n) << " N).\n";
  return out.str();
}

plot::Figure mujoco_force_figure(const MujocoResult& r) {
  const ExperimentResult& f = r.force;
  const double span = f.contact_end_s - f.contact_begin_s;
  const double margin = std::max(0.1 * span, 5.0 * f.config.step_s);
  const double begin = std::max(0.0, f.contact_begin_s - margin);
  const double end = std::min(f.config.duration_s, f.contact_end_s + margin);
  const std::size_t paper = variant_of(force::DeformationMode::kPaper);
  const auto named = [](const char* label, const char* color) {
    plot::Series s;
    s.label = label;
    s.color = color;
    return s;
  };
  plot::Series reference = named("reference (ADAMS-style IMPACT)", "#222222");
  reference.width_px = 3.0;
  plot::Series mj = named("MuJoCo, solref = (−k, −b), mj_contactForce", "#2ca02c");
  plot::Series virt = named("virtual, paper mode (eq. 2), m = 0.1 kg", "#1f77b4");
  virt.dashed = true;
  plot::Series e_ref = named("MuJoCo − reference", "#2ca02c");
  plot::Series e_virt = named("MuJoCo − virtual (paper mode)", "#1f77b4");
  e_virt.dashed = true;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const Sample& s = f.samples[i];
    const MujocoSample& m = r.samples[i];
    if (s.time_s < begin - 1e-12 || s.time_s > end + 1e-12) continue;
    for (plot::Series* series : {&reference, &mj, &virt, &e_ref, &e_virt}) {
      series->x.push_back(s.time_s);
    }
    reference.y.push_back(s.reference_normal_n);
    mj.y.push_back(m.normal_force_n);
    virt.y.push_back(s.virtual_force[paper].normal_force_n);
    e_ref.y.push_back(m.normal_force_n - s.reference_normal_n);
    e_virt.y.push_back(m.normal_force_n - s.virtual_force[paper].normal_force_n);
  }
  plot::Figure figure;
  figure.title = "Fig. 7 with MuJoCo as a second reference: normal force f, no friction";
  plot::Panel forces;
  forces.title = "normal force: MuJoCo, IMPACT reference, virtual";
  forces.x_label = "time (s)";
  forces.y_label = "f (N)";
  forces.series = {reference, mj, virt};
  plot::Panel errors;
  errors.title = "error (samples in contact on either side; 0 outside)";
  errors.x_label = "time (s)";
  errors.y_label = "f error (N)";
  errors.series = {e_ref, e_virt};
  figure.panels = {forces, errors};
  return figure;
}

}  // namespace vdr::validation
