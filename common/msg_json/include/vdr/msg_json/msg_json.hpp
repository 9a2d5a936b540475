#pragma once
// IDL samples as JSON: every field, named as in idl/*.idl and in IDL order,
// sequences as arrays. One conversion per type, with the two choices on
// which the readers differ as options:
//   vdr-monitor echo   enums as IDL names ("SEGMENT_GRASP"), 64-bit integers as numbers;
//   the viewer         enums as short names ("grasp"), 64-bit integers as numbers;
//   MCAP readers       enums as numbers, 64-bit integers as decimal text (BigInt in
//                      @foxglove/omgidl-serialization).

#include <vdr_idl/common.h>
#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>
#include <vdr_idl/robot.h>

#include <nlohmann/json.hpp>

#include <string>

namespace vdr::msg_json {

using Json = nlohmann::ordered_json;

enum class EnumStyle {
  kIdlName,    // "SEGMENT_GRASP"; "SEGMENT_UNKNOWN" for a value outside the enum
  kShortName,  // "grasp", "object_resting"; "invalid(<n>)" outside the enum
  kNumber,     // 3
};
enum class U64Style {
  kNumber,  // exact: nlohmann keeps unsigned 64-bit integers as such
  kText,    // "9007199254740993"
};

struct Options {
  EnumStyle enums{EnumStyle::kIdlName};
  U64Style u64{U64Style::kNumber};
};

// The name of an enum value in a name style (kNumber is taken as kIdlName).
std::string segment_name(msg::Segment segment, EnumStyle style = EnumStyle::kIdlName);
std::string event_kind_name(msg::GraspEventKind kind, EnumStyle style = EnumStyle::kIdlName);
// "COMMAND_REJECTED" / "rejected".
std::string command_status_name(msg::CommandStatus status, EnumStyle style = EnumStyle::kIdlName);

Json to_json(msg::Segment segment, const Options& options = {});
Json to_json(msg::GraspEventKind kind, const Options& options = {});
Json to_json(msg::CommandStatus status, const Options& options = {});

Json to_json(const msg::Vector3& v);
Json to_json(const msg::Quaternion& q);
Json to_json(const msg::Pose& p);
Json to_json(const msg::Condition& c);
Json to_json(const msg::JointTarget& t);
Json to_json(const msg::JointPosition& p);
Json to_json(const msg::LinkPose& l);
Json to_json(const msg::Contact& c);
Json to_json(const msg::ContactForce& f);
Json to_json(const msg::JointMeasurement& j);
Json to_json(const msg::LinkContactForce& c);
Json to_json(const msg::MeasuredObject& o);
Json to_json(const msg::Header& h, const Options& options = {});

Json to_json(const msg::HandCommand& m, const Options& options = {});
Json to_json(const msg::HandState& m, const Options& options = {});
Json to_json(const msg::ContactSet& m, const Options& options = {});
Json to_json(const msg::ContactForces& m, const Options& options = {});
Json to_json(const msg::GraspStatus& m, const Options& options = {});
Json to_json(const msg::GraspEvent& m, const Options& options = {});
Json to_json(const msg::ObjectState& m, const Options& options = {});
Json to_json(const msg::RobotState& m, const Options& options = {});
Json to_json(const msg::CommandAck& m, const Options& options = {});

}  // namespace vdr::msg_json
