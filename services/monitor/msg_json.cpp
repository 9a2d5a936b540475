#include "msg_json.hpp"

#include <vdr/core/segment.hpp>

#include <cmath>
#include <sstream>

namespace vdr::monitor {

using json = nlohmann::ordered_json;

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
  return {{"sequence_number", h.sequence_number()},
          {"source_stamp_ns", h.source_stamp_ns()},
          {"stages",
           {{"glove_ns", s.glove_ns()},
            {"kinematics_ns", s.kinematics_ns()},
            {"collision_ns", s.collision_ns()},
            {"force_ns", s.force_ns()},
            {"grasp_ns", s.grasp_ns()}}}};
}

json j(const msg::Condition& c) { return {{"satisfied", c.satisfied()}, {"margin", c.margin()}}; }

std::string event_kind_name(msg::GraspEventKind k) {
  return core::idl_name(static_cast<core::EventKind>(k));
}

}  // namespace

std::string segment_name(msg::Segment s) { return core::idl_name(static_cast<core::Segment>(s)); }

json to_json(const msg::HandCommand& m) {
  json joints = json::array();
  for (const auto& t : m.joints()) {
    joints.push_back({{"joint", t.joint().to_string()}, {"position_rad", t.position_rad()}});
  }
  return {{"source_id", m.source_id().to_string()}, {"header", j(m.header())},
          {"T_world_wrist", j(m.T_world_wrist())},  {"joints", std::move(joints)},
          {"segment", segment_name(m.segment())},   {"closure", m.closure()}};
}

json to_json(const msg::HandState& m) {
  json joints = json::array();
  for (const auto& p : m.joints()) {
    joints.push_back({{"joint", p.joint().to_string()},
                      {"position_rad", p.position_rad()},
                      {"clamped", p.clamped()}});
  }
  json links = json::array();
  for (const auto& l : m.links()) {
    links.push_back({{"link", l.link().to_string()}, {"T_world_link", j(l.T_world_link())}});
  }
  return {{"source_id", m.source_id().to_string()},
          {"header", j(m.header())},
          {"joints", std::move(joints)},
          {"links", std::move(links)},
          {"clamped_count", m.clamped_count()}};
}

json to_json(const msg::ContactSet& m) {
  json contacts = json::array();
  for (const auto& c : m.contacts()) {
    contacts.push_back({{"link", c.link().to_string()},
                        {"object", c.object().to_string()},
                        {"point_world_m", j(c.point_world_m())},
                        {"normal_world", j(c.normal_world())},
                        {"depth_m", c.depth_m()},
                        {"T_object_link", j(c.T_object_link())},
                        {"T_world_object", j(c.T_world_object())}});
  }
  json links = json::array();
  for (const auto& l : m.links_in_contact()) links.push_back(l.to_string());
  return {{"source_id", m.source_id().to_string()},
          {"header", j(m.header())},
          {"contacts", std::move(contacts)},
          {"links_in_contact", std::move(links)},
          {"dropped_contacts", m.dropped_contacts()}};
}

json to_json(const msg::ContactForces& m) {
  json forces = json::array();
  for (const auto& f : m.forces()) {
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
  return {{"source_id", m.source_id().to_string()},
          {"header", j(m.header())},
          {"forces", std::move(forces)}};
}

json to_json(const msg::GraspStatus& m) {
  return {{"source_id", m.source_id().to_string()},
          {"header", j(m.header())},
          {"segment", segment_name(m.segment())},
          {"coplanar_axis", j(m.coplanar_axis())},
          {"force_balance", j(m.force_balance())},
          {"friction_cone", j(m.friction_cone())},
          {"force_closure", m.force_closure()},
          {"epsilon_quality", m.epsilon_quality()},
          {"stable", m.stable()},
          {"attached", m.attached()},
          {"object", m.object().to_string()},
          {"parent_frame", m.parent_frame().to_string()},
          {"contact_count", m.contact_count()}};
}

json to_json(const msg::GraspEvent& m) {
  return {{"source_id", m.source_id().to_string()},
          {"header", j(m.header())},
          {"kind", event_kind_name(m.kind())},
          {"from_segment", segment_name(m.from_segment())},
          {"to_segment", segment_name(m.to_segment())},
          {"object", m.object().to_string()},
          {"reason", m.reason().to_string()}};
}

json to_json(const msg::ObjectState& m) {
  return {{"object_id", m.object_id().to_string()},
          {"source_id", m.source_id().to_string()},
          {"header", j(m.header())},
          {"parent_frame", m.parent_frame().to_string()},
          {"T_parent_object", j(m.T_parent_object())},
          {"T_world_object", j(m.T_world_object())},
          {"linear_velocity_mps", j(m.linear_velocity_mps())},
          {"attached", m.attached()},
          {"resting", m.resting()}};
}

namespace {

std::string scalar(const json& v) {
  if (v.is_string()) return json(v.get<std::string>()).dump();  // quoted, escaped
  if (v.is_null()) return "null";
  return v.dump();
}

void yaml(const json& v, int indent, std::ostringstream& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (v.is_object()) {
    for (const auto& [key, value] : v.items()) {
      out << pad << key << ":";
      if ((value.is_object() || value.is_array()) && !value.empty()) {
        out << "\n";
        yaml(value, indent + 2, out);
      } else if (value.is_object()) {
        out << " {}\n";
      } else if (value.is_array()) {
        out << " []\n";
      } else {
        out << " " << scalar(value) << "\n";
      }
    }
  } else if (v.is_array()) {
    for (const auto& value : v) {
      if (value.is_object() && !value.empty()) {
        // The first member on the dash line, the rest aligned under it.
        std::ostringstream inner;
        yaml(value, indent + 2, inner);
        std::string text = inner.str();
        out << pad << "- " << text.substr(static_cast<std::size_t>(indent + 2));
      } else if (value.is_array() && !value.empty()) {
        out << pad << "-\n";
        yaml(value, indent + 2, out);
      } else {
        out << pad << "- " << scalar(value) << "\n";
      }
    }
  } else {
    out << pad << scalar(v) << "\n";
  }
}

}  // namespace

std::string to_yaml(const json& j) {
  std::ostringstream out;
  yaml(j, 0, out);
  return out.str();
}

}  // namespace vdr::monitor
