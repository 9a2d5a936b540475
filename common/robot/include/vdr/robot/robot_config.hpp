#pragma once
// The robot's parameter file (deploy/config/robot.yaml, docs/robot.md): the
// physics, the safety gate and the service's rates. Every key is optional
// (absent keys keep the defaults of SimParameters, SafetyLimits and below);
// an unknown key, a value that is not a number or one outside its physical
// range is refused, naming the file, line and key.

#include <vdr/robot/command_gate.hpp>
#include <vdr/robot/robot_sim.hpp>

#include <Eigen/Core>

#include <string>
#include <string_view>

namespace vdr::robot {

struct RobotConfig {
  SimParameters physics;
  SafetyLimits safety;
  double telemetry_rate_hz{100.0};  // RobotState samples per second
  // Where the hand waits before the first command (the palm in the world, m
  // and URDF rpy, rad), joints at zero clamped into their limits: clear of
  // the scene, the gate then brings it to the first command at its speeds.
  Eigen::Vector3d home_position_m{0.0, 0.0, 0.5};
  Eigen::Vector3d home_rpy_rad{0.0, 0.0, 0.0};
  // Operator feedback (vdr-robot --operator-feedback, the direct topology):
  // the grasp counts as attached once this many hand links each push the
  // object with at least attach_force_n, and as released once fewer than
  // that push it with at least release_force_n.
  int attach_min_links{2};
  double attach_force_n{0.5};
  double release_force_n{0.1};
};

// Throws RobotError "<file>:<line>:<col>: <key>: <problem>".
RobotConfig load_robot_config(const std::string& path);
RobotConfig parse_robot_config(std::string_view text, std::string_view source);

}  // namespace vdr::robot
