#include "scenario_yaml.hpp"

#include "pose.hpp"

#include <vdr/cli/checks.hpp>

#include <sstream>
#include <unordered_map>

namespace vdr::glove::detail {

Profile read_profile(const yaml::Reader& r, const YAML::Node& root, Profile fallback) {
  const YAML::Node p = root["profile"];
  if (!p) return fallback;
  const std::string name = r.text(p, "profile");
  if (const auto profile = kProfileNames.parse(name)) return *profile;
  r.fail(p, "profile",
         "unknown profile '" + name + "' (expected " + kProfileNames.joined(" or ") + ")");
}

void read_hand_poses(const yaml::Reader& r, const YAML::Node& root,
                     std::vector<std::string>& joints, std::vector<double>& open_rad,
                     std::vector<double>& closed_rad) {
  const YAML::Node hand = r.require(root, "", "hand");
  r.check_keys(hand, "hand", {"open", "closed"});
  const YAML::Node open = r.require(hand, "hand", "open");
  const YAML::Node closed = r.require(hand, "hand", "closed");
  r.check_unique_keys(open, "hand.open");
  r.check_unique_keys(closed, "hand.closed");
  if (open.size() == 0) r.fail(open, "hand.open", "at least one joint is required");
  joints.clear();
  open_rad.clear();
  std::unordered_map<std::string, std::size_t> joint_index;
  for (const auto& entry : open) {
    const std::string joint = entry.first.Scalar();
    joint_index.emplace(joint, joints.size());
    joints.push_back(joint);
    open_rad.push_back(r.number(entry.second, "hand.open." + joint));
  }
  closed_rad.assign(joints.size(), 0.0);
  for (const auto& entry : closed) {
    const std::string joint = entry.first.Scalar();
    const auto it = joint_index.find(joint);
    if (it == joint_index.end()) {
      r.fail(entry.first, "hand.closed." + joint, "joint is not in hand.open");
    }
    closed_rad[it->second] = r.number(entry.second, "hand.closed." + joint);
  }
  if (closed.size() != open.size()) {
    for (const auto& joint : joints) {
      if (!closed[joint]) {
        r.fail(closed, "hand.closed", "joint '" + joint + "' of hand.open is missing");
      }
    }
  }
}

void read_wrist(const yaml::Reader& r, const YAML::Node& node, const std::string& path,
                bool require_all, Eigen::Vector3d& position_m, Eigen::Quaterniond& orientation) {
  r.check_keys(node, path, {"position_m", "rpy_rad"});
  if (require_all) {
    r.require(node, path, "position_m");
    r.require(node, path, "rpy_rad");
  } else if (node.size() == 0) {
    r.fail(node, path, "give position_m, rpy_rad or both (omit wrist to keep the previous pose)");
  }
  if (node["position_m"]) position_m = r.vector3(node["position_m"], path + ".position_m");
  if (node["rpy_rad"]) {
    orientation = quaternion_from_rpy(r.vector3(node["rpy_rad"], path + ".rpy_rad"));
  }
}

double max_duration_s() { return cli::kMaxSeconds; }

double read_duration(const yaml::Reader& r, const YAML::Node& node, const std::string& path,
                     const char* what) {
  const double v = r.number(node, path);
  std::ostringstream problem;
  if (!(v > 0.0)) {
    problem << what << " " << v << " s must be > 0";
    r.fail(node, path, problem.str());
  }
  if (v > max_duration_s()) {
    problem << what << " " << v << " s is beyond " << max_duration_s()
            << " s, the longest a scripted source may last";
    r.fail(node, path, problem.str());
  }
  return v;
}

double read_closure(const yaml::Reader& r, const YAML::Node& node, const std::string& path) {
  const double c = r.number(node, path);
  if (c < 0.0 || c > 1.0) {
    std::ostringstream problem;
    problem << "closure " << c << " outside [0, 1]";
    r.fail(node, path, problem.str());
  }
  return c;
}

double read_initial(const yaml::Reader& r, const YAML::Node& root, Eigen::Vector3d& position_m,
                    Eigen::Quaterniond& orientation) {
  const YAML::Node initial = r.require(root, "", "initial");
  r.check_keys(initial, "initial", {"wrist", "closure"});
  read_wrist(r, r.require(initial, "initial", "wrist"), "initial.wrist", true, position_m,
             orientation);
  return read_closure(r, r.require(initial, "initial", "closure"), "initial.closure");
}

}  // namespace vdr::glove::detail
