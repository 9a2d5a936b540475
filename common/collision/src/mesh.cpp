#include <vdr/collision/mesh.hpp>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

namespace vdr::collision {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string format_point(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(9);
  os << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return os.str();
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return out;
}

// Adds the triangles of `node` and its subtree; `T_world_node` already holds
// the node's own transform.
void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& T_world_node,
             TriangleMesh& out) {
  for (unsigned int m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices_m.size());
    for (unsigned int v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& a = mesh.mVertices[v];
      const Eigen::Vector4d p = T_world_node * Eigen::Vector4d(a.x, a.y, a.z, 1.0);
      out.vertices_m.emplace_back(p.head<3>());
    }
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        continue;  // points and lines carry no surface
      }
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned int c = 0; c < node.mNumChildren; ++c) {
    const aiNode& child = *node.mChildren[c];
    collect(scene, child, T_world_node * to_eigen(child.mTransformation), out);
  }
}

// Exact position key for welding; -0.0 and 0.0 are the same point.
struct PointKey {
  std::array<double, 3> v;
  bool operator==(const PointKey& o) const { return v == o.v; }
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const {
    std::size_t h = 1469598103934665603ull;
    for (double x : k.v) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &x, sizeof bits);
      h ^= static_cast<std::size_t>(bits + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2));
    }
    return h;
  }
};

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) | lo;
}

}  // namespace

TriangleMesh read_mesh_file(const std::string& path, const Eigen::Vector3d& scale) {
  const std::string where = "mesh '" + path + "'";
  if (!scale.allFinite() || (scale.array() <= 0.0).any()) {
    throw CollisionError(where + ": scale " + format_point(scale) + " is not positive");
  }
  const std::string extension = lower(std::filesystem::path(path).extension().string());
  const bool is_dae = extension == ".dae";
  if (extension != ".stl" && extension != ".obj" && !is_dae) {
    throw CollisionError(where + ": unsupported format '" + extension +
                         "' (supported: .stl, .obj, .dae)");
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw CollisionError(where + ": file not found");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw CollisionError(where + ": cannot be read: " + importer.GetErrorString());
  }
  // Assimp folds the COLLADA <unit> and a rotation to Y up into the root
  // node's transform; keep the unit (a uniform scale), drop the rotation.
  Eigen::Matrix4d T_root = Eigen::Matrix4d::Identity();
  if (is_dae) {
    const double unit = std::cbrt(
        std::abs(to_eigen(scene->mRootNode->mTransformation).topLeftCorner<3, 3>().determinant()));
    T_root.topLeftCorner<3, 3>() *= unit;
  } else {
    T_root = to_eigen(scene->mRootNode->mTransformation);
  }
  TriangleMesh out;
  collect(*scene, *scene->mRootNode, T_root, out);
  if (out.triangles.empty()) {
    throw CollisionError(where + ": contains no triangle (empty mesh)");
  }
  for (Eigen::Vector3d& v : out.vertices_m) {
    v = v.cwiseProduct(scale);
  }
  return out;
}

namespace {

// Welds equal positions and drops triangles with two equal corners.
TriangleMesh weld(const TriangleMesh& soup, const std::string& source, MeshReport& local) {
  const int n_in = static_cast<int>(soup.vertices_m.size());
  for (const Eigen::Vector3d& v : soup.vertices_m) {
    if (!v.allFinite()) {
      throw CollisionError(source + ": vertex " + format_point(v) + " is not finite");
    }
  }
  TriangleMesh mesh;
  std::vector<int> remap(static_cast<std::size_t>(n_in));
  std::unordered_map<PointKey, int, PointKeyHash> index_of;
  index_of.reserve(static_cast<std::size_t>(n_in));
  for (int i = 0; i < n_in; ++i) {
    const Eigen::Vector3d& v = soup.vertices_m[static_cast<std::size_t>(i)];
    // + 0.0 turns -0.0 into 0.0.
    const PointKey key{{v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}};
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(mesh.vertices_m.size()));
    if (inserted) {
      mesh.vertices_m.push_back(v);
    } else {
      ++local.welded_vertices;
    }
    remap[static_cast<std::size_t>(i)] = it->second;
  }
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = soup.triangles[t];
    if ((tri.array() < 0).any() || (tri.array() >= n_in).any()) {
      throw CollisionError(source + ": triangle " + std::to_string(t) +
                           " refers to a vertex that does not exist");
    }
    const Eigen::Vector3i w(remap[static_cast<std::size_t>(tri[0])],
                            remap[static_cast<std::size_t>(tri[1])],
                            remap[static_cast<std::size_t>(tri[2])]);
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
      ++local.degenerate_triangles;
      continue;
    }
    mesh.triangles.push_back(w);
  }
  if (mesh.triangles.empty()) {
    throw CollisionError(source + ": no triangle with three distinct corners (empty mesh)");
  }
  return mesh;
}

