#include "sample_values.hpp"

namespace vdr::test {

namespace {

void fill(msg::Vector3& v, ValueGen& g) {
  v.x(g.real());
  v.y(g.real());
  v.z(g.real());
}
void fill(msg::Quaternion& q, ValueGen& g) {
  q.x(g.real());
  q.y(g.real());
  q.z(g.real());
  q.w(g.real());
}
void fill(msg::Pose& p, ValueGen& g) {
  fill(p.position_m(), g);
  fill(p.orientation(), g);
}
void fill(msg::Header& h, ValueGen& g) {
  h.sequence_number(g.u64());
  h.source_stamp_ns(g.u64());
  h.stages().glove_ns(g.u64());
  h.stages().kinematics_ns(g.u64());
  h.stages().collision_ns(g.u64());
  h.stages().force_ns(g.u64());
  h.stages().grasp_ns(g.u64());
}
void fill(msg::Condition& c, ValueGen& g) {
  c.satisfied(g.flag());
  c.margin(g.real());
}
msg::Segment segment(ValueGen& g) { return static_cast<msg::Segment>(g.pick(7)); }

}  // namespace

// One instance (source_id) per topic, as each service writes: the profiles
// bound the instances a writer may hold.
void fill(msg::HandCommand& s, ValueGen& g) {
  s.source_id("glove");
  fill(s.header(), g);
  fill(s.T_world_wrist(), g);
  s.joints().resize(g.pick(5) + 1);
  for (auto& t : s.joints()) {
    t.joint(g.name("joint_"));
    t.position_rad(g.real());
  }
  s.segment(segment(g));
  s.closure(g.real());
}

void fill(msg::HandState& s, ValueGen& g) {
  s.source_id("kinematics");
  fill(s.header(), g);
  s.joints().resize(g.pick(6));
  for (auto& p : s.joints()) {
    p.joint(g.name("joint_"));
    p.position_rad(g.real());
    p.clamped(g.flag());
  }
  s.links().resize(g.pick(6) + 1);
  for (auto& l : s.links()) {
    l.link(g.name("link_"));
    fill(l.T_world_link(), g);
  }
  s.clamped_count(g.u32());
}

void fill(msg::ContactSet& s, ValueGen& g) {
  s.source_id("collision");
  fill(s.header(), g);
  s.contacts().resize(g.pick(4));
  for (auto& c : s.contacts()) {
    c.link(g.name("link_"));
    c.object(g.name("object_"));
    fill(c.point_world_m(), g);
    fill(c.normal_world(), g);
    c.depth_m(g.real());
    fill(c.T_object_link(), g);
    fill(c.T_world_object(), g);
  }
  s.links_in_contact().resize(g.pick(4));
  for (auto& n : s.links_in_contact()) n = g.name("red_");
  s.dropped_contacts(static_cast<std::uint32_t>(g.pick(3)));
}

void fill(msg::ContactForces& s, ValueGen& g) {
  s.source_id("force");
  fill(s.header(), g);
  s.forces().resize(g.pick(4) + 1);
  for (auto& f : s.forces()) {
    f.link(g.name("link_"));
    f.object(g.name("object_"));
    fill(f.point_world_m(), g);
    fill(f.normal_world(), g);
    fill(f.pushing_axis_world(), g);
    f.x_m(g.real());
    f.xdot_mps(g.real());
    f.xddot_mps2(g.real());
    f.normal_force_n(g.real());
    f.theta_rad(g.real());
    f.total_force_n(g.real());
    f.mu(g.real());
    f.cone_satisfied(g.flag());
    f.samples(g.u32());
  }
}

void fill(msg::GraspStatus& s, ValueGen& g) {
  s.source_id("grasp");
  fill(s.header(), g);
  s.segment(segment(g));
  fill(s.coplanar_axis(), g);
  fill(s.force_balance(), g);
  fill(s.friction_cone(), g);
  s.force_closure(g.flag());
  s.epsilon_quality(g.real());
  s.stable(g.flag());
  s.attached(g.flag());
  s.object(g.name("object_"));
  s.parent_frame(g.name("frame_"));
  s.contact_count(g.u32());
}

void fill(msg::GraspEvent& s, ValueGen& g) {
  s.source_id("grasp");
  fill(s.header(), g);
  s.event_number(g.pick(1000) + 1);
  s.kind(static_cast<msg::GraspEventKind>(g.pick(4)));
  s.from_segment(segment(g));
  s.to_segment(segment(g));
  s.object(g.name("object_"));
  s.reason(g.name("because the conditions (a), (b) and (c) held for 0.2 s: ") +
           std::string(60, 'x'));
}

void fill(msg::ObjectState& s, ValueGen& g) {
  s.object_id("cylinder");  // one instance: a state topic keeps the last sample of each
  s.source_id(g.name("grasp-"));
  fill(s.header(), g);
  s.parent_frame(g.name("frame_"));
  fill(s.T_parent_object(), g);
  fill(s.T_world_object(), g);
  fill(s.linear_velocity_mps(), g);
  s.attached(g.flag());
  s.resting(g.flag());
}

void fill(msg::RobotState& s, ValueGen& g) {
  s.source_id("robot");
  fill(s.header(), g);
  s.last_command_sequence(g.u64());
  s.telemetry_sequence(g.u64());
  s.measured_ns(g.u64());
  s.sim_time_s(g.real());
  s.holding(g.flag());
  s.joints().resize(g.pick(6));
  for (auto& j : s.joints()) {
    j.joint(g.name("joint_"));
    j.position_rad(g.real());
    j.velocity_rad_s(g.real());
  }
  s.links().resize(g.pick(5));
  for (auto& l : s.links()) {
    l.link(g.name("link_"));
    fill(l.T_world_link(), g);
  }
  s.contacts().resize(g.pick(4));
  for (auto& c : s.contacts()) {
    c.link(g.name("link_"));
    c.body(g.name("body_"));
    fill(c.point_world_m(), g);
    c.normal_force_n(g.real());
  }
  s.objects().resize(g.pick(2) + 1);
  for (auto& o : s.objects()) {
    o.object(g.name("object_"));
    fill(o.T_world_object(), g);
    fill(o.linear_velocity_mps(), g);
    fill(o.angular_velocity_rad_s(), g);
  }
}

void fill(msg::CommandAck& s, ValueGen& g) {
  s.source_id("robot");
  fill(s.header(), g);
  s.command_sequence(g.u64());
  s.status(static_cast<msg::CommandStatus>(g.pick(3)));
  s.reason(g.name("joint index_mcp: target 9 rad outside [0, 1.6] "));
  s.acked_ns(g.u64());
  s.accepted_count(g.u64());
  s.rejected_count(g.u64());
  s.last_rejected_sequence(g.u64());
  s.last_rejected_reason(g.name("stale: "));
}

}  // namespace vdr::test
