#include <vdr/validation/force_validation.hpp>

#include <vdr/force/force_model.hpp>
#include <vdr/model/hand_description.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace vdr::validation {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

[[noreturn]] void fail(const std::string& what) { throw ValidationError(what); }

void require(bool condition, const std::string& field, const std::string& problem, double value) {
  if (!condition)
    fail("force validation config: " + field + " " + problem + ", got " + format_number(value));
}

// Radius of the sphere collision element centred on the origin of `link`;
// the experiment's geometry (exact overlap, D_o, R_f) assumes exactly that.
double centred_sphere_radius_m(const model::Model& model, const model::Link& link) {
  for (const model::Shape& shape : link.collisions) {
    if (shape.geometry.kind != model::Geometry::Kind::kSphere) continue;
    if (shape.T_link_shape.translation().norm() > 1e-12) {
      fail(model.source() + ": link '" + link.name +
           "': its collision sphere is not centred on the link origin");
    }
    return shape.geometry.radius_m;
  }
  fail(model.source() + ": link '" + link.name + "' has no collision sphere");
}

int actuated_index(const model::Model& model, const std::string& joint_name) {
  const int index = model.joint_index(joint_name);
  if (index < 0) fail(model.source() + ": no joint '" + joint_name + "'");
  const model::Joint& joint = model.joints()[static_cast<std::size_t>(index)];
  if (joint.q_index < 0) {
    fail(model.source() + ": joint '" + joint_name + "' is not an actuated joint");
  }
  return joint.q_index;
}

void validate_config(const ExperimentConfig& c) {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(finite(c.duration_s) && c.duration_s > 0.0, "duration_s", "must be > 0", c.duration_s);
  require(finite(c.step_s) && c.step_s > 0.0 && c.step_s <= c.duration_s, "step_s",
          "must be > 0 and at most duration_s", c.step_s);
  const double steps = c.duration_s / c.step_s;
  require(std::abs(steps - std::round(steps)) < 1e-9 * steps, "duration_s",
          "must be a whole number of steps of step_s", c.duration_s);
  require(finite(c.peak_penetration_m) && c.peak_penetration_m > 0.0, "peak_penetration_m",
          "must be > 0", c.peak_penetration_m);
  require(finite(c.paper_axis_tilt_rad) && std::abs(c.paper_axis_tilt_rad) < kPi / 2.0,
          "paper_axis_tilt_rad", "must be finite and below pi/2 in magnitude",
          c.paper_axis_tilt_rad);
  require(
      finite(c.derivative_step_s) && c.derivative_step_s > 0.0 && c.derivative_step_s < c.step_s,
      "derivative_step_s", "must be > 0 and below step_s", c.derivative_step_s);
  for (const auto& [name, value] :
       {std::pair{"mcp_rest_rad", c.mcp_rest_rad}, std::pair{"pip_rest_rad", c.pip_rest_rad},
        std::pair{"mcp_peak_rad", c.mcp_peak_rad}, std::pair{"pip_peak_rad", c.pip_peak_rad}}) {
    require(finite(value), name, "must be finite", value);
  }
  require(finite(c.impact.full_damping_depth_m) && c.impact.full_damping_depth_m > 0.0,
          "impact.full_damping_depth_m", "must be > 0", c.impact.full_damping_depth_m);
  require(finite(c.impact.exponent) && c.impact.exponent > 0.0, "impact.exponent", "must be > 0",
          c.impact.exponent);
  require(c.impact.stiffness_n_per_m == c.force.stiffness_n_per_m, "impact.stiffness_n_per_m",
          "must equal force.stiffness_n_per_m (" + format_number(c.force.stiffness_n_per_m) +
              ": the reference uses the virtual model's k)",
          c.impact.stiffness_n_per_m);
  require(c.impact.max_damping_n_s_per_m == c.force.damping_n_s_per_m,
          "impact.max_damping_n_s_per_m",
          "must equal force.damping_n_s_per_m (" + format_number(c.force.damping_n_s_per_m) +
              ": the reference uses the virtual model's b)",
          c.impact.max_damping_n_s_per_m);
}

