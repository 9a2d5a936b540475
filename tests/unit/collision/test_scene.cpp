// The collision scene: construction (all or nothing, bad input), contacts of
// one cycle (definition, frames, eq. 4), broad phase against brute force, and
// the whole hand closing on the section 7.2 cylinder.

#include "test_support.hpp"

#include <vdr/collision/collision_scene.hpp>
#include <vdr/collision/mesh_io.hpp>
#include <vdr/collision/point_query.hpp>
#include <vdr/collision/tessellation.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace vdr::collision {
namespace {

namespace fs = std::filesystem;
using test::angle_between;
using test::error_of;
using test::object_model;
using test::section_7_2_cylinder_pose;
using test::TempDir;

constexpr double kPi = 3.14159265358979323846;

model::Model load(const std::string& file) {
  return model::Model::from_urdf_file(test::models_dir() + "/" + file);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Eigen::VectorXd grasp_configuration(const model::Model& hand,
                                    const Eigen::Isometry3d& T_world_cylinder);

class CollisionHand : public ::testing::Test {
 protected:
  CollisionHand()
      : hand_(load("vdr_hand.urdf")),
        ws_(hand_),
        q_(Eigen::VectorXd::Zero(hand_.num_positions())) {}
  const Eigen::Isometry3d& pose(const std::string& link) const {
    return ws_.T_world_link[static_cast<std::size_t>(hand_.link_index(link))];
  }
  void fk() { kinematics::forward_kinematics(hand_, Eigen::Isometry3d::Identity(), q_, ws_); }
  // One cycle of `dut` (its object at `T_world_object`) with the hand closed by
  // grasp_configuration(): the contacts.
  ContactSet grasp(CollisionScene& dut, const Eigen::Isometry3d& T_world_object) {
    q_ = grasp_configuration(hand_, T_world_object);
    fk();
    dut.update(ws_, {T_world_object});
    ContactSet set;
    dut.find_contacts(set);
    return set;
  }

  model::Model hand_;
  kinematics::Workspace ws_;
  Eigen::VectorXd q_;
};

// ---------------------------------------------------------------- construction

TEST_F(CollisionHand, BadMeshOnAnObjectNamesTheFileAndTheObject) {
  TempDir dir;
  const model::Model cylinder = load("cylinder.urdf");
  // Missing: the model loader checks that the file exists, so it is removed
  // after loading (a file deleted between the two steps).
  write_stl_binary(tessellate_box({0.02, 0.02, 0.02}), dir.file("gone.stl"), "gone");
  const model::Model gone = object_model("gone", "<mesh filename=\"gone.stl\"/>", dir.path());
  fs::remove(dir.file("gone.stl"));
  std::ofstream(dir.file("empty.stl")) << "solid empty\nendsolid empty\n";
  const model::Model empty = object_model("empty", "<mesh filename=\"empty.stl\"/>", dir.path());
  std::ofstream(dir.file("cloud.xyz")) << "0 0 0\n";
  const model::Model cloud = object_model("cloud", "<mesh filename=\"cloud.xyz\"/>", dir.path());
  struct Case {
    const model::Model* bad;
    std::string file;
    std::string what;
  };
  for (const Case& c :
       {Case{&gone, "gone.stl", "file not found"}, Case{&empty, "empty.stl", "empty mesh"},
        Case{&cloud, "cloud.xyz", "unsupported format '.xyz'"}}) {
    // The bad object comes after a good one: nothing is built at all.
    const std::string message = error_of([&] {
      CollisionScene dut(hand_, {{"cylinder", &cylinder}, {"target", c.bad}});
    });
    EXPECT_TRUE(contains(message, dir.file(c.file))) << message;
    EXPECT_TRUE(contains(message, "object 'target'")) << message;
    EXPECT_TRUE(contains(message, c.what)) << message;
  }
}

TEST(CollisionSceneConstruction, BadMeshOnAHandLinkNamesTheLink) {
  TempDir dir;
  write_obj(tessellate_box({0.02, 0.02, 0.02}), dir.file("pad.obj"), "pad");
  const model::Model hand = model::Model::from_urdf_string(
      R"(<robot name="probe"><link name="base"/>
         <joint name="j" type="fixed"><parent link="base"/><child link="pad"/></joint>
         <link name="pad"><collision><geometry><mesh filename="pad.obj"/></geometry></collision></link>
         </robot>)",
      "probe.urdf", dir.path());
  EXPECT_NO_THROW(CollisionScene(hand, {}));
  fs::remove(dir.file("pad.obj"));
  const std::string message = error_of([&] { CollisionScene dut(hand, {}); });
  EXPECT_TRUE(contains(message, "link 'pad' of 'probe.urdf'")) << message;
  EXPECT_TRUE(contains(message, dir.file("pad.obj") + "': file not found")) << message;
}

TEST_F(CollisionHand, InvalidObjectSpecsAreRejected) {
  const model::Model cylinder = load("cylinder.urdf");
  const model::Model nothing =
      model::Model::from_urdf_string("<robot name=\"n\"><link name=\"n\"/></robot>", "n.urdf");
  EXPECT_TRUE(contains(error_of([&] { CollisionScene(hand_, {{"", &cylinder}}); }), "empty name"));
  EXPECT_TRUE(contains(error_of([&] {
                         CollisionScene(hand_, {{"a", &cylinder}, {"a", &cylinder}});
                       }),
                       "'a': the name is used by another object"));
  EXPECT_TRUE(contains(error_of([&] { CollisionScene(hand_, {{"a", nullptr}}); }), "no model"));
  EXPECT_TRUE(contains(error_of([&] {
                         CollisionScene(hand_, {{"other_hand", &hand_}});
                       }),
                       "an object is one rigid link"));
  EXPECT_TRUE(contains(error_of([&] {
                         CollisionScene(hand_, {{"n", &nothing}});
                       }),
                       "link 'n' has no collision geometry"));
  EXPECT_THROW(CollisionScene(hand_, {}, SceneOptions{BroadPhase::kDynamicAabbTree, 0.0, 16, {}}),
               std::invalid_argument);
}

TEST_F(CollisionHand, UpdateRejectsBadInput) {
  const model::Model cylinder = load("cylinder.urdf");
  CollisionScene dut(hand_, {{"cylinder", &cylinder}});
  std::vector<Contact> contacts;
  EXPECT_THROW(dut.find_contacts(contacts), std::logic_error);
  fk();
  const kinematics::Workspace wrong(cylinder);
  EXPECT_THROW(dut.update(wrong, {Eigen::Isometry3d::Identity()}), std::invalid_argument);
  EXPECT_THROW(dut.update(ws_, {}), std::invalid_argument);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  try {
    dut.update(ws_, {nan});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "object 'cylinder'")) << e.what();
  }
  std::size_t hand_elements = 0;
  for (const model::Link& link : hand_.links()) {
    hand_elements += link.collisions.size();
  }
  EXPECT_EQ(hand_elements, 21u);  // palm, and 4 links of each finger
  EXPECT_EQ(dut.num_elements(), hand_elements + 1u);
  EXPECT_EQ(dut.colliding_hand_links().size(), 21u);
  EXPECT_EQ(dut.object_names(), std::vector<std::string>{"cylinder"});
}

