#include <vdr/model/model.hpp>

#include <console_bridge/console.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdr::model {
namespace {

const std::string kModels = VDR_MODELS_DIR;
const std::vector<std::string> kFingers{"thumb", "index", "middle", "ring", "little"};

bool is_movable(const Joint& joint) { return joint.type != JointType::kFixed; }

// Message of the ModelError thrown by `load`, or "" when nothing is thrown.
template <typename Load>
std::string error_of(Load load) {
  try {
    load();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(VdrHand, LoadsWithPalmRootAndFiveTips) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  EXPECT_EQ(dut.name(), "vdr_hand");
  EXPECT_EQ(dut.root().name, "palm");
  EXPECT_EQ(dut.root().parent_joint, -1);
  EXPECT_EQ(dut.links().size(), 26u);
  EXPECT_EQ(dut.joints().size(), 25u);
  // Four fingers with abduction, MCP, PIP actuated (DIP mimics PIP), and a four-joint thumb.
  EXPECT_EQ(dut.num_positions(), 16);
  EXPECT_EQ(dut.mimic_joints().size(), 4u);

  int tips = 0;
  for (const Link& link : dut.links()) {
    if (link.name.size() > 4 && link.name.compare(link.name.size() - 4, 4, "_tip") == 0) {
      ++tips;
      ASSERT_EQ(link.collisions.size(), 1u) << link.name;
      const Shape& sphere = link.collisions.front();
      EXPECT_EQ(sphere.geometry.kind, Geometry::Kind::kSphere) << link.name;
      EXPECT_DOUBLE_EQ(sphere.geometry.radius_m, 0.006) << link.name;
      EXPECT_TRUE(sphere.T_link_shape.isApprox(Eigen::Isometry3d::Identity())) << link.name;
    }
  }
  EXPECT_EQ(tips, 5);

  const Shape& palm_box = dut.root().collisions.at(0);
  EXPECT_EQ(palm_box.geometry.kind, Geometry::Kind::kBox);
  EXPECT_TRUE(palm_box.geometry.box_size_m.isApprox(Eigen::Vector3d(0.095, 0.085, 0.025)));
}

TEST(VdrHand, EveryFingerHasFourJointsBetweenPalmAndTip) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  for (const std::string& finger : kFingers) {
    const Link& tip = dut.link(finger + "_tip");
    const Joint& tip_joint = dut.joints()[static_cast<std::size_t>(tip.parent_joint)];
    EXPECT_EQ(tip_joint.type, JointType::kFixed) << finger;
    EXPECT_EQ(dut.links()[static_cast<std::size_t>(tip_joint.parent_link)].name,
              finger + "_distal");
    int movable = 0;
    for (int link = tip.index; link != dut.root().index;
         link = dut.links()[static_cast<std::size_t>(link)].parent_link) {
      const Joint& joint = dut.joints()[static_cast<std::size_t>(
          dut.links()[static_cast<std::size_t>(link)].parent_joint)];
      movable += is_movable(joint) ? 1 : 0;
    }
    EXPECT_GE(movable, 4) << finger;
  }
}

TEST(VdrHand, TipFrameZPointsAlongTheDistalPhalanx) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  for (const std::string& finger : kFingers) {
    const Joint& tip_joint =
        dut.joints()[static_cast<std::size_t>(dut.link(finger + "_tip").parent_joint)];
    const Eigen::Isometry3d& T_distal_tip = tip_joint.T_parent_joint;
    // Distal links run along +x; the tip sphere's far surface is where the phalanx ends.
    EXPECT_TRUE((T_distal_tip.linear() * Eigen::Vector3d::UnitZ())
                    .isApprox(Eigen::Vector3d::UnitX(), 1e-12))
        << finger;
    EXPECT_TRUE((T_distal_tip.linear() * Eigen::Vector3d::UnitX())
                    .isApprox(-Eigen::Vector3d::UnitZ(), 1e-12))
        << finger;
    EXPECT_NEAR(T_distal_tip.translation().y(), 0.0, 1e-15) << finger;
    EXPECT_GT(T_distal_tip.translation().x(), 0.0) << finger;
  }
  EXPECT_DOUBLE_EQ(dut.joint("index_tip_joint").T_parent_joint.translation().x() + 0.006, 0.020);
}

