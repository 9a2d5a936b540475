#pragma once
// The static description of a virtual scene: which hand, which graspable
// objects and supports, where they start. Shared by the collision, force,
// grasp and visualization services so that all of them see one world.

#include <Eigen/Geometry>

#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::scene {

// A scene file that cannot be read or is inconsistent; what() reads
// "<file>:<line>:<col>: <key path>: <problem>", e.g.
// "scene.yaml:3:49: objects[0] (cylinder).position_m: expected a list of 3 numbers, got 2 entries".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Body {
  std::string name;  // the frame name used on every topic (ObjectState.object_id, Contact.object)
  std::string model_path;  // absolute path of its URDF
  Eigen::Isometry3d T_world_body{
      Eigen::Isometry3d::Identity()};  // initial (objects) or fixed (supports)
  double mass_kg{0.0};                 // objects: overrides the model's mass when > 0
};

struct Scene {
  std::string source;           // the file it came from
  std::string hand_model_path;  // absolute
  std::vector<Body> objects;    // graspable; their pose is owned by the grasp service
  std::vector<Body> supports;   // static (tables); never move
};

// YAML:
//   hand: vdr_hand.urdf                    # relative paths: against models_dir
//   objects:
//     - {name: cylinder, model: cylinder.urdf, position_m: [x, y, z], rpy_rad: [r, p, y], mass_kg:
//     0.2}
//   supports:
//     - {name: table, model: table.urdf, position_m: [0, 0, 0]}
// Names are unique across objects and supports; model files must exist.
Scene load_scene(const std::string& path, const std::string& models_dir);

}  // namespace vdr::scene
