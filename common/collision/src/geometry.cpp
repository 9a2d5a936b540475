#include <vdr/collision/geometry.hpp>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace vdr::collision {

namespace {

bool positive(double value) { return std::isfinite(value) && value > 0.0; }

std::string number(double value) {
  std::ostringstream os;
  os.precision(9);
  os << value;
  return os.str();
}

std::shared_ptr<fcl::CollisionGeometryd> make_bvh(const TriangleMesh& mesh,
                                                  const std::string& where) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  if (bvh->beginModel(static_cast<int>(triangles.size()),
                      static_cast<int>(mesh.vertices_m.size())) != fcl::BVH_OK ||
      bvh->addSubModel(mesh.vertices_m, triangles) != fcl::BVH_OK ||
      bvh->endModel() != fcl::BVH_OK) {
    throw CollisionError(where + ": FCL could not build its bounding-volume hierarchy");
  }
  bvh->computeLocalAABB();
  return bvh;
}

}  // namespace

CollisionShape CollisionShape::from_model_shape(const model::Shape& shape,
                                                const std::string& owner) {
  CollisionShape out;
  out.geometry_ = shape.geometry;
  out.T_link_shape_ = shape.T_link_shape;
  if (!shape.T_link_shape.matrix().allFinite()) {
    throw CollisionError(owner + ": collision origin is not finite");
  }
  const model::Geometry& g = shape.geometry;
  switch (g.kind) {
    case model::Geometry::Kind::kSphere:
      if (!positive(g.radius_m)) {
        throw CollisionError(owner + ": sphere radius " + number(g.radius_m) +
                             " m is not positive");
      }
      out.fcl_geometry_ = std::make_shared<fcl::Sphered>(g.radius_m);
      break;
    case model::Geometry::Kind::kBox:
      if (!positive(g.box_size_m.x()) || !positive(g.box_size_m.y()) ||
          !positive(g.box_size_m.z())) {
        throw CollisionError(owner + ": box size " + number(g.box_size_m.x()) + " " +
                             number(g.box_size_m.y()) + " " + number(g.box_size_m.z()) +
                             " m is not positive");
      }
      out.fcl_geometry_ =
          std::make_shared<fcl::Boxd>(g.box_size_m.x(), g.box_size_m.y(), g.box_size_m.z());
      break;
    case model::Geometry::Kind::kCylinder:
      if (!positive(g.radius_m) || !positive(g.length_m)) {
        throw CollisionError(owner + ": cylinder radius " + number(g.radius_m) + " m and length " +
                             number(g.length_m) + " m must be positive");
      }
      out.fcl_geometry_ = std::make_shared<fcl::Cylinderd>(g.radius_m, g.length_m);
      break;
    case model::Geometry::Kind::kMesh: {
      const std::string where = "mesh '" + g.mesh_path + "'";
      try {
        const TriangleMesh soup = read_mesh_file(g.mesh_path, g.mesh_scale);
        CollisionSurface surface = make_collision_surface(soup, where);
        out.surface_method_ = surface.method;
        out.load_note_ = describe(surface);
        out.num_triangles_ = static_cast<int>(surface.triangles.triangles.size());
        out.fcl_geometry_ = make_bvh(surface.triangles, where);
        out.mesh_ = std::make_unique<const MeshSignedDistance>(std::move(surface.distance_surface),
                                                               surface.report);
      } catch (const CollisionError& error) {
        throw CollisionError(owner + ": " + error.what());
      }
      break;
    }
  }
  return out;
}

int CollisionShape::num_triangles() const { return num_triangles_; }

PointQuery CollisionShape::point_query(const Eigen::Vector3d& p_shape_m) const {
  switch (geometry_.kind) {
    case model::Geometry::Kind::kSphere:
      return sphere_point_query(geometry_.radius_m, p_shape_m);
    case model::Geometry::Kind::kBox:
      return box_point_query(geometry_.box_size_m, p_shape_m);
    case model::Geometry::Kind::kCylinder:
      return cylinder_point_query(geometry_.radius_m, geometry_.length_m, p_shape_m);
    case model::Geometry::Kind::kMesh:
      break;
  }
  return mesh_->query(p_shape_m);
}

bool sphere_contact(const CollisionShape& shape, const Eigen::Isometry3d& T_world_shape,
                    const Eigen::Vector3d& centre_world_m, double radius_m, SphereContact& out) {
  const Eigen::Matrix3d& R_world_shape = T_world_shape.linear();
  const Eigen::Vector3d p_shape =
      R_world_shape.transpose() * (centre_world_m - T_world_shape.translation());
  const PointQuery q = shape.point_query(p_shape);
  if (q.signed_distance_m > radius_m) {
    return false;
  }
  out.depth_m = radius_m - q.signed_distance_m;
  out.normal_world = R_world_shape * q.normal;
  out.point_world_m = T_world_shape * q.closest_point_m - (0.5 * out.depth_m) * out.normal_world;
  return true;
}

}  // namespace vdr::collision
