#include <vdr/viz/scene_builder.hpp>

#include <vdr/viz/conversions.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace vdr::viz {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json rgba_json(const Eigen::Vector4d& c) {
  return {{"r", c[0]}, {"g", c[1]}, {"b", c[2]}, {"a", c[3]}};
}

json vector_json(const Eigen::Vector3d& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

const char* kind_name(SceneBuilder::Kind kind) {
  switch (kind) {
    case SceneBuilder::Kind::kHand:
      return "hand";
    case SceneBuilder::Kind::kObject:
      return "object";
    case SceneBuilder::Kind::kSupport:
      return "support";
  }
  return "hand";
}

std::string percent_encode_path(const std::string& path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) != 0 || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 0x0F];
    }
  }
  return out;
}

}  // namespace

std::string mesh_media_type(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl") return "model/stl";
  if (ext == ".obj") return "model/obj";
  if (ext == ".dae") return "model/vnd.collada+xml";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".gltf") return "model/gltf+json";
  return "";
}

namespace {
// The /models/ URL of `file`, or empty when it is not inside `models_dir`.
std::string url_in_models_dir(const std::string& file, const std::string& models_dir) {
  const fs::path root = fs::weakly_canonical(fs::absolute(models_dir));
  const fs::path target = fs::weakly_canonical(fs::absolute(file));
  const fs::path relative = target.lexically_relative(root);
  if (relative.empty() || *relative.begin() == "..") return "";
  return "/models/" + percent_encode_path(relative.generic_string());
}
}  // namespace

std::string model_url(const std::string& file, const std::string& models_dir) {
  std::string url = url_in_models_dir(file, models_dir);
  if (url.empty()) {
    throw SceneError("mesh '" + file + "' is outside the models folder '" + models_dir +
                     "' that /models/ serves");
  }
  return url;
}

std::string listed_mesh_url(std::size_t index, const fs::path& file) {
  return "/meshes/" + std::to_string(index) + "/" + percent_encode_path(file.filename().string());
}

std::string SceneBuilder::mesh_url(const std::string& file) {
  std::string url = url_in_models_dir(file, models_dir_);
  if (!url.empty()) return url;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(file));
  for (const auto& m : mesh_files_) {
    if (m.file == canonical) return m.url;
  }
  mesh_files_.push_back({listed_mesh_url(mesh_files_.size(), canonical), canonical});
  return mesh_files_.back().url;
}

void SceneBuilder::add_shapes(const model::Model& model, const model::Link& link,
                              const Eigen::Isometry3d& T_frame_link, std::vector<Primitive>& out) {
  using GeoKind = model::Geometry::Kind;
  const auto& shapes = link.visuals.empty() ? link.collisions : link.visuals;
  for (const auto& shape : shapes) {
    const model::Geometry& g = shape.geometry;
    Primitive p;
    p.rgba = shape.rgba;
    p.body["pose"] = pose_to_json(T_frame_link * shape.T_link_shape);
    switch (g.kind) {
      case GeoKind::kBox:
        p.list = "cubes";
        p.body["size"] = vector_json(g.box_size_m);
        break;
      case GeoKind::kSphere:
        p.list = "spheres";
        p.body["size"] = vector_json(Eigen::Vector3d::Constant(2.0 * g.radius_m));
        break;
      case GeoKind::kCylinder:
        p.list = "cylinders";
        p.body["size"] =
            vector_json(Eigen::Vector3d(2.0 * g.radius_m, 2.0 * g.radius_m, g.length_m));
        p.body["bottom_scale"] = 1.0;
        p.body["top_scale"] = 1.0;
        break;
      case GeoKind::kMesh: {
        const std::string media_type = mesh_media_type(g.mesh_path);
        const std::string where = model.source() + ": link '" + link.name + "': ";
        if (media_type.empty()) {
          throw SceneError(where + "mesh '" + g.mesh_path +
                           "': not a format the viewers load (.stl, .obj, .dae, .glb, .gltf)");
        }
        p.list = "models";
        p.body["url"] = mesh_url(g.mesh_path);
        p.body["media_type"] = media_type;
        p.body["scale"] = vector_json(g.mesh_scale);
        // The URDF's colour, not the file's materials: contact turns it red.
        p.body["override_color"] = true;
        p.body["data"] = "";
        break;
      }
    }
    out.push_back(std::move(p));
  }
}

