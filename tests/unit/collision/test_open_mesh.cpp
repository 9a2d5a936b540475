// Meshes as vendors publish them: open surfaces, mixed winding, slivers and
// duplicate vertices collide (FCL on the repaired triangles, the signed
// distance to their convex hull), and the scene says once per element what it
// did with each.

#include "fixtures.hpp"
#include "test_support.hpp"

#include <vdr/collision/collision_scene.hpp>
#include <vdr/collision/geometry.hpp>
#include <vdr/collision/mesh.hpp>
#include <vdr/collision/mesh_io.hpp>
#include <vdr/collision/tessellation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

namespace vdr::collision {
namespace {

using test::error_of;
using test::TempDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A soup: three corners of their own per triangle, as STL stores them.
TriangleMesh as_soup(const TriangleMesh& mesh) {
  TriangleMesh soup;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int base = static_cast<int>(soup.vertices_m.size());
    for (int k = 0; k < 3; ++k) {
      soup.vertices_m.push_back(mesh.vertices_m[static_cast<std::size_t>(t[k])]);
    }
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  return soup;
}

// A tube: the cylinder of radius r, length l about z without its two caps, as
// CAD exports of a phalanx often are.
TriangleMesh open_tube(double r, double l, int segments) {
  const TriangleMesh closed = tessellate_cylinder(r, l, segments, 2);
  TriangleMesh tube;
  tube.vertices_m = closed.vertices_m;
  for (const Eigen::Vector3i& t : closed.triangles) {
    const Eigen::Vector3d& a = closed.vertices_m[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = closed.vertices_m[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = closed.vertices_m[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    if (std::abs(n.z()) < 0.5) tube.triangles.push_back(t);  // side only
  }
  return tube;
}

TEST(CollisionMakeClosedMesh, TurnsTrianglesThatDisagreeWithTheirNeighbours) {
  TriangleMesh mixed = tessellate_box({0.04, 0.06, 0.08});
  std::swap(mixed.triangles[3][1], mixed.triangles[3][2]);
  std::swap(mixed.triangles[7][1], mixed.triangles[7][2]);
  MeshReport report;
  const TriangleMesh dut = make_closed_mesh(as_soup(mixed), "mixed.stl", &report);
  EXPECT_EQ(report.flipped_triangles, 2);
  EXPECT_FALSE(report.reoriented);
  EXPECT_NEAR(enclosed_volume_m3(dut), 0.04 * 0.06 * 0.08, 1e-15);
}

TEST(CollisionMakeClosedMesh, OrientsEveryClosedPieceOutwardOnItsOwn) {
  // Two boxes apart in one file, the second inside out: one global flip would
  // leave one of them wrong.
  const TriangleMesh box = tessellate_box({0.02, 0.02, 0.02});
  TriangleMesh two = box;
  for (const Eigen::Vector3d& v : box.vertices_m)
    two.vertices_m.push_back(v + Eigen::Vector3d(0.1, 0, 0));
  for (const Eigen::Vector3i& t : box.triangles) {
    two.triangles.emplace_back(t[0] + 8, t[2] + 8, t[1] + 8);
  }
  MeshReport report;
  const TriangleMesh dut = make_closed_mesh(two, "two.obj", &report);
  EXPECT_TRUE(report.reoriented);
  EXPECT_NEAR(enclosed_volume_m3(dut), 2 * 0.02 * 0.02 * 0.02, 1e-15);
}

TEST(CollisionConvexHull, OfABoxIsTheBoxAndOfAPlaneIsAnErrorNamingTheSource) {
  const TriangleMesh box = tessellate_box({0.04, 0.06, 0.08});
  std::vector<Eigen::Vector3d> points = box.vertices_m;
  points.emplace_back(0.0, 0.0, 0.0);    // inside
  points.emplace_back(0.02, 0.0, 0.0);   // on a face
  points.emplace_back(0.02, 0.03, 0.0);  // on an edge
  const TriangleMesh hull = convex_hull_mesh(points, "box");
  EXPECT_EQ(hull.vertices_m.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(enclosed_volume_m3(hull), 0.04 * 0.06 * 0.08, 1e-15);
  const std::vector<Eigen::Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::string message = error_of([&] { convex_hull_mesh(flat, "sheet.stl"); });
  EXPECT_TRUE(contains(message, "sheet.stl: its points span no volume")) << message;
}

TEST(CollisionSurfaceOfAMesh, AClosedMeshWithASliverKeepsItsExactSurface) {
  // A closed box plus a sliver on one of its edges: dropped, the box is closed.
  TriangleMesh soup = as_soup(tessellate_box({0.04, 0.06, 0.08}));
  soup.vertices_m.push_back(0.5 * (soup.vertices_m[0] + soup.vertices_m[1]));
  const int mid = static_cast<int>(soup.vertices_m.size()) - 1;
  soup.triangles.emplace_back(0, mid, 1);
  const CollisionSurface dut = make_collision_surface(soup, "sliver.stl");
  EXPECT_EQ(dut.method, SurfaceMethod::kClosedSurface);
  EXPECT_EQ(dut.report.zero_area_triangles, 1);
  EXPECT_TRUE(contains(describe(dut), "closed surface, exact signed distance; dropped 1 zero-area"))
      << describe(dut);
}

TEST(CollisionSurfaceOfAMesh, AClosedMeshKeepsItsExactSurface) {
  const CollisionSurface dut =
      make_collision_surface(as_soup(tessellate_box({0.04, 0.06, 0.08})), "box.stl");
  EXPECT_EQ(dut.method, SurfaceMethod::kClosedSurface);
  EXPECT_EQ(dut.triangles.triangles.size(), 12u);
  EXPECT_EQ(dut.distance_surface.triangles.size(), 12u);
  EXPECT_EQ(describe(dut), "");  // welding an STL's corners is no news
}

TEST(CollisionSurfaceOfAMesh, AnOpenMixedMessyMeshCollidesThroughItsHullAndSaysSo) {
  // A box missing one triangle, one triangle turned, a sliver (three corners on
  // a line) and a triangle with two equal corners.
  TriangleMesh messy = tessellate_box({0.04, 0.06, 0.08});
  messy.triangles.pop_back();
  std::swap(messy.triangles[2][1], messy.triangles[2][2]);
  TriangleMesh soup = as_soup(messy);
  const int base = static_cast<int>(soup.vertices_m.size());
  soup.vertices_m.insert(soup.vertices_m.end(),
                         {{-0.02, -0.03, -0.04}, {0.0, -0.03, -0.04}, {0.02, -0.03, -0.04}});
  soup.triangles.emplace_back(base, base + 1, base + 2);
  soup.triangles.emplace_back(base, base, base + 2);
  const CollisionSurface dut = make_collision_surface(soup, "vendor.stl");
  EXPECT_EQ(dut.method, SurfaceMethod::kConvexHull);
  EXPECT_TRUE(contains(dut.why_not_closed, "belongs to one triangle only")) << dut.why_not_closed;
  EXPECT_EQ(dut.triangles.triangles.size(), 11u);
  EXPECT_EQ(dut.report.zero_area_triangles, 1);
  EXPECT_EQ(dut.report.degenerate_triangles, 1);
  EXPECT_EQ(dut.report.flipped_triangles, 1);
  EXPECT_NEAR(enclosed_volume_m3(dut.distance_surface), 0.04 * 0.06 * 0.08, 1e-15);
  const std::string note = describe(dut);
  EXPECT_TRUE(contains(note, "not a closed surface")) << note;
  EXPECT_TRUE(contains(note, "contacts from its 11 triangles (FCL)")) << note;
  EXPECT_TRUE(contains(note, "signed distance to its convex hull (12 triangles)")) << note;
  EXPECT_TRUE(contains(note, "dropped 1 zero-area triangles")) << note;
  EXPECT_TRUE(contains(note, "turned 1 triangles")) << note;
}

TEST(CollisionSurfaceOfAMesh, NothingToCollideWithIsAnErrorNamingTheSource) {
  TriangleMesh sheet;
  sheet.vertices_m = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0.01, 0.01, 0}};
  sheet.triangles = {{0, 1, 2}, {1, 3, 2}};
  EXPECT_TRUE(contains(error_of([&] { make_collision_surface(sheet, "sheet.obj"); }),
                       "sheet.obj: its points span no volume"));
  TriangleMesh line;
  line.vertices_m = {{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}};
  line.triangles = {{0, 1, 2}};
  EXPECT_TRUE(contains(error_of([&] { make_collision_surface(line, "line.obj"); }),
                       "line.obj: no triangle with area"));
}

// A tube without caps in a file, as a collision element: the fingertip sphere
// against its side gets the depth of the solid cylinder within the chord error.
TEST(CollisionSurfaceOfAMesh, ASphereOnAnOpenTubeGetsTheSolidCylindersDepth) {
  TempDir dir;
  const double r = 0.01;
  write_stl_binary(open_tube(r, 0.04, 64), dir.file("tube.stl"), "tube");
  const auto tube =
      CollisionShape::from_model_shape(test::mesh_shape(dir.file("tube.stl")), "phalanx");
  EXPECT_EQ(tube.surface_method(), SurfaceMethod::kConvexHull);
  EXPECT_TRUE(contains(tube.load_note(), "not a closed surface")) << tube.load_note();
  const double chord = r * (1.0 - std::cos(3.14159265358979323846 / 64));
  for (const Eigen::Vector3d& centre :
       {Eigen::Vector3d(0.015, 0.0, 0.0), Eigen::Vector3d(0.0, -0.0148, 0.01),
        Eigen::Vector3d(0.0, 0.0, 0.0245)}) {  // the last one over the open end
    SphereContact contact;
    ASSERT_TRUE(sphere_contact(tube, Eigen::Isometry3d::Identity(), centre, 0.006, contact));
    const double exact =
        centre.z() > 0.02 ? 0.006 - (centre.z() - 0.02) : 0.006 - (centre.head<2>().norm() - r);
    EXPECT_NEAR(contact.depth_m, exact, chord + 1e-9) << centre.transpose();
  }
}

TEST(CollisionSceneConstruction, OpenMeshesAreNotedOnceAndContactLinksLimitTheHand) {
  TempDir dir;
  write_stl_binary(open_tube(0.008, 0.03, 32), dir.file("phalanx.stl"), "phalanx");
  const model::Model hand = model::Model::from_urdf_string(
      R"(<robot name="probe"><link name="base"><collision><geometry><box size="0.02 0.02 0.02"/></geometry></collision></link>
         <joint name="j" type="fixed"><parent link="base"/><child link="finger"/><origin xyz="0 0 0.05"/></joint>
         <link name="finger"><collision><geometry><mesh filename="phalanx.stl"/></geometry></collision>
           <collision><origin xyz="0 0 0.03"/><geometry><mesh filename="phalanx.stl"/></geometry></collision></link>
         </robot>)",
      "probe.urdf", dir.path());
  const model::Model sphere = test::object_model("ball", "<sphere radius=\"0.01\"/>");
  CollisionScene all(hand, {{"ball", &sphere}});
  ASSERT_EQ(all.load_notes().size(), 1u);  // one file, two elements: one line
  EXPECT_TRUE(contains(all.load_notes()[0], "(link 'finger' of 'probe.urdf', link 'finger' of"))
      << all.load_notes()[0];
  EXPECT_TRUE(contains(all.load_notes()[0], "link 'finger' of 'probe.urdf'"))
      << all.load_notes()[0];
  EXPECT_TRUE(contains(all.load_notes()[0], dir.file("phalanx.stl"))) << all.load_notes()[0];
  EXPECT_EQ(all.colliding_hand_links().size(), 2u);
  EXPECT_EQ(all.num_elements(), 4u);

  // The ball touching the tube's side: a contact with the open mesh.
  kinematics::Workspace ws(hand);
  kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), ws);
  Eigen::Isometry3d T_ball = Eigen::Isometry3d::Identity();
  T_ball.translation() = Eigen::Vector3d(0.017, 0.0, 0.05);
  all.update(ws, {T_ball});
  std::vector<Contact> contacts;
  all.find_contacts(contacts);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].link, "finger");
  EXPECT_GT(contacts[0].depth_m, 0.0005);

  SceneOptions only_base;
  only_base.contact_links = {"base"};
  CollisionScene base(hand, {{"ball", &sphere}}, only_base);
  EXPECT_EQ(base.colliding_hand_links().size(), 1u);
  EXPECT_TRUE(base.load_notes().empty());
  base.update(ws, {T_ball});
  base.find_contacts(contacts);
  EXPECT_TRUE(contacts.empty());

  SceneOptions unknown;
  unknown.contact_links = {"palm"};
  EXPECT_TRUE(contains(error_of([&] { CollisionScene(hand, {}, unknown); }),
                       "contact link 'palm' is not a link of 'probe.urdf'"));
}

}  // namespace
}  // namespace vdr::collision