// ------------------------------------------------------------- single contacts

// The index fingertip against the cylinder's barrel, the cylinder placed and
// turned arbitrarily: every field of the contact against hand-derived values.
TEST_F(CollisionHand, FingertipOnCylinderBarrelEveryField) {
  const model::Model cylinder = load("cylinder.urdf");
  CollisionScene dut(hand_, {{"cylinder", &cylinder}});
  q_[hand_.joint("index_mcp").q_index] = 0.4;
  // The other fingers curled into the palm, out of the way.
  for (const char* finger : {"middle", "ring", "little"}) {
    q_[hand_.joint(std::string(finger) + "_mcp").q_index] = 1.5;
    q_[hand_.joint(std::string(finger) + "_pip").q_index] = 1.5;
  }
  fk();
  const Eigen::Isometry3d& T_world_tip = pose("index_tip");
  std::mt19937 rng(17);
  const Eigen::Vector3d axis_tip = T_world_tip.linear().col(2);
  // Across the finger, in its flexion plane.
  const Eigen::Vector3d across = T_world_tip.linear().col(0);
  std::uniform_real_distribution<double> tilt(-0.6, 0.6);
  for (int trial = 0; trial < 20; ++trial) {
    // The barrel faces the fingertip (it points into the cylinder), the
    // cylinder's axis across the finger, tilted about the finger's axis; the tip
    // centre at 30.2 mm from the axis (overlap 0.8 mm), 15 mm along it, at an
    // angle of 0.4 * trial about it.
    const Eigen::Vector3d a = Eigen::AngleAxisd(tilt(rng), axis_tip) * across;
    Eigen::Matrix3d R0;
    R0.col(0) = -axis_tip;
    R0.col(1) = a.cross(-axis_tip);
    R0.col(2) = a;
    const double theta = 0.4 * trial;
    const Eigen::Isometry3d R(R0 * Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d radial_c(std::cos(theta), std::sin(theta), 0.0);
    const Eigen::Vector3d tip_c = 0.0302 * radial_c + Eigen::Vector3d(0.0, 0.0, 0.015);
    Eigen::Isometry3d T_world_cyl = Eigen::Isometry3d::Identity();
    T_world_cyl.linear() = R.linear();
    T_world_cyl.translation() = T_world_tip.translation() - R.linear() * tip_c;
    dut.update(ws_, {T_world_cyl});
    ContactSet set;
    dut.find_contacts(set);
    ASSERT_EQ(set.contacts.size(), 1u);
    const Contact& c = set.contacts[0];
    EXPECT_EQ(c.kind, ContactKind::kHandObject);
    EXPECT_EQ(c.link, "index_tip");
    EXPECT_EQ(c.link_index, hand_.link_index("index_tip"));
    EXPECT_EQ(c.object, "cylinder");
    EXPECT_EQ(c.object_index, 0);
    EXPECT_EQ(c.method, DepthMethod::kAnalytic);
    EXPECT_NEAR(c.depth_m, 0.0008, 1e-9);
    const Eigen::Vector3d n_world = R.linear() * radial_c;
    EXPECT_LE(angle_between(c.normal_world, n_world), 1e-9);
    EXPECT_LE(
        (c.point_world_m - T_world_cyl * (0.0246 * radial_c + Eigen::Vector3d(0, 0, 0.015))).norm(),
        1e-9);
    // From the object into the link: the tip centre lies along +normal.
    EXPECT_GT(c.normal_world.dot(T_world_tip.translation() - c.point_world_m), 0.0);
    // Eq. (4): T = T_RO^-1 T_RF.
    const Eigen::Isometry3d expected_T = T_world_cyl.inverse() * T_world_tip;
    EXPECT_LE((c.T_object_link.matrix() - expected_T.matrix()).norm(), 1e-12);
    EXPECT_LE((c.T_object_link.translation() - tip_c).norm(), 1e-12);
    EXPECT_EQ(set.links_in_contact, std::vector<std::string_view>{"index_tip"});
  }
}

TEST_F(CollisionHand, NoContactAtOneMicrometreGrazingAtOnePicometre) {
  const model::Model sphere = load("sphere_r10mm.urdf");
  for (const BroadPhase mode : {BroadPhase::kDynamicAabbTree, BroadPhase::kBruteForce}) {
    CollisionScene dut(hand_, {{"sphere", &sphere}}, SceneOptions{mode, 1e-9, 4096, {}});
    fk();
    const Eigen::Isometry3d& T_world_tip = pose("middle_tip");
    // The sphere straight ahead of the fingertip, along its axis (+z of the tip).
    const Eigen::Vector3d axis = T_world_tip.linear().col(2);
    std::vector<Contact> contacts;
    for (const double gap : {1e-6, 1e-12}) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = T_world_tip.translation() + (0.016 + gap) * axis;
      dut.update(ws_, {T});
      dut.find_contacts(contacts);
      EXPECT_TRUE(contacts.empty()) << gap;
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = T_world_tip.translation() + (0.016 - 1e-12) * axis;
    dut.update(ws_, {T});
    dut.find_contacts(contacts);
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_EQ(contacts[0].link, "middle_tip");
    EXPECT_NEAR(contacts[0].depth_m, 1e-12, 2e-15);
    EXPECT_LE(angle_between(contacts[0].normal_world, -axis), 1e-9);
  }
}

TEST_F(CollisionHand, ObjectOnTableIsASupportContact) {
  const model::Model cylinder = load("cylinder.urdf");
  const model::Model sphere = load("sphere_r10mm.urdf");
  const model::Model table = load("table.urdf");
  CollisionScene dut(
      hand_,
      {{"cylinder", &cylinder}, {"sphere", &sphere}, {"table", &table, ObjectRole::kSupport}});
  fk();
  // Hand far above; the table top at z = 0.7 m; the cylinder standing 1 mm
  // into it, the sphere resting 0.5 mm into it, away from each other.
  Eigen::Isometry3d T_table = Eigen::Isometry3d::Identity();
  T_table.translation() = Eigen::Vector3d(0.3, -0.2, -0.7);
  Eigen::Isometry3d T_cyl = Eigen::Isometry3d::Identity();
  T_cyl.translation() = T_table.translation() + Eigen::Vector3d(0.1, 0.0, 0.06 - 0.001);
  Eigen::Isometry3d T_sph = Eigen::Isometry3d::Identity();
  T_sph.translation() = T_table.translation() + Eigen::Vector3d(-0.1, 0.05, 0.010 - 0.0005);
  dut.update(ws_, {T_cyl, T_sph, T_table});
  ContactSet set;
  dut.find_contacts(set);
  ASSERT_EQ(set.contacts.size(), 2u);
  EXPECT_TRUE(set.links_in_contact.empty());
  const Contact& c = set.contacts[0];  // sorted: object index 0 first
  EXPECT_EQ(c.kind, ContactKind::kObjectSupport);
  EXPECT_EQ(c.link, "cylinder");
  EXPECT_EQ(c.link_index, 0);
  EXPECT_EQ(c.object, "table");
  EXPECT_EQ(c.object_index, 2);
  EXPECT_EQ(c.method, DepthMethod::kFcl);
  EXPECT_NEAR(c.depth_m, 0.001, 1e-8);
  EXPECT_LE(angle_between(c.normal_world, Eigen::Vector3d::UnitZ()), 1e-6);
  EXPECT_LE((c.T_object_link.translation() - Eigen::Vector3d(0.1, 0.0, 0.059)).norm(), 1e-12);
  const Contact& s = set.contacts[1];
  EXPECT_EQ(s.link, "sphere");
  EXPECT_EQ(s.method, DepthMethod::kAnalytic);
  EXPECT_NEAR(s.depth_m, 0.0005, 1e-12);
  EXPECT_LE(angle_between(s.normal_world, Eigen::Vector3d::UnitZ()), 1e-12);
  EXPECT_LE(
      (s.point_world_m - (T_table.translation() + Eigen::Vector3d(-0.1, 0.05, -0.00025))).norm(),
      1e-12);
}

// A mesh on the link side and a sphere object: the normal still points from
// the object into the link. A link with two spheres in the same object gives
// one contact, the deeper.
TEST(CollisionSceneContacts, MeshLinkAgainstSphereObjectAndOneContactPerPair) {
  const model::Model hand = model::Model::from_urdf_string(
      R"(<robot name="probe"><link name="base"/>
         <joint name="j" type="fixed"><parent link="base"/><child link="paddle"/></joint>
         <link name="paddle"><collision><geometry><mesh filename="box_40x60x80mm.dae"/></geometry></collision></link>
         <joint name="k" type="fixed"><parent link="base"/><child link="twin"/><origin xyz="0 0.5 0"/></joint>
         <link name="twin">
           <collision><geometry><sphere radius="0.006"/></geometry></collision>
           <collision><origin xyz="0.004 0 0"/><geometry><sphere radius="0.006"/></geometry></collision>
         </link></robot>)",
      "probe.urdf", test::meshes_dir());
  const model::Model sphere = load("sphere_r10mm.urdf");
  CollisionScene dut(hand, {{"ball", &sphere}, {"ball2", &sphere}});
  kinematics::Workspace ws(hand);
  kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), Eigen::VectorXd(), ws);
  Eigen::Isometry3d T_ball = Eigen::Isometry3d::Identity();
  T_ball.translation() = Eigen::Vector3d(0.029, 0.0, 0.0);  // 1 mm into the +x face
  Eigen::Isometry3d T_ball2 = Eigen::Isometry3d::Identity();
  T_ball2.translation() = Eigen::Vector3d(0.004 + 0.015, 0.5, 0.0);  // 1 mm into the 2nd sphere
  dut.update(ws, {T_ball, T_ball2});
  ContactSet set;
  dut.find_contacts(set);
  ASSERT_EQ(set.contacts.size(), 2u);
  const Contact& m = set.contacts[0];
  EXPECT_EQ(m.link, "paddle");
  EXPECT_EQ(m.object, "ball");
  EXPECT_EQ(m.method, DepthMethod::kMeshSignedDistance);
  // The box mesh is exact but for float rounding of its vertices (1e-9 m).
  EXPECT_NEAR(m.depth_m, 0.001, 2e-9);
  EXPECT_LE(angle_between(m.normal_world, -Eigen::Vector3d::UnitX()), 1e-9);
  EXPECT_LE((m.point_world_m - Eigen::Vector3d(0.0195, 0.0, 0.0)).norm(), 2e-9);
  const Contact& t = set.contacts[1];
  EXPECT_EQ(t.link, "twin");
  EXPECT_EQ(t.object, "ball2");
  EXPECT_NEAR(t.depth_m, 0.001, 1e-12);  // only the second sphere reaches it
  EXPECT_EQ(set.links_in_contact, (std::vector<std::string_view>{"paddle", "twin"}));
  // Move ball2 between the two spheres: both overlap it, one contact remains,
  // the deeper (centre 13 mm from one, 9 mm from the other: 3 and 7 mm).
  T_ball2.translation() = Eigen::Vector3d(0.004 + 0.009, 0.5, 0.0);
  dut.update(ws, {T_ball, T_ball2});
  dut.find_contacts(set);
  ASSERT_EQ(set.contacts.size(), 2u);
  EXPECT_NEAR(set.contacts[1].depth_m, 0.007, 1e-12);
}

