// Meshes: reading STL, OBJ and DAE, making a closed surface, the exact signed
// distance, and tessellated shapes against the analytic ones within the
// tessellation's chord error.

#include "test_meshes.hpp"
#include "test_support.hpp"

#include <vdr/collision/geometry.hpp>
#include <vdr/collision/mesh.hpp>
#include <vdr/collision/mesh_io.hpp>
#include <vdr/collision/point_query.hpp>
#include <vdr/collision/signed_distance.hpp>
#include <vdr/collision/tessellation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>

namespace vdr::collision {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

using test::error_of;
using test::TempDir;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

double triangle_distance_brute_force(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  // Minimum over each triangle of the distance to its plane region or its
  // edges, by dense barycentric sampling refined to the exact edge distances.
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_m[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices_m[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices_m[static_cast<std::size_t>(t[2])];
    // Projection onto the plane, kept if inside the triangle.
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d q = p - n.dot(p - a) * n;
    const double s_ab = (b - a).cross(q - a).dot(n);
    const double s_bc = (c - b).cross(q - b).dot(n);
    const double s_ca = (a - c).cross(q - c).dot(n);
    if (s_ab >= 0 && s_bc >= 0 && s_ca >= 0) {
      best = std::min(best, (p - q).norm());
    }
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (u + s * (v - u))).norm());
    }
  }
  return best;
}

// Generalised winding number (sum of signed solid angles / 4 pi, Van
// Oosterom-Strackee): 1 inside a closed outward surface, 0 outside. An
// independent inside test for non-convex meshes.
double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double sum = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices_m[static_cast<std::size_t>(t[0])] - p;
    const Eigen::Vector3d b = mesh.vertices_m[static_cast<std::size_t>(t[1])] - p;
    const Eigen::Vector3d c = mesh.vertices_m[static_cast<std::size_t>(t[2])] - p;
    const double la = a.norm();
    const double lb = b.norm();
    const double lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * kPi);
}

