#pragma once
// IDL samples -> the JSON payloads of the channels (docs/viz.md): subsets of
// each sample's JSON (vdr::msg_json, enums as short names) and Foxglove's
// schemas. Every timestamp is the glove sample's source stamp, as Foxglove's
// {sec, nsec}.

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>
#include <vdr_idl/robot.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace vdr::viz {

// {"sec": s, "nsec": ns} of a time in ns since the Unix epoch.
nlohmann::json to_time_json(std::uint64_t stamp_ns);
// A foxglove.Pose: {"position": {"x","y","z"}, "orientation": {"x","y","z","w"}}.
nlohmann::json to_json(const msg::Pose& pose);
nlohmann::json pose_to_json(const Eigen::Isometry3d& T);

// One foxglove.FrameTransform.
nlohmann::json frame_transform(std::uint64_t stamp_ns, const std::string& parent_frame,
                               const std::string& child_frame, const msg::Pose& T_parent_child);
nlohmann::json frame_transform(std::uint64_t stamp_ns, const std::string& parent_frame,
                               const std::string& child_frame,
                               const Eigen::Isometry3d& T_parent_child);
// world -> link for every link of the sample, in its order.
nlohmann::json hand_transforms(const msg::HandState& s);
// parent frame -> object with T_parent_object.
nlohmann::json object_transform(const msg::ObjectState& s);

// The robot's frames are the VE's names under this prefix ("robot/palm",
// "robot/cylinder"), children of the one "world" both share: in a Foxglove
// 3D panel the ghost and the VE hand are two trees side by side.
inline constexpr const char* kRobotFramePrefix = "robot/";
std::string robot_frame(const std::string& name);
// world -> robot/<link> for every link, then world -> robot/<object> for
// every object the robot measures, stamped with the RobotState's measured_ns.
nlohmann::json robot_transforms(const msg::RobotState& s);

// The vdr.* payloads.
nlohmann::json hand_state_json(const msg::HandState& s);
nlohmann::json contact_set_json(const msg::ContactSet& s);
nlohmann::json contact_forces_json(const msg::ContactForces& s);
nlohmann::json grasp_status_json(const msg::GraspStatus& s);
nlohmann::json grasp_event_json(const msg::GraspEvent& s);
nlohmann::json object_state_json(const msg::ObjectState& s);
// The robot's: /robot/state (the link poses are in /robot/tf) and
// /robot/command_ack.
nlohmann::json robot_state_json(const msg::RobotState& s);
nlohmann::json command_ack_json(const msg::CommandAck& s);

// The payload text of a channel. Names from the wire that are not UTF-8
// are written with U+FFFD in place of the bad bytes rather than refused;
// NaN and infinities become null.
std::string dump_payload(const nlohmann::json& payload);

}  // namespace vdr::viz
