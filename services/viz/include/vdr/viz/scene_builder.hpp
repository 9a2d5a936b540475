#pragma once
// The geometry of the scene as foxglove.SceneUpdate entities: one per hand
// link that has a shape, one per object and one per support, each in its
// own frame (frame_locked, so it follows /tf). Built once from the URDF
// models and the scene file; each update only sets colours and metadata.

#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/viz/static_files.hpp>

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
// "/meshes/<index>/<file name>", percent-encoded: the URL of a mesh outside
// the models folder, the index-th such file of a scene.
std::string listed_mesh_url(std::size_t index, const std::filesystem::path& file);

// The ghost's colour (r, g, b, a in 0..1): a violet far in hue from the
// hand's grey and blue, the object's green and the contact and near-contact
// colours, and see-through, so that the VE hand stays visible inside it.
inline const Eigen::Vector4d kGhostRgba{0.58, 0.36, 0.86, 0.35};

class SceneBuilder {
 public:
  enum class Kind { kHand, kObject, kSupport };

  // `hand`: the hand model. `scene`: objects and supports (none is fine);
  // their URDFs are loaded here, every link's shapes at the zero
  // configuration in the model's root frame. `models_dir`: the folder served
  // under /models/; a mesh inside it is named by its /models/ URL, any other
  // (a package:// mesh found through the package path, an absolute path)
  // gets a /meshes/<n>/<name> URL of its own and is listed in mesh_files().
  // Links show their visual shapes, or their collision shapes where they
  // have no visual.
  // Throws SceneError, or model::ModelError for a model that does not load.
  SceneBuilder(const model::Model& hand, const scene::Scene& scene, const std::string& models_dir);

  // A full foxglove.SceneUpdate (no deletions: every entity is replaced by
  // id). `in_contact`: the names of links, objects and supports in contact;
  // hand links among them are red {1,0,0,1}, everything keeps its colour
  // otherwise. `stamp_ns`: the entities' timestamp.
  nlohmann::json scene_update(const std::set<std::string>& in_contact,
                              std::uint64_t stamp_ns) const;

  // The robot's ghost (/robot/scene): every hand link and object entity
  // again, id and frame "robot/<name>" (kRobotFramePrefix), all drawn in the
  // translucent kGhostRgba; metadata kind robot_hand or robot_object,
  // in_contact false. No supports: the robot's table stands where the VE's
  // does. The robot's contacts are not coloured: in its physics they come
  // and go from one telemetry sample to the next, and each change would send
  // the whole ghost again (the page rebuilds every entity of an update).
  nlohmann::json ghost_scene_update(std::uint64_t stamp_ns) const;

  // world -> support (fixed poses from the scene), as foxglove.FrameTransform.
  nlohmann::json support_transforms(std::uint64_t stamp_ns) const;
  // world -> each object at its start pose in the scene.
  nlohmann::json initial_object_transforms(std::uint64_t stamp_ns) const;

  const std::vector<std::string>& object_names() const { return object_names_; }
  // The meshes outside the models folder, each once, with the URL the
  // scene names it by: the only files the server's /meshes/ route serves.
  const std::vector<MeshFile>& mesh_files() const { return mesh_files_; }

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

  // One foxglove.SceneEntity of `e`, with `id` for its id and frame.
  nlohmann::json entity_json(const Entity& e, const std::string& id, const char* kind,
                             bool touching, const nlohmann::json& stamp,
                             const Eigen::Vector4d* rgba) const;
  // The shapes of one link, placed by T_frame_link, appended to `out`.
  void add_shapes(const model::Model& model, const model::Link& link,
                  const Eigen::Isometry3d& T_frame_link, std::vector<Primitive>& out);
  // The URL of a mesh file; a file outside the models folder is listed.
  std::string mesh_url(const std::string& file);

  std::vector<Entity> entities_;
  std::vector<Placed> objects_;
  std::vector<Placed> supports_;
  std::vector<std::string> object_names_;
  std::string models_dir_;
  std::vector<MeshFile> mesh_files_;  // each file once, index = position
};

}  // namespace vdr::viz
