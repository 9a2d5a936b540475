#include <vdr/collision/signed_distance.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace vdr::collision {

namespace {

constexpr int kLeafSize = 4;
// Deepest tree the query's fixed stack supports: median splits halve every
// range, so this holds up to 4 * 2^90 triangles.
constexpr int kMaxDepth = 90;

// Nearest feature of a triangle (a, b, c) to a point.
enum Feature : int { kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA, kFace };

// Ericson, "Real-Time Collision Detection", 5.1.5, with the Voronoi region of
// the result.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    Feature& feature) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    feature = kVertexA;
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    feature = kVertexB;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    feature = kEdgeAB;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    feature = kVertexC;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    feature = kEdgeCA;
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    feature = kEdgeBC;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  feature = kFace;
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double squared_distance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d below = (box.min() - p).cwiseMax(0.0);
  const Eigen::Vector3d above = (p - box.max()).cwiseMax(0.0);
  return below.squaredNorm() + above.squaredNorm();
}

}  // namespace

MeshSignedDistance::MeshSignedDistance(const TriangleMesh& soup, const std::string& source)
    : mesh_(make_closed_mesh(soup, source, &report_)) {
  index();
}

MeshSignedDistance::MeshSignedDistance(TriangleMesh closed_surface, const MeshReport& report)
    : mesh_(std::move(closed_surface)), report_(report) {
  index();
}

void MeshSignedDistance::index() {
  const std::size_t n = mesh_.triangles.size();
  face_normals_.resize(n);
  face_edges_.resize(n);
  vertex_normals_.assign(mesh_.vertices_m.size(), Eigen::Vector3d::Zero());
  std::unordered_map<std::uint64_t, int> edge_id;
  edge_id.reserve(n * 2);
  for (std::size_t t = 0; t < n; ++t) {
    const Eigen::Vector3i& tri = mesh_.triangles[t];
    const Eigen::Vector3d* v[3];
    for (int k = 0; k < 3; ++k) {
      v[k] = &mesh_.vertices_m[static_cast<std::size_t>(tri[k])];
    }
    const Eigen::Vector3d normal = (*v[1] - *v[0]).cross(*v[2] - *v[0]).normalized();
    face_normals_[t] = normal;
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k];
      const int b = tri[(k + 1) % 3];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::max(a, b)) << 32) |
                                static_cast<std::uint64_t>(std::min(a, b));
      const auto [it, inserted] = edge_id.emplace(key, static_cast<int>(edge_normals_.size()));
      if (inserted) {
        edge_normals_.push_back(Eigen::Vector3d::Zero());
      }
      edge_normals_[static_cast<std::size_t>(it->second)] += normal;
      face_edges_[t][static_cast<std::size_t>(k)] = it->second;
      // Angle of the triangle at corner k.
      const Eigen::Vector3d e1 = (*v[(k + 1) % 3] - *v[k]).normalized();
      const Eigen::Vector3d e2 = (*v[(k + 2) % 3] - *v[k]).normalized();
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      vertex_normals_[static_cast<std::size_t>(a)] += angle * normal;
    }
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Eigen::Vector3d> centroids(n);
  for (std::size_t t = 0; t < n; ++t) {
    const Eigen::Vector3i& tri = mesh_.triangles[t];
    centroids[t] = (mesh_.vertices_m[static_cast<std::size_t>(tri[0])] +
                    mesh_.vertices_m[static_cast<std::size_t>(tri[1])] +
                    mesh_.vertices_m[static_cast<std::size_t>(tri[2])]) /
                   3.0;
  }
  nodes_.reserve(2 * n / kLeafSize + 2);
  nodes_.emplace_back();
  build(0, 0, static_cast<int>(n), centroids);
  on_surface_m_ = 1e-9 * nodes_.front().box.sizes().norm();
}

