#pragma once
// A second, independent reference for the paper's section 7.1 force
// validation: the same press (hand, fingertip, sphere, trajectory) simulated
// in MuJoCo (vdr::robot::PressSim), the contact's stiffness and damping set
// directly through solref with a constant impedance. MuJoCo's normal contact
// force is compared with the IMPACT stand-in and with the paper's virtual
// force f of the existing validation (docs/validation.md, "MuJoCo reference").

#include <vdr/plot/plot.hpp>
#include <vdr/validation/force_validation.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace vdr::validation {

struct MujocoConfig {
  double timestep_s{0.001};  // MuJoCo's step; the samples are every ExperimentConfig::step_s
  // 1 / R of the contact row (kg); 0: solref = (-k, -b) as given, 1 / R = d kg
  // (robot::PressParameters::contact_inertia_kg).
  double contact_inertia_kg{0.0};
  double tracking_frequency_rad_s{200.0};  // the joints' equality constraints
  // MuJoCo's contact law, N/m and N s/m; 0: the force parameters' k and b
  // (another value shows what the comparison detects).
  double stiffness_n_per_m{0.0};
  double damping_n_s_per_m{0.0};
};

struct MujocoSample {
  double time_s{0.0};
  bool contact{false};           // MuJoCo's contact exists
  double depth_m{0.0};           // MuJoCo's penetration (0 without contact)
  double depth_rate_mps{0.0};    // MuJoCo's penetration rate
  double normal_force_n{0.0};    // mj_contactForce, normal
  double inertial_force_n{0.0};  // the (1/R) x_ddot part of it
  double tip_error_m{0.0};       // |MuJoCo's tip centre - the kinematics' tip centre|
};

struct MujocoResult {
  ExperimentResult force;  // the existing validation: reference and virtual forces
  MujocoConfig mujoco;
  std::vector<MujocoSample> samples;  // at the same instants as force.samples
  // Errors over the samples where either the exact geometry or MuJoCo is in
  // contact (the other side counts 0 there).
  ErrorStats vs_reference;        // MuJoCo f - IMPACT f_ref
  ErrorStats vs_reference_after;  // the same without the first contact sample
  ErrorStats vs_paper;            // MuJoCo f - the virtual f, paper mode with m
  ErrorStats vs_exact;            // MuJoCo f - the virtual f, exact mode with m
  // MuJoCo f - (k x + b x_dot) on MuJoCo's own penetration: the law it applies.
  ErrorStats vs_own_law;
  std::size_t contact_samples{0};   // MuJoCo's
  std::size_t compared_samples{0};  // the union above
  double max_depth_error_m{0.0};    // |MuJoCo depth - exact depth| over the compared samples
  double max_rate_error_mps{0.0};   // |MuJoCo rate - exact rate| likewise
  double max_tip_error_m{0.0};      // over all samples
  double peak_normal_force_n{0.0};
  double max_inertial_force_n{0.0};
  // The law MuJoCo applied, read back from its constraint row.
  double impedance{0.0};
  double diag_approx{0.0};
  double solref_stiffness{0.0};  // -solref
  double solref_damping{0.0};
  double law_stiffness_n_per_m{0.0};
  double law_damping_n_s_per_m{0.0};
  double law_inertia_kg{0.0};
  double wall_time_s{0.0};
};

// Runs the existing validation (run_force_validation) and the MuJoCo press on
// the same configuration. Throws ValidationError for a bad MuJoCo
// configuration, or what run_force_validation and PressSim throw.
MujocoResult run_mujoco_validation(const ExperimentConfig& config, const MujocoConfig& mujoco,
                                   const std::function<void(const std::string&)>& progress = {});

// The bar: mean |MuJoCo f - f_ref| over the compared samples, N. Its
// argument is in docs/validation.md: the first contact sample differs by the
// IMPACT ramp (b x_dot at first touch, about 1.6 N here, one sample in 255),
// the rest by the joints' tracking and MuJoCo's (1 kg) x_ddot, both below
// 0.01 N.
inline constexpr double kMujocoMeanBarN = 0.02;
bool mujoco_bar_met(const MujocoResult& result);

// A named change of the MuJoCo run or of the experiment, for the table of
// docs/validation.md; options reproduce it with vdr-validate-force --mujoco.
struct MujocoVariation {
  std::string name;
  std::string options;
  ExperimentConfig config;
  MujocoConfig mujoco;
};
// The baseline, MuJoCo's step, the contact inertia, IMPACT's d_max, faster
// presses, the paper axis's tilt and a deeper press, one at a time.
std::vector<MujocoVariation> mujoco_sensitivity_variations(const ExperimentConfig& baseline,
                                                           const MujocoConfig& mujoco);
std::string mujoco_sensitivity_markdown(
    const std::vector<std::pair<MujocoVariation, MujocoResult>>& runs);

std::string mujoco_samples_csv(const MujocoResult& result);
std::string mujoco_summary_markdown(const MujocoResult& result);
// MuJoCo's f, the IMPACT reference and the paper's virtual f, and the errors.
plot::Figure mujoco_force_figure(const MujocoResult& result);

}  // namespace vdr::validation
