#include "sample_values.hpp"

namespace vdr::test {

using nlohmann::json;

namespace {

json j(const msg::Vector3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
json j(const msg::Quaternion& q) {
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}
json j(const msg::Pose& p) {
  return {{"position_m", j(p.position_m())}, {"orientation", j(p.orientation())}};
}
json j(const msg::Header& h) {
  const auto& s = h.stages();
  return {{"sequence_number", std::to_string(h.sequence_number())},
          {"source_stamp_ns", std::to_string(h.source_stamp_ns())},
          {"stages",
           {{"glove_ns", std::to_string(s.glove_ns())},
            {"kinematics_ns", std::to_string(s.kinematics_ns())},
            {"collision_ns", std::to_string(s.collision_ns())},
            {"force_ns", std::to_string(s.force_ns())},
            {"grasp_ns", std::to_string(s.grasp_ns())}}}};
}
json j(const msg::Condition& c) { return {{"satisfied", c.satisfied()}, {"margin", c.margin()}}; }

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

json to_json(const msg::HandCommand& s) {
  json joints = json::array();
  for (const auto& t : s.joints())
    joints.push_back({{"joint", t.joint().to_string()}, {"position_rad", t.position_rad()}});
  return {{"source_id", s.source_id().to_string()},   {"header", j(s.header())},
          {"T_world_wrist", j(s.T_world_wrist())},    {"joints", joints},
          {"segment", static_cast<int>(s.segment())}, {"closure", s.closure()}};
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

json to_json(const msg::HandState& s) {
  json joints = json::array(), links = json::array();
  for (const auto& p : s.joints()) {
    joints.push_back({{"joint", p.joint().to_string()},
                      {"position_rad", p.position_rad()},
                      {"clamped", p.clamped()}});
  }
  for (const auto& l : s.links())
    links.push_back({{"link", l.link().to_string()}, {"T_world_link", j(l.T_world_link())}});
  return {{"source_id", s.source_id().to_string()},
          {"header", j(s.header())},
          {"joints", joints},
          {"links", links},
          {"clamped_count", s.clamped_count()}};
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

json to_json(const msg::ContactSet& s) {
  json contacts = json::array(), links = json::array();
  for (const auto& c : s.contacts()) {
    contacts.push_back({{"link", c.link().to_string()},
                        {"object", c.object().to_string()},
                        {"point_world_m", j(c.point_world_m())},
                        {"normal_world", j(c.normal_world())},
                        {"depth_m", c.depth_m()},
                        {"T_object_link", j(c.T_object_link())},
                        {"T_world_object", j(c.T_world_object())}});
  }
  for (const auto& n : s.links_in_contact()) links.push_back(n.to_string());
  return {{"source_id", s.source_id().to_string()},
          {"header", j(s.header())},
          {"contacts", contacts},
          {"links_in_contact", links},
          {"dropped_contacts", s.dropped_contacts()}};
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

json to_json(const msg::ContactForces& s) {
  json forces = json::array();
  for (const auto& f : s.forces()) {
    forces.push_back({{"link", f.link().to_string()},
                      {"object", f.object().to_string()},
                      {"point_world_m", j(f.point_world_m())},
                      {"normal_world", j(f.normal_world())},
                      {"pushing_axis_world", j(f.pushing_axis_world())},
                      {"x_m", f.x_m()},
                      {"xdot_mps", f.xdot_mps()},
                      {"xddot_mps2", f.xddot_mps2()},
                      {"normal_force_n", f.normal_force_n()},
                      {"theta_rad", f.theta_rad()},
                      {"total_force_n", f.total_force_n()},
                      {"mu", f.mu()},
                      {"cone_satisfied", f.cone_satisfied()},
                      {"samples", f.samples()}});
  }
  return {{"source_id", s.source_id().to_string()}, {"header", j(s.header())}, {"forces", forces}};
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

json to_json(const msg::GraspStatus& s) {
  return {{"source_id", s.source_id().to_string()},
          {"header", j(s.header())},
          {"segment", static_cast<int>(s.segment())},
          {"coplanar_axis", j(s.coplanar_axis())},
          {"force_balance", j(s.force_balance())},
          {"friction_cone", j(s.friction_cone())},
          {"force_closure", s.force_closure()},
          {"epsilon_quality", s.epsilon_quality()},
          {"stable", s.stable()},
          {"attached", s.attached()},
          {"object", s.object().to_string()},
          {"parent_frame", s.parent_frame().to_string()},
          {"contact_count", s.contact_count()}};
}

void fill(msg::GraspEvent& s, ValueGen& g) {
  s.source_id("grasp");
  fill(s.header(), g);
  s.kind(static_cast<msg::GraspEventKind>(g.pick(4)));
  s.from_segment(segment(g));
  s.to_segment(segment(g));
  s.object(g.name("object_"));
  s.reason(g.name("because the conditions (a), (b) and (c) held for 0.2 s: ") +
           std::string(60, 'x'));
}

json to_json(const msg::GraspEvent& s) {
  return {{"source_id", s.source_id().to_string()},
          {"header", j(s.header())},
          {"kind", static_cast<int>(s.kind())},
          {"from_segment", static_cast<int>(s.from_segment())},
          {"to_segment", static_cast<int>(s.to_segment())},
          {"object", s.object().to_string()},
          {"reason", s.reason().to_string()}};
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

json to_json(const msg::ObjectState& s) {
  return {{"object_id", s.object_id().to_string()},
          {"source_id", s.source_id().to_string()},
          {"header", j(s.header())},
          {"parent_frame", s.parent_frame().to_string()},
          {"T_parent_object", j(s.T_parent_object())},
          {"T_world_object", j(s.T_world_object())},
          {"linear_velocity_mps", j(s.linear_velocity_mps())},
          {"attached", s.attached()},
          {"resting", s.resting()}};
}

}  // namespace vdr::test
