#include <vdr/viz/conversions.hpp>

#include <vdr/msg_json/msg_json.hpp>

#include <initializer_list>

namespace vdr::viz {

using nlohmann::json;

namespace {

const msg_json::Options kOptions{msg_json::EnumStyle::kShortName, msg_json::U64Style::kNumber};

// The members `keys` of a sample's JSON.
json pick(const msg_json::Json& from, std::initializer_list<const char*> keys) {
  json out = json::object();
  for (const char* key : keys) out[key] = json(from.at(key));
  return out;
}

}  // namespace

json to_time_json(std::uint64_t stamp_ns) {
  return {{"sec", stamp_ns / 1'000'000'000ULL}, {"nsec", stamp_ns % 1'000'000'000ULL}};
}

json to_json(const msg::Pose& pose) {
  return {{"position", json(msg_json::to_json(pose.position_m()))},
          {"orientation", json(msg_json::to_json(pose.orientation()))}};
}

json pose_to_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d p = T.translation();
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json frame_transform(std::uint64_t stamp_ns, const std::string& parent_frame,
                     const std::string& child_frame, const msg::Pose& T_parent_child) {
  return {{"timestamp", to_time_json(stamp_ns)},
          {"parent_frame_id", parent_frame},
          {"child_frame_id", child_frame},
          {"translation", json(msg_json::to_json(T_parent_child.position_m()))},
          {"rotation", json(msg_json::to_json(T_parent_child.orientation()))}};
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

std::string robot_frame(const std::string& name) { return kRobotFramePrefix + name; }

json robot_transforms(const msg::RobotState& s) {
  json out = json::array();
  const std::uint64_t stamp = s.measured_ns();
  for (const auto& l : s.links()) {
    out.push_back(
        frame_transform(stamp, "world", robot_frame(l.link().to_string()), l.T_world_link()));
  }
  for (const auto& o : s.objects()) {
    out.push_back(
        frame_transform(stamp, "world", robot_frame(o.object().to_string()), o.T_world_object()));
  }
  return out;
}

json hand_state_json(const msg::HandState& s) {
  json joints = json::array();
  for (const auto& j : s.joints()) joints.push_back(json(msg_json::to_json(j)));
  return {{"sequence", s.header().sequence_number()},
          {"joints", std::move(joints)},
          {"clamped_count", s.clamped_count()}};
}

json contact_set_json(const msg::ContactSet& s) {
  json contacts = json::array();
  for (const auto& c : s.contacts()) {
    contacts.push_back(pick(msg_json::to_json(c), {"link", "object", "depth_m", "point_world_m"}));
  }
  json links = json::array();
  for (const auto& l : s.links_in_contact()) links.push_back(l.to_string());
  return {{"sequence", s.header().sequence_number()},
          {"contacts", std::move(contacts)},
          {"links_in_contact", std::move(links)}};
}

json contact_forces_json(const msg::ContactForces& s) {
  json forces = json::array();
  for (const auto& f : s.forces()) {
    forces.push_back(
        pick(msg_json::to_json(f), {"link", "object", "normal_force_n", "total_force_n",
                                    "theta_rad", "x_m", "xdot_mps", "mu", "cone_satisfied"}));
  }
  return {{"sequence", s.header().sequence_number()}, {"forces", forces}};
}

json grasp_status_json(const msg::GraspStatus& s) {
  json out =
      pick(msg_json::to_json(s, kOptions),
           {"segment", "coplanar_axis", "force_balance", "friction_cone", "force_closure",
            "epsilon_quality", "stable", "attached", "object", "parent_frame", "contact_count"});
  out["sequence"] = s.header().sequence_number();
  return out;
}

json grasp_event_json(const msg::GraspEvent& s) {
  json out = pick(msg_json::to_json(s, kOptions),
                  {"event_number", "kind", "from_segment", "to_segment", "object", "reason"});
  out["sequence"] = s.header().sequence_number();
  return out;
}

json object_state_json(const msg::ObjectState& s) {
  json out =
      pick(msg_json::to_json(s, kOptions), {"object_id", "parent_frame", "attached", "resting"});
  out["T_world_object"] = to_json(s.T_world_object());
  out["T_parent_object"] = to_json(s.T_parent_object());
  return out;
}

json robot_state_json(const msg::RobotState& s) {
  json joints = json::array();
  for (const auto& j : s.joints()) joints.push_back(json(msg_json::to_json(j)));
  json contacts = json::array();
  for (const auto& c : s.contacts()) contacts.push_back(json(msg_json::to_json(c)));
  json objects = json::array();
  for (const auto& o : s.objects()) {
    objects.push_back(
        {{"object", o.object().to_string()},
         {"T_world_object", to_json(o.T_world_object())},
         {"linear_velocity_mps", json(msg_json::to_json(o.linear_velocity_mps()))},
         {"angular_velocity_rad_s", json(msg_json::to_json(o.angular_velocity_rad_s()))}});
  }
  return {{"telemetry_sequence", s.telemetry_sequence()},
          {"command_sequence", s.last_command_sequence()},
          {"command_source_stamp_ns", s.header().source_stamp_ns()},
          {"measured_ns", s.measured_ns()},
          {"sim_time_s", s.sim_time_s()},
          {"holding", s.holding()},
          {"joints", std::move(joints)},
          {"contacts", std::move(contacts)},
          {"objects", std::move(objects)}};
}

json command_ack_json(const msg::CommandAck& s) {
  return pick(msg_json::to_json(s, kOptions),
              {"command_sequence", "status", "reason", "acked_ns", "accepted_count",
               "rejected_count", "last_rejected_sequence", "last_rejected_reason"});
}

std::string dump_payload(const json& payload) {
  return payload.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace vdr::viz
