#include "robot/conversions.hpp"

#include <vdr/service/common.hpp>

#include <algorithm>
#include <map>

namespace vdr::robot_service {

void to_command(const msg::HandCommand& in, robot::RobotCommand& out) {
  out.sequence = in.header().sequence_number();
  out.source_stamp_ns = static_cast<std::int64_t>(in.header().source_stamp_ns());
  out.T_world_wrist = service::from_msg(in.T_world_wrist());
  out.joints.resize(in.joints().size());
  for (std::size_t i = 0; i < in.joints().size(); ++i) {
    out.joints[i].first = in.joints()[i].joint().to_string();
    out.joints[i].second = in.joints()[i].position_rad();
  }
}

void to_joint_measurements(const model::Model& hand, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& q_dot, std::vector<msg::JointMeasurement>& out) {
  const auto& joints = hand.joints();
  std::vector<double> position(joints.size(), 0.0), velocity(joints.size(), 0.0);
  for (const model::Joint& j : joints) {
    if (j.q_index < 0) continue;
    position[static_cast<std::size_t>(j.index)] = q[j.q_index];
    velocity[static_cast<std::size_t>(j.index)] = q_dot[j.q_index];
  }
  for (const int m : hand.mimic_joints()) {
    const model::Mimic& mimic = *joints[static_cast<std::size_t>(m)].mimic;
    const auto driver = static_cast<std::size_t>(mimic.joint);
    position[static_cast<std::size_t>(m)] = mimic.offset + mimic.multiplier * position[driver];
    velocity[static_cast<std::size_t>(m)] = mimic.multiplier * velocity[driver];
  }
  std::size_t n = 0;
  for (const model::Joint& j : joints) n += j.type == model::JointType::kFixed ? 0 : 1;
  out.resize(n);
  std::size_t k = 0;
  for (const model::Joint& j : joints) {
    if (j.type == model::JointType::kFixed) continue;
    msg::JointMeasurement& m = out[k++];
    service::assign_name(m.joint(), j.name);
    m.position_rad(position[static_cast<std::size_t>(j.index)]);
    m.velocity_rad_s(velocity[static_cast<std::size_t>(j.index)]);
  }
}

void to_robot_state(const robot::RobotSim& sim, const std::vector<std::string>& objects,
                    const TelemetryContext& c, msg::RobotState& out) {
  const model::Model& hand = sim.hand();
  service::assign_name(out.source_id(), c.source_id);
  if (c.last_command != nullptr) {
    out.header(*c.last_command);
  } else {
    out.header(msg::Header{});
  }
  out.last_command_sequence(c.last_command_sequence);
  out.telemetry_sequence(c.telemetry_sequence);
  out.measured_ns(c.measured_ns);
  out.sim_time_s(sim.time_s());
  out.holding(c.holding);
  to_joint_measurements(hand, sim.joint_positions(), sim.joint_velocities(), out.joints());

  const std::vector<Eigen::Isometry3d> poses = sim.link_poses();
  out.links().resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    service::assign_name(out.links()[i].link(), hand.links()[i].name);
    service::to_msg(poses[i], out.links()[i].T_world_link());
  }

  const std::vector<robot::LinkContact> contacts = sim.link_contacts();
  const std::size_t n = std::min<std::size_t>(contacts.size(), msg::kMaxContacts);
  out.contacts().resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const robot::LinkContact& from = contacts[i];
    msg::LinkContactForce& to = out.contacts()[i];
    service::assign_name(to.link(), hand.links()[static_cast<std::size_t>(from.link)].name);
    service::assign_name(to.body(), from.body);
    service::to_msg(from.point_world_m, to.point_world_m());
    to.normal_force_n(from.normal_force_n);
  }

  const std::size_t m = std::min<std::size_t>(objects.size(), msg::kMaxRobotObjects);
  out.objects().resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    msg::MeasuredObject& o = out.objects()[i];
    service::assign_name(o.object(), objects[i]);
    service::to_msg(sim.body_pose(objects[i]), o.T_world_object());
    const Eigen::Matrix<double, 6, 1> twist = sim.body_twist(objects[i]);
    service::to_msg(Eigen::Vector3d(twist.head<3>()), o.linear_velocity_mps());
    service::to_msg(Eigen::Vector3d(twist.tail<3>()), o.angular_velocity_rad_s());
  }
}