// ------------------------------------------------- broad phase vs brute force

TEST_F(CollisionHand, BroadPhaseFindsExactlyWhatBruteForceFinds) {
  TempDir dir;
  write_stl_binary(tessellate_sphere(0.012, 2), dir.file("ball.stl"), "ball");
  const std::vector<model::Model> kinds = {
      load("cylinder.urdf"),
      load("sphere_r10mm.urdf"),
      object_model("box", "<box size=\"0.03 0.02 0.05\"/>"),
      object_model("mesh_ball", "<mesh filename=\"ball.stl\"/>", dir.path()),
      object_model("mesh_box", "<mesh filename=\"box_40x60x80mm.obj\"/>", test::meshes_dir()),
  };
  const model::Model table = load("table.urdf");
  std::vector<ObjectSpec> specs;
  for (int i = 0; i < 30; ++i) {
    specs.push_back(
        {"object_" + std::to_string(i), &kinds[static_cast<std::size_t>(i) % kinds.size()]});
  }
  specs.push_back({"table", &table, ObjectRole::kSupport});
  CollisionScene tree(hand_, specs, SceneOptions{BroadPhase::kDynamicAabbTree, 1e-9, 4096, {}});
  CollisionScene brute(hand_, specs, SceneOptions{BroadPhase::kBruteForce, 1e-9, 4096, {}});
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> x(0.0, 0.2);
  std::uniform_real_distribution<double> y(-0.08, 0.08);
  std::uniform_real_distribution<double> z(-0.08, 0.03);
  const Eigen::VectorXd lo = hand_.lower_limits();
  const Eigen::VectorXd hi = hand_.upper_limits();
  std::size_t total = 0;
  ContactSet a;
  ContactSet b;
  for (int cycle = 0; cycle < 60; ++cycle) {
    for (int k = 0; k < q_.size(); ++k) {
      q_[k] = lo[k] + unit(rng) * (hi[k] - lo[k]);
    }
    fk();
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 0; i < 30; ++i) {
      Eigen::Isometry3d T = test::random_pose(rng);
      T.translation() = Eigen::Vector3d(x(rng), y(rng), z(rng));
      poses.push_back(T);
    }
    Eigen::Isometry3d T_table = Eigen::Isometry3d::Identity();
    T_table.translation() = Eigen::Vector3d(0.1, 0.0, -0.05);
    poses.push_back(T_table);
    tree.update(ws_, poses);
    brute.update(ws_, poses);
    tree.find_contacts(a);
    brute.find_contacts(b);
    ASSERT_EQ(a.contacts.size(), b.contacts.size()) << "cycle " << cycle;
    for (std::size_t i = 0; i < a.contacts.size(); ++i) {
      const Contact& ca = a.contacts[i];
      const Contact& cb = b.contacts[i];
      EXPECT_EQ(ca.kind, cb.kind);
      EXPECT_EQ(ca.link, cb.link);
      EXPECT_EQ(ca.object, cb.object);
      EXPECT_EQ(ca.depth_m, cb.depth_m);
      EXPECT_EQ(ca.normal_world, cb.normal_world);
      EXPECT_EQ(ca.point_world_m, cb.point_world_m);
      EXPECT_GE(ca.depth_m, 0.0);
      EXPECT_NEAR(ca.normal_world.norm(), 1.0, 1e-12);
    }
    EXPECT_EQ(a.links_in_contact, b.links_in_contact);
    EXPECT_LT(tree.last_narrow_phase_pairs(), brute.last_narrow_phase_pairs());
    total += a.contacts.size();
  }
  EXPECT_GT(total, 100u);  // the scenes do touch
}