struct ErrorAccumulator {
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
      const double n = static_cast<double>(out.samples);
      out.mean_abs_n = sum_abs / n;
      out.rms_n = std::sqrt(sum_sq / n);
    }
    return out;
  }
};

// Fingertip pose and the exact sphere-sphere quantities at one configuration.
struct TipState {
  Eigen::Isometry3d T_world_tip{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d normal_world{Eigen::Vector3d::Zero()};  // object centre -> tip centre
  double depth_m{0.0};
};

}  // namespace

double adams_step(double x, double x0, double h0, double x1, double h1) {
  if (!(x1 > x0)) {
    throw std::invalid_argument("adams_step: x1 (" + format_number(x1) + ") must exceed x0 (" +
                                format_number(x0) + ")");
  }
  if (x <= x0) return h0;
  if (x >= x1) return h1;
  const double u = (x - x0) / (x1 - x0);
  return h0 + (h1 - h0) * u * u * (3.0 - 2.0 * u);
}

double impact_force_n(const ImpactLaw& law, double depth_m, double depth_rate_mps) {
  if (!(depth_m > 0.0)) return 0.0;
  const double damping =
      adams_step(depth_m, 0.0, 0.0, law.full_damping_depth_m, law.max_damping_n_s_per_m);
  return std::max(
      0.0, law.stiffness_n_per_m * std::pow(depth_m, law.exponent) + damping * depth_rate_mps);
}

double reference_total_force_n(double normal_force_n, double theta_rad, double mu) {
  const double tangent = std::tan(theta_rad);
  if (theta_rad < kPi / 2.0 && tangent <= mu) return normal_force_n / std::cos(theta_rad);
  return normal_force_n * std::sqrt(1.0 + mu * mu);
}

void origin_jacobian(const model::Model& model, const kinematics::Workspace& ws, int link_index,
                     Eigen::Matrix3Xd& J_world) {
  const auto& links = model.links();
  const auto& joints = model.joints();
  if (link_index < 0 || link_index >= static_cast<int>(links.size())) {
    throw std::invalid_argument("origin_jacobian: model '" + model.name() + "': link index " +
                                std::to_string(link_index) + " out of range");
  }
  if (ws.T_world_link.size() != links.size() ||
      ws.joint_positions.size() != static_cast<Eigen::Index>(joints.size())) {
    throw std::invalid_argument("origin_jacobian: workspace was not made for model '" +
                                model.name() + "'");
  }
  J_world.setZero(3, model.num_positions());
  const Eigen::Vector3d p_world =
      ws.T_world_link[static_cast<std::size_t>(link_index)].translation();
  for (int link = link_index; links[static_cast<std::size_t>(link)].parent_joint >= 0;
       link = links[static_cast<std::size_t>(link)].parent_link) {
    const model::Joint& joint =
        joints[static_cast<std::size_t>(links[static_cast<std::size_t>(link)].parent_joint)];
    if (joint.type == model::JointType::kFixed) continue;
    // The child frame is T_world_parent T_parent_joint R(axis, q): the axis is
    // the same in the joint frame and the child frame, and the child origin is
    // the joint origin.
    const Eigen::Isometry3d& T_world_child =
        ws.T_world_link[static_cast<std::size_t>(joint.child_link)];
    const Eigen::Vector3d axis_world = T_world_child.linear() * joint.axis;
    const Eigen::Vector3d column =
        joint.type == model::JointType::kPrismatic
            ? axis_world
            : Eigen::Vector3d(axis_world.cross(p_world - T_world_child.translation()));
    // A mimic joint moves at multiplier times its driver's rate; a chain of
    // mimics multiplies.
    double scale = 1.0;
    const model::Joint* driver = &joint;
    while (driver->mimic) {
      scale *= driver->mimic->multiplier;
      driver = &joints[static_cast<std::size_t>(driver->mimic->joint)];
    }
    if (driver->q_index >= 0) J_world.col(driver->q_index) += scale * column;
  }
}

