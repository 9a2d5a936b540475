// The robot's command gate: each refusal with its reason and nothing moved,
// bounded joint and wrist speeds, hold on a missed deadline and resume, the
// playout that keeps the link's jitter out of the motion.

#include <vdr/model/model.hpp>
#include <vdr/robot/command_gate.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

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

// Commands of a smooth motion stamped every 10 ms arrive 1.28 s later with a
// jitter of up to 20 ms either way, in order (as over the Moon link); the
// first one is the fastest. Played out 50 ms after it, the targets at every
// step are those of arrivals without jitter, shifted by the difference of
// their smallest delays: the motion, interpolated between the commands, a
// constant delay after them. Executed on arrival instead, they differ by the
// steps the jitter makes.
TEST(RobotCommandGatePlayout, JitterDoesNotReachTheTargets) {
  const model::Model hand =
      model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf");
  const int index_mcp = hand.joint("index_mcp").q_index;
  const auto x_at = [](double t_s) { return 0.05 * t_s; };  // the wrist, 0.05 m/s
  const auto mcp_at = [](double t_s) { return 0.5 - 0.5 * std::cos(2.0 * t_s); };
  constexpr int kCommands = 300;
  constexpr std::int64_t kDelay = 1280 * kMs, kJitter = 20 * kMs;
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int64_t> jitter(-kJitter + 1, kJitter);
  std::vector<std::int64_t> jittered(kCommands), even(kCommands);
  for (int i = 0; i < kCommands; ++i) {
    even[i] = i * 10 * kMs + kDelay;
    jittered[i] = i == 0 ? even[0] - kJitter : std::max(even[i] + jitter(rng), jittered[i - 1]);
  }
  // The targets at every 1 ms step from 1.26 s on (k = 0), for `arrivals` and
  // a playout delay of `playout_s`; and the late commands.
  struct Run {
    std::vector<std::pair<double, double>> targets;  // wrist x, index MCP
    std::uint64_t late{0};
  };
  const auto run = [&](const std::vector<std::int64_t>& arrivals, double playout_s) {
    SafetyLimits limits;
    limits.playout_delay_s = playout_s;
    CommandGate gate(hand, limits, Eigen::VectorXd::Zero(hand.num_positions()),
                     Eigen::Isometry3d::Identity());
    Run out;
    int next = 0;
    for (std::int64_t now = kDelay - kJitter; now < arrivals.back() + 200 * kMs; now += kMs) {
      for (; next < kCommands && arrivals[next] <= now; ++next) {
        RobotCommand c;
        c.sequence = static_cast<std::uint64_t>(next + 1);
        c.source_stamp_ns = next * 10 * kMs;
        c.T_world_wrist.translation().x() = x_at(next * 0.01);
        c.joints = {{"index_mcp", mcp_at(next * 0.01)}};
        EXPECT_TRUE(gate.submit(c, now).accepted);
      }
      gate.advance(now, 0.001);
      out.targets.emplace_back(gate.wrist_target().translation().x(),
                               gate.joint_targets()[index_mcp]);
      EXPECT_FALSE(gate.holding() && next > 0 && next < kCommands) << "held at " << now;
    }
    out.late = gate.late();
    return out;
  };
  const Run even_played = run(even, 0.05);
  const Run jittered_played = run(jittered, 0.05);
  EXPECT_EQ(even_played.late, 0u);
  EXPECT_EQ(jittered_played.late, 0u);  // 40 ms of jitter in all, within the 50 ms
  // Without jitter, the interpolated motion: step k plays source time
  // k - 20 ms (the delay after 1.26 s) - 50 ms (the playout).
  double even_error_m = 0.0, even_error_rad = 0.0;
  for (std::size_t k = 100; k < 3000; ++k) {
    const double t_s = (static_cast<double>(k) - 70.0) * 1e-3;
    even_error_m = std::max(even_error_m, std::abs(even_played.targets[k].first - x_at(t_s)));
    // Linear between samples of a curve: within 1/8 of its second derivative (2 rad/s^2) times
    // the 10 ms between them squared.
    even_error_rad =
        std::max(even_error_rad, std::abs(even_played.targets[k].second - mcp_at(t_s)));
  }
  EXPECT_LT(even_error_m, 1e-9);
  EXPECT_LT(even_error_rad, 2.6e-5);
  // With jitter: the same targets, 20 ms earlier (its fastest command came 20 ms sooner).
  constexpr std::size_t kShift = 20;
  double shifted_error = 0.0;
  for (std::size_t k = 100; k < 3000; ++k) {
    shifted_error = std::max(
        {shifted_error,
         std::abs(jittered_played.targets[k].first - even_played.targets[k + kShift].first),
         std::abs(jittered_played.targets[k].second - even_played.targets[k + kShift].second)});
  }
  EXPECT_LT(shifted_error, 1e-9);
  // On arrival (no playout) the jitter shows: the targets stand still, then
  // jump, each at its own time; at least one command's step apart somewhere
  // (0.5 mm at 0.05 m/s).
  const Run even_direct = run(even, 0.0);
  const Run jittered_direct = run(jittered, 0.0);
  double direct_error_m = 0.0;
  for (std::size_t k = 100; k < 3000; ++k) {
    direct_error_m = std::max(
        direct_error_m, std::abs(jittered_direct.targets[k].first - even_direct.targets[k].first));
  }
  EXPECT_GT(direct_error_m, 0.9 * 0.0005);
}

}  // namespace
}  // namespace vdr::robot
