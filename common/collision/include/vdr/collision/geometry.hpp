#pragma once
// Collision geometry of one collision element (model::Shape): the FCL geometry
// (primitive, or a BVHModel<OBBRSS> for a mesh) used by the broad phase and the
// general narrow phase, and what the exact narrow phase of a sphere needs.

#include <vdr/collision/mesh.hpp>
#include <vdr/collision/point_query.hpp>
#include <vdr/collision/signed_distance.hpp>
#include <vdr/model/model.hpp>

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace vdr::collision {

// Move-only: it owns the signed-distance tree of a mesh.
class CollisionShape {
 public:
  // Builds the geometry of `shape`. A mesh is read with read_mesh_file() and
  // made fit for collision with make_collision_surface(): a closed surface
  // gets an FCL BVHModel of itself and an exact signed distance; anything else
  // an FCL BVHModel of its repaired triangles and the signed distance to their
  // convex hull (load_note() says which). `owner` names the element in error messages,
  // e.g. "link 'index_tip' of 'vdr_hand.urdf'". Throws CollisionError naming
  // the mesh file and `owner`, or for non-positive or non-finite sizes.
  static CollisionShape from_model_shape(const model::Shape& shape, const std::string& owner);

  model::Geometry::Kind kind() const { return geometry_.kind; }
  // Sizes as in the model; for a mesh, mesh_path and mesh_scale.
  const model::Geometry& geometry() const { return geometry_; }
  const Eigen::Isometry3d& T_link_shape() const { return T_link_shape_; }
  // Shared with every fcl::CollisionObject that places it (FCL's ownership
  // model). Never null.
  const std::shared_ptr<fcl::CollisionGeometryd>& fcl_geometry() const { return fcl_geometry_; }
  // Non-null iff kind() is kMesh.
  const MeshSignedDistance* mesh() const { return mesh_.get(); }
  // Number of triangles of a mesh, 0 for a primitive.
  int num_triangles() const;
  // For a mesh: how it collides (SurfaceMethod); kClosedSurface for a primitive.
  SurfaceMethod surface_method() const { return surface_method_; }
  // What a log at load should say about this element: describe() of its
  // surface, empty for a primitive and for a closed mesh needing no repair.
  const std::string& load_note() const { return load_note_; }

  // Exact signed distance from `p_shape_m` (shape frame, m) to the solid. No
  // allocation.
  PointQuery point_query(const Eigen::Vector3d& p_shape_m) const;

 private:
  CollisionShape() = default;
  model::Geometry geometry_;
  Eigen::Isometry3d T_link_shape_{Eigen::Isometry3d::Identity()};
  std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry_;  // never null once built
  std::unique_ptr<const MeshSignedDistance> mesh_;         // non-null iff a mesh
  SurfaceMethod surface_method_{SurfaceMethod::kClosedSurface};
  std::string load_note_;
  int num_triangles_{0};
};

// Exact contact of a sphere with a shape, world frame.
struct SphereContact {
  double depth_m{0.0};  // overlap along the normal, R - signed distance, >= 0
  // Middle of the overlap: the shape's surface point moved depth/2 into it.
  Eigen::Vector3d point_world_m{Eigen::Vector3d::Zero()};
  // Unit, from the shape into the sphere (the way the sphere is pushed out).
  Eigen::Vector3d normal_world{Eigen::Vector3d::UnitZ()};
};

// Contact of the sphere (centre `centre_world_m`, radius `radius_m`) with
// `shape` placed at `T_world_shape`, when the two closed solids intersect
// (signed distance of the centre <= radius: touching counts, with depth 0).
// Returns false, leaving `out` unchanged, when they are apart.
bool sphere_contact(const CollisionShape& shape, const Eigen::Isometry3d& T_world_shape,
                    const Eigen::Vector3d& centre_world_m, double radius_m, SphereContact& out);

}  // namespace vdr::collision