FlexTrajectory::FlexTrajectory(Eigen::VectorXd q_rest, Eigen::VectorXd q_peak, double duration_s)
    : q_rest_(std::move(q_rest)), q_peak_(std::move(q_peak)), duration_s_(duration_s) {
  if (q_rest_.size() != q_peak_.size()) {
    fail("FlexTrajectory: q_rest has " + std::to_string(q_rest_.size()) + " entries, q_peak " +
         std::to_string(q_peak_.size()));
  }
  if (!q_rest_.allFinite() || !q_peak_.allFinite()) {
    fail("FlexTrajectory: q_rest or q_peak holds a NaN or an infinity");
  }
  if (!(std::isfinite(duration_s_) && duration_s_ > 0.0)) {
    fail("FlexTrajectory: duration_s must be > 0, got " + format_number(duration_s_));
  }
}

double FlexTrajectory::weight(double time_s) const {
  return 0.5 * (1.0 - std::cos(2.0 * kPi * time_s / duration_s_));
}

double FlexTrajectory::weight_rate(double time_s) const {
  return kPi / duration_s_ * std::sin(2.0 * kPi * time_s / duration_s_);
}

Eigen::VectorXd FlexTrajectory::position(double time_s) const {
  return q_rest_ + (q_peak_ - q_rest_) * weight(time_s);
}

Eigen::VectorXd FlexTrajectory::velocity(double time_s) const {
  return (q_peak_ - q_rest_) * weight_rate(time_s);
}

ExperimentConfig default_config(const std::string& models_dir) {
  ExperimentConfig config;
  config.hand_urdf = models_dir + "/vdr_hand.urdf";
  config.object_urdf = models_dir + "/sphere_r10mm.urdf";
  return config;
}

const std::array<Variant, kVariantCount>& variants() {
  static const std::array<Variant, kVariantCount> all{{
      {force::DeformationMode::kPaper, true, "paper_m"},
      {force::DeformationMode::kPaper, false, "paper_nom"},
      {force::DeformationMode::kExact, true, "exact_m"},
      {force::DeformationMode::kExact, false, "exact_nom"},
  }};
  return all;
}

std::string_view mode_name(force::DeformationMode mode) { return force::to_string(mode); }

