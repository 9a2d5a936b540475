// The robot's parameter file (deploy/config/robot.yaml): the shipped file is
// the defaults, and bad keys and values are refused naming the file, line and key.

#include <vdr/robot/robot_config.hpp>

#include <gtest/gtest.h>

#include <string>

namespace vdr::robot {
namespace {

std::string message_of(const std::string& text) {
  try {
    parse_robot_config(text, "robot.yaml");
  } catch (const RobotError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RobotConfig, TheShippedFileHoldsTheDefaults) {
  const RobotConfig dut =
      load_robot_config(std::string(VDR_SOURCE_DIR) + "/deploy/config/robot.yaml");
  const RobotConfig defaults;
  EXPECT_EQ(dut.physics.timestep_s, defaults.physics.timestep_s);
  EXPECT_EQ(dut.physics.joint_kp, defaults.physics.joint_kp);
  EXPECT_EQ(dut.physics.friction, defaults.physics.friction);
  EXPECT_EQ(dut.safety.lifespan_s, defaults.safety.lifespan_s);
  EXPECT_EQ(dut.safety.deadline_s, defaults.safety.deadline_s);
  EXPECT_EQ(dut.safety.max_wrist_speed_m_s, defaults.safety.max_wrist_speed_m_s);
  EXPECT_EQ(dut.telemetry_rate_hz, defaults.telemetry_rate_hz);
  // The two keys that differ: the margin for the operator model's closure and the playout.
  EXPECT_EQ(dut.safety.joint_limit_margin_rad, 0.25);
  EXPECT_EQ(dut.safety.playout_delay_s, 0.05);
  EXPECT_EQ(dut.home_position_m, defaults.home_position_m);
  EXPECT_EQ(dut.attach_min_links, defaults.attach_min_links);
}

TEST(RobotConfig, KeysAreReadAndAbsentOnesKeepTheirDefaults) {
  const RobotConfig dut = parse_robot_config(
      "physics: {joint_kp: 50}\nsafety:\n  deadline_s: 0.25\ntelemetry: {rate_hz: 50}\n"
      "home: {wrist_position_m: [0.1, 0.2, 0.3]}\n",
      "robot.yaml");
  EXPECT_EQ(dut.physics.joint_kp, 50.0);
  EXPECT_EQ(dut.physics.joint_kv, SimParameters{}.joint_kv);
  EXPECT_EQ(dut.safety.deadline_s, 0.25);
  EXPECT_EQ(dut.telemetry_rate_hz, 50.0);
  EXPECT_EQ(dut.home_position_m, Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(RobotConfig, BadKeysAndValuesAreRefusedNamingThem) {
  EXPECT_NE(
      message_of("physics:\n  gains: 3\n").find("robot.yaml:2:3: physics: unknown key 'gains'"),
      std::string::npos)
      << message_of("physics:\n  gains: 3\n");
  EXPECT_NE(message_of("speed: 3\n").find("unknown key 'speed'"), std::string::npos);
  // Coarser than 1 kHz is not the robot's physics.
  EXPECT_NE(message_of("physics: {timestep_s: 0.01}\n").find("physics.timestep_s"),
            std::string::npos)
      << message_of("physics: {timestep_s: 0.01}\n");
  EXPECT_NE(message_of("safety: {lifespan_s: .nan}\n").find("safety.lifespan_s"),
            std::string::npos);
  // Played out within the deadline, or holding would cut off buffered commands.
  EXPECT_NE(message_of("safety: {playout_delay_s: 0.2, deadline_s: 0.1}\n")
                .find("safety.playout_delay_s: must be less than safety.deadline_s (0.1 s)"),
            std::string::npos)
      << message_of("safety: {playout_delay_s: 0.2, deadline_s: 0.1}\n");
  EXPECT_NE(message_of("safety: {playout_delay_s: -0.01}\n").find("safety.playout_delay_s"),
            std::string::npos);
  EXPECT_NE(message_of("telemetry: {rate_hz: fast}\n").find("telemetry.rate_hz"),
            std::string::npos);
  EXPECT_NE(message_of("home: {wrist_position_m: [0, 0]}\n").find("home.wrist_position_m"),
            std::string::npos);
  EXPECT_NE(message_of("feedback: {attach_min_links: 0}\n").find("feedback.attach_min_links"),
            std::string::npos);
}

}  // namespace
}  // namespace vdr::robot
