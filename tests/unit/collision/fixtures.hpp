#pragma once
// Fixtures of the collision tests and of benchmarks/collision: shapes and
// one-link object models, the section 7.2 cylinder's pose, a temporary
// directory, the model folders. No GoogleTest here (the benchmark uses it too);
// test_support.hpp adds the test-only helpers.

#include <vdr/model/model.hpp>

#include <Eigen/Geometry>

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace vdr::collision::test {

inline std::string models_dir() { return VDR_MODELS_DIR; }
inline std::string meshes_dir() { return std::string(VDR_MODELS_DIR) + "/meshes"; }

// A shape of `kind` at its link's origin; the fields `kind` does not use stay zero.
inline model::Shape shape(model::Geometry::Kind kind, double radius_m = 0.0, double length_m = 0.0,
                          const Eigen::Vector3d& box_size_m = Eigen::Vector3d::Zero(),
                          const std::string& mesh_path = "") {
  model::Shape s;
  s.geometry.kind = kind;
  s.geometry.radius_m = radius_m;
  s.geometry.length_m = length_m;
  s.geometry.box_size_m = box_size_m;
  s.geometry.mesh_path = mesh_path;
  return s;
}
inline model::Shape sphere_shape(double radius_m) {
  return shape(model::Geometry::Kind::kSphere, radius_m);
}
inline model::Shape box_shape(const Eigen::Vector3d& size_m) {
  return shape(model::Geometry::Kind::kBox, 0.0, 0.0, size_m);
}
inline model::Shape cylinder_shape(double radius_m, double length_m) {
  return shape(model::Geometry::Kind::kCylinder, radius_m, length_m);
}
inline model::Shape mesh_shape(const std::string& path) {
  return shape(model::Geometry::Kind::kMesh, 0.0, 0.0, Eigen::Vector3d::Zero(), path);
}

// A one-link object model around `geometry_xml` (URDF <geometry> content),
// relative mesh paths from `base_dir`.
inline model::Model object_model(const std::string& name, const std::string& geometry_xml,
                                 const std::string& base_dir = ".") {
  return model::Model::from_urdf_string("<robot name=\"" + name + "\"><link name=\"" + name +
                                            "\"><collision><geometry>" + geometry_xml +
                                            "</geometry></collision></link></robot>",
                                        name + ".urdf", base_dir);
}

// The section 7.2 cylinder: horizontal, axis along the world y, 105 mm ahead of
// the wrist and 50 mm below the palm's mid-plane (the palm at the origin).
inline Eigen::Isometry3d section_7_2_cylinder_pose() {
  constexpr double kPi = 3.14159265358979323846;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.105, 0.0, -0.05);
  return T;
}

// A fresh directory under the system temp dir, removed with everything in it
// at the end.
class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "vdr_collision_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary directory like " + pattern);
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace vdr::collision::test