ExperimentResult run_force_validation(const ExperimentConfig& config,
                                      const std::function<void(const std::string&)>& progress) {
  const auto report = [&progress](const std::string& line) {
    if (progress) progress(line);
  };
  validate_config(config);
  force::validate_parameters(config.force, "force validation config: force");

  ExperimentResult result;
  result.config = config;

  report("loading " + config.hand_urdf + " and " + config.object_urdf);
  const model::Model hand = model::Model::from_urdf_file(config.hand_urdf);
  const model::Model object = model::Model::from_urdf_file(config.object_urdf);
  // The finger's tip link from the hand description (docs/hand_model.md).
  const model::HandDescription description = model::find_hand_description(hand);
  for (const std::string& warning : description.warnings) report("warning: " + warning);
  const model::Fingertip* tip = description.fingertip_of_finger(config.finger);
  if (tip == nullptr) {
    std::string fingers;
    for (const model::Fingertip& f : description.fingertips) {
      fingers += (fingers.empty() ? "'" : ", '") + f.finger + "'";
    }
    fail(description.source + ": no fingertip of finger '" + config.finger +
         "' (fingers: " + (fingers.empty() ? "none" : fingers) + ")");
  }
  const std::string tip_name = tip->link;
  const int tip_index = hand.link_index(tip_name);
  const std::string mcp_name = config.mcp_joint.empty() ? config.finger + "_mcp" : config.mcp_joint;
  const std::string pip_name = config.pip_joint.empty() ? config.finger + "_pip" : config.pip_joint;
  const int mcp_q = actuated_index(hand, mcp_name);
  const int pip_q = actuated_index(hand, pip_name);
  const int mcp_joint = hand.joint_index(mcp_name);
  const int pip_joint = hand.joint_index(pip_name);
  const int dip_joint = hand.joint_index(config.finger + "_dip");  // -1: no DIP to report

  result.fingertip_radius_m =
      centred_sphere_radius_m(hand, hand.links()[static_cast<std::size_t>(tip_index)]);
  result.object_radius_m = centred_sphere_radius_m(object, object.root());
  if (std::abs(result.fingertip_radius_m - config.force.fingertip_radius_m) > 1e-9) {
    fail(hand.source() + ": link '" + tip_name + "': sphere radius " +
         format_number(result.fingertip_radius_m) + " m differs from R_f = " +
         format_number(config.force.fingertip_radius_m) + " m of the force parameters");
  }
  const double reach_m = result.fingertip_radius_m + result.object_radius_m;
  if (!(config.peak_penetration_m < reach_m)) {
    fail("force validation config: peak_penetration_m must be below R_f + R_o = " +
         format_number(reach_m) + " m, got " + format_number(config.peak_penetration_m));
  }

  Eigen::VectorXd q_rest = Eigen::VectorXd::Zero(hand.num_positions());
  Eigen::VectorXd q_peak = q_rest;
  q_rest[mcp_q] = config.mcp_rest_rad;
  q_rest[pip_q] = config.pip_rest_rad;
  q_peak[mcp_q] = config.mcp_peak_rad;
  q_peak[pip_q] = config.pip_peak_rad;
  for (const Eigen::VectorXd* q : {&q_rest, &q_peak}) {
    Eigen::VectorXd clamped = *q;
    if (hand.clamp(clamped) > 0) {
      fail("force validation config: the rest or peak posture of '" + config.finger +
           "' is outside the joint limits of " + hand.source());
    }
  }
  const FlexTrajectory trajectory(q_rest, q_peak, config.duration_s);

  // Place the sphere on the fingertip's direction of motion at the deepest
  // press, so the approach runs along the object's +x axis as eq. (2) and
  // Fig. 3 assume. q_dot is parallel to q_peak - q_rest at every instant.
  kinematics::Workspace ws(hand);
  Eigen::Matrix3Xd J_world;
  const Eigen::Isometry3d T_world_palm = Eigen::Isometry3d::Identity();
  kinematics::forward_kinematics(hand, T_world_palm, q_peak, ws);
  origin_jacobian(hand, ws, tip_index, J_world);
  const Eigen::Vector3d motion_world = J_world * (q_peak - q_rest);
  if (motion_world.norm() < 1e-9) {
    fail("force validation config: the rest and peak postures do not move '" + tip_name + "'");
  }
  result.approach_world = motion_world.normalized();
  const Eigen::Isometry3d T_world_tip_peak = ws.T_world_link[static_cast<std::size_t>(tip_index)];
  const Eigen::Vector3d centre_world =
      T_world_tip_peak.translation() +
      (reach_m - config.peak_penetration_m) * result.approach_world;
  // Sphere frame: +x from the centre to the fingertip (against the approach),
  // y along the finger's flexion axis (the tip's +y, normal to the plane of
  // motion), z = x cross y; then tilted about y by paper_axis_tilt_rad.
  const Eigen::Vector3d x_axis = -result.approach_world;
  const Eigen::Vector3d flexion_axis = T_world_tip_peak.linear().col(1);
  const Eigen::Vector3d y_axis = (flexion_axis - flexion_axis.dot(x_axis) * x_axis).normalized();
  Eigen::Matrix3d R_world_object0;
  R_world_object0.col(0) = x_axis;
  R_world_object0.col(1) = y_axis;
  R_world_object0.col(2) = x_axis.cross(y_axis);
  result.T_world_object.linear() =
      Eigen::AngleAxisd(config.paper_axis_tilt_rad, y_axis).toRotationMatrix() * R_world_object0;
  result.T_world_object.translation() = centre_world;
  const Eigen::Isometry3d T_object_world = result.T_world_object.inverse();
  report("sphere centre (world = palm frame) " + format_number(centre_world.x()) + " " +
         format_number(centre_world.y()) + " " + format_number(centre_world.z()) + " m");

  const auto tip_state = [&](const Eigen::VectorXd& q) {
    kinematics::forward_kinematics(hand, T_world_palm, q, ws);
    TipState s;
    s.T_world_tip = ws.T_world_link[static_cast<std::size_t>(tip_index)];
    const Eigen::Vector3d offset = s.T_world_tip.translation() - centre_world;
    const double distance_m = offset.norm();
    s.normal_world = offset / distance_m;
    s.depth_m = reach_m - distance_m;
    return s;
  };
  if (tip_state(q_rest).depth_m > 0.0) {
    fail("force validation config: the rest posture already overlaps the sphere");
  }

  // Virtual force models, one per variant, fed exactly as the force service
  // would be: one cycle per sample, the contact listed while the exact
  // geometry overlaps, an empty cycle otherwise.
  std::vector<force::ForceModel> models;
  models.reserve(kVariantCount);
  for (const Variant& variant : variants()) {
    force::Parameters parameters = config.force;
    parameters.mode = variant.mode;
    parameters.mass_kg = variant.inertial ? config.force.mass_kg : 0.0;
    parameters.nominal_step_s = config.step_s;
    parameters.max_step_s = std::max(parameters.max_step_s, 5.0 * config.step_s);
    parameters.paper_axis_object = Eigen::Vector3d::UnitX();
    models.emplace_back(parameters);
  }
  const double mu = force::friction_coefficient(config.force, tip_name, object.root().name);

  const auto steps = static_cast<std::size_t>(std::llround(config.duration_s / config.step_s));
  report("running " + std::to_string(steps + 1) + " samples at t = " +
         format_number(config.step_s) + " s over " + format_number(config.duration_s) + " s");
  result.samples.reserve(steps + 1);
  std::array<ErrorAccumulator, kVariantCount> normal_errors;
  std::array<ErrorAccumulator, kVariantCount> total_errors;
  std::vector<force::ContactSample> contacts;
  std::vector<force::ContactForceResult> out;
  bool previous_contact = false;
  const double h = config.derivative_step_s;

  for (std::size_t i = 0; i <= steps; ++i) {
    Sample s;
    s.time_s = static_cast<double>(i) * config.step_s;
    const Eigen::VectorXd q = trajectory.position(s.time_s);
    const Eigen::VectorXd q_dot = trajectory.velocity(s.time_s);

    // Central differences on the analytic trajectory, before the main state
    // (tip_state overwrites the workspace).
    const TipState ahead = tip_state(trajectory.position(s.time_s + h));
    const TipState behind = tip_state(trajectory.position(s.time_s - h));
    s.depth_rate_fd_mps = (ahead.depth_m - behind.depth_m) / (2.0 * h);
    const Eigen::Vector3d p_dot_fd =
        (ahead.T_world_tip.translation() - behind.T_world_tip.translation()) / (2.0 * h);

    const TipState now = tip_state(q);
    origin_jacobian(hand, ws, tip_index, J_world);
    const Eigen::Vector3d p_dot_world = J_world * q_dot;
    s.depth_rate_mps = -now.normal_world.dot(p_dot_world);
    result.max_rate_check_error_mps =
        std::max(result.max_rate_check_error_mps, std::abs(s.depth_rate_mps - s.depth_rate_fd_mps));
    result.max_jacobian_check_error_mps =
        std::max(result.max_jacobian_check_error_mps, (p_dot_world - p_dot_fd).norm());

    s.mcp_rad = ws.joint_positions[mcp_joint];
    s.pip_rad = ws.joint_positions[pip_joint];
    s.dip_rad = dip_joint >= 0 ? ws.joint_positions[dip_joint] : 0.0;
    s.depth_exact_m = now.depth_m;
    const Eigen::Isometry3d T_object_tip = T_object_world * now.T_world_tip;  // eq. (4)
    s.depth_paper_m = reach_m - T_object_tip.translation().x();               // eq. (2)
    const Eigen::Vector3d tip_axis_world = now.T_world_tip.linear().col(2);
    s.theta_exact_rad = std::atan2(now.normal_world.cross(tip_axis_world).norm(),
                                   -now.normal_world.dot(tip_axis_world));
    s.contact = s.depth_exact_m > 0.0;
    s.reference_normal_n = impact_force_n(config.impact, s.depth_exact_m, s.depth_rate_mps);
    s.reference_total_n = reference_total_force_n(s.reference_normal_n, s.theta_exact_rad, mu);

    for (std::size_t v = 0; v < kVariantCount; ++v) {
      contacts.clear();
      if (s.contact) {
        force::ContactSample& c = contacts.emplace_back();
        c.link = tip_name;
        c.object = object.root().name;
        c.time_s = s.time_s;
        c.exact_depth_m = s.depth_exact_m;
        c.T_object_link = T_object_tip;
        // The paper reads everything from T, with the contact on the object's
        // +x axis; the exact mode takes the exact normal, as the collision
        // stage delivers it.
        c.normal_object = variants()[v].mode == force::DeformationMode::kExact
                              ? Eigen::Vector3d(T_object_world.linear() * now.normal_world)
                              : Eigen::Vector3d::UnitX();
        c.pushing_axis_link = Eigen::Vector3d::UnitZ();
        c.object_surface_distance_m = result.object_radius_m;
      }
      models[v].update(s.time_s, contacts, out);
      if (!s.contact) continue;
      const force::ContactForceResult& r = out.front();
      VirtualForce& f = s.virtual_force[v];
      f.x_m = r.x_m;
      f.xdot_mps = r.xdot_mps;
      f.xddot_mps2 = r.xddot_mps2;
      f.normal_force_n = r.normal_force_n;
      f.total_force_n = r.total_force_n;
      f.theta_rad = r.theta_rad;
      f.status = r.status;
      normal_errors[v].add(f.normal_force_n - s.reference_normal_n, s.time_s);
      total_errors[v].add(f.total_force_n - s.reference_total_n, s.time_s);
      result.summaries[v].max_depth_error_m =
          std::max(result.summaries[v].max_depth_error_m, std::abs(f.x_m - s.depth_exact_m));
      if (!previous_contact && f.status != force::SampleStatus::kEntry) ++result.non_entry_starts;
    }

    if (s.contact) {
      if (result.contact_samples == 0) result.contact_begin_s = s.time_s;
      result.contact_end_s = s.time_s;
      ++result.contact_samples;
      result.max_theta_exact_rad = std::max(result.max_theta_exact_rad, s.theta_exact_rad);
      result.max_approach_speed_mps =
          std::max(result.max_approach_speed_mps, std::abs(s.depth_rate_mps));
    } else {
      result.max_reference_outside_contact_n =
          std::max(result.max_reference_outside_contact_n, std::abs(s.reference_normal_n));
    }
    if (s.depth_exact_m > result.peak_depth_m) {
      result.peak_depth_m = s.depth_exact_m;
      result.peak_depth_time_s = s.time_s;
    }
    result.peak_reference_normal_n = std::max(result.peak_reference_normal_n, s.reference_normal_n);
    previous_contact = s.contact;
    result.samples.push_back(s);
  }

  for (std::size_t v = 0; v < kVariantCount; ++v) {
    result.summaries[v].variant = variants()[v];
    result.summaries[v].normal = normal_errors[v].finish();
    result.summaries[v].total = total_errors[v].finish();
  }
  report("contact over " + std::to_string(result.contact_samples) + " samples, " +
         format_number(result.contact_begin_s) + " s to " + format_number(result.contact_end_s) +
         " s; peak penetration " + format_number(result.peak_depth_m * 1e3) + " mm");
  return result;
}

std::vector<Bar> evaluate_bars(const ExperimentResult& result) {
  std::vector<Bar> bars;
  for (const VariantSummary& summary : result.summaries) {
    const bool paper = summary.variant.mode == force::DeformationMode::kPaper;
    const std::string stem = std::string(mode_name(summary.variant.mode)) + " mode, " +
                             (summary.variant.inertial ? "with m" : "without m") + ": mean |";
    for (const auto& [name, stats] : {std::pair{"f error| (Fig. 7)", &summary.normal},
                                      std::pair{"F error| (Fig. 8)", &summary.total}}) {
      Bar bar;
      bar.what = stem + name;
      bar.value_n = stats->mean_abs_n;
      bar.limit_n = paper ? kPaperModeMeanBarN : kExactModeMeanBarN;
      bar.inclusive = !paper;
      bar.passed = stats->samples > 0 &&
                   (bar.inclusive ? bar.value_n <= bar.limit_n : bar.value_n < bar.limit_n);
      bars.push_back(bar);
    }
  }
  return bars;
}

}  // namespace vdr::validation