bool has_zero_area(const TriangleMesh& mesh, const Eigen::Vector3i& tri) {
  const Eigen::Vector3d& a = mesh.vertices_m[static_cast<std::size_t>(tri[0])];
  const Eigen::Vector3d& b = mesh.vertices_m[static_cast<std::size_t>(tri[1])];
  const Eigen::Vector3d& c = mesh.vertices_m[static_cast<std::size_t>(tri[2])];
  const double longest_sq =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return (b - a).cross(c - a).norm() <= 1e-12 * longest_sq;
}

// Turns triangles so that every edge shared by exactly two triangles is run
// through in opposite directions, one connected piece at a time (a breadth-
// first walk over those edges); in each piece the larger group keeps its
// winding. Returns how many triangles were turned. A piece that cannot be
// oriented (a Moebius strip) is left as it is for the edge check to report.
// `piece_of` gets the piece of every triangle, numbered from 0.
int orient_consistently(TriangleMesh& mesh, std::vector<int>& piece_of) {
  const std::size_t n = mesh.triangles.size();
  // Undirected edge -> the triangles holding it (up to two kept; more marks it shared).
  struct EdgeTriangles {
    int first{-1};
    int second{-1};
    int count{0};
  };
  std::unordered_map<std::uint64_t, EdgeTriangles> by_edge;
  by_edge.reserve(n * 2);
  for (std::size_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      EdgeTriangles& e = by_edge[edge_key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])];
      (e.count == 0 ? e.first : e.second) = static_cast<int>(t);
      ++e.count;
    }
  }
  // Whether triangle t runs from a to b.
  const auto runs = [&mesh](int t, int a, int b) {
    const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] == a && tri[(k + 1) % 3] == b) return true;
    }
    return false;
  };
  std::vector<int> flip(n, -1);  // -1 unvisited, 0 keep, 1 turn
  std::vector<int> piece;
  std::vector<int> queue;
  int turned = 0;
  int pieces = 0;
  piece_of.assign(n, -1);
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    piece.clear();
    queue.assign(1, static_cast<int>(seed));
    flip[seed] = 0;
    bool orientable = true;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int t = queue[head];
      piece.push_back(t);
      piece_of[static_cast<std::size_t>(t)] = pieces;
      const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
      for (int k = 0; k < 3; ++k) {
        // The edge as triangle t runs through it once turned as decided.
        int a = tri[k];
        int b = tri[(k + 1) % 3];
        if (flip[static_cast<std::size_t>(t)] == 1) std::swap(a, b);
        const EdgeTriangles& e = by_edge.at(edge_key(a, b));
        if (e.count != 2) continue;
        const int other = e.first == t ? e.second : e.first;
        // Kept as it is, `other` agrees when it runs from b to a.
        const int needed = runs(other, b, a) ? 0 : 1;
        if (flip[static_cast<std::size_t>(other)] < 0) {
          flip[static_cast<std::size_t>(other)] = needed;
          queue.push_back(other);
        } else if (flip[static_cast<std::size_t>(other)] != needed) {
          orientable = false;
        }
      }
    }
    ++pieces;
    if (!orientable) {
      for (int t : piece) flip[static_cast<std::size_t>(t)] = 0;
      continue;
    }
    const auto to_turn =
        static_cast<std::size_t>(std::count_if(piece.begin(), piece.end(), [&flip](int t) {
          return flip[static_cast<std::size_t>(t)] == 1;
        }));
    const bool invert = 2 * to_turn > piece.size();
    for (int t : piece) {
      const bool turn = (flip[static_cast<std::size_t>(t)] == 1) != invert;
      if (turn) {
        Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
        std::swap(tri[1], tri[2]);
        ++turned;
      }
    }
  }
  return turned;
}

}  // namespace

