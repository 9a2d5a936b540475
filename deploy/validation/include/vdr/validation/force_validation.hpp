#pragma once
// The paper's section 7.1 force validation: the middle finger presses into a
// fixed 10 mm sphere and withdraws; the virtual force of vdr_force (eq. 1-8)
// is compared, sample by sample, with a reference built like ADAMS's contact
// force (IMPACT on the exact geometric penetration and its exact rate).
// docs/validation.md describes the experiment and its results.

#include <vdr/force/contact.hpp>
#include <vdr/force/parameters.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vdr::validation {

// Raised for an experiment that cannot be set up: an unusable model (no
// fingertip or object sphere, missing joints), a radius that disagrees with
// the force parameters, or a configuration value out of range. what() names
// the file or the configuration field and the problem.
class ValidationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ADAMS's STEP(x, x0, h0, x1, h1): h0 for x <= x0, h1 for x >= x1, and the
// cubic h0 + (h1 - h0) u^2 (3 - 2 u), u = (x - x0) / (x1 - x0), between them
// (zero slope at both ends). Requires x1 > x0.
double adams_step(double x, double x0, double h0, double x1, double h1);

// ADAMS's IMPACT contact law with the paper's stiffness and damping.
struct ImpactLaw {
  double stiffness_n_per_m{10000.0};     // k
  double exponent{1.0};                  // e: 1, the paper's linear spring
  double max_damping_n_s_per_m{1000.0};  // c_max: the paper's b
  // d_max, m: the penetration at which the damping reaches c_max; the STEP
  // ramps it from 0 at first touch, so the force has no jump there.
  double full_damping_depth_m{1e-5};
};

// IMPACT written on the penetration depth delta (m; > 0 when overlapping) and
// its rate delta_dot (m/s; > 0 while pressing in):
//   f = max(0, k delta^e + STEP(delta, 0, 0, d_max, c_max) delta_dot), delta > 0
//   f = 0,                                                              delta <= 0.
// ADAMS states it on the distance q between markers and its free length q1,
// IMPACT = max(0, k (q1 - q)^e - STEP(q, q1 - d_max, c_max, q1, 0) q_dot):
// there q_dot < 0 while approaching, so -c q_dot >= 0 opposes penetration; with
// delta = q1 - q and delta_dot = -q_dot both forms are the same function.
double impact_force_n(const ImpactLaw& law, double depth_m, double depth_rate_mps);

// Position Jacobian of the origin of link `link_index`, world frame:
// p_dot_world = J q_dot, 3 x Model::num_positions(), columns in q order
// (m/rad for revolute joints, m/m for prismatic ones). Built analytically from
// the joint axes and origins in `ws`, which must hold forward_kinematics()
// output of `model` at the configuration of interest; a mimic joint adds its
// column, times its multiplier, to the joint it follows. Resizes `J_world`.
// Throws std::invalid_argument for a link index out of range or a workspace
// sized for another model.
void origin_jacobian(const model::Model& model, const kinematics::Workspace& ws, int link_index,
                     Eigen::Matrix3Xd& J_world);

// A smooth flex-and-return joint motion:
//   q(t) = q_rest + (q_peak - q_rest) w(t),  w(t) = (1 - cos(2 pi t / T)) / 2,
// at rest at t = 0 and t = T, at q_peak at t = T / 2, with every derivative
// defined (velocities and accelerations are continuous).
class FlexTrajectory {
 public:
  // Throws ValidationError for vectors of different sizes, non-finite entries
  // or a duration that is not > 0.
  FlexTrajectory(Eigen::VectorXd q_rest, Eigen::VectorXd q_peak, double duration_s);

  Eigen::VectorXd position(double time_s) const;  // rad
  Eigen::VectorXd velocity(double time_s) const;  // rad/s
  // The weight w(t) in [0, 1] and its derivative (1/s).
  double weight(double time_s) const;
  double weight_rate(double time_s) const;

  const Eigen::VectorXd& q_rest() const { return q_rest_; }
  const Eigen::VectorXd& q_peak() const { return q_peak_; }
  double duration_s() const { return duration_s_; }

