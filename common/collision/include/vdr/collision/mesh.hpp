#pragma once
// Triangle meshes for collision: reading STL, OBJ and DAE files (assimp), and
// turning a triangle soup into a closed, consistently oriented surface, the
// precondition of an exact signed distance.

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::collision {

// Raised for collision geometry that cannot be built: a mesh file that is
// missing, unreadable, empty, of an unsupported format or not a closed
// surface; an object model that is not one rigid link. what() names the file
// (and the link or object when known) and what is wrong.
class CollisionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_m;  // in the mesh's frame
  // Indices into vertices_m. After make_closed_mesh(): counter-clockwise seen
  // from outside (right-hand normals point out), no two vertices equal.
  std::vector<Eigen::Vector3i> triangles;
};

// Reads every triangle of a mesh file, in metres, scaled per axis by `scale`
// (URDF <mesh scale>). Supported: .stl (binary or ASCII), .obj, .dae (case
// insensitive). Node transforms are applied; for DAE the <unit> is applied and
// the <up_axis> is ignored (coordinates are taken as written, in the link
// frame, as URDF expects). Points and lines are ignored. Throws CollisionError
// naming `path`: missing or unreadable file, unsupported extension, a file
// assimp rejects, no triangle. The result is a soup: see make_closed_mesh().
TriangleMesh read_mesh_file(const std::string& path,
                            const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

// Summary of the surface make_closed_mesh() built.
struct MeshReport {
  int welded_vertices{0};       // input vertices merged into an equal one
  int degenerate_triangles{0};  // removed: two corners at the same point
  int zero_area_triangles{0};   // removed from a triangle soup (make_collision_surface)
  int flipped_triangles{0};     // turned to agree with their neighbours' winding
  bool reoriented{false};       // a closed piece was inside out and was turned
};

// Welds vertices at equal positions, drops triangles with two equal corners,
// turns triangles whose winding disagrees with their neighbours' (in each
// connected piece the larger group keeps its winding), and checks that the
// result is a closed, consistently oriented 2-manifold: every edge shared by
// exactly two triangles that traverse it in opposite directions, and no
// zero-area triangle. Orients every closed piece outward (positive enclosed
// volume; a hollow body's inner shell is turned too, making it solid). Throws
// CollisionError naming `source` and the first edge or triangle at fault
// otherwise, or when nothing is left.
TriangleMesh make_closed_mesh(const TriangleMesh& soup, const std::string& source,
                              MeshReport* report = nullptr);

// The convex hull of `points` (Qhull) as a closed, outward-oriented mesh of
// its extreme points (coplanar facets merged, then fanned into triangles).
// Throws CollisionError naming `source` when the points span no volume (all on
// a plane or a line) or Qhull fails.
TriangleMesh convex_hull_mesh(const std::vector<Eigen::Vector3d>& points,
                              const std::string& source);

// How a mesh collides.
enum class SurfaceMethod {
  kClosedSurface,  // closed 2-manifold: exact signed distance to the mesh itself
  kConvexHull,     // anything else: FCL on the triangles, signed distance to their convex hull
};

struct CollisionSurface {
  SurfaceMethod method{SurfaceMethod::kClosedSurface};
  // What FCL's bounding-volume hierarchy collides: the closed surface, or the
  // welded soup without degenerate and zero-area triangles.
  TriangleMesh triangles;
  // Closed and outward: what the exact signed distance is taken to (the
  // surface itself, or its convex hull).
  TriangleMesh distance_surface;
  MeshReport report;
  std::string why_not_closed;  // make_closed_mesh()'s reason, for kConvexHull
};

// A mesh as read (vendor CAD exports are often open, hold duplicate vertices,
// slivers and mixed winding) made fit for collision: the closed surface when
// make_closed_mesh() accepts it, else the repaired soup and its convex hull.
// Throws CollisionError naming `source` only when nothing can collide: no
// triangle with area, or a hull without volume.
CollisionSurface make_collision_surface(const TriangleMesh& soup, const std::string& source);

// One line for a load log, e.g. "not a closed surface: edge ... belongs to one
// triangle only; contacts from its 212 triangles (FCL), signed distance to its convex
// hull (96 triangles); turned 3 triangles to their neighbours' winding". Empty for a closed surface
// that needed no repair.
std::string describe(const CollisionSurface& surface);

// Volume enclosed by a closed, outward-oriented mesh, m^3 (negative when
// inside out).
double enclosed_volume_m3(const TriangleMesh& mesh);

}  // namespace vdr::collision