TriangleMesh make_closed_mesh(const TriangleMesh& soup, const std::string& source,
                              MeshReport* report) {
  MeshReport local;
  TriangleMesh mesh = weld(soup, source, local);
  // Zero-area triangles have no normal.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (has_zero_area(mesh, tri)) {
      throw CollisionError(source + ": triangle " + std::to_string(t) + " with corners " +
                           format_point(mesh.vertices_m[static_cast<std::size_t>(tri[0])]) + ", " +
                           format_point(mesh.vertices_m[static_cast<std::size_t>(tri[1])]) + ", " +
                           format_point(mesh.vertices_m[static_cast<std::size_t>(tri[2])]) +
                           " has zero area");
    }
  }
  std::vector<int> piece_of;
  local.flipped_triangles = orient_consistently(mesh, piece_of);
  // Every edge: once in each direction.
  struct EdgeUse {
    int forward{0};  // traversed from the lower to the higher vertex index
    int backward{0};
    int first_triangle{-1};
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.triangles.size() * 2);
  std::unordered_map<std::uint64_t, int> triangle_of_directed;  // (from << 32 | to) -> triangle
  triangle_of_directed.reserve(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k];
      const int b = mesh.triangles[t][(k + 1) % 3];
      EdgeUse& use = edges[edge_key(a, b)];
      (a < b ? use.forward : use.backward) += 1;
      if (use.first_triangle < 0) {
        use.first_triangle = static_cast<int>(t);
      }
      triangle_of_directed[(static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b)] =
          static_cast<int>(t);
    }
  }
  for (const auto& [key, use] : edges) {
    const auto lo = static_cast<std::size_t>(key & 0xffffffffu);
    const auto hi = static_cast<std::size_t>(key >> 32);
    const std::string edge = "edge " + format_point(mesh.vertices_m[lo]) + " - " +
                             format_point(mesh.vertices_m[hi]) + " (triangle " +
                             std::to_string(use.first_triangle) + ")";
    const int total = use.forward + use.backward;
    if (total == 1) {
      throw CollisionError(source + ": not a closed surface: " + edge +
                           " belongs to one triangle only");
    }
    if (total > 2) {
      throw CollisionError(source + ": not a 2-manifold: " + edge + " is shared by " +
                           std::to_string(total) + " triangles");
    }
    if (use.forward != 1) {
      throw CollisionError(source + ": inconsistent orientation: the two triangles at " + edge +
                           " run through it in the same direction");
    }
  }
  // Every vertex: its triangles form a single fan (no two cones meeting at a
  // point), walking from triangle (v, a, b) to the one holding v -> b.
  std::vector<int> corners(mesh.vertices_m.size(), 0);
  std::vector<int> a_corner(mesh.vertices_m.size(), -1);  // one triangle at each vertex
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(mesh.triangles[t][k]);
      ++corners[v];
      a_corner[v] = static_cast<int>(t);
    }
  }
  for (std::size_t v = 0; v < mesh.vertices_m.size(); ++v) {
    if (a_corner[v] < 0) {
      continue;  // a vertex no triangle uses
    }
    int steps = 0;
    int t = a_corner[v];
    do {
      const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
      const int k = tri[0] == static_cast<int>(v) ? 0 : (tri[1] == static_cast<int>(v) ? 1 : 2);
      const int b = tri[(k + 2) % 3];
      t = triangle_of_directed.at((static_cast<std::uint64_t>(v) << 32) |
                                  static_cast<std::uint64_t>(b));
      ++steps;
    } while (t != a_corner[v] && steps <= corners[v]);
    if (steps != corners[v]) {
      throw CollisionError(source + ": not a 2-manifold: separate sheets of the surface meet at " +
                           format_point(mesh.vertices_m[v]));
    }
  }
  // Each closed piece outward on its own (a mesh file may hold several bodies).
  const int pieces = piece_of.empty() ? 0 : 1 + *std::max_element(piece_of.begin(), piece_of.end());
  std::vector<double> six_volume(static_cast<std::size_t>(pieces), 0.0);
  const Eigen::Vector3d o = mesh.vertices_m.front();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices_m[static_cast<std::size_t>(tri[0])] - o;
    const Eigen::Vector3d b = mesh.vertices_m[static_cast<std::size_t>(tri[1])] - o;
    const Eigen::Vector3d c = mesh.vertices_m[static_cast<std::size_t>(tri[2])] - o;
    six_volume[static_cast<std::size_t>(piece_of[t])] += a.dot(b.cross(c));
  }
  for (double v : six_volume) {
    if (!(std::abs(v) > 0.0)) {
      throw CollisionError(source + ": the closed surface encloses no volume");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (six_volume[static_cast<std::size_t>(piece_of[t])] < 0.0) {
      std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
      local.reoriented = true;
    }
  }
  if (report != nullptr) {
    *report = local;
  }
  return mesh;
}

