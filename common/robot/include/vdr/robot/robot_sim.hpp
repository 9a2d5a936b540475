#pragma once
// The robot hand on the far side of the link as a rigid-body physics world
// (MuJoCo): built from the same hand model and scene the virtual environment
// uses, the hand's base driven to the commanded wrist pose (a mocap body and a
// weld), position actuators on the actuated joints, <mimic> couplings kept as
// joint equalities, each graspable object a free body, each support fixed.
// Grasping happens through contact physics, not by re-parenting. No DDS here.
// MuJoCo types never appear in this header.

#include <vdr/model/model.hpp>

#include <Eigen/Geometry>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::robot {

// A world that cannot be built (a model MuJoCo refuses, a bad parameter) or a
// call out of range. what() names the input.
class RobotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimBody {
  std::string name;                    // unique among the bodies
  const model::Model* model{nullptr};  // one link with collision elements; read at construction
  Eigen::Isometry3d T_world_body{Eigen::Isometry3d::Identity()};
  bool fixed{false};  // a support (table): part of the world, never moves
};

struct SimParameters {
  double timestep_s{0.001};  // physics step
  double gravity_m_s2{9.81};
  double friction{0.55};  // sliding friction of every contact (the force stage's mu)
  // Position actuators: torque = kp (target - q) - kv q_dot, N m/rad and N m s/rad.
  double joint_kp{100.0};
  // kv is joint damping on the actuated joints only: on a <mimic> joint it
  // would fight the coupling (an equality whose stiffness scales with the
  // joint's inertia, tiny for a phalanx).
  double joint_kv{1.0};
  // Rotor inertia added to every joint, kg m^2: it keeps the light phalanges
  // well conditioned at the 1 ms step.
  double joint_armature{1e-3};
  // Mass of a hand link the URDF gives none, kg (MuJoCo needs mass on moving bodies).
  double default_link_mass_kg{0.01};
  // Weld of the hand's base to the commanded wrist pose: MuJoCo's solref
  // time constant, s (smaller is stiffer; at least two time steps).
  double wrist_time_constant_s{0.01};
};

struct LinkContact {
  int link{-1};      // index into the hand Model::links()
  std::string body;  // what it touches: an object's or support's name
  double normal_force_n{0.0};
  Eigen::Vector3d point_world_m{Eigen::Vector3d::Zero()};
};

class RobotSim {
 public:
  // Throws RobotError naming the model or body at fault.
  RobotSim(const model::Model& hand, const Eigen::Isometry3d& T_world_wrist,
           const std::vector<SimBody>& bodies, const SimParameters& parameters = {});
  ~RobotSim();
  RobotSim(RobotSim&&) noexcept;
  RobotSim& operator=(RobotSim&&) noexcept;
  RobotSim(const RobotSim&) = delete;
  RobotSim& operator=(const RobotSim&) = delete;

  // The MJCF document the world was built from (for inspection and docs).
  const std::string& mjcf() const;

  // Targets held until changed. Joint targets are in the hand's q order
  // (Model::actuated_joints()), clamped into the joint limits; throws
  // RobotError for a wrong size or a non-finite value.
  void set_wrist_target(const Eigen::Isometry3d& T_world_wrist);
  void set_joint_targets(const Eigen::VectorXd& q);
  // Advances the physics by `steps` time steps.
  void step(int steps = 1);

  double time_s() const;
  const model::Model& hand() const;
  // Measured, in q order.
  Eigen::VectorXd joint_positions() const;
  Eigen::VectorXd joint_velocities() const;
  // Every hand link's pose, in Model::links() order.
  std::vector<Eigen::Isometry3d> link_poses() const;
  // Pose and twist (linear m/s, angular rad/s, world frame) of body `name`.
  Eigen::Isometry3d body_pose(const std::string& name) const;
  Eigen::Matrix<double, 6, 1> body_twist(const std::string& name) const;
  // Every contact between a hand link and a body, this step.
  std::vector<LinkContact> link_contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdr::robot
