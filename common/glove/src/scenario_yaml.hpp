#pragma once
// What scenario files and operator files share: the motion profile, the
// open and closed hand poses, and wrist targets. Private to vdr_glove.

#include <vdr/glove/profile.hpp>

#include "glove_yaml.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace vdr::glove::detail {

// root["profile"]: minimum_jerk or smoothstep; `fallback` when absent.
Profile read_profile(const yaml::Reader& r, const YAML::Node& root, Profile fallback);

// root["hand"]: {open: {joint: rad, ...}, closed: {...}} with the same joints,
// into `joints` (in the order of hand.open) and the open and closed position of each.
void read_hand_poses(const yaml::Reader& r, const YAML::Node& root,
                     std::vector<std::string>& joints, std::vector<double>& open_rad,
                     std::vector<double>& closed_rad);

// The longest time a scripted source may last, s: common/cli's bound on every
// duration a program is given; beyond it tick counts overflow (a duration of
// 1e300 s made the glove publish nothing and exit 0).
double max_duration_s();

// A duration, s, in (0, max_duration_s()]; `what` names it in the message
// ("duration", "timeout").
double read_duration(const yaml::Reader& r, const YAML::Node& node, const std::string& path,
                     const char* what);

// A closure, 0 (open) .. 1 (closed).
double read_closure(const yaml::Reader& r, const YAML::Node& node, const std::string& path);

// root["initial"]: {wrist: {position_m, rpy_rad}, closure}; returns the closure.
double read_initial(const yaml::Reader& r, const YAML::Node& root, Eigen::Vector3d& position_m,
                    Eigen::Quaterniond& orientation);

// A wrist target {position_m, rpy_rad} into position/orientation; keys absent
// keep the values passed in. `require_all`: both keys must be present.
void read_wrist(const yaml::Reader& r, const YAML::Node& node, const std::string& path,
                bool require_all, Eigen::Vector3d& position_m, Eigen::Quaterniond& orientation);

}  // namespace vdr::glove::detail