// A torus about z (major radius R, minor r): non-convex, closed, outward.
TriangleMesh torus(double R, double r, int n_major, int n_minor) {
  TriangleMesh m;
  for (int i = 0; i < n_major; ++i) {
    const double u = 2.0 * kPi * i / n_major;
    for (int j = 0; j < n_minor; ++j) {
      const double v = 2.0 * kPi * j / n_minor;
      m.vertices_m.emplace_back((R + r * std::cos(v)) * std::cos(u),
                                (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto at = [&](int i, int j) { return (i % n_major) * n_minor + (j % n_minor); };
  for (int i = 0; i < n_major; ++i) {
    for (int j = 0; j < n_minor; ++j) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return m;
}

TEST(CollisionTestMeshes, CommittedFilesAreExactlyWhatTheGeneratorWrites) {
  TempDir dir;
  std::uintmax_t total_bytes = 0;
  const auto paths = test::write_test_meshes(dir.file(""));
  ASSERT_EQ(paths.size(), test::committed_test_meshes().size());
  for (const std::string& path : paths) {
    const std::string name = fs::path(path).filename().string();
    const std::string committed = test::meshes_dir() + "/" + name;
    ASSERT_TRUE(fs::exists(committed))
        << committed << " (run vdr_make_test_meshes " << test::meshes_dir() << ")";
    EXPECT_EQ(read_bytes(path), read_bytes(committed)) << name;
    total_bytes += fs::file_size(committed);
  }
  EXPECT_LT(total_bytes, 500u * 1000u);
}

TEST(CollisionReadMeshFile, EveryFormatGivesTheGeneratedSurface) {
  for (const test::GeneratedMesh& g : test::committed_test_meshes()) {
    SCOPED_TRACE(g.file);
    const std::string path = test::meshes_dir() + "/" + g.file;
    const TriangleMesh soup = read_mesh_file(path);
    EXPECT_EQ(soup.triangles.size(), g.mesh.triangles.size());
    MeshReport report;
    const TriangleMesh closed = make_closed_mesh(soup, path, &report);
    EXPECT_EQ(closed.triangles.size(), g.mesh.triangles.size());
    EXPECT_EQ(closed.vertices_m.size(), g.mesh.vertices_m.size());
    EXPECT_FALSE(report.reoriented);
    EXPECT_EQ(report.degenerate_triangles, 0);
    // Same vertices up to rounding to float (relative 2^-24).
    double max_error = 0.0;
    for (const Eigen::Vector3d& v : closed.vertices_m) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& w : g.mesh.vertices_m) {
        nearest = std::min(nearest, (v - w).norm());
      }
      max_error = std::max(max_error, nearest);
    }
    EXPECT_LT(max_error, 1e-8);
    EXPECT_NEAR(enclosed_volume_m3(closed), enclosed_volume_m3(g.mesh),
                1e-6 * enclosed_volume_m3(g.mesh));
  }
}

TEST(CollisionReadMeshFile, ScaleAndUpperCaseExtension) {
  TempDir dir;
  write_obj(tessellate_box({0.04, 0.06, 0.08}), dir.file("BOX.OBJ"), "box");
  const TriangleMesh dut =
      make_closed_mesh(read_mesh_file(dir.file("BOX.OBJ"), {2.0, 1.0, 0.5}), "box");
  Eigen::AlignedBox3d bounds;
  for (const Eigen::Vector3d& v : dut.vertices_m) {
    bounds.extend(v);
  }
  EXPECT_LT((bounds.sizes() - Eigen::Vector3d(0.08, 0.06, 0.04)).norm(), 1e-8);
}

TEST(CollisionReadMeshFile, DaeUnitIsAppliedUpAxisIgnoredNodeTransformsApplied) {
  TempDir dir;
  // A triangle in millimetres, Y up, placed by a node translation (mm); the
  // file's coordinates are taken as written, in metres after the unit.
  const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 10 0 0 0 20 30</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><translate>1 2 3</translate><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  for (const char* up : {"Y_UP", "Z_UP"}) {
    std::string text = dae;
    text.replace(text.find("Y_UP"), 4, up);
    write_text(dir.file("tri.dae"), text);
    const TriangleMesh dut = read_mesh_file(dir.file("tri.dae"));
    ASSERT_EQ(dut.vertices_m.size(), 3u) << up;
    // Assimp composes the transforms in float: ~1e-9 m.
    EXPECT_LT((dut.vertices_m[0] - Eigen::Vector3d(0.001, 0.002, 0.003)).norm(), 1e-8) << up;
    EXPECT_LT((dut.vertices_m[1] - Eigen::Vector3d(0.011, 0.002, 0.003)).norm(), 1e-8) << up;
    EXPECT_LT((dut.vertices_m[2] - Eigen::Vector3d(0.001, 0.022, 0.033)).norm(), 1e-8) << up;
  }
}

TEST(CollisionReadMeshFile, BadInputNamesTheFile) {
  TempDir dir;
  const std::string missing = dir.file("missing.stl");
  EXPECT_NE(error_of([&] { read_mesh_file(missing); }).find(missing + "': file not found"),
            std::string::npos);
  const std::string xyz = dir.file("points.xyz");
  write_text(xyz, "0 0 0\n1 0 0\n0 1 0\n");
  const std::string unsupported = error_of([&] { read_mesh_file(xyz); });
  EXPECT_NE(unsupported.find(xyz), std::string::npos);
  EXPECT_NE(unsupported.find("unsupported format '.xyz'"), std::string::npos);
  // Empty in three ways: a zero-byte file, an ASCII STL without facets, an
  // OBJ with vertices only, a binary STL of zero triangles.
  const std::string zero = dir.file("zero.stl");
  write_text(zero, "");
  const std::string ascii = dir.file("nofacet.stl");
  write_text(ascii, "solid nothing\nendsolid nothing\n");
  const std::string obj = dir.file("vertices.obj");
  write_text(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const std::string binary = dir.file("binary0.stl");
  write_stl_binary(TriangleMesh{}, binary, "empty");
  for (const std::string& path : {zero, ascii, obj, binary}) {
    const std::string message = error_of([&] { read_mesh_file(path); });
    EXPECT_NE(message.find("mesh '" + path + "'"), std::string::npos) << message;
  }
  EXPECT_NE(error_of([&] { read_mesh_file(ascii); }).find("empty mesh"), std::string::npos);
  const std::string garbage = dir.file("garbage.dae");
  write_text(garbage, "<COLLADA><unclosed");
  EXPECT_NE(error_of([&] { read_mesh_file(garbage); }).find(garbage + "': cannot be read"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_mesh_file(ascii, {1.0, 0.0, 1.0});
            }).find("not positive"),
            std::string::npos);
}

TEST(CollisionMakeClosedMesh, WeldsAndReorients) {
  // Box as a soup: three corners per triangle, turned inside out.
  const TriangleMesh box = tessellate_box({0.04, 0.06, 0.08});
  TriangleMesh soup;
  for (const Eigen::Vector3i& t : box.triangles) {
    const int base = static_cast<int>(soup.vertices_m.size());
    for (int k : {0, 2, 1}) {
      soup.vertices_m.push_back(box.vertices_m[static_cast<std::size_t>(t[k])]);
    }
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  // A degenerate triangle with two equal corners.
  soup.triangles.emplace_back(0, 0, 1);
  MeshReport report;
  const TriangleMesh dut = make_closed_mesh(soup, "soup", &report);
  EXPECT_EQ(dut.vertices_m.size(), 8u);
  EXPECT_EQ(dut.triangles.size(), 12u);
  EXPECT_EQ(report.welded_vertices, 36 - 8);
  EXPECT_EQ(report.degenerate_triangles, 1);
  EXPECT_TRUE(report.reoriented);
  EXPECT_NEAR(enclosed_volume_m3(dut), 0.04 * 0.06 * 0.08, 1e-15);
}

TEST(CollisionMakeClosedMesh, RejectsSurfacesWithoutAnInsideNamingTheSource) {
  const TriangleMesh box = tessellate_box({0.04, 0.06, 0.08});
  TriangleMesh open = box;
  open.triangles.pop_back();
  EXPECT_NE(
      error_of([&] { make_closed_mesh(open, "open.stl"); }).find("open.stl: not a closed surface"),
      std::string::npos);
  // (A triangle wound against its neighbours is turned, not refused:
  // test_open_mesh.cpp.)
  // Two boxes sharing an edge: the edge belongs to four triangles.
  TriangleMesh two = box;
  const Eigen::Vector3d shift(0.04, 0.06, 0.0);
  for (const Eigen::Vector3d& v : box.vertices_m) {
    two.vertices_m.push_back(v + shift);
  }
  for (const Eigen::Vector3i& t : box.triangles) {
    two.triangles.push_back(t + Eigen::Vector3i::Constant(8));
  }
  EXPECT_NE(error_of([&] { make_closed_mesh(two, "two.dae"); }).find("two.dae: not a 2-manifold"),
            std::string::npos);
  // Two boxes sharing one corner only.
  TriangleMesh corner = box;
  for (const Eigen::Vector3d& v : box.vertices_m) {
    corner.vertices_m.push_back(v + Eigen::Vector3d(0.04, 0.06, 0.08));
  }
  for (const Eigen::Vector3i& t : box.triangles) {
    corner.triangles.push_back(t + Eigen::Vector3i::Constant(8));
  }
  EXPECT_NE(error_of([&] { make_closed_mesh(corner, "corner.stl"); }).find("separate sheets"),
            std::string::npos);
  TriangleMesh flat;
  flat.vertices_m = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_NE(error_of([&] { make_closed_mesh(flat, "flat.stl"); }).find("zero area"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_closed_mesh(TriangleMesh{}, "none.stl"); }).find("empty mesh"),
            std::string::npos);
}

TEST(CollisionMeshSignedDistance, MatchesBruteForceDistanceAndWindingNumberSign) {
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
      {"sphere", tessellate_sphere(0.01, 2)},
      {"cylinder", tessellate_cylinder(0.025, 0.12, 24, 3)},
      {"torus", torus(0.03, 0.01, 24, 12)},
  };
  std::mt19937 rng(42);
  for (const auto& [name, mesh] : meshes) {
    SCOPED_TRACE(name);
    const MeshSignedDistance dut(mesh, name);
    Eigen::AlignedBox3d box = dut.bounds();
    box.extend(box.max() + 0.3 * box.sizes());
    box.extend(box.min() - 0.3 * box.sizes());
    std::uniform_real_distribution<double> ux(box.min().x(), box.max().x());
    std::uniform_real_distribution<double> uy(box.min().y(), box.max().y());
    std::uniform_real_distribution<double> uz(box.min().z(), box.max().z());
    int inside = 0;
    for (int i = 0; i < 1500; ++i) {
      // Half the points near the surface, where the sign is hardest.
      Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
      if (i % 2 == 1) {
        const PointQuery q = dut.query(p);
        p = q.closest_point_m + std::uniform_real_distribution<double>(-1e-4, 1e-4)(rng) * q.normal;
      }
      const PointQuery q = dut.query(p);
      EXPECT_NEAR(std::abs(q.signed_distance_m), triangle_distance_brute_force(mesh, p), 1e-15);
      const double w = winding_number(mesh, p);
      EXPECT_NEAR(w, q.signed_distance_m < 0.0 ? 1.0 : 0.0, 1e-6) << p.transpose();
      EXPECT_LE((q.closest_point_m + q.signed_distance_m * q.normal - p).norm(), 1e-15);
      inside += q.signed_distance_m < 0.0;
    }
    EXPECT_GT(inside, 100);
  }
}

TEST(CollisionMeshSignedDistance, PointsOnVerticesEdgesAndFacesAreAtZero) {
  const TriangleMesh box = tessellate_box({0.04, 0.06, 0.08});
  const MeshSignedDistance dut(box, "box");
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.02, 0.03, 0.04), Eigen::Vector3d(0.02, 0.03, 0.0),
        Eigen::Vector3d(0.02, 0.01, -0.01)}) {
    const PointQuery q = dut.query(p);
    EXPECT_NEAR(q.signed_distance_m, 0.0, 1e-16);
    EXPECT_NEAR(q.normal.norm(), 1.0, 1e-15);
    EXPECT_GT(q.normal.dot(p), 0.0);  // outward
  }
  // On the +x face, 1e-18 m off it either way: the face normal, not noise.
  for (const double offset : {-1e-18, 0.0, 1e-18}) {
    const PointQuery q = dut.query(Eigen::Vector3d(0.02 + offset, 0.01, -0.01));
    EXPECT_LE((q.normal - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  }
  // A box mesh is the box: exact against the analytic formula everywhere.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const PointQuery exact = box_point_query({0.04, 0.06, 0.08}, p);
    const PointQuery q = dut.query(p);
    EXPECT_NEAR(q.signed_distance_m, exact.signed_distance_m, 1e-16);
    if (std::abs(exact.signed_distance_m) > 1e-9) {
      EXPECT_LE((q.normal - exact.normal).norm(), 1e-9) << p.transpose();
    }
  }
}

