#include <vdr/robot/command_gate.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vdr::robot {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

CommandGate::CommandGate(const model::Model& hand, const SafetyLimits& limits,
                         Eigen::VectorXd q_start, const Eigen::Isometry3d& T_world_wrist_start)
    : hand_(hand),
      limits_(limits),
      lower_(hand.lower_limits()),
      upper_(hand.upper_limits()),
      q_goal_(std::move(q_start)),
      T_wrist_goal_(T_world_wrist_start),
      T_wrist_target_(T_world_wrist_start) {
  if (!positive(limits.max_joint_speed_rad_s) || !positive(limits.max_wrist_speed_m_s) ||
      !positive(limits.max_wrist_turn_rad_s) || !positive(limits.lifespan_s) ||
      !positive(limits.deadline_s) || !std::isfinite(limits.joint_limit_margin_rad) ||
      limits.joint_limit_margin_rad < 0.0) {
    throw std::invalid_argument(
        "safety limits: every speed, the lifespan and the deadline must "
        "be positive and finite, the joint limit margin finite and not negative");
  }
  if (q_goal_.size() != hand.num_positions() || !q_goal_.allFinite() ||
      !T_world_wrist_start.matrix().allFinite()) {
    throw std::invalid_argument("safety: the start posture must be finite, one value per joint");
  }
  q_goal_ = q_goal_.cwiseMax(lower_).cwiseMin(upper_);
  q_target_ = q_goal_;
}

CommandVerdict CommandGate::submit(const RobotCommand& command, std::int64_t now_ns) {
  const auto refuse = [](std::string reason) { return CommandVerdict{false, std::move(reason)}; };
  if (last_sequence_ && command.sequence <= *last_sequence_) {
    return refuse("sequence " + std::to_string(command.sequence) + " is not newer than " +
                  std::to_string(*last_sequence_));
  }
  const double age_s = static_cast<double>(now_ns - command.source_stamp_ns) * 1e-9;
  if (age_s > limits_.lifespan_s) {
    return refuse("older than its lifespan: " + number(age_s) + " s > " +
                  number(limits_.lifespan_s) + " s");
  }
  const Eigen::Isometry3d& T = command.T_world_wrist;
  if (!T.matrix().allFinite()) return refuse("wrist pose is not finite");
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0) {
    return refuse("wrist orientation is not a rotation");
  }
  Eigen::VectorXd goal = q_goal_;
  std::uint64_t clamped = 0;
  const double margin = limits_.joint_limit_margin_rad;
  for (const auto& [name, value] : command.joints) {
    const int index = hand_.joint_index(name);
    if (index < 0) return refuse("unknown joint '" + name + "'");
    const int q = hand_.joints()[static_cast<std::size_t>(index)].q_index;
    if (q < 0) return refuse("joint '" + name + "' is fixed or coupled (mimic)");
    if (!std::isfinite(value)) return refuse("joint '" + name + "': target is not finite");
    if (value < lower_[q] - margin || value > upper_[q] + margin) {
      return refuse("joint '" + name + "': target " + number(value) + " outside its limits [" +
                    number(lower_[q]) + ", " + number(upper_[q]) + "]" +
                    (margin > 0.0 ? " by more than " + number(margin) : std::string()));
    }
    goal[q] = std::clamp(value, lower_[q], upper_[q]);
    if (goal[q] != value) ++clamped;
  }
  clamped_ += clamped;
  q_goal_ = std::move(goal);
  T_wrist_goal_ = T;
  last_sequence_ = command.sequence;
  last_accept_ns_ = now_ns;
  holding_ = false;
  return {true, ""};
}

void CommandGate::advance(std::int64_t now_ns, double dt_s) {
  if (!holding_ && static_cast<double>(now_ns - last_accept_ns_) * 1e-9 > limits_.deadline_s) {
    holding_ = true;
    ++holds_;
  }
  if (holding_ || !(dt_s > 0.0)) return;
  const double joint_step = limits_.max_joint_speed_rad_s * dt_s;
  q_target_ += (q_goal_ - q_target_).cwiseMax(-joint_step).cwiseMin(joint_step);
  const Eigen::Vector3d dp = T_wrist_goal_.translation() - T_wrist_target_.translation();
  const double reach = limits_.max_wrist_speed_m_s * dt_s;
  T_wrist_target_.translation() +=
      dp.norm() > reach ? Eigen::Vector3d(dp * (reach / dp.norm())) : dp;
  const Eigen::Quaterniond from(T_wrist_target_.linear());
  const Eigen::Quaterniond to(T_wrist_goal_.linear());
  const double angle = from.angularDistance(to);
  const double turn = limits_.max_wrist_turn_rad_s * dt_s;
  T_wrist_target_.linear() =
      (angle > turn ? from.slerp(turn / angle, to) : to).normalized().toRotationMatrix();
}

}  // namespace vdr::robot