TEST(VdrHand, LimitsAndCouplingsAreSane) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  for (const Joint& joint : dut.joints()) {
    if (!is_movable(joint)) {
      continue;
    }
    EXPECT_EQ(joint.type, JointType::kRevolute) << joint.name;
    EXPECT_LT(joint.lower, joint.upper) << joint.name;
    EXPECT_GE(joint.lower, -0.35) << joint.name;
    EXPECT_LE(joint.upper, 1.75) << joint.name;
    EXPECT_GT(joint.velocity, 0.0) << joint.name;
    EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-15) << joint.name;
  }
  for (const char* finger : {"index", "middle", "ring", "little"}) {
    const Joint& abduction = dut.joint(finger + std::string("_abduction"));
    EXPECT_DOUBLE_EQ(abduction.lower, -0.35);
    EXPECT_DOUBLE_EQ(abduction.upper, 0.35);
    EXPECT_DOUBLE_EQ(dut.joint(finger + std::string("_mcp")).upper, 1.57);
    const Joint& pip = dut.joint(finger + std::string("_pip"));
    const Joint& dip = dut.joint(finger + std::string("_dip"));
    EXPECT_DOUBLE_EQ(pip.upper, 1.75);
    EXPECT_DOUBLE_EQ(dip.upper, 1.4);
    ASSERT_TRUE(dip.mimic.has_value()) << finger;
    EXPECT_EQ(dip.mimic->joint, pip.index);
    EXPECT_EQ(dip.q_index, -1);
    EXPECT_GE(dip.mimic->multiplier, 0.67);
    EXPECT_LE(dip.mimic->multiplier, 1.0);
    // The coupling maps the PIP range into the DIP's own limits.
    EXPECT_GE(dip.mimic->multiplier * pip.lower + dip.mimic->offset, dip.lower - 1e-12);
    EXPECT_LE(dip.mimic->multiplier * pip.upper + dip.mimic->offset, dip.upper + 1e-12);
  }
  const Eigen::VectorXd lower = dut.lower_limits();
  const Eigen::VectorXd upper = dut.upper_limits();
  ASSERT_EQ(lower.size(), dut.num_positions());
  EXPECT_TRUE((lower.array() < upper.array()).all());
  EXPECT_GT(dut.total_mass_kg(), 0.3);
  EXPECT_LT(dut.total_mass_kg(), 1.5);
}

TEST(VdrHand, OrderIsTopologicalAndJointsMatchChildLinks) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  for (const Link& link : dut.links()) {
    EXPECT_EQ(dut.link_index(link.name), link.index);
    if (link.index == 0) {
      continue;
    }
    EXPECT_LT(link.parent_link, link.index) << link.name;
    const Joint& joint = dut.joints()[static_cast<std::size_t>(link.parent_joint)];
    EXPECT_EQ(joint.child_link, link.index);
    EXPECT_EQ(joint.parent_link, link.parent_link);
    EXPECT_EQ(joint.index, link.index - 1);
    const auto& siblings = dut.links()[static_cast<std::size_t>(link.parent_link)].child_links;
    EXPECT_NE(std::find(siblings.begin(), siblings.end(), link.index), siblings.end());
  }
  // q order is joint order without fixed and mimic joints.
  int previous = -1;
  for (int i = 0; i < dut.num_positions(); ++i) {
    const Joint& joint =
        dut.joints()[static_cast<std::size_t>(dut.actuated_joints()[static_cast<std::size_t>(i)])];
    EXPECT_EQ(joint.q_index, i);
    EXPECT_GT(joint.index, previous);
    previous = joint.index;
  }
  // Children keep the order of the file: thumb, index, middle, ring, little.
  EXPECT_EQ(dut.links()[1].name, "thumb_base");
  EXPECT_EQ(dut.joints()[0].name, "thumb_cmc_abduction");
  EXPECT_EQ(dut.joint("index_abduction").q_index, 4);
  EXPECT_EQ(dut.joint("little_pip").q_index, 15);
}

TEST(VdrHand, VisualsCarryMaterialColours) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  const Link& tip = dut.link("middle_tip");
  ASSERT_EQ(tip.visuals.size(), 1u);
  // urdfdom keeps colours as float.
  EXPECT_TRUE(tip.visuals[0].rgba.isApprox(Eigen::Vector4d(0.20, 0.45, 0.85, 1.0), 1e-6));
}

