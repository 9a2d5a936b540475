#pragma once
// Exact signed distance from a point to a closed triangle mesh: the nearest
// point of the triangle soup (bounding-volume tree), and the sign from the
// angle-weighted pseudo-normal of the nearest feature (Baerentzen and Aanaes,
// "Signed distance computation using the angle weighted pseudonormal", IEEE
// TVCG 11(3), 2005), which is exact for a closed, consistently oriented
// surface.

#include <vdr/collision/mesh.hpp>
#include <vdr/collision/point_query.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace vdr::collision {

class MeshSignedDistance {
 public:
  // Makes `soup` a closed, outward-oriented surface with make_closed_mesh()
  // (which throws CollisionError naming `source` if it cannot be one) and
  // builds the tree.
  MeshSignedDistance(const TriangleMesh& soup, const std::string& source);
  // From a surface make_closed_mesh() (or convex_hull_mesh()) returned, with
  // its report; not checked again.
  MeshSignedDistance(TriangleMesh closed_surface, const MeshReport& report);

  // Exact signed distance from `p_mesh_m` (mesh frame, m) to the surface. The
  // normal is the direction between the point and its nearest surface point;
  // within 1e-9 of the mesh's size of the surface, where that direction is
  // rounding noise, it is the nearest feature's pseudo-normal (the face normal
  // on a face). No allocation.
  PointQuery query(const Eigen::Vector3d& p_mesh_m) const;

  // The closed surface the distances are to (welded, oriented outward).
  const TriangleMesh& mesh() const { return mesh_; }
  const MeshReport& report() const { return report_; }
  // Axis-aligned bounds of the mesh, mesh frame.
  const Eigen::AlignedBox3d& bounds() const { return nodes_.front().box; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int first{0};  // leaf: first entry of order_; inner: index of the left child
    int count{0};  // leaf: number of triangles (> 0); inner: 0, right child = first + 1
  };
  void build(int node, int begin, int end, const std::vector<Eigen::Vector3d>& centroids);
  void index();  // everything below from mesh_

  TriangleMesh mesh_;
  MeshReport report_;
  std::vector<Node> nodes_;                      // nodes_[0] is the root; children after parents
  std::vector<int> order_;                       // triangle indices, leaves own contiguous ranges
  std::vector<Eigen::Vector3d> face_normals_;    // unit, outward
  std::vector<std::array<int, 3>> face_edges_;   // edge ids of (v0 v1), (v1 v2), (v2 v0)
  std::vector<Eigen::Vector3d> edge_normals_;    // sum of the two adjacent face normals
  std::vector<Eigen::Vector3d> vertex_normals_;  // angle-weighted sum of the face normals
  double on_surface_m_{0.0};  // distances up to this count as on the surface for the normal, m
};

}  // namespace vdr::collision
