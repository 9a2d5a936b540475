#pragma once
// The paper's section 7.1 press in MuJoCo, as a second reference for the
// virtual contact force (docs/validation.md, "MuJoCo reference"): the hand's
// palm is fixed to the world, its joints follow prescribed angles (joint
// equality constraints whose targets move with the trajectory, as ADAMS's
// motions drive the recorded angles), and one fingertip sphere presses a
// fixed sphere. The contact's stiffness and damping are set directly,
// solref = (-k, -b), with a constant impedance d (solimp dmin = dmax = d)
// chosen so that MuJoCo's normal force is
//   f = k delta + b delta_dot + (1 / R) delta_ddot   (delta: penetration)
// while the contact is active and pushing, R the constraint's regulariser
// (docs/validation.md derives it). MuJoCo types never appear here.

#include <vdr/model/model.hpp>

#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace vdr::robot {

struct PressParameters {
  double timestep_s{0.001};
  double stiffness_n_per_m{10000.0};  // k
  double damping_n_s_per_m{1000.0};   // b
  // 1 / R of the contact's normal row, kg: the weight MuJoCo's soft contact
  // gives the penetration's acceleration. 0: solref = (-k, -b) exactly as
  // given, d = 1 - 1 / A (A the row's approximate inverse inertia, 1/kg) and
  // 1 / R = d kg. Otherwise d = M A / (1 + M A) and solref = (-k, -b) d / M.
  double contact_inertia_kg{0.0};
  // The joints' tracking: each joint equality's reference is a critically
  // damped spring of this natural frequency (rad/s), with impedance
  // tracking_impedance; the moving target carries a feed-forward term so the
  // reference is met exactly when the joint is on its trajectory.
  double tracking_frequency_rad_s{200.0};
  double tracking_impedance{0.9999};
  double joint_armature{1e-3};        // rotor inertia of every joint, kg m^2
  double default_link_mass_kg{0.01};  // a link the URDF gives no mass
  double solver_tolerance{1e-12};     // MuJoCo's Newton solver
};

// MuJoCo's view of the tip-object contact at the current instant. The
// contact is frictionless (condim 1), as the paper's Fig. 7: MuJoCo's soft
// friction opposes sliding and is not the paper's F = f / cos(theta).
struct PressContact {
  bool active{false};          // MuJoCo generated the contact (distance < 0)
  double depth_m{0.0};         // -distance of MuJoCo's contact (sphere-sphere: exact)
  double depth_rate_mps{0.0};  // -velocity of the normal constraint row
  double normal_force_n{0.0};  // mj_contactForce, normal component
  Eigen::Vector3d normal_world{Eigen::Vector3d::Zero()};  // from the object to the tip
  // The law MuJoCo applied, read back from the constraint row: the reference
  // acceleration a_ref = -B v - K I r over R, in N/m, N s/m and kg.
  double law_stiffness_n_per_m{0.0};  // K I / R
  double law_damping_n_s_per_m{0.0};  // B / R
  double law_inertia_kg{0.0};         // 1 / R
  double impedance{0.0};              // I
  // a_ref / R - f: the inertial part (1/R) delta_ddot of the force (N).
  double inertial_force_n{0.0};
};

class PressSim {
 public:
  // `tip_link`: the hand link with a sphere collision element that presses;
  // `object`: a one-link model with a sphere collision element, fixed at
  // T_world_object; the palm is the world frame. `q_start`: the joints at
  // t = 0, Model q order. Throws RobotError naming the input at fault.
  PressSim(const model::Model& hand, const std::string& tip_link, const model::Model& object,
           const Eigen::Isometry3d& T_world_object, const Eigen::VectorXd& q_start,
           const PressParameters& parameters = {});
  ~PressSim();
  PressSim(PressSim&&) noexcept;
  PressSim& operator=(PressSim&&) noexcept;
  PressSim(const PressSim&) = delete;
  PressSim& operator=(const PressSim&) = delete;

  const std::string& mjcf() const;
  double time_s() const;
  // The impedance d chosen for the contact and the approximate diagonal
  // MuJoCo's regulariser starts from (R = (1 - d) / d * diag), 1/kg.
  double contact_impedance() const;
  double contact_diag_approx() const;
  // -solref of the contact: k and b, times d / M when contact_inertia_kg is set.
  double contact_solref_stiffness() const;
  double contact_solref_damping() const;

  // The prescribed motion at the current time (q order): position, velocity,
  // acceleration. Holds until the next call. Throws RobotError for a wrong
  // size or a value that is not finite.
  void set_joint_reference(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                           const Eigen::VectorXd& q_ddot);
  void step(int steps = 1);

  // MuJoCo's state at the current instant (recomputed, the state unchanged).
  PressContact contact();
  Eigen::VectorXd joint_positions() const;  // q order
  Eigen::Vector3d tip_centre_world() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdr::robot
