#pragma once
// The robot's safety between the link and its actuators: every command is
// checked before it may move anything (known actuated joints, finite values
// inside the joint limits, a proper wrist pose, newer than the last one, not
// older than its lifespan). The accepted commands are played out on their own
// time line, each at its source stamp plus the smallest delay seen plus a
// playout delay, the reference interpolated between them, so that the link's
// jitter does not reach the motion; the targets the physics gets move toward
// that reference at bounded joint and wrist speeds. When commands stop (the
// deadline passes) the targets hold where they are; the next accepted command
// resumes the motion. No DDS, no clock of its own: times come in.

#include <vdr/model/model.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vdr::robot {

struct SafetyLimits {
  double max_joint_speed_rad_s{3.0};  // each actuated joint's target, rad/s (or m/s)
  double max_wrist_speed_m_s{0.5};    // the wrist target's translation
  double max_wrist_turn_rad_s{3.0};   // the wrist target's rotation
  double lifespan_s{2.0};  // a command older than this (source stamp to arrival) is refused
  double deadline_s{0.1};  // no accepted command for this long: hold
  // A joint target beyond a limit by at most this much is clamped onto the
  // limit (counted in clamped()), as the VE's kinematics clamps it; further
  // out it is refused. 0: every target outside the limits is refused.
  double joint_limit_margin_rad{0.0};
  // Each accepted command becomes the reference at its source stamp plus the
  // smallest source-to-arrival delay seen since the motion (re)started plus
  // this much; between two commands the reference is interpolated. A command
  // that arrives later than that is the reference at once (counted in late()).
  // Jitter up to this much then changes nothing in the motion. 0: every
  // command is the reference on arrival. Less than deadline_s.
  double playout_delay_s{0.0};
};

struct RobotCommand {
  std::uint64_t sequence{0};
  std::int64_t source_stamp_ns{0};
  Eigen::Isometry3d T_world_wrist{Eigen::Isometry3d::Identity()};
  std::vector<std::pair<std::string, double>> joints;  // URDF joint name, target
};

struct CommandVerdict {
  bool accepted{false};
  std::string reason;  // why it was refused; empty when accepted
};

class CommandGate {
 public:
  // Starts holding `q_start` (q order) and `T_world_wrist_start`. Throws
  // std::invalid_argument for limits that are not positive and finite, or a
  // start of the wrong size.
  CommandGate(const model::Model& hand, const SafetyLimits& limits, Eigen::VectorXd q_start,
              const Eigen::Isometry3d& T_world_wrist_start);

  // Checks `command`, arrived at `now_ns` (same clock as its stamp); an
  // accepted one joins the commands to play out. A joint the command does not
  // name keeps the previous command's target.
  CommandVerdict submit(const RobotCommand& command, std::int64_t now_ns);

  // Moves the targets `dt_s` toward the reference at `now_ns` at the bounded
  // speeds, unless holding: no command accepted within the deadline before
  // `now_ns`.
  void advance(std::int64_t now_ns, double dt_s);

  const Eigen::VectorXd& joint_targets() const { return q_target_; }
  const Eigen::Isometry3d& wrist_target() const { return T_wrist_target_; }
  bool holding() const { return holding_; }
  // Sequence number of the last accepted command (nullopt before the first).
  std::optional<std::uint64_t> last_accepted() const { return last_sequence_; }
  // Times holding began (a deadline missed), since construction.
  std::uint64_t holds() const { return holds_; }
  // Joint targets clamped onto a limit (within the margin), since construction.
  std::uint64_t clamped() const { return clamped_; }
  // Accepted commands that arrived after their playout time, since construction.
  std::uint64_t late() const { return late_; }

 private:
  // An accepted command on the playout time line (source time).
  struct Waypoint {
    std::int64_t stamp_ns{0};
    Eigen::VectorXd q;
    Eigen::Isometry3d T_world_wrist{Eigen::Isometry3d::Identity()};
  };
  // Waypoints kept at most: far more than a playout delay below the deadline
  // holds at any command rate the link carries.
  static constexpr std::size_t kMaxWaypoints = 4096;

  const model::Model& hand_;
  SafetyLimits limits_;
  std::int64_t playout_ns_{0};
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXd q_target_, q_reference_;
  Eigen::Isometry3d T_wrist_target_, T_wrist_reference_;
  // Oldest first, the last accepted command at the back: the targets at the
  // motion's (re)start and the commands accepted since, minus those already
  // passed (the front is the one the reference is leaving).
  std::deque<Waypoint> plan_;
  std::int64_t min_delay_ns_{0};  // smallest source-to-arrival delay since the (re)start
  std::optional<std::uint64_t> last_sequence_;
  std::int64_t last_accept_ns_{0};
  bool holding_{true};  // nothing to follow until the first command
  std::uint64_t holds_{0};
  std::uint64_t clamped_{0};
  std::uint64_t late_{0};
};

}  // namespace vdr::robot
