#include <vdr/msg_json/msg_json.hpp>

#include <vdr/core/segment.hpp>

#include <array>
#include <cctype>
#include <cstdint>

namespace vdr::msg_json {

namespace {

std::string upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

// `short_name` null: the value is outside the enum.
std::string name(const char* short_name, std::uint32_t value, const char* idl_prefix,
                 EnumStyle style) {
  if (style == EnumStyle::kShortName) {
    return short_name ? std::string(short_name) : "invalid(" + std::to_string(value) + ")";
  }
  return idl_prefix + (short_name ? upper(short_name) : std::string("UNKNOWN"));
}

Json u64(std::uint64_t v, const Options& o) {
  return o.u64 == U64Style::kText ? Json(std::to_string(v)) : Json(v);
}

}  // namespace

std::string segment_name(msg::Segment segment, EnumStyle style) {
  const auto i = static_cast<std::uint32_t>(segment);
  const bool known = i < core::kSegmentNames.size();
  const std::string short_name =
      known ? std::string(core::kSegmentNames(static_cast<core::Segment>(i))) : "";
  return name(known ? short_name.c_str() : nullptr, i, "SEGMENT_", style);
}

std::string event_kind_name(msg::GraspEventKind kind, EnumStyle style) {
  const auto i = static_cast<std::uint32_t>(kind);
  const bool known = i < core::kEventKindNames.size();
  const std::string short_name =
      known ? std::string(core::kEventKindNames(static_cast<core::EventKind>(i))) : "";
  return name(known ? short_name.c_str() : nullptr, i, "EVENT_", style);
}

std::string command_status_name(msg::CommandStatus status, EnumStyle style) {
  static constexpr std::array<const char*, 3> kNames{"accepted", "executing", "rejected"};
  const auto i = static_cast<std::uint32_t>(status);
  return name(i < kNames.size() ? kNames[i] : nullptr, i, "COMMAND_", style);
}

Json to_json(msg::Segment segment, const Options& o) {
  if (o.enums == EnumStyle::kNumber) return static_cast<int>(segment);
  return segment_name(segment, o.enums);
}

Json to_json(msg::GraspEventKind kind, const Options& o) {
  if (o.enums == EnumStyle::kNumber) return static_cast<int>(kind);
  return event_kind_name(kind, o.enums);
}

Json to_json(msg::CommandStatus status, const Options& o) {
  if (o.enums == EnumStyle::kNumber) return static_cast<int>(status);
  return command_status_name(status, o.enums);
}

Json to_json(const msg::Vector3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

Json to_json(const msg::Quaternion& q) {
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}

Json to_json(const msg::Pose& p) {
  return {{"position_m", to_json(p.position_m())}, {"orientation", to_json(p.orientation())}};
}

Json to_json(const msg::Condition& c) {
  return {{"satisfied", c.satisfied()}, {"margin", c.margin()}};
}

Json to_json(const msg::JointTarget& t) {
  return {{"joint", t.joint().to_string()}, {"position_rad", t.position_rad()}};
}

Json to_json(const msg::JointPosition& p) {
  return {{"joint", p.joint().to_string()},
          {"position_rad", p.position_rad()},
          {"clamped", p.clamped()}};
}

Json to_json(const msg::LinkPose& l) {
  return {{"link", l.link().to_string()}, {"T_world_link", to_json(l.T_world_link())}};
}

Json to_json(const msg::Contact& c) {
  return {{"link", c.link().to_string()},
          {"object", c.object().to_string()},
          {"point_world_m", to_json(c.point_world_m())},
          {"normal_world", to_json(c.normal_world())},
          {"depth_m", c.depth_m()},
          {"T_object_link", to_json(c.T_object_link())},
          {"T_world_object", to_json(c.T_world_object())}};
}

Json to_json(const msg::ContactForce& f) {
  return {{"link", f.link().to_string()},
          {"object", f.object().to_string()},
          {"point_world_m", to_json(f.point_world_m())},
          {"normal_world", to_json(f.normal_world())},
          {"pushing_axis_world", to_json(f.pushing_axis_world())},
          {"x_m", f.x_m()},
          {"xdot_mps", f.xdot_mps()},
          {"xddot_mps2", f.xddot_mps2()},
          {"normal_force_n", f.normal_force_n()},
          {"theta_rad", f.theta_rad()},
          {"total_force_n", f.total_force_n()},
          {"mu", f.mu()},
          {"cone_satisfied", f.cone_satisfied()},
          {"samples", f.samples()}};
}

Json to_json(const msg::JointMeasurement& j) {
  return {{"joint", j.joint().to_string()},
          {"position_rad", j.position_rad()},
          {"velocity_rad_s", j.velocity_rad_s()}};
}

Json to_json(const msg::LinkContactForce& c) {
  return {{"link", c.link().to_string()},
          {"body", c.body().to_string()},
          {"point_world_m", to_json(c.point_world_m())},
          {"normal_force_n", c.normal_force_n()}};
}

Json to_json(const msg::MeasuredObject& m) {
  return {{"object", m.object().to_string()},
          {"T_world_object", to_json(m.T_world_object())},
          {"linear_velocity_mps", to_json(m.linear_velocity_mps())},
          {"angular_velocity_rad_s", to_json(m.angular_velocity_rad_s())}};
}

Json to_json(const msg::Header& h, const Options& o) {
  const auto& s = h.stages();
  return {{"sequence_number", u64(h.sequence_number(), o)},
          {"source_stamp_ns", u64(h.source_stamp_ns(), o)},
          {"stages",
           {{"glove_ns", u64(s.glove_ns(), o)},
            {"kinematics_ns", u64(s.kinematics_ns(), o)},
            {"collision_ns", u64(s.collision_ns(), o)},
            {"force_ns", u64(s.force_ns(), o)},
            {"grasp_ns", u64(s.grasp_ns(), o)}}}};
}

namespace {

template <class Sequence>
Json array_of(const Sequence& items) {
  Json out = Json::array();
  for (const auto& item : items) out.push_back(to_json(item));
  return out;
}

}  // namespace

Json to_json(const msg::HandCommand& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},      {"header", to_json(m.header(), o)},
          {"T_world_wrist", to_json(m.T_world_wrist())}, {"joints", array_of(m.joints())},
          {"segment", to_json(m.segment(), o)},          {"closure", m.closure()}};
}

