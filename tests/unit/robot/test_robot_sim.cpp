// The robot's physics world (common/robot): built from the VE's hand model and
// scene, it holds objects on supports by contact, follows joint and wrist
// targets, and grasps through contact physics alone.

#include <vdr/glove/scenario_source.hpp>
#include <vdr/model/model.hpp>
#include <vdr/robot/robot_sim.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace vdr::robot {
namespace {

const std::string kModels = VDR_MODELS_DIR;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

struct World {
  model::Model hand = model::Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  model::Model cylinder = model::Model::from_urdf_file(kModels + "/cylinder.urdf");
  model::Model table = model::Model::from_urdf_file(kModels + "/table.urdf");
};

TEST(RobotSim, ACylinderDroppedOntoTheTableComesToRestStandingOnIt) {
  World w;
  RobotSim sim(w.hand, at(0.0, 0.0, 0.5),
               {{"cylinder", &w.cylinder, at(0.0, 0.0, 0.065), false},
                {"table", &w.table, at(0.0, 0.0, 0.0), true}});
  sim.set_joint_targets(Eigen::VectorXd::Zero(w.hand.num_positions()));
  sim.step(1000);  // 1 s
  const Eigen::Isometry3d T = sim.body_pose("cylinder");
  std::printf("cylinder after 1 s: z %.5f m, tilt %.2e rad\n", T.translation().z(),
              std::acos(std::min(1.0, T.linear()(2, 2))));
  EXPECT_NEAR(T.translation().z(), 0.06, 0.001);  // half its 120 mm length above the top
  EXPECT_LT(std::acos(std::min(1.0, T.linear()(2, 2))), 0.01);
  EXPECT_LT(sim.body_twist("cylinder").norm(), 0.01);
  EXPECT_NEAR(sim.time_s(), 1.0, 1e-9);
}

TEST(RobotSim, JointsAndWristFollowTheirTargetsAndMimicCouplingsHold) {
  World w;
  RobotSim sim(w.hand, at(0.0, 0.0, 0.5), {});
  Eigen::VectorXd q = Eigen::VectorXd::Zero(w.hand.num_positions());
  const int mcp = w.hand.joint("index_mcp").q_index;
  const int pip = w.hand.joint("index_pip").q_index;
  q[mcp] = 0.6;
  q[pip] = 1.0;
  sim.set_joint_targets(q);
  sim.set_wrist_target(at(0.05, 0.0, 0.45));
  sim.step(1500);
  const Eigen::VectorXd measured = sim.joint_positions();
  std::printf("index mcp %.4f pip %.4f rad; wrist at %.4f %.4f %.4f m\n", measured[mcp],
              measured[pip], sim.link_poses()[0].translation().x(),
              sim.link_poses()[0].translation().y(), sim.link_poses()[0].translation().z());
  EXPECT_NEAR(measured[mcp], 0.6, 0.03);
  EXPECT_NEAR(measured[pip], 1.0, 0.03);
  EXPECT_LT(sim.joint_velocities().norm(), 0.05);
  // The DIP follows the PIP through the URDF's <mimic> (0.8 x), kept as an equality.
  const model::Link& distal = w.hand.link("index_distal");
  const model::Link& middle = w.hand.link("index_middle");
  const std::vector<Eigen::Isometry3d> poses = sim.link_poses();
  const Eigen::Matrix3d R_middle_distal =
      poses[static_cast<std::size_t>(middle.index)].linear().transpose() *
      poses[static_cast<std::size_t>(distal.index)].linear();
  const double dip = std::atan2(R_middle_distal(0, 2), R_middle_distal(0, 0));

  EXPECT_NEAR(std::abs(dip), 0.8 * measured[pip], 0.02);
  EXPECT_LT((poses[0].translation() - Eigen::Vector3d(0.05, 0.0, 0.45)).norm(), 0.002);
}

TEST(RobotSim, BadTargetsAndBodiesAreRefusedNamingThem) {
  World w;
  RobotSim sim(w.hand, at(0, 0, 0.5), {});
  EXPECT_THROW(sim.set_joint_targets(Eigen::VectorXd::Zero(3)), RobotError);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(w.hand.num_positions());
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sim.set_joint_targets(nan), RobotError);
  Eigen::Isometry3d bad = at(0, 0, 0);
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(sim.set_wrist_target(bad), RobotError);
  EXPECT_THROW(sim.body_pose("nothing"), RobotError);
  try {
    RobotSim wrong(w.hand, at(0, 0, 0.5), {{"hand", &w.hand, at(0, 0, 0), false}});
    ADD_FAILURE() << "a many-link body was accepted";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("body 'hand'"), std::string::npos) << e.what();
  }
}

// The section 7.2 script played into the physics at the glove's 100 Hz: the
// tips close on the cylinder, friction lifts and carries it 10 cm, and it is
// put down where it was carried. Nothing re-parents it.
TEST(RobotSim, TheSection72ScriptGraspsCarriesAndPutsDownTheCylinderByContact) {
  World w;
  glove::ScenarioSource script = glove::ScenarioSource::from_yaml_file(
      std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml");
  const auto first = script.sample_at(0.0);
  ASSERT_TRUE(first);
  RobotSim sim(w.hand, first->T_world_wrist,
               {{"cylinder", &w.cylinder, at(0.0, 0.0, 0.06), false},
                {"table", &w.table, at(0.0, 0.0, 0.0), true}});
  Eigen::VectorXd q = Eigen::VectorXd::Zero(w.hand.num_positions());
  double highest_z = 0.0;
  double max_force = 0.0;
  for (double t = 0.0; t <= script.duration_s() + 1e-9; t += 0.01) {
    const auto sample = script.sample_at(t);
    for (const auto& j : sample->joints) q[w.hand.joint(j.joint).q_index] = j.position_rad;
    sim.set_joint_targets(q);
    sim.set_wrist_target(sample->T_world_wrist);
    sim.step(10);
    highest_z = std::max(highest_z, sim.body_pose("cylinder").translation().z());
    for (const LinkContact& c : sim.link_contacts())
      max_force = std::max(max_force, c.normal_force_n);
  }
  sim.step(500);
  const Eigen::Vector3d end = sim.body_pose("cylinder").translation();
  std::printf(
      "cylinder: highest centre z %.4f m, end at %.4f %.4f %.4f m; largest tip force %.2f N\n",
      highest_z, end.x(), end.y(), end.z(), max_force);
  EXPECT_GT(highest_z, 0.06 + 0.02);  // lifted off the table
  EXPECT_NEAR(end.z(), 0.06, 0.002);  // standing on the table again
  EXPECT_NEAR(end.x(), 0.10, 0.01);   // carried 10 cm along +x, as the script carries it
}

}  // namespace
}  // namespace vdr::robot