// A 6 mm fingertip sphere at `centre` (shape frame) against the mesh and the
// exact shape, both at `T`: the mesh's depth minus the exact one, checked
// within `bounds`, and the mesh contact in `on_mesh`. nullopt when the mesh
// reports no contact, which is right only while the exact depth is within the
// inner bound.
std::optional<double> mesh_depth_error(const CollisionShape& mesh, const CollisionShape& exact,
                                       const Eigen::Isometry3d& T, const Eigen::Vector3d& centre,
                                       const ChordBounds& bounds, SphereContact& on_mesh) {
  SphereContact on_exact;
  EXPECT_TRUE(sphere_contact(exact, T, T * centre, 0.006, on_exact));
  if (!sphere_contact(mesh, T, T * centre, 0.006, on_mesh)) {
    EXPECT_LE(on_exact.depth_m, bounds.inner_m);
    return std::nullopt;
  }
  const double error = on_mesh.depth_m - on_exact.depth_m;
  EXPECT_GE(error, -bounds.inner_m - 1e-15);
  EXPECT_LE(error, bounds.outer_m + 1e-15);
  return error;
}

// The tessellated sphere of the paper's section 7.1 (committed STL, 1280
// triangles) against the analytic sphere: the fingertip's overlap on the mesh is
// within the chord bounds computed from the file's vertices.
TEST(CollisionTessellatedShapes, StlSphereWithinChordErrorOfAnalyticSphere) {
  const auto mesh = CollisionShape::from_model_shape(
      test::mesh_shape(test::meshes_dir() + "/sphere_r10mm_ico3.stl"), "sphere mesh");
  const auto exact = CollisionShape::from_model_shape(test::sphere_shape(0.010), "sphere");
  const ChordBounds bounds = sphere_chord_bounds(mesh.mesh()->mesh(), 0.010);
  std::printf("ico3 sphere r = 10 mm: chord bounds inner %.3g m, outer %.3g m\n", bounds.inner_m,
              bounds.outer_m);
  // The design value: the largest sagitta of a face, R - sqrt(R^2 - rho^2) with
  // rho the circumradius, about 50 um here; the float rounding adds < 1e-9 m.
  EXPECT_GT(bounds.inner_m, 1e-5);
  EXPECT_LT(bounds.inner_m, 1e-4);
  EXPECT_LT(bounds.outer_m, 2e-9);
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> overlap(0.0, 0.003);
  double max_below = 0.0;
  double max_above = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Eigen::Vector3d centre = (0.016 - overlap(rng)) * u;
    const Eigen::Isometry3d T = test::random_pose(rng);
    SphereContact on_mesh;
    const auto found = mesh_depth_error(mesh, exact, T, centre, bounds, on_mesh);
    if (!found) continue;
    const double error = *found;
    max_below = std::max(max_below, -error);
    max_above = std::max(max_above, error);
    // The normal of the mesh contact points out of the sphere too.
    EXPECT_GT(on_mesh.normal_world.dot(T.linear() * u), 0.99);
  }
  std::printf("  observed overlap error: %.3g m below, %.3g m above\n", max_below, max_above);
  // The bound is reached nearly: it is not loose by orders of magnitude.
  EXPECT_GT(max_below, 0.5 * bounds.inner_m);
}

