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
      q_target_(std::move(q_start)),
      T_wrist_target_(T_world_wrist_start),
      T_wrist_reference_(T_world_wrist_start) {
  if (!positive(limits.max_joint_speed_rad_s) || !positive(limits.max_wrist_speed_m_s) ||
      !positive(limits.max_wrist_turn_rad_s) || !positive(limits.lifespan_s) ||
      !positive(limits.deadline_s) || !std::isfinite(limits.joint_limit_margin_rad) ||
      limits.joint_limit_margin_rad < 0.0 || !std::isfinite(limits.playout_delay_s) ||
      limits.playout_delay_s < 0.0 || limits.playout_delay_s >= limits.deadline_s) {
    throw std::invalid_argument(
        "safety limits: every speed, the lifespan and the deadline must "
        "be positive and finite, the joint limit margin finite and not negative, the playout "
        "delay not negative and less than the deadline");
  }
  if (q_target_.size() != hand.num_positions() || !q_target_.allFinite() ||
      !T_world_wrist_start.matrix().allFinite()) {
    throw std::invalid_argument("safety: the start posture must be finite, one value per joint");
  }
  q_target_ = q_target_.cwiseMax(lower_).cwiseMin(upper_);
  q_reference_ = q_target_;
  playout_ns_ = static_cast<std::int64_t>(std::llround(limits.playout_delay_s * 1e9));
  plan_.push_back({0, q_target_, T_wrist_target_});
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
  Eigen::VectorXd goal = plan_.back().q;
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
  const std::int64_t delay_ns = now_ns - command.source_stamp_ns;
  if (holding_) {
    // The motion (re)starts from where the targets are, a playout delay
    // before this command's turn.
    plan_.clear();
    plan_.push_back({command.source_stamp_ns - playout_ns_, q_target_, T_wrist_target_});
    min_delay_ns_ = delay_ns;
  } else if (delay_ns < min_delay_ns_) {
    min_delay_ns_ = delay_ns;
  }
  if (delay_ns - min_delay_ns_ > playout_ns_) ++late_;
  // Source stamps out of order would run the time line backwards: a command
  // stamped before the previous one takes its turn with it.
  plan_.push_back({std::max(command.source_stamp_ns, plan_.back().stamp_ns), std::move(goal), T});
  if (plan_.size() > kMaxWaypoints) plan_.pop_front();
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
  // The reference: the plan at source time `now - min delay - playout`,
  // interpolated between the waypoint passed last and the next one.
  const std::int64_t at_ns = now_ns - min_delay_ns_ - playout_ns_;
  while (plan_.size() > 1 && plan_[1].stamp_ns <= at_ns) plan_.pop_front();
  const Waypoint& passed = plan_.front();
  if (plan_.size() == 1 || at_ns <= passed.stamp_ns) {
    q_reference_ = passed.q;
    T_wrist_reference_ = passed.T_world_wrist;
  } else {
    const Waypoint& next = plan_[1];
    const double s = static_cast<double>(at_ns - passed.stamp_ns) /
                     static_cast<double>(next.stamp_ns - passed.stamp_ns);
    q_reference_ = passed.q + s * (next.q - passed.q);
    T_wrist_reference_.translation() =
        passed.T_world_wrist.translation() +
        s * (next.T_world_wrist.translation() - passed.T_world_wrist.translation());
    T_wrist_reference_.linear() = Eigen::Quaterniond(passed.T_world_wrist.linear())
                                      .slerp(s, Eigen::Quaterniond(next.T_world_wrist.linear()))
                                      .normalized()
                                      .toRotationMatrix();
  }

  const double joint_step = limits_.max_joint_speed_rad_s * dt_s;
  q_target_ += (q_reference_ - q_target_).cwiseMax(-joint_step).cwiseMin(joint_step);
  const Eigen::Vector3d dp = T_wrist_reference_.translation() - T_wrist_target_.translation();
  const double reach = limits_.max_wrist_speed_m_s * dt_s;
  T_wrist_target_.translation() +=
      dp.norm() > reach ? Eigen::Vector3d(dp * (reach / dp.norm())) : dp;
  const Eigen::Quaterniond from(T_wrist_target_.linear());
  const Eigen::Quaterniond to(T_wrist_reference_.linear());
  const double angle = from.angularDistance(to);
  const double turn = limits_.max_wrist_turn_rad_s * dt_s;
  T_wrist_target_.linear() =
      (angle > turn ? from.slerp(turn / angle, to) : to).normalized().toRotationMatrix();
}

}  // namespace vdr::robot