// ------------------------------------------------- section 7.2: the grasp

// Closes one finger along q = s * direction (its joints only) until the
// fingertip centre is 31 mm - depth from the cylinder's axis: the tip sphere
// (6 mm) then overlaps the barrel (25 mm) by `depth_m`. Scans s upward, then
// bisects; returns s.
double close_finger(const model::Model& hand, const Eigen::Isometry3d& T_world_cylinder,
                    const std::vector<std::pair<std::string, double>>& direction,
                    const std::string& tip, double depth_m, Eigen::VectorXd& q) {
  kinematics::Workspace ws(hand);
  bool at_barrel = false;
  auto overlap = [&](double s) {
    for (const auto& [joint, value] : direction) {
      q[hand.joint(joint).q_index] = s * value;
    }
    kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
    const Eigen::Vector3d c =
        T_world_cylinder.inverse() *
        ws.T_world_link[static_cast<std::size_t>(hand.link_index(tip))].translation();
    // Valid once the tip is on the barrel, clear of the caps (checked below).
    at_barrel = std::abs(c.z()) < 0.06 - 0.006;
    return 0.031 - std::hypot(c.x(), c.y());
  };
  double lo = 0.0;
  double hi = 0.0;
  while (overlap(hi) < depth_m) {
    lo = hi;
    hi += 0.01;
    if (hi > 1.5) {
      ADD_FAILURE() << tip << " never reaches the cylinder";
      return 0.0;
    }
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (overlap(mid) < depth_m ? lo : hi) = mid;
  }
  overlap(hi);
  EXPECT_TRUE(at_barrel) << tip;
  return hi;
}