 private:
  Eigen::VectorXd q_rest_;  // same size as q_peak_
  Eigen::VectorXd q_peak_;
  double duration_s_;  // > 0
};

struct ExperimentConfig {
  std::string hand_urdf;    // the VDR hand (deploy/models/vdr_hand.urdf)
  std::string object_urdf;  // the sphere (deploy/models/sphere_r10mm.urdf)
  // Finger whose <finger>_mcp and <finger>_pip joints move; its tip link,
  // the paper's fingertip frame O_f, is the hand description's fingertip of
  // this finger (docs/hand_model.md). Every other joint is 0.
  std::string finger{"middle"};
  // The two joints that flex it; empty: <finger>_mcp and <finger>_pip.
  std::string mcp_joint;
  std::string pip_joint;
  // Joint positions, rad, at rest (t = 0 and t = T) and at the deepest press
  // (t = T / 2). The default posture holds the proximal phalanx level and the
  // middle and distal phalanges bent down, so that MCP flexion drives the
  // fingertip nearly along its own axis (a fingertip press, as in Fig. 3);
  // the small PIP flexion turns the approach about 18 deg off that axis, so
  // friction shows in Fig. 8 while the contact stays inside the cone.
  double mcp_rest_rad{0.05};
  double pip_rest_rad{1.2};
  double mcp_peak_rad{0.1};
  double pip_peak_rad{1.22};
  double duration_s{6.0};  // T
  // Sampling step t of the paper (0.01 s); also the force model's nominal step.
  double step_s{0.01};
  // The sphere is placed on the fingertip's direction of motion at the deepest
  // press, at the distance that gives this largest penetration (m).
  double peak_penetration_m{0.0015};
  // Rotation (rad) of the sphere frame about its y axis (the finger's flexion
  // axis) away from the approach: 0 points the object's +x axis, the axis of
  // eq. (2), at the fingertip; another value measures the paper mode's
  // sensitivity to that assumption.
  double paper_axis_tilt_rad{0.0};
  // Reference law; stiffness and damping must equal the force parameters'.
  ImpactLaw impact;
  // Virtual force parameters (the paper's values by default); the mode, the
  // mass and the nominal step are set per variant.
  force::Parameters force;
  // Time step (s) of the central differences that cross-check the exact
  // penetration rate, on the analytic trajectory.
  double derivative_step_s{1e-6};
};

// Default configuration with the hand and sphere models of `models_dir`.
ExperimentConfig default_config(const std::string& models_dir);

// One run of the virtual force model: a deformation mode with or without the
// inertial term m x_ddot (ADAMS has none; "without" sets m = 0).
struct Variant {
  force::DeformationMode mode{force::DeformationMode::kExact};
  bool inertial{true};
  std::string label;  // "paper_m", "paper_nom", "exact_m", "exact_nom": CSV column stems
};
constexpr std::size_t kVariantCount = 4;
// Paper with m, paper without m, exact with m, exact without m.
const std::array<Variant, kVariantCount>& variants();

struct VirtualForce {
  double x_m{0.0};             // deformation the model used (0 outside contact)
  double xdot_mps{0.0};        // eq. (5) and the entry rule of docs/force.md
  double xddot_mps2{0.0};      // second difference, eq. (6)
  double normal_force_n{0.0};  // f, Fig. 7 (0 outside contact)
  double total_force_n{0.0};   // F = f / cos(theta), Fig. 8
  double theta_rad{0.0};
  force::SampleStatus status{force::SampleStatus::kColdStart};
};