// The section 7.2 cylinder (committed STL, 128 sides): side, cap and rim.
TEST(CollisionTessellatedShapes, StlCylinderWithinChordErrorOfAnalyticCylinder) {
  const double r = 0.025;
  const double length = 0.12;
  const auto mesh = CollisionShape::from_model_shape(
      test::mesh_shape(test::meshes_dir() + "/cylinder_r25mm_l120mm_n128.stl"), "cylinder mesh");
  const auto exact = CollisionShape::from_model_shape(test::cylinder_shape(r, length), "cylinder");
  const ChordBounds bounds = cylinder_chord_bounds(mesh.mesh()->mesh(), r, length);
  // Design: sqrt(2) r (1 - cos(pi / 128)) = 10.6 um, plus float rounding.
  const double design = std::sqrt(2.0) * r * (1.0 - std::cos(kPi / 128.0));
  std::printf("n128 cylinder: chord bounds inner %.4g m (design %.4g m), outer %.3g m\n",
              bounds.inner_m, design, bounds.outer_m);
  EXPECT_NEAR(bounds.inner_m, design, 1e-8);
  EXPECT_LT(bounds.outer_m, 5e-9);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> along(-0.05, 0.05);
  std::uniform_real_distribution<double> overlap(0.0, 0.003);
  std::uniform_real_distribution<double> tilt(0.05, 1.52);
  double max_side = 0.0;
  for (int i = 0; i < 6000; ++i) {
    const double a = angle(rng);
    const Eigen::Vector3d radial_unit(std::cos(a), std::sin(a), 0.0);
    Eigen::Vector3d centre;
    switch (i % 3) {
      case 0:  // side
        centre = (r + 0.006 - overlap(rng)) * radial_unit + along(rng) * Eigen::Vector3d::UnitZ();
        break;
      case 1:  // cap
        centre = 0.02 * std::abs(along(rng)) / 0.05 * radial_unit +
                 (0.5 * length + 0.006 - overlap(rng)) * Eigen::Vector3d::UnitZ();
        break;
      default: {  // rim
        const double t = tilt(rng);
        centre = r * radial_unit + 0.5 * length * Eigen::Vector3d::UnitZ() +
                 (0.006 - overlap(rng)) *
                     (std::cos(t) * radial_unit + std::sin(t) * Eigen::Vector3d::UnitZ());
      }
    }
    SphereContact on_mesh;
    const auto found =
        mesh_depth_error(mesh, exact, test::random_pose(rng), centre, bounds, on_mesh);
    if (!found) continue;
    const double error = *found;
    if (i % 3 == 0) {
      max_side = std::max(max_side, -error);
    }
    if (i % 3 == 1) {
      // The caps are planar in the mesh too: exact but for float rounding.
      EXPECT_NEAR(error, 0.0, 5e-9);
    }
  }
  std::printf("  observed side overlap error up to %.3g m\n", max_side);
  EXPECT_GT(max_side, 0.5 * r * (1.0 - std::cos(kPi / 128.0)));
}

TEST(CollisionTessellation, ClosedOutwardAndCounted) {
  for (int n = 0; n <= 3; ++n) {
    const TriangleMesh s = tessellate_sphere(0.01, n);
    EXPECT_EQ(s.triangles.size(), 20u << (2 * n));
    MeshReport report;
    const TriangleMesh closed = make_closed_mesh(s, "sphere", &report);
    EXPECT_FALSE(report.reoriented);
    EXPECT_EQ(closed.vertices_m.size(), s.vertices_m.size());
  }
  const TriangleMesh c = tessellate_cylinder(0.025, 0.12, 32, 4);
  EXPECT_EQ(c.triangles.size(), static_cast<std::size_t>(2 * 32 * 5));
  MeshReport report;
  make_closed_mesh(c, "cylinder", &report);
  EXPECT_FALSE(report.reoriented);
  make_closed_mesh(tessellate_box({1, 2, 3}), "box", &report);
  EXPECT_FALSE(report.reoriented);
  EXPECT_THROW(tessellate_cylinder(0.025, 0.12, 2, 1), std::invalid_argument);
  EXPECT_THROW(tessellate_sphere(-1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace vdr::collision
