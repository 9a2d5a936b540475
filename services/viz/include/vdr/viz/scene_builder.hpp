#pragma once
// The geometry of the scene as foxglove.SceneUpdate entities: one per hand
// link that has a shape, one per object and one per support, each in its
// own frame (frame_locked, so it follows /tf). Built once from the URDF
// models and the scene file; each update only sets colours and metadata.

#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::viz {

// A model whose geometry cannot be shown; what() names the model file, the
// link and the mesh.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Foxglove's media type of a mesh file by its extension (.stl, .obj, .dae,
// .glb, .gltf); empty for any other.
std::string mesh_media_type(const std::string& path);
// "/models/<path of `file` relative to `models_dir`>", percent-encoded.
// Throws SceneError when `file` is not inside `models_dir`.
std::string model_url(const std::string& file, const std::string& models_dir);

class SceneBuilder {
 public:
  enum class Kind { kHand, kObject, kSupport };

  // `hand`: the hand model. `scene`: objects and supports (none is fine);
  // their URDFs are loaded here, every link's shapes at the zero
  // configuration in the model's root frame. `models_dir`: the folder served
  // under /models/; every mesh must lie inside it. Links show their visual
  // shapes, or their collision shapes where they have no visual.
  // Throws SceneError, or model::ModelError for a model that does not load.
  SceneBuilder(const model::Model& hand, const scene::Scene& scene, const std::string& models_dir);

  // A full foxglove.SceneUpdate (no deletions: every entity is replaced by
  // id). `in_contact`: the names of links, objects and supports in contact;
  // hand links among them are red {1,0,0,1}, everything keeps its colour
  // otherwise. `stamp_ns`: the entities' timestamp.
  nlohmann::json scene_update(const std::set<std::string>& in_contact,
                              std::uint64_t stamp_ns) const;

  // world -> support (fixed poses from the scene), as foxglove.FrameTransform.
  nlohmann::json support_transforms(std::uint64_t stamp_ns) const;
  // world -> each object at its start pose in the scene.
  nlohmann::json initial_object_transforms(std::uint64_t stamp_ns) const;

  const std::vector<std::string>& object_names() const { return object_names_; }

 private:
  struct Primitive {
    const char* list{nullptr};  // "cubes", "spheres", "cylinders" or "models"
    nlohmann::json body;        // everything but "color"
    Eigen::Vector4d rgba{Eigen::Vector4d::Ones()};
  };
  struct Entity {
    std::string id;  // also its frame
    Kind kind{Kind::kHand};
    std::vector<Primitive> primitives;  // non-empty
  };
  struct Placed {
    std::string name;
    Eigen::Isometry3d T_world_body;
  };

  // The shapes of one link, placed by T_frame_link, appended to `out`.
  static void add_shapes(const model::Model& model, const model::Link& link,
                         const Eigen::Isometry3d& T_frame_link, const std::string& models_dir,
                         std::vector<Primitive>& out);

  std::vector<Entity> entities_;
  std::vector<Placed> objects_;
  std::vector<Placed> supports_;
  std::vector<std::string> object_names_;
};

}  // namespace vdr::viz
