#pragma once
// vdr-robot's edge: HandCommand into the gate's command, the physics'
// measurements into RobotState, the gate's verdicts into CommandAck, and for
// the direct topology (--operator-feedback) the robot's contacts into the
// ContactForces and GraspStatus the glove's operator model perceives. The
// logic stays in common/robot; nothing here decides anything but the
// attach of the feedback's grasp status (GraspDetector).

#include <vdr/robot/command_gate.hpp>
#include <vdr/robot/robot_sim.hpp>

#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/robot.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vdr::robot_service {

int run(int argc, char** argv);

// `out` takes the command's sequence number, source stamp, wrist pose and
// joint targets (by name; the gate checks them).
void to_command(const msg::HandCommand& in, robot::RobotCommand& out);

// Every movable joint of `hand` in joint order, mimic joints from their
// coupling of the measured driver (MuJoCo keeps it as an equality).
void to_joint_measurements(const model::Model& hand, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& q_dot, std::vector<msg::JointMeasurement>& out);

struct TelemetryContext {
  std::string source_id;
  const msg::Header* last_command{nullptr};  // header of the last accepted command; null: none
  std::uint64_t last_command_sequence{0};
  std::uint64_t telemetry_sequence{0};
  std::uint64_t measured_ns{0};
  bool holding{true};
};

// One RobotState from the world as it is now; `objects` are the scene's
// graspable bodies.
void to_robot_state(const robot::RobotSim& sim, const std::vector<std::string>& objects,
                    const TelemetryContext& context, msg::RobotState& out);

// The running counts every ack carries (docs/topics.md).
struct AckCounts {
  std::uint64_t accepted{0};
  std::uint64_t rejected{0};
  std::uint64_t last_rejected_sequence{0};
  std::string last_rejected_reason;
};

// The verdict on `command`; `was_holding`: the gate held before it (an
// accepted command then starts the motion: COMMAND_ACCEPTED, else
// COMMAND_EXECUTING). `counts` must already include this verdict.
void to_ack(const msg::HandCommand& command, const robot::CommandVerdict& verdict, bool was_holding,
            const std::string& source_id, std::uint64_t acked_ns, const AckCounts& counts,
            msg::CommandAck& out);

// The grasp as the robot's contacts show it: attached once `min_links` hand
// links each push the object with at least `attach_force_n`; released once
// fewer than `min_links` push it with at least `release_force_n` (the gap
// between the two is the hysteresis).
class GraspDetector {
 public:
  GraspDetector(int min_links, double attach_force_n, double release_force_n);
  // Returns attached().
  bool update(const std::vector<robot::LinkContact>& contacts, const std::string& object);
  bool attached() const { return attached_; }

 private:
  int min_links_;
  double attach_force_n_;
  double release_force_n_;
  bool attached_{false};
};

// The robot's own contacts with `object` as ContactForces for the operator
// model: link, object, point and normal force as measured (total_force_n the
// same, mu the physics' friction); what the VE's force model computes and the
// physics does not (deformation, its rates, the friction angle) is 0.
void to_contact_forces(const model::Model& hand, const std::vector<robot::LinkContact>& contacts,
                       const std::string& object, double mu, const std::string& source_id,
                       const msg::Header& header, msg::ContactForces& out);

// The grasp status for the operator model: `attached` and `stable` from the
// detector, the segment the operator commanded, the parent frame the palm
// while attached; the VE's conditions (a)-(c) and force closure are not
// evaluated on the robot (false, margin 0).
void to_grasp_status(bool attached, const std::string& object, const std::string& palm,
                     int contact_count, msg::Segment segment, const std::string& source_id,
                     const msg::Header& header, msg::GraspStatus& out);

}  // namespace vdr::robot_service