void to_ack(const msg::HandCommand& command, const robot::CommandVerdict& verdict, bool was_holding,
            const std::string& source_id, std::uint64_t acked_ns, const AckCounts& counts,
            msg::CommandAck& out) {
  service::assign_name(out.source_id(), source_id);
  out.header(command.header());
  out.command_sequence(command.header().sequence_number());
  out.status(!verdict.accepted ? msg::COMMAND_REJECTED
             : was_holding     ? msg::COMMAND_ACCEPTED
                               : msg::COMMAND_EXECUTING);
  service::assign_name(out.reason(), verdict.reason);
  out.acked_ns(acked_ns);
  out.accepted_count(counts.accepted);
  out.rejected_count(counts.rejected);
  out.last_rejected_sequence(counts.last_rejected_sequence);
  service::assign_name(out.last_rejected_reason(), counts.last_rejected_reason);
}

GraspDetector::GraspDetector(int min_links, double attach_force_n, double release_force_n)
    : min_links_(min_links), attach_force_n_(attach_force_n), release_force_n_(release_force_n) {}

bool GraspDetector::update(const std::vector<robot::LinkContact>& contacts,
                           const std::string& object) {
  // A link may touch through several contact points: its force is their sum.
  std::map<int, double> force_of_link;
  for (const robot::LinkContact& c : contacts) {
    if (c.body == object) force_of_link[c.link] += c.normal_force_n;
  }
  const auto links_above = [&](double f_n) {
    return static_cast<int>(std::count_if(force_of_link.begin(), force_of_link.end(),
                                          [&](const auto& lf) { return lf.second >= f_n; }));
  };
  if (!attached_) {
    attached_ = links_above(attach_force_n_) >= min_links_;
  } else {
    attached_ = links_above(release_force_n_) >= min_links_;
  }
  return attached_;
}

void to_contact_forces(const model::Model& hand, const std::vector<robot::LinkContact>& contacts,
                       const std::string& object, double mu, const std::string& source_id,
                       const msg::Header& header, msg::ContactForces& out) {
  service::assign_name(out.source_id(), source_id);
  out.header(header);
  std::size_t n = 0;
  for (const robot::LinkContact& c : contacts) n += c.body == object ? 1 : 0;
  out.forces().resize(std::min<std::size_t>(n, msg::kMaxContacts));
  std::size_t k = 0;
  for (const robot::LinkContact& c : contacts) {
    if (c.body != object || k >= out.forces().size()) continue;
    msg::ContactForce& f = out.forces()[k++];
    f = msg::ContactForce{};
    service::assign_name(f.link(), hand.links()[static_cast<std::size_t>(c.link)].name);
    service::assign_name(f.object(), c.body);
    service::to_msg(c.point_world_m, f.point_world_m());
    f.normal_force_n(c.normal_force_n);
    f.total_force_n(c.normal_force_n);
    f.mu(mu);
    f.cone_satisfied(true);  // the physics' contacts stay in their cones by construction
  }
}

void to_grasp_status(bool attached, const std::string& object, const std::string& palm,
                     int contact_count, msg::Segment segment, const std::string& source_id,
                     const msg::Header& header, msg::GraspStatus& out) {
  service::assign_name(out.source_id(), source_id);
  out.header(header);
  out.segment(segment);
  out.coplanar_axis(msg::Condition{});
  out.force_balance(msg::Condition{});
  out.friction_cone(msg::Condition{});
  out.force_closure(false);
  out.epsilon_quality(0.0);
  out.stable(attached);
  out.attached(attached);
  service::assign_name(out.object(), object);
  service::assign_name(out.parent_frame(), attached ? palm : std::string("world"));
  out.contact_count(static_cast<std::uint32_t>(std::max(0, contact_count)));
}

}  // namespace vdr::robot_service