SceneBuilder::SceneBuilder(const model::Model& hand, const scene::Scene& scene,
                           const std::string& models_dir)
    : models_dir_(models_dir) {
  for (const auto& link : hand.links()) {
    Entity e;
    e.id = link.name;
    e.kind = Kind::kHand;
    add_shapes(hand, link, Eigen::Isometry3d::Identity(), e.primitives);
    if (!e.primitives.empty()) entities_.push_back(std::move(e));
  }
  auto add_body = [&](const scene::Body& body, Kind kind, std::vector<Placed>& placed) {
    const model::Model model = model::Model::from_urdf_file(body.model_path);
    // Every link at the zero configuration, in the root link's frame: a
    // joint at zero adds only its origin.
    std::vector<Eigen::Isometry3d> T_root_link(model.links().size(), Eigen::Isometry3d::Identity());
    Entity e;
    e.id = body.name;
    e.kind = kind;
    for (const auto& link : model.links()) {
      const auto i = static_cast<std::size_t>(link.index);
      if (link.parent_joint >= 0) {
        const auto& joint = model.joints()[static_cast<std::size_t>(link.parent_joint)];
        T_root_link[i] =
            T_root_link[static_cast<std::size_t>(link.parent_link)] * joint.T_parent_joint;
      }
      add_shapes(model, link, T_root_link[i], e.primitives);
    }
    if (!e.primitives.empty()) entities_.push_back(std::move(e));
    placed.push_back({body.name, body.T_world_body});
  };
  for (const auto& b : scene.objects) {
    add_body(b, Kind::kObject, objects_);
    object_names_.push_back(b.name);
  }
  for (const auto& b : scene.supports) add_body(b, Kind::kSupport, supports_);
}

json SceneBuilder::entity_json(const Entity& e, const std::string& id, const char* kind,
                               bool touching, const json& stamp,
                               const Eigen::Vector4d* rgba) const {
  json entity = {{"timestamp", stamp},
                 {"frame_id", id},
                 {"id", id},
                 {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                 {"frame_locked", true},
                 {"metadata",
                  {{{"key", "kind"}, {"value", kind}},
                   {{"key", "in_contact"}, {"value", touching ? "true" : "false"}}}}};
  for (const char* list :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
    entity[list] = json::array();
  }
  for (const auto& p : e.primitives) {
    json body = p.body;
    body["color"] = rgba_json(rgba != nullptr ? *rgba : p.rgba);
    entity[p.list].push_back(std::move(body));
  }
  return entity;
}

json SceneBuilder::scene_update(const std::set<std::string>& in_contact,
                                std::uint64_t stamp_ns) const {
  static const Eigen::Vector4d kRed(1.0, 0.0, 0.0, 1.0);
  json entities = json::array();
  const json stamp = to_time_json(stamp_ns);
  for (const auto& e : entities_) {
    const bool touching = in_contact.count(e.id) != 0;
    const bool red = touching && e.kind == Kind::kHand;
    entities.push_back(
        entity_json(e, e.id, kind_name(e.kind), touching, stamp, red ? &kRed : nullptr));
  }
  return {{"deletions", json::array()}, {"entities", entities}};
}

json SceneBuilder::ghost_scene_update(std::uint64_t stamp_ns) const {
  json entities = json::array();
  const json stamp = to_time_json(stamp_ns);
  for (const auto& e : entities_) {
    if (e.kind == Kind::kSupport) continue;
    const char* kind = e.kind == Kind::kHand ? "robot_hand" : "robot_object";
    entities.push_back(entity_json(e, robot_frame(e.id), kind, false, stamp, &kGhostRgba));
  }
  return {{"deletions", json::array()}, {"entities", entities}};
}

json SceneBuilder::support_transforms(std::uint64_t stamp_ns) const {
  json out = json::array();
  for (const auto& s : supports_)
    out.push_back(frame_transform(stamp_ns, "world", s.name, s.T_world_body));
  return out;
}

json SceneBuilder::initial_object_transforms(std::uint64_t stamp_ns) const {
  json out = json::array();
  for (const auto& o : objects_)
    out.push_back(frame_transform(stamp_ns, "world", o.name, o.T_world_body));
  return out;
}

}  // namespace vdr::viz
