#include <vdr/viz/conversions.hpp>

#include <vdr/core/segment.hpp>

#include <array>

namespace vdr::viz {

using nlohmann::json;

json to_time_json(std::uint64_t stamp_ns) {
  return {{"sec", stamp_ns / 1'000'000'000ULL}, {"nsec", stamp_ns % 1'000'000'000ULL}};
}

json to_json(const msg::Vector3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

json to_json(const msg::Quaternion& q) {
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}

json to_json(const msg::Pose& pose) {
  return {{"position", to_json(pose.position_m())}, {"orientation", to_json(pose.orientation())}};
}

json pose_to_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d p = T.translation();
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

std::string segment_name(msg::Segment segment) {
  const auto i = static_cast<std::uint32_t>(segment);
  if (i >= core::kSegmentNames.size()) return "invalid(" + std::to_string(i) + ")";
  return std::string(core::kSegmentNames(static_cast<core::Segment>(i)));
}

std::string event_kind_name(msg::GraspEventKind kind) {
  const auto i = static_cast<std::uint32_t>(kind);
  if (i >= core::kEventKindNames.size()) return "invalid(" + std::to_string(i) + ")";
  return std::string(core::kEventKindNames(static_cast<core::EventKind>(i)));
}

json frame_transform(std::uint64_t stamp_ns, const std::string& parent_frame,
                     const std::string& child_frame, const msg::Pose& T_parent_child) {
  return {{"timestamp", to_time_json(stamp_ns)},
          {"parent_frame_id", parent_frame},
          {"child_frame_id", child_frame},
          {"translation", to_json(T_parent_child.position_m())},
          {"rotation", to_json(T_parent_child.orientation())}};
}

json frame_transform(std::uint64_t stamp_ns, const std::string& parent_frame,
                     const std::string& child_frame, const Eigen::Isometry3d& T_parent_child) {
  const json pose = pose_to_json(T_parent_child);
  return {{"timestamp", to_time_json(stamp_ns)},
          {"parent_frame_id", parent_frame},
          {"child_frame_id", child_frame},
          {"translation", pose["position"]},
          {"rotation", pose["orientation"]}};
}

json hand_transforms(const msg::HandState& s) {
  json out = json::array();
  const std::uint64_t stamp = s.header().source_stamp_ns();
  for (const auto& l : s.links()) {
    out.push_back(frame_transform(stamp, "world", l.link().to_string(), l.T_world_link()));
  }
  return out;
}

json object_transform(const msg::ObjectState& s) {
  return frame_transform(s.header().source_stamp_ns(), s.parent_frame().to_string(),
                         s.object_id().to_string(), s.T_parent_object());
}

json hand_state_json(const msg::HandState& s) {
  json joints = json::array();
  for (const auto& j : s.joints()) {
    joints.push_back({{"joint", j.joint().to_string()},
                      {"position_rad", j.position_rad()},
                      {"clamped", j.clamped()}});
  }
  return {{"sequence", s.header().sequence_number()},
          {"joints", joints},
          {"clamped_count", s.clamped_count()}};
}

json contact_set_json(const msg::ContactSet& s) {
  json contacts = json::array();
  for (const auto& c : s.contacts()) {
    contacts.push_back({{"link", c.link().to_string()},
                        {"object", c.object().to_string()},
                        {"depth_m", c.depth_m()},
                        {"point_world_m", to_json(c.point_world_m())}});
  }
  json links = json::array();
  for (const auto& l : s.links_in_contact()) links.push_back(l.to_string());
  return {{"sequence", s.header().sequence_number()},
          {"contacts", contacts},
          {"links_in_contact", links}};
}

json contact_forces_json(const msg::ContactForces& s) {
  json forces = json::array();
  for (const auto& f : s.forces()) {
    forces.push_back({{"link", f.link().to_string()},
                      {"object", f.object().to_string()},
                      {"normal_force_n", f.normal_force_n()},
                      {"total_force_n", f.total_force_n()},
                      {"theta_rad", f.theta_rad()},
                      {"x_m", f.x_m()},
                      {"xdot_mps", f.xdot_mps()},
                      {"mu", f.mu()},
                      {"cone_satisfied", f.cone_satisfied()}});
  }
  return {{"sequence", s.header().sequence_number()}, {"forces", forces}};
}

json grasp_status_json(const msg::GraspStatus& s) {
  auto condition = [](const msg::Condition& c) {
    return json{{"satisfied", c.satisfied()}, {"margin", c.margin()}};
  };
  return {{"sequence", s.header().sequence_number()},
          {"segment", segment_name(s.segment())},
          {"coplanar_axis", condition(s.coplanar_axis())},
          {"force_balance", condition(s.force_balance())},
          {"friction_cone", condition(s.friction_cone())},
          {"force_closure", s.force_closure()},
          {"epsilon_quality", s.epsilon_quality()},
          {"stable", s.stable()},
          {"attached", s.attached()},
          {"object", s.object().to_string()},
          {"parent_frame", s.parent_frame().to_string()},
          {"contact_count", s.contact_count()}};
}

json grasp_event_json(const msg::GraspEvent& s) {
  return {{"sequence", s.header().sequence_number()},
          {"kind", event_kind_name(s.kind())},
          {"from_segment", segment_name(s.from_segment())},
          {"to_segment", segment_name(s.to_segment())},
          {"object", s.object().to_string()},
          {"reason", s.reason().to_string()}};
}

json object_state_json(const msg::ObjectState& s) {
  return {{"object_id", s.object_id().to_string()},
          {"parent_frame", s.parent_frame().to_string()},
          {"attached", s.attached()},
          {"resting", s.resting()},
          {"T_world_object", to_json(s.T_world_object())},
          {"T_parent_object", to_json(s.T_parent_object())}};
}

std::string dump_payload(const json& payload) {
  return payload.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace vdr::viz