// The cylinder of section 7.2, horizontal (axis along the world y), 105 mm
// ahead of the wrist and 50 mm below the palm's mid-plane; the hand closes
// thumb, index and middle finger until each tip overlaps it by 1 mm.
Eigen::VectorXd grasp_configuration(const model::Model& hand,
                                    const Eigen::Isometry3d& T_world_cylinder) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
  close_finger(hand, T_world_cylinder, {{"index_mcp", 0.2}, {"index_pip", 1.5}}, "index_tip", 0.001,
               q);
  close_finger(hand, T_world_cylinder, {{"middle_mcp", 0.2}, {"middle_pip", 1.5}}, "middle_tip",
               0.001, q);
  // The thumb first turns into opposition, then flexes its last joint.
  q[hand.joint("thumb_cmc_abduction").q_index] = 1.23;
  q[hand.joint("thumb_cmc_flexion").q_index] = -0.285;
  q[hand.joint("thumb_mcp").q_index] = 0.003;
  close_finger(hand, T_world_cylinder, {{"thumb_ip", 0.87}}, "thumb_tip", 0.001, q);
  return q;
}

TEST_F(CollisionHand, HandClosingOnTheCylinderTouchesExactlyThumbIndexMiddleTips) {
  const model::Model cylinder = load("cylinder.urdf");
  const Eigen::Isometry3d T_world_cylinder = section_7_2_cylinder_pose();
  CollisionScene dut(hand_, {{"cylinder", &cylinder}});
  ContactSet set = grasp(dut, T_world_cylinder);
  EXPECT_EQ(set.links_in_contact,
            (std::vector<std::string_view>{"thumb_tip", "index_tip", "middle_tip"}));
  ASSERT_EQ(set.contacts.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Contact& c = set.contacts[i];
    SCOPED_TRACE(std::string(c.link));
    EXPECT_EQ(c.kind, ContactKind::kHandObject);
    EXPECT_EQ(c.object, "cylinder");
    EXPECT_EQ(c.method, DepthMethod::kAnalytic);
    EXPECT_NEAR(c.depth_m, 0.001, 1e-9);
    const Eigen::Vector3d tip_c =
        T_world_cylinder.inverse() * pose(std::string(c.link)).translation();
    const Eigen::Vector3d radial_c = Eigen::Vector3d(tip_c.x(), tip_c.y(), 0.0).normalized();
    EXPECT_LE(angle_between(c.normal_world, T_world_cylinder.linear() * radial_c), 1e-9);
    EXPECT_LE((c.point_world_m -
               T_world_cylinder * (0.0245 * radial_c + tip_c.z() * Eigen::Vector3d::UnitZ()))
                  .norm(),
              1e-9);
    EXPECT_LE((c.T_object_link.translation() - tip_c).norm(), 1e-12);
  }
  // Thumb against index and middle: opposite sides of the axis.
  EXPECT_LT(set.contacts[0].normal_world.dot(set.contacts[1].normal_world), -0.3);
  EXPECT_LT(set.contacts[0].normal_world.dot(set.contacts[2].normal_world), -0.3);
  // Opening the three fingers half-way back along their closing paths ends
  // every contact.
  for (const char* joint : {"thumb_ip", "index_mcp", "index_pip", "middle_mcp", "middle_pip"}) {
    q_[hand_.joint(joint).q_index] *= 0.5;
  }
  fk();
  dut.update(ws_, {T_world_cylinder});
  dut.find_contacts(set);
  EXPECT_TRUE(set.links_in_contact.empty());
}

// The same grasp on the tessellated cylinder (committed STL, 128 sides): the
// same links, depths within the chord bounds, by exact signed distance.
TEST_F(CollisionHand, HandClosingOnTheMeshCylinderTouchesTheSameTips) {
  const model::Model cylinder = object_model(
      "mesh_cylinder", "<mesh filename=\"cylinder_r25mm_l120mm_n128.stl\"/>", test::meshes_dir());
  const Eigen::Isometry3d T_world_cylinder = section_7_2_cylinder_pose();
  CollisionScene dut(hand_, {{"cylinder", &cylinder}});
  const ContactSet set = grasp(dut, T_world_cylinder);
  EXPECT_EQ(set.links_in_contact,
            (std::vector<std::string_view>{"thumb_tip", "index_tip", "middle_tip"}));
  const double inner = std::sqrt(2.0) * 0.025 * (1.0 - std::cos(kPi / 128.0)) + 5e-9;
  for (const Contact& c : set.contacts) {
    EXPECT_EQ(c.method, DepthMethod::kMeshSignedDistance);
    EXPECT_LE(c.depth_m, 0.001 + 5e-9);
    EXPECT_GE(c.depth_m, 0.001 - inner);
  }
}

}  // namespace
}  // namespace vdr::collision