double enclosed_volume_m3(const TriangleMesh& mesh) {
  // Divergence theorem, about the first vertex to keep the sum well scaled.
  if (mesh.vertices_m.empty()) {
    return 0.0;
  }
  const Eigen::Vector3d o = mesh.vertices_m.front();
  double six_volume = 0.0;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices_m[static_cast<std::size_t>(tri[0])] - o;
    const Eigen::Vector3d b = mesh.vertices_m[static_cast<std::size_t>(tri[1])] - o;
    const Eigen::Vector3d c = mesh.vertices_m[static_cast<std::size_t>(tri[2])] - o;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

CollisionSurface make_collision_surface(const TriangleMesh& soup, const std::string& source) {
  CollisionSurface out;
  // Slivers first: dropping one often leaves a closed surface behind.
  MeshReport cleaning;
  TriangleMesh welded = weld(soup, source, cleaning);
  TriangleMesh cleaned;
  cleaned.vertices_m = std::move(welded.vertices_m);
  cleaned.triangles.reserve(welded.triangles.size());
  for (const Eigen::Vector3i& tri : welded.triangles) {
    if (has_zero_area(cleaned, tri)) {
      ++cleaning.zero_area_triangles;
    } else {
      cleaned.triangles.push_back(tri);
    }
  }
  if (cleaned.triangles.empty()) {
    throw CollisionError(source + ": no triangle with area (empty mesh)");
  }
  const auto merge = [&cleaning](MeshReport& r) {
    r.welded_vertices += cleaning.welded_vertices;
    r.degenerate_triangles += cleaning.degenerate_triangles;
    r.zero_area_triangles += cleaning.zero_area_triangles;
  };
  try {
    out.distance_surface = make_closed_mesh(cleaned, source, &out.report);
    merge(out.report);
    out.triangles = out.distance_surface;
    out.method = SurfaceMethod::kClosedSurface;
    return out;
  } catch (const CollisionError& error) {
    out.why_not_closed = error.what();
    // The reason names the source first; keep what follows it.
    if (out.why_not_closed.rfind(source + ": ", 0) == 0) {
      out.why_not_closed.erase(0, source.size() + 2);
    }
  }
  out.report = cleaning;
  out.triangles = std::move(cleaned);
  std::vector<int> piece_of;
  out.report.flipped_triangles = orient_consistently(out.triangles, piece_of);
  // Only the vertices that triangles use span the hull.
  std::vector<char> used(out.triangles.vertices_m.size(), 0);
  for (const Eigen::Vector3i& tri : out.triangles.triangles) {
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(tri[k])] = 1;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(out.triangles.vertices_m.size());
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (used[v] != 0) points.push_back(out.triangles.vertices_m[v]);
  }
  out.distance_surface = convex_hull_mesh(points, source);
  out.method = SurfaceMethod::kConvexHull;
  return out;
}

std::string describe(const CollisionSurface& surface) {
  std::vector<std::string> repairs;
  const MeshReport& r = surface.report;
  // Welding is not listed: every STL repeats each vertex once per triangle.
  if (r.degenerate_triangles > 0) {
    repairs.push_back("dropped " + std::to_string(r.degenerate_triangles) +
                      " triangles with two equal corners");
  }
  if (r.zero_area_triangles > 0) {
    repairs.push_back("dropped " + std::to_string(r.zero_area_triangles) + " zero-area triangles");
  }
  if (r.flipped_triangles > 0) {
    repairs.push_back("turned " + std::to_string(r.flipped_triangles) +
                      " triangles to their neighbours' winding");
  }
  if (r.reoriented) repairs.push_back("turned an inside-out piece outward");
  std::string text;
  if (surface.method == SurfaceMethod::kConvexHull) {
    text = surface.why_not_closed + "; contacts from its " +
           std::to_string(surface.triangles.triangles.size()) +
           " triangles (FCL), signed distance to its convex hull (" +
           std::to_string(surface.distance_surface.triangles.size()) + " triangles)";
  } else if (!repairs.empty()) {
    text = "closed surface, exact signed distance";
  }
  for (std::size_t i = 0; i < repairs.size(); ++i) {
    text += (i == 0 ? "; " : ", ") + repairs[i];
  }
  return text;
}

}  // namespace vdr::collision