TEST(ObjectModels, SphereCylinderTable) {
  const Model sphere = Model::from_urdf_file(kModels + "/sphere_r10mm.urdf");
  ASSERT_EQ(sphere.links().size(), 1u);
  EXPECT_EQ(sphere.root().name, "sphere");
  EXPECT_EQ(sphere.num_positions(), 0);
  ASSERT_EQ(sphere.root().collisions.size(), 1u);
  EXPECT_EQ(sphere.root().collisions[0].geometry.kind, Geometry::Kind::kSphere);
  EXPECT_DOUBLE_EQ(sphere.root().collisions[0].geometry.radius_m, 0.010);

  const Model cylinder = Model::from_urdf_file(kModels + "/cylinder.urdf");
  ASSERT_EQ(cylinder.links().size(), 1u);
  EXPECT_EQ(cylinder.root().name, "cylinder");
  const Shape& body = cylinder.root().collisions.at(0);
  EXPECT_EQ(body.geometry.kind, Geometry::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(body.geometry.radius_m, 0.025);
  EXPECT_DOUBLE_EQ(body.geometry.length_m, 0.12);
  EXPECT_TRUE(body.T_link_shape.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_DOUBLE_EQ(cylinder.total_mass_kg(), 0.2);

  const Model table = Model::from_urdf_file(kModels + "/table.urdf");
  ASSERT_EQ(table.links().size(), 1u);
  const Shape& top = table.root().collisions.at(0);
  EXPECT_EQ(top.geometry.kind, Geometry::Kind::kBox);
  EXPECT_TRUE(top.geometry.box_size_m.isApprox(Eigen::Vector3d(0.8, 0.6, 0.04)));
  // Frame on the top face: the box reaches up to z = 0.
  EXPECT_DOUBLE_EQ(top.T_link_shape.translation().z() + 0.02, 0.0);
  EXPECT_DOUBLE_EQ(table.total_mass_kg(), 0.0);
}

// A URDF around `body`: links a and b (a the root) plus whatever `body` adds.
std::string robot(const std::string& body) {
  return "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n" + body + "</robot>\n";
}

std::string revolute(
    const std::string& name, const std::string& parent, const std::string& child,
    const std::string& extra,
    const std::string& limit = "<limit lower='0' upper='1' effort='1' velocity='1'/>") {
  return "<joint name='" + name + "' type='revolute'><parent link='" + parent + "'/><child link='" +
         child + "'/><axis xyz='0 0 1'/>" + limit + extra + "</joint>\n";
}

std::string fixed_ab() {
  return "<joint name='j' type='fixed'><parent link='a'/><child link='b'/></joint>\n";
}

// Link c under b (j: a -> b, k: b -> c), with `geometry` as its collision geometry.
std::string link_c(const std::string& geometry) {
  return fixed_ab() + "<link name='c'><collision><geometry>" + geometry +
         "</geometry></collision></link>\n"
         "<joint name='k' type='fixed'><parent link='b'/><child link='c'/></joint>\n";
}

struct BadUrdf {
  const char* label;
  std::string xml;
  std::vector<std::string> fragments;  // every one must appear in the message
};

class BadUrdfTest : public ::testing::TestWithParam<BadUrdf> {};

TEST_P(BadUrdfTest, ThrowsModelErrorNamingSourceElementAndProblem) {
  const BadUrdf& bad = GetParam();
  const std::string message = error_of([&] { Model::from_urdf_string(bad.xml, "bad.urdf"); });
  ASSERT_FALSE(message.empty()) << bad.label << ": no ModelError";
  EXPECT_EQ(message.rfind("bad.urdf", 0), 0u) << message;
  for (const std::string& fragment : bad.fragments) {
    EXPECT_NE(message.find(fragment), std::string::npos)
        << bad.label << ": '" << fragment << "' not in: " << message;
  }
}

// Test names from the labels: "lower above upper" -> lower_above_upper.
std::string bad_urdf_name(const ::testing::TestParamInfo<BadUrdf>& info) {
  std::string name = info.param.label;
  for (char& c : name) {
    c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(
    Model, BadUrdfTest,
    ::testing::Values(
        BadUrdf{"empty", "", {"malformed XML"}},
        BadUrdf{"unclosed tag",
                "<robot name='r'>\n<link name='a'>\n</robot>\n",
                {"bad.urdf:3:", "malformed XML"}},
        BadUrdf{"not a robot", "<model name='r'><link name='a'/></model>", {"robot"}},
        BadUrdf{"revolute without limit",
                robot(revolute("j", "a", "b", "", "")),
                {"[j]", "does not specify limits"}},
        BadUrdf{
            "prismatic without limit",
            robot("<joint name='p' type='prismatic'><parent link='a'/><child link='b'/></joint>"),
            {"[p]", "PRISMATIC without limits"}},
        BadUrdf{"lower above upper",
                robot(revolute("index_pip", "a", "b", "",
                               "<limit lower='1.2' upper='0.3' effort='1' velocity='1'/>")),
                {"bad.urdf:4: joint 'index_pip': lower limit 1.2 rad above upper limit 0.3 rad"}},
        BadUrdf{"prismatic lower above upper",
                robot("<joint name='p' type='prismatic'><parent link='a'/><child link='b'/>"
                      "<limit lower='0.5' upper='0.1' effort='1' velocity='1'/></joint>"),
                {"joint 'p'", "lower limit 0.5 m above upper limit 0.1 m"}},
        BadUrdf{"negative velocity limit",
                robot(revolute("j", "a", "b", "",
                               "<limit lower='0' upper='1' effort='1' velocity='-2'/>")),
                {"joint 'j'", "velocity limit -2 rad/s is negative"}},
        BadUrdf{
            "zero axis",
            robot(
                "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
                "<axis xyz='0 0 0'/><limit lower='0' upper='1' effort='1' velocity='1'/></joint>"),
            {"joint 'j'", "<axis> (0 0 0) is zero"}},
        BadUrdf{"mimic of an unknown joint",
                robot(revolute("j", "a", "b", "<mimic joint='nope'/>")),
                {"joint 'j'", "<mimic> names unknown joint 'nope'"}},
        BadUrdf{"mimic of itself",
                robot(revolute("j", "a", "b", "<mimic joint='j'/>")),
                {"joint 'j'", "<mimic> cycle j -> j"}},
        BadUrdf{"mimic cycle",
                robot("<link name='c'/>\n" + revolute("j1", "a", "b", "<mimic joint='j2'/>") +
                      revolute("j2", "b", "c", "<mimic joint='j1'/>")),
                {"<mimic> cycle", "j1 -> j2 -> j1"}},
        BadUrdf{"mimic of a fixed joint",
                robot("<link name='c'/>\n" + fixed_ab() +
                      revolute("k", "b", "c", "<mimic joint='j'/>")),
                {"joint 'k'", "<mimic> follows fixed joint 'j'"}},
        BadUrdf{"mimic on a fixed joint",
                robot("<joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
                      "<mimic joint='j'/></joint>"),
                {"joint 'j'", "a fixed joint cannot have <mimic>"}},
        BadUrdf{"negative sphere radius",
                robot(link_c("<sphere radius='-1'/>")),
                {"link 'c'", "<collision> 0", "sphere radius -1 m must be positive"}},
        BadUrdf{"zero box edge",
                robot(link_c("<box size='0.1 0 0.1'/>")),
                {"link 'c'", "box size y 0 m must be positive"}},
        BadUrdf{"zero cylinder length",
                robot(link_c("<cylinder radius='0.01' length='0'/>")),
                {"link 'c'", "cylinder length 0 m must be positive"}},
        BadUrdf{"mesh file missing",
                robot(link_c("<mesh filename='/nonexistent/finger.stl'/>")),
                {"link 'c'", "mesh file '/nonexistent/finger.stl' does not exist"}},
        BadUrdf{"package URI without a path",
                robot(link_c("<mesh filename='package://vdr'/>")),
                {"link 'c'", "package://vdr", "a package URI is package://NAME/PATH"}},
        BadUrdf{"empty mesh filename",
                robot(link_c("<mesh filename=''/>")),
                {"link 'c'", "mesh has an empty filename"}},
        BadUrdf{"http URI",
                robot(link_c("<mesh filename='http://example.org/finger.stl'/>")),
                {"link 'c'", "unsupported URI scheme"}},
        BadUrdf{"NaN in a joint origin",
                robot("<joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
                      "<origin xyz='nan 0 0'/></joint>"),
                {"[nan]", "origin", "[j]"}},
        BadUrdf{"NaN in a collision origin",
                robot(fixed_ab() +
                      "<link name='c'><collision><origin xyz='0 0 0' rpy='0 nan 0'/>"
                      "<geometry><sphere radius='1'/></geometry></collision></link>"
                      "<joint name='k' type='fixed'><parent link='b'/><child link='c'/></joint>"),
                {"[nan]", "collision", "[c]"}},
        BadUrdf{
            "NaN in an inertial origin",
            robot(
                fixed_ab() +
                "<link name='c'><inertial><origin xyz='nan 0 0'/><mass value='1'/>"
                "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>"
                "</link><joint name='k' type='fixed'><parent link='b'/><child link='c'/></joint>"),
            {"[nan]", "inertial", "[c]"}},
        BadUrdf{"visual without geometry",
                robot(fixed_ab() +
                      "<link name='c'><visual></visual></link>"
                      "<joint name='k' type='fixed'><parent link='b'/><child link='c'/></joint>"),
                {"visual", "[c]"}},
        BadUrdf{"planar joint",
                robot("<joint name='j' type='planar'><parent link='a'/><child link='b'/></joint>"),
                {"joint 'j'", "type 'planar' is not supported"}},
        BadUrdf{
            "floating joint",
            robot("<joint name='j' type='floating'><parent link='a'/><child link='b'/></joint>"),
            {"joint 'j'", "type 'floating' is not supported"}},
        BadUrdf{"negative mass",
                robot(fixed_ab() +
                      "<link name='c'><inertial><mass value='-1'/><inertia ixx='1' ixy='0' "
                      "ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
                      "<joint name='k' type='fixed'><parent link='b'/><child link='c'/></joint>"),
                {"link 'c'", "mass -1 kg is negative"}},
        BadUrdf{"two roots", robot(""), {"Two root links found"}},
        BadUrdf{"unknown child link",
                robot("<joint name='j' type='fixed'><parent link='a'/><child link='zz'/></joint>"),
                {"[zz]", "not found"}},
        BadUrdf{"link with two parent joints",
                robot("<link name='c'/>\n" + fixed_ab() +
                      "<joint name='k' type='fixed'><parent link='a'/><child link='c'/></joint>\n"
                      "<joint name='m' type='fixed'><parent link='b'/><child link='c'/></joint>\n"),
                {"link 'c'", "is the child of two joints", "'k'", "'m'"}},
        BadUrdf{"duplicate link",
                "<robot name='r'><link name='a'/><link name='a'/></robot>",
                {"'a' is not unique"}},
        BadUrdf{"duplicate joint",
                robot(fixed_ab() +
                      "<joint name='j' type='fixed'><parent link='a'/><child link='b'/></joint>"),
                {"'j' is not unique"}}),
    bad_urdf_name);

TEST(ModelFile, MissingFileIsNamed) {
  const std::string message = error_of([] { Model::from_urdf_file("/nonexistent/hand.urdf"); });
  EXPECT_EQ(message, "/nonexistent/hand.urdf: cannot read URDF: file does not exist");
}

TEST(ModelFile, DirectoryIsRejected) {
  const std::string message = error_of([] { Model::from_urdf_file(kModels); });
  EXPECT_NE(message.find("not a regular file"), std::string::npos) << message;
}

TEST(ModelFile, MalformedFileNamesPathAndLine) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "vdr_model_malformed.urdf";
  std::ofstream(path) << "<robot name='r'>\n  <link name='a'>\n</robot>\n";
  const std::string message = error_of([&] { Model::from_urdf_file(path.string()); });
  EXPECT_EQ(message.rfind(path.string() + ":3:", 0), 0u) << message;
  EXPECT_NE(message.find("malformed XML"), std::string::npos) << message;
  std::filesystem::remove(path);
}

TEST(ModelParse, NonUnitAxisIsNormalised) {
  const Model dut = Model::from_urdf_string(
      robot("<joint name='j' type='continuous'><parent link='a'/><child link='b'/>"
            "<axis xyz='0 3 4'/></joint>"),
      "axis.urdf");
  const Joint& joint = dut.joint("j");
  EXPECT_TRUE(joint.axis.isApprox(Eigen::Vector3d(0.0, 0.6, 0.8), 1e-15));
  EXPECT_EQ(joint.type, JointType::kContinuous);
  EXPECT_EQ(joint.lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(joint.upper, std::numeric_limits<double>::infinity());
  Eigen::VectorXd q(1);
  q << 1e6;
  EXPECT_EQ(dut.clamp(q), 0);
  EXPECT_EQ(q[0], 1e6);
}

TEST(ModelParse, MeshPathsResolveToExistingAbsoluteFiles) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "vdr_model_mesh";
  std::filesystem::create_directories(dir / "meshes");
  const std::filesystem::path mesh = dir / "meshes" / "finger.stl";
  std::ofstream(mesh) << "solid finger\nendsolid finger\n";

  const Model relative =
      Model::from_urdf_string(robot(link_c("<mesh filename='meshes/finger.stl' scale='2 2 2'/>")),
                              "mesh.urdf", dir.string());
  const Geometry& geometry = relative.link("c").collisions.at(0).geometry;
  EXPECT_EQ(geometry.kind, Geometry::Kind::kMesh);
  EXPECT_EQ(geometry.mesh_path, std::filesystem::absolute(mesh).lexically_normal().string());
  EXPECT_TRUE(geometry.mesh_scale.isApprox(Eigen::Vector3d(2.0, 2.0, 2.0)));

  const Model uri = Model::from_urdf_string(
      robot(link_c("<mesh filename='file://" + mesh.string() + "'/>")), "mesh.urdf");
  EXPECT_EQ(uri.link("c").collisions.at(0).geometry.mesh_path,
            std::filesystem::absolute(mesh).lexically_normal().string());

  // Relative to the base directory, not to the working directory.
  const std::string message = error_of([&] {
    Model::from_urdf_string(robot(link_c("<mesh filename='meshes/finger.stl'/>")), "mesh.urdf",
                            "/nonexistent");
  });
  EXPECT_NE(message.find("'/nonexistent/meshes/finger.stl' does not exist"), std::string::npos)
      << message;
  std::filesystem::remove_all(dir);
}

TEST(ModelParse, ChildrenFollowTheFileAndMimicChainsResolveInOrder) {
  // Joint j2 mimics j3, which mimics j1: evaluation order j3 before j2.
  const Model dut = Model::from_urdf_string(
      "<robot name='r'><link name='a'/><link name='z'/><link name='y'/><link name='x'/>"
      "<joint name='j1' type='revolute'><parent link='a'/><child link='z'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<joint name='j2' type='revolute'><parent link='a'/><child link='y'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/><mimic joint='j3' "
      "multiplier='2'/></joint>"
      "<joint name='j3' type='revolute'><parent link='z'/><child link='x'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/><mimic joint='j1'/></joint>"
      "</robot>",
      "chain.urdf");
  // Depth first: a, z (j1), x (j3, under z), y (j2).
  ASSERT_EQ(dut.links().size(), 4u);
  EXPECT_EQ(dut.links()[1].name, "z");
  EXPECT_EQ(dut.links()[2].name, "x");
  EXPECT_EQ(dut.links()[3].name, "y");
  EXPECT_EQ(dut.num_positions(), 1);
  ASSERT_EQ(dut.mimic_joints().size(), 2u);
  EXPECT_EQ(dut.joints()[static_cast<std::size_t>(dut.mimic_joints()[0])].name, "j3");
  EXPECT_EQ(dut.joints()[static_cast<std::size_t>(dut.mimic_joints()[1])].name, "j2");
  EXPECT_EQ(dut.joint("j2").mimic->joint, dut.joint_index("j3"));
  EXPECT_DOUBLE_EQ(dut.joint("j2").mimic->multiplier, 2.0);
}

TEST(ModelLookup, UnknownNamesAreReported) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  EXPECT_EQ(dut.link_index("pinky_tip"), -1);
  EXPECT_EQ(dut.joint_index("pinky_dip"), -1);
  const std::string message = error_of([&] { dut.link("pinky_tip"); });
  EXPECT_NE(message.find("model 'vdr_hand' has no link 'pinky_tip'"), std::string::npos) << message;
  EXPECT_NE(error_of([&] { dut.joint("pinky_dip"); }).find("no joint 'pinky_dip'"),
            std::string::npos);
}

TEST(ModelClamp, ClampsIntoLimitsAndCounts) {
  const Model dut = Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  Eigen::VectorXd q = 0.5 * (dut.lower_limits() + dut.upper_limits());
  const int mcp = dut.joint("index_mcp").q_index;
  const int abduction = dut.joint("ring_abduction").q_index;
  q[mcp] = 2.0;
  q[abduction] = -1.0;
  EXPECT_EQ(dut.clamp(q), 2);
  EXPECT_DOUBLE_EQ(q[mcp], 1.57);
  EXPECT_DOUBLE_EQ(q[abduction], -0.35);
  EXPECT_EQ(dut.clamp(q), 0);

  q[mcp] = std::numeric_limits<double>::quiet_NaN();
  try {
    dut.clamp(q);
    ADD_FAILURE() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'index_mcp'"), std::string::npos) << e.what();
  }
  Eigen::VectorXd short_q(3);
  EXPECT_THROW(dut.clamp(short_q), std::invalid_argument);
}

// Limits, checked before TinyXML and urdfdom see the text: each of these
// inputs crashed the loader (stack overflow) or made a model no hand message
// can carry.

// `levels` nested <g> elements inside link 'a' of a one-link robot; the first
// <g> is on line 3, one a line.
std::string nested(int levels) {
  std::string xml = "<robot name='r'>\n<link name='a'>\n";
  for (int i = 0; i < levels; ++i) xml += "<g>\n";
  for (int i = 0; i < levels; ++i) xml += "</g>";
  return xml + "</link>\n</robot>\n";
}

// A chain l0 - j1 - l1 - ... - l<links-1> of fixed joints, one link and joint a line.
std::string chain(int links) {
  std::string xml = "<robot name='r'>\n<link name='l0'/>\n";
  for (int i = 1; i < links; ++i) {
    const std::string n = std::to_string(i);
    const std::string p = std::to_string(i - 1);
    xml += "<link name='l" + n + "'/><joint name='j" + n + "' type='fixed'><parent link='l" + p +
           "'/><child link='l" + n + "'/></joint>\n";
  }
  return xml + "</robot>\n";
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(ModelLimits, FortyThousandNestedElementsAreRefusedNamingDepthAndLine) {
  // Root at depth 1, link 'a' at 2: the 63rd <g> (line 65) is at depth 65.
  EXPECT_EQ(error_of([] { Model::from_urdf_string(nested(40000), "hand.urdf"); }),
            "hand.urdf: XML nesting depth exceeds 64 (at line 65)");
}

TEST(ModelLimits, NestingUpToTheLimitLoads) {
  EXPECT_EQ(Model::from_urdf_string(nested(62), "deep.urdf").links().size(), 1u);
  EXPECT_EQ(error_of([] { Model::from_urdf_string(nested(63), "deep.urdf"); }),
            "deep.urdf: XML nesting depth exceeds 64 (at line 65)");
}

TEST(ModelLimits, MarkupInCommentsCdataAndAttributesIsNotNesting) {
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "<g>";
  const Model dut =
      Model::from_urdf_string("<?xml version='1.0'?>\n<!-- " + deep +
                                  " -->\n<robot name='r'>\n<link name='a'>"
                                  "<x note='" +
                                  deep + "'/><y><![CDATA[" + deep + "]]></y></link>\n</robot>\n",
                              "comments.urdf");
  EXPECT_EQ(dut.links().size(), 1u);
}

TEST(ModelLimits, MillionLinkChainFileIsRefusedBySize) {
  const std::filesystem::path path = write_temp("vdr_model_chain_1e6.urdf", chain(1000000));
  const std::string message = error_of([&] { Model::from_urdf_file(path.string()); });
  std::filesystem::remove(path);
  EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(" bytes exceeds the URDF size limit of 8388608 bytes"), std::string::npos)
      << message;
}

TEST(ModelLimits, NineMegabyteFileIsRefusedBeforeItIsRead) {
  // A valid robot padded with a comment: only the size is wrong.
  const std::string text = "<robot name='r'><link name='a'/></robot>\n<!--" +
                           std::string(9 * 1024 * 1024, 'x') + "-->\n";
  const std::filesystem::path path = write_temp("vdr_model_9mb.urdf", text);
  const std::string message = error_of([&] { Model::from_urdf_file(path.string()); });
  std::filesystem::remove(path);
  EXPECT_EQ(message, path.string() + ": " + std::to_string(text.size()) +
                         " bytes exceeds the URDF size limit of 8388608 bytes");
  EXPECT_EQ(error_of([&] { Model::from_urdf_string(text, "big.urdf"); }),
            "big.urdf: " + std::to_string(text.size()) +
                " bytes exceeds the URDF size limit of 8388608 bytes");
}

TEST(ModelLimits, TooManyLinksOrJointsAreRefusedNamingTheLine) {
  // Link l256 is the 257th, on line 258.
  EXPECT_EQ(error_of([] { Model::from_urdf_string(chain(1000), "chain.urdf"); }),
            "chain.urdf: more than 256 <link> elements (the limit; link 257 at line 258)");
  std::string joints = "<robot name='r'>\n<link name='a'/>\n";
  for (int i = 0; i < 300; ++i) {
    joints += "<joint name='j" + std::to_string(i) +
              "' type='fixed'><parent link='a'/><child link='a'/></joint>\n";
  }
  EXPECT_EQ(error_of([&] { Model::from_urdf_string(joints + "</robot>\n", "joints.urdf"); }),
            "joints.urdf: more than 256 <joint> elements (the limit; joint 257 at line 259)");
}

TEST(ModelLimits, KinematicTreeDeeperThanTheLimitIsRefusedNamingTheLink) {
  EXPECT_EQ(Model::from_urdf_string(chain(65), "chain.urdf").links().size(), 65u);
  // l65 is 65 joints below l0, on line 67.
  EXPECT_EQ(error_of([] { Model::from_urdf_string(chain(100), "chain.urdf"); }),
            "chain.urdf:67: link 'l65': is 65 joints from the root link 'l0': the kinematic tree "
            "depth limit is 64");
}

TEST(ModelLimits, TextThatIsNotUtf8IsRefusedNamingLineColumnAndByte) {
  const std::string head = "<robot name='r'>\n<link name='a'/>\n<joint name='j' type='fixed'>";
  // A lead byte cut off at the end: TinyXML's name reader used to step past the text.
  EXPECT_EQ(
      error_of([&] { Model::from_urdf_string(head + "<parent link='knuckl\xC8", "cut.urdf"); }),
      "cut.urdf:3: byte 0xC8 at column 50 starts a character the text ends inside (a URDF "
      "is read as UTF-8)");
  EXPECT_EQ(error_of([] { Model::from_urdf_string("<robot name='r\xFF'/>", "ff.urdf"); }),
            "ff.urdf:1: byte 0xFF at column 15 is not a UTF-8 lead byte (a URDF is read as UTF-8)");
  // An overlong '/' and a surrogate (U+D800).
  EXPECT_EQ(error_of([] { Model::from_urdf_string("<robot name='\xC0\xAF'/>", "o.urdf"); }),
            "o.urdf:1: byte 0xC0 at column 14 is not a UTF-8 lead byte (a URDF is read as UTF-8)");
  EXPECT_EQ(error_of([] { Model::from_urdf_string("<robot name='\xED\xA0\x80'/>", "s.urdf"); }),
            "s.urdf:1: byte 0xED at column 14 starts an invalid UTF-8 sequence (a URDF is read as "
            "UTF-8)");
  // The fuzzer's input itself (kept as a regression input): its first bad byte is on line 12.
  const std::filesystem::path input = std::filesystem::path(VDR_SOURCE_DIR) /
                                      "tests/fuzz/regressions/urdf/tinyxml-readname-overread.urdf";
  EXPECT_EQ(error_of([&] { Model::from_urdf_file(input.string()); }),
            input.string() +
                ":12: byte 0xFF at column 67 is not a UTF-8 lead byte (a URDF is read as UTF-8)");
}

TEST(ModelLimits, Utf8NamesLoad) {
  const Model dut = Model::from_urdf_string(
      "<robot name='r\xC3\xB6'><link name='\xE6\x89\x8B'/><link name='b\xF0\x9F\xA4\x96'/>"
      "<joint name='j' type='fixed'><parent link='\xE6\x89\x8B'/><child link='b\xF0\x9F\xA4\x96'/>"
      "</joint></robot>",
      "utf8.urdf");
  EXPECT_EQ(dut.links().size(), 2u);
}

// --- package:// URIs ---------------------------------------------------------

class PackageUris : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per process: ctest -j runs this fixture's cases side by side.
    std::string pattern =
        (std::filesystem::path(::testing::TempDir()) / "vdr_model_packages_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << pattern;
    root_ = pattern;
    ::unsetenv("VDR_PACKAGE_PATH");
    ::unsetenv("ROS_PACKAGE_PATH");
  }
  void TearDown() override {
    std::filesystem::remove_all(root_);
    ::unsetenv("VDR_PACKAGE_PATH");
    ::unsetenv("ROS_PACKAGE_PATH");
  }
  // A file at `relative` under the root (its folders made).
  std::filesystem::path make_file(const std::string& relative, const std::string& text = "") {
    const std::filesystem::path path = root_ / relative;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
  }
  void make_package(const std::string& folder, const std::string& name) {
    make_file(folder + "/package.xml", "<?xml version='1.0'?>\n<package format='3'>\n  <name>" +
                                           name +
                                           "</name>\n  <version>1.0.0</version>\n</package>\n");
  }
  static std::string hand_with_mesh(const std::string& uri) {
    return robot(link_c("<mesh filename='" + uri + "'/>"));
  }
  const Link& link_named(const Model& m, const std::string& name) {
    for (const auto& l : m.links()) {
      if (l.name == name) return l;
    }
    throw std::runtime_error("no link " + name);
  }
  std::string mesh_of(const Model& m) {
    return link_named(m, "c").collisions.at(0).geometry.mesh_path;
  }
  std::filesystem::path root_;
};

TEST_F(PackageUris, TheUrdfsOwnPackageIsFoundAboveIt) {
  // A vendor's description package: package.xml at its top, the URDF in urdf/.
  make_package("ws/src/acme_hand_description", "acme_hand_description");
  const auto mesh = make_file("ws/src/acme_hand_description/meshes/visual/palm.stl");
  const auto urdf =
      make_file("ws/src/acme_hand_description/urdf/hand.urdf",
                hand_with_mesh("package://acme_hand_description/meshes/visual/palm.stl"));
  EXPECT_EQ(mesh_of(Model::from_urdf_file(urdf.string())), mesh.string());
}

TEST_F(PackageUris, PackagesAreFoundThroughTheSearchPathsByManifestOrFolderName) {
  // By its manifest's <name>, two levels below a VDR_PACKAGE_PATH entry (the folder's name
  // differs).
  make_package("shared/vendor/hand-v2", "other_hand");
  const auto mesh = make_file("shared/vendor/hand-v2/meshes/tip.stl");
  // By folder name, directly in a ROS_PACKAGE_PATH entry.
  const auto plain = make_file("ros/plain_pkg/meshes/tip.stl");
  const std::string paths = "/nonexistent/folder::" + (root_ / "shared").string();
  ::setenv("VDR_PACKAGE_PATH", paths.c_str(), 1);
  ::setenv("ROS_PACKAGE_PATH", (root_ / "ros").string().c_str(), 1);
  EXPECT_EQ(mesh_of(Model::from_urdf_string(hand_with_mesh("package://other_hand/meshes/tip.stl"),
                                            "hand.urdf", "/")),
            mesh.string());
  EXPECT_EQ(mesh_of(Model::from_urdf_string(hand_with_mesh("package://plain_pkg/meshes/tip.stl"),
                                            "hand.urdf", "/")),
            plain.string());
}

TEST_F(PackageUris, AMissingPackageOrFileNamesTheUriTheLinkAndWhatWasSearched) {
  EXPECT_EQ(error_of([&] {
              Model::from_urdf_string(hand_with_mesh("package://nowhere/meshes/a.stl"), "hand.urdf",
                                      root_.string());
            }),
            "hand.urdf:5: link 'c': <collision> 0: mesh 'package://nowhere/meshes/a.stl': package "
            "'nowhere' not found (searched the URDF's folder " +
                root_.string() +
                " and those above it; no package path is set (VDR_PACKAGE_PATH, ROS_PACKAGE_PATH "
                "or --package-path))");
  make_package("pkgs/here", "here");
  ::setenv("VDR_PACKAGE_PATH", (root_ / "pkgs").string().c_str(), 1);
  const std::string message = error_of([&] {
    Model::from_urdf_string(hand_with_mesh("package://nowhere/meshes/a.stl"), "hand.urdf", "/");
  });
  EXPECT_NE(message.find("the package path: " + (root_ / "pkgs").string() + ")"), std::string::npos)
      << message;
  EXPECT_EQ(error_of([&] {
              Model::from_urdf_string(hand_with_mesh("package://here/meshes/gone.stl"), "hand.urdf",
                                      "/");
            }),
            "hand.urdf:5: link 'c': <collision> 0: mesh 'package://here/meshes/gone.stl': package "
            "'here' is " +
                (root_ / "pkgs/here").string() + ", but it has no file 'meshes/gone.stl'");
}

// Records what reaches the console through console_bridge.
class RecordingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    messages.push_back(text);
  }
  std::vector<std::string> messages;
};

TEST(ModelConsole, RejectionsAreCapturedNotPrintedAndTheHandlerIsRestored) {
  RecordingHandler console;
  console_bridge::useOutputHandler(&console);
  const std::string message =
      error_of([] { Model::from_urdf_string(robot(revolute("j", "a", "b", "", "")), "bad.urdf"); });
  EXPECT_NE(message.find("does not specify limits"), std::string::npos);
  EXPECT_TRUE(console.messages.empty());
  CONSOLE_BRIDGE_logError("after the load");
  console_bridge::restorePreviousOutputHandler();
  ASSERT_EQ(console.messages.size(), 1u);
  EXPECT_EQ(console.messages[0], "after the load");
}

}  // namespace
}  // namespace vdr::model