struct Sample {
  double time_s{0.0};
  double mcp_rad{0.0};
  double pip_rad{0.0};
  double dip_rad{0.0};  // from the mimic coupling
  // Exact sphere-sphere penetration R_f + R_o - |c_tip - c_object|, m;
  // negative: the clearance.
  double depth_exact_m{0.0};
  // Eq. (2) unclamped, R_f + D_o - T_x, T = T_object_tip; m.
  double depth_paper_m{0.0};
  // Exact penetration rate -n . (J q_dot), m/s, n the unit normal from the
  // object centre to the fingertip centre, J the analytic tip Jacobian.
  double depth_rate_mps{0.0};
  // The same rate by central differences of depth_exact_m on the trajectory.
  double depth_rate_fd_mps{0.0};
  // Exact angle between the fingertip axis (+z of the tip) and the inward
  // normal -n, rad.
  double theta_exact_rad{0.0};
  bool contact{false};             // depth_exact_m > 0
  double reference_normal_n{0.0};  // IMPACT
  double reference_total_n{0.0};   // see ExperimentResult::reference_total_force_n()
  std::array<VirtualForce, kVariantCount> virtual_force{};
};

struct ErrorStats {
  std::size_t samples{0};  // contact samples
  double mean_abs_n{0.0};  // mean |virtual - reference| over them
  double max_abs_n{0.0};   // largest |virtual - reference|
  double max_abs_time_s{0.0};
  double rms_n{0.0};
};

struct VariantSummary {
  Variant variant;
  ErrorStats normal;              // f against the reference normal force (Fig. 7)
  ErrorStats total;               // F against the reference total force (Fig. 8)
  double max_depth_error_m{0.0};  // largest |x_model - x_exact| over the contact samples
};

struct ExperimentResult {
  ExperimentConfig config;
  Eigen::Isometry3d T_world_object{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d approach_world{Eigen::Vector3d::Zero()};  // unit, fingertip motion at the peak
  double object_radius_m{0.0};
  double fingertip_radius_m{0.0};
  std::vector<Sample> samples;  // t_i = i step, i = 0 .. T / step
  std::array<VariantSummary, kVariantCount> summaries{};

  std::size_t contact_samples{0};
  double contact_begin_s{0.0};  // first and last contact sample
  double contact_end_s{0.0};
  double peak_depth_m{0.0};  // largest sampled exact penetration
  double peak_depth_time_s{0.0};
  double peak_reference_normal_n{0.0};
  double max_theta_exact_rad{0.0};     // over the contact samples
  double max_approach_speed_mps{0.0};  // largest |depth rate| over the contact samples
  // Largest |depth_rate - depth_rate_fd| over all samples, m/s.
  double max_rate_check_error_mps{0.0};
  // Largest |J q_dot - central difference of the tip position| over all
  // samples, m/s: the analytic Jacobian against the trajectory.
  double max_jacobian_check_error_mps{0.0};
  // Largest reference force at a sample outside contact, N (0 when right).
  double max_reference_outside_contact_n{0.0};
  // Contact samples whose virtual contact was not entered by the entry rule
  // (docs/force.md): 0 when the force model saw every approach.
  std::size_t non_entry_starts{0};
};

// The friction-including reference force: the IMPACT normal force f with the
// tangential force a fingertip pushing along its axis needs, |F| = f / cos
// theta, as long as Coulomb friction can carry it (tan theta <= mu); beyond
// the cone the tangential force saturates at mu f, |F| = f sqrt(1 + mu^2).
double reference_total_force_n(double normal_force_n, double theta_rad, double mu);

// Runs the experiment. `progress`, when set, receives one line per stage.
// Throws ValidationError (setup), model::ModelError (URDF) or
// force::ParameterError (force parameters).
ExperimentResult run_force_validation(const ExperimentConfig& config,
                                      const std::function<void(const std::string&)>& progress = {});

// The pass criteria of the validation.
struct Bar {
  std::string what;  // e.g. "paper mode, with m: mean |f error|"
  double value_n{0.0};
  double limit_n{0.0};
  bool inclusive{false};  // value <= limit (else value < limit)
  bool passed{false};
};
// The paper's claim for its own mode (mean error < 0.2 N, Fig. 7 and 8), and
// <= 0.02 N for the exact mode, for both with and without the inertial term.
inline constexpr double kPaperModeMeanBarN = 0.2;
inline constexpr double kExactModeMeanBarN = 0.02;
std::vector<Bar> evaluate_bars(const ExperimentResult& result);

std::string_view mode_name(force::DeformationMode mode);

}  // namespace vdr::validation
