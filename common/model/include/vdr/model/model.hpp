#pragma once
// The hand (or any robot or object) as an immutable tree of named frames,
// loaded from URDF: the paper's scene tree (Fig. 2). Parser types (urdfdom)
// never appear in this header.

#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace vdr::model {

// Raised for a file that cannot be read, malformed XML, or a URDF that is
// inconsistent. what() names the file, the element and the problem, e.g.
// "hand.urdf: joint 'index_pip': lower limit 1.2 rad above upper limit 0.3 rad".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Limits of what the loader accepts, checked on the text before any XML
// parser sees it (TinyXML and urdfdom parse recursively: a deep enough file
// overflows the stack) and on the tree before the loader walks it. A hand on
// the wire has at most 64 links and 48 joints (idl/common.idl); these leave
// room for objects, supports and other robots.
inline constexpr std::size_t kMaxUrdfBytes = 8 * 1024 * 1024;
inline constexpr int kMaxUrdfNestingDepth = 64;  // element nesting, <robot> is depth 1
inline constexpr int kMaxUrdfLinks = 256;
inline constexpr int kMaxUrdfJoints = 256;
inline constexpr int kMaxKinematicDepth = 64;  // joints from the root to any link

struct Geometry {
  enum class Kind { kSphere, kBox, kCylinder, kMesh };
  Kind kind{Kind::kSphere};
  double radius_m{0.0};                                 // sphere, cylinder
  double length_m{0.0};                                 // cylinder, along its local z
  Eigen::Vector3d box_size_m{Eigen::Vector3d::Zero()};  // full edge lengths
  std::string mesh_path;                                // absolute path, resolved at load time
  Eigen::Vector3d mesh_scale{Eigen::Vector3d::Ones()};
};

// One collision or visual element of a link.
struct Shape {
  Eigen::Isometry3d T_link_shape{Eigen::Isometry3d::Identity()};
  Geometry geometry;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};  // visuals only; collisions keep the default
};

struct Link {
  std::string name;
  int index{-1};         // position in Model::links(); parents come before children
  int parent_joint{-1};  // index into Model::joints(), -1 for the root
  int parent_link{-1};   // index into Model::links(), -1 for the root
  std::vector<int> child_links;
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  double mass_kg{0.0};  // from <inertial>, 0 when absent
};

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

// <mimic>: position = multiplier * position(joint) + offset.
struct Mimic {
  int joint{-1};  // index into Model::joints() of the driving joint
  double multiplier{1.0};
  double offset{0.0};
};

struct Joint {
  std::string name;
  JointType type{JointType::kFixed};
  int index{-1};  // position in Model::joints(), in the same order as the child links
  int parent_link{-1};
  int child_link{-1};
  Eigen::Isometry3d T_parent_joint{Eigen::Isometry3d::Identity()};  // <origin>
  Eigen::Vector3d axis{Eigen::Vector3d::UnitX()};                   // unit, joint frame
  double lower{0.0};  // rad or m; -inf/+inf for continuous joints
  double upper{0.0};
  double velocity{0.0};  // limit, rad/s or m/s; 0 when not given
  std::optional<Mimic> mimic;
  // Index into the configuration vector q of the actuated (independent,
  // movable, non-mimic) joints; -1 for fixed and mimic joints.
  int q_index{-1};
};

class Model {
 public:
  // Loads and validates a URDF file. Mesh file names (paths relative to the
  // URDF's folder, absolute paths, file:// and package:// URIs, the latter
  // through package_path.hpp) are resolved to absolute paths. Throws ModelError, also for a file beyond one
  // of the limits above (naming the limit and, where there is one, the line).
  static Model from_urdf_file(const std::string& path);
  // `source_name` is used in error messages in place of a file name; relative
  // mesh paths resolve against `base_dir`.
  static Model from_urdf_string(const std::string& xml, const std::string& source_name,
                                const std::string& base_dir = ".");

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& root() const { return links_.front(); }

  // -1 when absent.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  // Throws ModelError naming the model when absent.
  const Link& link(const std::string& name) const;
  const Joint& joint(const std::string& name) const;

  // Number of actuated joints, the size of q.
  int num_positions() const { return static_cast<int>(actuated_.size()); }
  // Joint indices of the actuated joints, in q order.
  const std::vector<int>& actuated_joints() const { return actuated_; }
  // Joint indices of the mimic joints, each after the joint it follows (a
  // mimic may follow another mimic): evaluating them in this order resolves
  // every coupling in one pass.
  const std::vector<int>& mimic_joints() const { return mimic_order_; }
  // Configuration limits in q order.
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  // Clamps q into the limits in place; returns how many entries changed.
  // Throws std::invalid_argument when q has the wrong size or holds a NaN.
  int clamp(Eigen::VectorXd& q) const;

  // Total mass of all links, kg.
  double total_mass_kg() const;

 private:
  Model() = default;
  std::string name_;
  std::string source_;
  std::vector<Link> links_;    // topological order, root first
  std::vector<Joint> joints_;  // joint i has child link joints_[i].child_link == i + 1
  std::vector<int> actuated_;
  std::vector<int> mimic_order_;  // every mimic joint once, drivers first
  std::unordered_map<std::string, int> link_by_name_;
  std::unordered_map<std::string, int> joint_by_name_;
};

}  // namespace vdr::model
