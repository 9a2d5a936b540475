#include <vdr/collision/mesh.hpp>
#include <vdr/core/memory_stream.hpp>

#include <libqhull_r/libqhull_r.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace vdr::collision {

TriangleMesh convex_hull_mesh(const std::vector<Eigen::Vector3d>& points,
                              const std::string& source) {
  if (points.size() < 4) {
    throw CollisionError(source + ": " + std::to_string(points.size()) +
                         " points span no volume, so there is no convex hull to take a signed "
                         "distance to");
  }
  std::vector<coordT> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) throw CollisionError(source + ": a vertex is not finite");
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  }
  core::MemoryStream errors;  // Qhull reports to a FILE*; its messages end up in the exception
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file());
  // Default options: coplanar facets are merged, so every facet is a convex
  // polygon of extreme points and the fan below has no sliver.
  char command[] = "qhull";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(),
                                     False, command, nullptr, errors.file());
  TriangleMesh hull;
  if (exit_code == qh_ERRnone) {
    std::unordered_map<int, int> vertex_of_point;
    std::vector<std::pair<double, int>> ring;
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      const Eigen::Vector3d normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      ring.clear();
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      std::vector<int> corners;
      for (vertexT** v = reinterpret_cast<vertexT**>(&facet->vertices->e[0].p); *v != nullptr;
           ++v) {
        const int id = qh_pointid(qh, (*v)->point);
        const auto [it, inserted] =
            vertex_of_point.emplace(id, static_cast<int>(hull.vertices_m.size()));
        if (inserted) hull.vertices_m.push_back(points[static_cast<std::size_t>(id)]);
        corners.push_back(it->second);
        centre += hull.vertices_m[static_cast<std::size_t>(it->second)];
      }
      centre /= static_cast<double>(corners.size());
      // Corners in counter-clockwise order about the outward normal.
      const Eigen::Vector3d u =
          (hull.vertices_m[static_cast<std::size_t>(corners.front())] - centre).normalized();
      const Eigen::Vector3d w = normal.cross(u);
      for (int c : corners) {
        const Eigen::Vector3d d = hull.vertices_m[static_cast<std::size_t>(c)] - centre;
        ring.emplace_back(std::atan2(d.dot(w), d.dot(u)), c);
      }
      std::sort(ring.begin(), ring.end());
      for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
        hull.triangles.emplace_back(ring.front().second, ring[k].second, ring[k + 1].second);
      }
    }
  }
  const std::string message = errors.first_line();
  qh_freeqhull(qh, !qh_ALL);
  int current_long = 0;
  int total_long = 0;
  qh_memfreeshort(qh, &current_long, &total_long);
  if (exit_code != qh_ERRnone) {
    throw CollisionError(source + ": its points span no volume (Qhull: " + message +
                         "), so there is no convex hull to take a signed distance to");
  }
  // The hull is closed by construction; make_closed_mesh() checks it and
  // welds nothing.
  return make_closed_mesh(hull, source + " (convex hull)");
}

}  // namespace vdr::collision