Json to_json(const msg::HandState& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"joints", array_of(m.joints())},
          {"links", array_of(m.links())},
          {"clamped_count", m.clamped_count()}};
}

Json to_json(const msg::ContactSet& m, const Options& o) {
  Json links = Json::array();
  for (const auto& l : m.links_in_contact()) links.push_back(l.to_string());
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"contacts", array_of(m.contacts())},
          {"links_in_contact", std::move(links)},
          {"dropped_contacts", m.dropped_contacts()}};
}

Json to_json(const msg::ContactForces& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"forces", array_of(m.forces())}};
}

Json to_json(const msg::GraspStatus& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"segment", to_json(m.segment(), o)},
          {"coplanar_axis", to_json(m.coplanar_axis())},
          {"force_balance", to_json(m.force_balance())},
          {"friction_cone", to_json(m.friction_cone())},
          {"force_closure", m.force_closure()},
          {"epsilon_quality", m.epsilon_quality()},
          {"stable", m.stable()},
          {"attached", m.attached()},
          {"object", m.object().to_string()},
          {"parent_frame", m.parent_frame().to_string()},
          {"contact_count", m.contact_count()}};
}

Json to_json(const msg::GraspEvent& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"event_number", u64(m.event_number(), o)},
          {"kind", to_json(m.kind(), o)},
          {"from_segment", to_json(m.from_segment(), o)},
          {"to_segment", to_json(m.to_segment(), o)},
          {"object", m.object().to_string()},
          {"reason", m.reason().to_string()}};
}

Json to_json(const msg::ObjectState& m, const Options& o) {
  return {{"object_id", m.object_id().to_string()},
          {"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"parent_frame", m.parent_frame().to_string()},
          {"T_parent_object", to_json(m.T_parent_object())},
          {"T_world_object", to_json(m.T_world_object())},
          {"linear_velocity_mps", to_json(m.linear_velocity_mps())},
          {"attached", m.attached()},
          {"resting", m.resting()}};
}

Json to_json(const msg::RobotState& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"last_command_sequence", u64(m.last_command_sequence(), o)},
          {"telemetry_sequence", u64(m.telemetry_sequence(), o)},
          {"measured_ns", u64(m.measured_ns(), o)},
          {"sim_time_s", m.sim_time_s()},
          {"holding", m.holding()},
          {"joints", array_of(m.joints())},
          {"links", array_of(m.links())},
          {"contacts", array_of(m.contacts())},
          {"objects", array_of(m.objects())}};
}

Json to_json(const msg::CommandAck& m, const Options& o) {
  return {{"source_id", m.source_id().to_string()},
          {"header", to_json(m.header(), o)},
          {"command_sequence", u64(m.command_sequence(), o)},
          {"status", to_json(m.status(), o)},
          {"reason", m.reason().to_string()},
          {"acked_ns", u64(m.acked_ns(), o)},
          {"accepted_count", u64(m.accepted_count(), o)},
          {"rejected_count", u64(m.rejected_count(), o)},
          {"last_rejected_sequence", u64(m.last_rejected_sequence(), o)},
          {"last_rejected_reason", m.last_rejected_reason().to_string()}};
}

}  // namespace vdr::msg_json
