#pragma once
// The topics of the whole system (docs/topics.md): their names, IDL types and
// the QoS class their writers use, and the QoS classes themselves (docs/qos.md).
// No middleware here (library vdr_topics): vdr_dds takes QosClass as it is, and
// tools that only name topics (the recorder's list, the monitor, viz) need no
// Fast DDS. Adding a topic: a name below and a row in kAll.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vdr::topics {

// The QoS classes of docs/qos.md. Each maps to XML profiles named
// "<class>.writer" / "<class>.reader"; a topic may override them with
// "<Topic>.<class>.writer" / "<Topic>.<class>.reader". kMonitor is for
// readers of tools: it requests nothing a writer of any class cannot offer.
enum class QosClass { kStream, kState, kEvent, kLockstep, kMonitor };
// "stream", "state", "event", "lockstep", "monitor".
std::string_view to_string(QosClass qos);
// Inverse of to_string(); nullopt for any other text.
std::optional<QosClass> qos_class_from_string(std::string_view text);

inline constexpr const char* kHandCommand = "vdr/HandCommand";
inline constexpr const char* kHandState = "vdr/HandState";
inline constexpr const char* kContactSet = "vdr/ContactSet";
inline constexpr const char* kContactForces = "vdr/ContactForces";
inline constexpr const char* kGraspStatus = "vdr/GraspStatus";
inline constexpr const char* kGraspEvent = "vdr/GraspEvent";
inline constexpr const char* kObjectState = "vdr/ObjectState";
// The robot across the link (vdr-robot): what it measures, and its verdict
// on each command. Topics of their own, never read by the VE's services.
inline constexpr const char* kRobotState = "vdr/RobotState";
inline constexpr const char* kCommandAck = "vdr/CommandAck";

struct Topic {
  const char* name;       // "vdr/HandState"
  const char* type_name;  // fully qualified IDL name, as on the wire: "vdr::msg::HandState"
  const char* idl_file;   // the file of idl/ that defines the type: "hand.idl"
  // The class of its writers. kStream topics follow the run's stream class
  // (--qos stream or lockstep); the others keep theirs.
  QosClass qos;
};

// Every topic, in pipeline order, then the robot's.
inline constexpr std::array<Topic, 9> kAll{{
    {kHandCommand, "vdr::msg::HandCommand", "glove.idl", QosClass::kStream},
    {kHandState, "vdr::msg::HandState", "hand.idl", QosClass::kStream},
    {kContactSet, "vdr::msg::ContactSet", "contact.idl", QosClass::kStream},
    {kContactForces, "vdr::msg::ContactForces", "force.idl", QosClass::kStream},
    {kGraspStatus, "vdr::msg::GraspStatus", "grasp.idl", QosClass::kStream},
    {kGraspEvent, "vdr::msg::GraspEvent", "grasp.idl", QosClass::kEvent},
    {kObjectState, "vdr::msg::ObjectState", "grasp.idl", QosClass::kState},
    {kRobotState, "vdr::msg::RobotState", "robot.idl", QosClass::kStream},
    {kCommandAck, "vdr::msg::CommandAck", "robot.idl", QosClass::kStream},
}};

// The topic of kAll named `name` ("vdr/HandState"); null if none.
const Topic* find(std::string_view name);
// The names of kAll, in its order.
std::vector<std::string> names();

}  // namespace vdr::topics
