// The robot's command gate: each refusal with its reason and nothing moved,
// bounded joint and wrist speeds, hold on a missed deadline and resume.

#include <vdr/model/model.hpp>
#include <vdr/robot/command_gate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace vdr::robot {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class RobotCommandGate : public ::testing::Test {
 protected:
  RobotCommandGate()
      : hand_(model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf")),
        gate_(hand_, SafetyLimits{}, Eigen::VectorXd::Zero(hand_.num_positions()),
              Eigen::Isometry3d::Identity()) {}
  RobotCommand command(std::uint64_t seq, std::int64_t stamp_ns, double index_mcp) const {
    RobotCommand c;
    c.sequence = seq;
    c.source_stamp_ns = stamp_ns;
    c.joints = {{"index_mcp", index_mcp}};
    return c;
  }
  int q(const std::string& joint) const { return hand_.joint(joint).q_index; }

  model::Model hand_;
  CommandGate gate_;
};

TEST_F(RobotCommandGate, RefusesBadCommandsWithTheReasonAndMovesNothing) {
  ASSERT_TRUE(gate_.submit(command(1, 0, 0.5), 10 * kMs).accepted);
  struct Case {
    RobotCommand c;
    std::string reason;
  };
  RobotCommand nan = command(2, 10 * kMs, std::numeric_limits<double>::quiet_NaN());
  RobotCommand far = command(3, 10 * kMs, 2.0);
  RobotCommand unknown = command(4, 10 * kMs, 0.1);
  unknown.joints = {{"sixth_mcp", 0.1}};
  RobotCommand mimic = command(5, 10 * kMs, 0.1);
  mimic.joints = {{"index_dip", 0.1}};
  RobotCommand skew = command(6, 10 * kMs, 0.1);
  skew.T_world_wrist.linear()(0, 1) = 0.3;
  RobotCommand infinite = command(7, 10 * kMs, 0.1);
  infinite.T_world_wrist.translation().x() = std::numeric_limits<double>::infinity();
  RobotCommand old = command(8, 0, 0.1);  // stamped 2.5 s before it arrives
  RobotCommand repeated = command(1, 10 * kMs, 0.1);
  for (const Case& c : {Case{nan, "joint 'index_mcp': target is not finite"},
                        Case{far, "joint 'index_mcp': target 2 outside its limits [0, 1.57]"},
                        Case{unknown, "unknown joint 'sixth_mcp'"},
                        Case{mimic, "joint 'index_dip' is fixed or coupled (mimic)"},
                        Case{skew, "wrist orientation is not a rotation"},
                        Case{infinite, "wrist pose is not finite"},
                        Case{repeated, "sequence 1 is not newer than 1"}}) {
    const CommandVerdict v = gate_.submit(c.c, 20 * kMs);
    EXPECT_FALSE(v.accepted) << c.reason;
    EXPECT_EQ(v.reason, c.reason);
  }
  const CommandVerdict stale = gate_.submit(old, 2500 * kMs);
  EXPECT_FALSE(stale.accepted);
  EXPECT_EQ(stale.reason, "older than its lifespan: 2.5 s > 2 s");
  EXPECT_EQ(gate_.last_accepted(), 1u);
  // The goal is still the accepted 0.5: the targets go there and nowhere else.
  for (int i = 0; i < 400; ++i) gate_.advance(20 * kMs + i * kMs / 10, 0.001);
  EXPECT_NEAR(gate_.joint_targets()[q("index_mcp")], 0.5, 1e-12);
  EXPECT_TRUE(gate_.wrist_target().isApprox(Eigen::Isometry3d::Identity()));
}

TEST_F(RobotCommandGate, TargetsMoveAtBoundedJointAndWristSpeeds) {
  RobotCommand c = command(1, 0, 1.0);
  c.T_world_wrist.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  c.T_world_wrist.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_TRUE(gate_.submit(c, 0).accepted);
  for (int i = 1; i <= 100; ++i) gate_.advance(i * kMs / 10, 0.001);  // 0.1 s of steps
  EXPECT_NEAR(gate_.joint_targets()[q("index_mcp")], 0.3, 1e-9);      // 3 rad/s
  EXPECT_NEAR(gate_.wrist_target().translation().x(), 0.05, 1e-9);    // 0.5 m/s
  const double turned = Eigen::AngleAxisd(gate_.wrist_target().linear()).angle();
  EXPECT_NEAR(turned, 0.3, 1e-6);  // 3 rad/s
  for (int i = 101; i <= 400; ++i) gate_.advance(i * kMs / 10, 0.001);
  EXPECT_NEAR(gate_.joint_targets()[q("index_mcp")], 1.0, 1e-12);
  EXPECT_TRUE(gate_.wrist_target().isApprox(c.T_world_wrist, 1e-9));
}

TEST_F(RobotCommandGate, HoldsWhenCommandsStopAndResumesWhenTheyReturn) {
  ASSERT_TRUE(gate_.submit(command(1, 0, 1.0), 0).accepted);
  std::int64_t now = 0;
  for (; now <= 150 * kMs; now += kMs) gate_.advance(now, 0.001);  // the deadline is 0.1 s
  EXPECT_TRUE(gate_.holding());
  EXPECT_EQ(gate_.holds(), 1u);
  const double held = gate_.joint_targets()[q("index_mcp")];
  EXPECT_NEAR(held, 0.3, 0.004);  // moved for 0.1 s at 3 rad/s, then stopped
  for (; now <= 400 * kMs; now += kMs) gate_.advance(now, 0.001);
  EXPECT_EQ(gate_.joint_targets()[q("index_mcp")], held);
  ASSERT_TRUE(gate_.submit(command(2, now, 1.0), now).accepted);
  EXPECT_FALSE(gate_.holding());
  gate_.advance(now + kMs, 0.001);
  EXPECT_GT(gate_.joint_targets()[q("index_mcp")], held);
}

// With a margin, a target just beyond a limit is clamped onto it (as the VE's
// kinematics does) and counted; one beyond the margin is still refused.
TEST(RobotCommandGateMargin, ClampsWithinTheMarginAndRefusesBeyondIt) {
  const model::Model hand =
      model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf");
  SafetyLimits limits;
  limits.joint_limit_margin_rad = 0.25;
  CommandGate dut(hand, limits, Eigen::VectorXd::Zero(hand.num_positions()),
                  Eigen::Isometry3d::Identity());
  RobotCommand c;
  c.sequence = 1;
  c.joints = {{"thumb_ip", 1.596}};  // the operator model at closure 1.2; the limit is 1.4
  ASSERT_TRUE(dut.submit(c, 0).accepted);
  EXPECT_EQ(dut.clamped(), 1u);
  for (int i = 0; i < 1000; ++i) dut.advance(i * kMs / 10, 0.001);
  EXPECT_NEAR(dut.joint_targets()[hand.joint("thumb_ip").q_index], 1.4, 1e-12);
  c.sequence = 2;
  c.joints = {{"thumb_ip", 1.7}};
  const CommandVerdict v = dut.submit(c, 0);
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.reason, "joint 'thumb_ip': target 1.7 outside its limits [0, 1.4] by more than 0.25");
  EXPECT_EQ(dut.clamped(), 1u);
}

}  // namespace
}  // namespace vdr::robot
