#pragma once
// Every field of every topic type as JSON, named as in idl/*.idl; enums as
// their IDL names ("SEGMENT_GRASP"). One conversion per type, used by
// vdr-monitor echo.

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <nlohmann/json.hpp>

namespace vdr::monitor {

nlohmann::ordered_json to_json(const msg::HandCommand& m);
nlohmann::ordered_json to_json(const msg::HandState& m);
nlohmann::ordered_json to_json(const msg::ContactSet& m);
nlohmann::ordered_json to_json(const msg::ContactForces& m);
nlohmann::ordered_json to_json(const msg::GraspStatus& m);
nlohmann::ordered_json to_json(const msg::GraspEvent& m);
nlohmann::ordered_json to_json(const msg::ObjectState& m);

std::string segment_name(msg::Segment s);

// Block-style YAML of a JSON value (mappings, sequences, scalars), the
// format of `ros2 topic echo`.
std::string to_yaml(const nlohmann::ordered_json& j);

}  // namespace vdr::monitor
