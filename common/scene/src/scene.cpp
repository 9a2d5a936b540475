#include <vdr/scene/scene.hpp>

#include <vdr/core/workspace.hpp>
#include <vdr/yaml/yaml.hpp>

#include <filesystem>
#include <set>

namespace vdr::scene {
namespace {

namespace fs = std::filesystem;

constexpr yaml::Raise kRaise = &yaml::raise<SceneError>;

// Physical ranges: 1e308 kg made the grasp publish an infinite weight, and a
// body outside the workspace could never be reached (nor pass vdr-collision's checks).
constexpr yaml::Bounds kMassRange{1e-6, 1e4, "kg"};
constexpr yaml::Bounds kPositionRange{-core::kWorkspaceHalfExtentM, core::kWorkspaceHalfExtentM,
                                      "m"};
constexpr yaml::Bounds kAngleRange{-100.0, 100.0, "rad"};

Eigen::Vector3d bounded_vector3(const yaml::Reader& r, const YAML::Node& node,
                                const std::string& path, const yaml::Bounds& bounds) {
  const Eigen::Vector3d v = r.vector3(node, path);
  for (std::size_t i = 0; i < 3; ++i) {
    if (auto problem = yaml::range_problem(v[static_cast<Eigen::Index>(i)], bounds)) {
      r.fail(node[i], yaml::index_path(path, i), *problem);
    }
  }
  return v;
}

std::string resolve_model(const yaml::Reader& r, const YAML::Node& node, const std::string& path,
                          const std::string& models_dir) {
  fs::path p = r.text(node, path);
  if (p.is_relative()) p = fs::path(models_dir) / p;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) r.fail(node, path, "no such file " + p.string());
  return fs::absolute(p).lexically_normal().string();
}

Body body(const yaml::Reader& r, const YAML::Node& node, const std::string& index_path,
          const std::string& models_dir) {
  r.check_keys(node, index_path, {"name", "model", "position_m", "rpy_rad", "mass_kg"});
  Body b;
  b.name = r.text(r.require(node, index_path, "name"), index_path + ".name");
  // From here on the path names the body, which is easier to find in a long file.
  const std::string path = index_path + " (" + b.name + ")";
  b.model_path = resolve_model(r, r.require(node, path, "model"), path + ".model", models_dir);
  if (const YAML::Node p = node["position_m"]; p) {
    b.T_world_body.translation() = bounded_vector3(r, p, path + ".position_m", kPositionRange);
  }
  if (const YAML::Node rpy_node = node["rpy_rad"]; rpy_node) {
    const Eigen::Vector3d rpy = bounded_vector3(r, rpy_node, path + ".rpy_rad", kAngleRange);
    b.T_world_body.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  }
  if (const YAML::Node m = node["mass_kg"]; m) {
    b.mass_kg = r.number(m, path + ".mass_kg", kMassRange);
  }
  return b;
}

}  // namespace

Scene load_scene(const std::string& path, const std::string& models_dir) {
  const auto document = yaml::parse_document(yaml::read_file(path, kRaise), path, kRaise);
  const yaml::Reader& r = document.reader;
  const YAML::Node& root = document.root;
  r.check_keys(root, "", {"hand", "objects", "supports"});
  Scene scene;
  scene.source = path;
  scene.hand_model_path = resolve_model(r, r.require(root, "", "hand"), "hand", models_dir);
  std::set<std::string> names;
  for (const std::string list : {"objects", "supports"}) {
    const YAML::Node node = root[list];
    if (!node) continue;
    r.require_sequence(node, list);
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string index_path = yaml::index_path(list, i);
      Body b = body(r, node[i], index_path, models_dir);
      if (!names.insert(b.name).second) {
        r.fail(node[i]["name"], index_path + ".name", "name '" + b.name + "' used twice");
      }
      (list == "objects" ? scene.objects : scene.supports).push_back(std::move(b));
    }
  }
  return scene;
}

}  // namespace vdr::scene
