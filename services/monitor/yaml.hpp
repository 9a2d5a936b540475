#pragma once
// vdr-monitor echo --yaml: the samples' JSON (vdr::msg_json) as YAML.

#include <nlohmann/json.hpp>

#include <string>

namespace vdr::monitor {

// Block-style YAML of a JSON value (mappings, sequences, scalars), the
// format of `ros2 topic echo`.
std::string to_yaml(const nlohmann::ordered_json& j);

}  // namespace vdr::monitor
