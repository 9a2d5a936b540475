#pragma once
// The collision service's world from a scene file: the hand, then every
// object and support with its model, name, role and initial pose.

#include <vdr/collision/collision_scene.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>

#include <Eigen/Geometry>

#include <deque>
#include <string>
#include <vector>

namespace vdr::collision_service {

struct SceneBodies {
  model::Model hand;
  std::deque<model::Model> models;  // objects, then supports (a deque: specs point into it)
  std::vector<std::string> names;
  std::vector<Eigen::Isometry3d> T_world_body;  // initial poses, same order
  std::vector<collision::ObjectSpec> specs;     // for collision::CollisionScene
  std::size_t num_objects{0};                   // the first num_objects bodies are graspable
};

// Loads the hand's and every body's URDF; throws what the loaders throw.
SceneBodies load_bodies(const scene::Scene& world);

}  // namespace vdr::collision_service