void MeshSignedDistance::build(int node, int begin, int end,
                               const std::vector<Eigen::Vector3d>& centroids) {
  Eigen::AlignedBox3d box;
  Eigen::AlignedBox3d centre_box;
  for (int i = begin; i < end; ++i) {
    const auto t = static_cast<std::size_t>(order_[static_cast<std::size_t>(i)]);
    for (int k = 0; k < 3; ++k) {
      box.extend(mesh_.vertices_m[static_cast<std::size_t>(mesh_.triangles[t][k])]);
    }
    centre_box.extend(centroids[t]);
  }
  nodes_[static_cast<std::size_t>(node)].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[static_cast<std::size_t>(node)].first = begin;
    nodes_[static_cast<std::size_t>(node)].count = end - begin;
    return;
  }
  int axis = 0;
  centre_box.sizes().maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int l, int r) {
                     return centroids[static_cast<std::size_t>(l)][axis] <
                            centroids[static_cast<std::size_t>(r)][axis];
                   });
  const int left = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[static_cast<std::size_t>(node)].first = left;
  nodes_[static_cast<std::size_t>(node)].count = 0;
  build(left, begin, mid, centroids);
  build(left + 1, mid, end, centroids);
}

PointQuery MeshSignedDistance::query(const Eigen::Vector3d& p) const {
  double best_sq = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  int best_triangle = -1;
  Feature best_feature = kFace;

  std::array<int, kMaxDepth + 2> stack{};
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[static_cast<std::size_t>(--top)])];
    if (squared_distance(node.box, p) >= best_sq) {
      continue;
    }
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int t = order_[static_cast<std::size_t>(i)];
        const Eigen::Vector3i& tri = mesh_.triangles[static_cast<std::size_t>(t)];
        Feature feature = kFace;
        const Eigen::Vector3d q =
            closest_on_triangle(p, mesh_.vertices_m[static_cast<std::size_t>(tri[0])],
                                mesh_.vertices_m[static_cast<std::size_t>(tri[1])],
                                mesh_.vertices_m[static_cast<std::size_t>(tri[2])], feature);
        const double d_sq = (p - q).squaredNorm();
        if (d_sq < best_sq) {
          best_sq = d_sq;
          best_point = q;
          best_triangle = t;
          best_feature = feature;
        }
      }
      continue;
    }
    // Visit the nearer child first; it is pushed last.
    const int left = node.first;
    const double d_left = squared_distance(nodes_[static_cast<std::size_t>(left)].box, p);
    const double d_right = squared_distance(nodes_[static_cast<std::size_t>(left + 1)].box, p);
    const bool left_first = d_left <= d_right;
    stack[static_cast<std::size_t>(top++)] = left_first ? left + 1 : left;
    stack[static_cast<std::size_t>(top++)] = left_first ? left : left + 1;
  }

  const auto t = static_cast<std::size_t>(best_triangle);
  Eigen::Vector3d pseudo_normal = face_normals_[t];
  switch (best_feature) {
    case kVertexA:
    case kVertexB:
    case kVertexC:
      pseudo_normal =
          vertex_normals_[static_cast<std::size_t>(mesh_.triangles[t][best_feature - kVertexA])];
      break;
    case kEdgeAB:
    case kEdgeBC:
    case kEdgeCA:
      pseudo_normal = edge_normals_[static_cast<std::size_t>(
          face_edges_[t][static_cast<std::size_t>(best_feature - kEdgeAB)])];
      break;
    case kFace:
      break;
  }
  PointQuery out;
  out.closest_point_m = best_point;
  const Eigen::Vector3d away = p - best_point;
  const double distance = std::sqrt(best_sq);
  const double sign = away.dot(pseudo_normal) >= 0.0 ? 1.0 : -1.0;
  out.signed_distance_m = sign * distance;
  // Within rounding of the surface the direction p - q is noise: use the
  // feature's normal there.
  out.normal = distance > on_surface_m_ ? Eigen::Vector3d((sign / distance) * away)
                                        : Eigen::Vector3d(pseudo_normal.normalized());
  return out;
}

}  // namespace vdr::collision
