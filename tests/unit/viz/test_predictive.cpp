// The predictive display's figures from synthetic telemetry with hand-set
// reception times: the round trip of a command (telemetry and
// acknowledgement), timed once and only for commands the viewer saw; the
// objects' divergence between the VE and the robot for the same command and
// as shown now; and the exporter's robot channels: the robot's frames under
// robot/, the translucent ghost (sent once), the acknowledgements.

#include <vdr/viz/channels.hpp>
#include <vdr/viz/conversions.hpp>
#include <vdr/viz/exporter.hpp>
#include <vdr/viz/predictive.hpp>

#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/topics/topics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace vdr::viz {
namespace {

using nlohmann::json;
const std::string kModels = VDR_MODELS_DIR;
constexpr std::int64_t kStart = 1'700'000'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

msg::Header header(std::uint64_t sequence, std::uint64_t stamp_ns) {
  msg::Header h;
  h.sequence_number(sequence);
  h.source_stamp_ns(stamp_ns);
  return h;
}

msg::Pose pose_at(double x, double y, double z, double yaw_rad = 0.0) {
  msg::Pose p;
  p.position_m().x(x);
  p.position_m().y(y);
  p.position_m().z(z);
  p.orientation().w(std::cos(yaw_rad / 2));
  p.orientation().z(std::sin(yaw_rad / 2));
  return p;
}

// The glove stamp of command n: one every 10 ms.
std::uint64_t stamp_of(std::uint64_t n) {
  return static_cast<std::uint64_t>(kStart) + n * 10 * kMs;
}

// A RobotState that has executed command `n` (0: none), the cylinder at x.
msg::RobotState robot_state(std::uint64_t n, std::uint64_t telemetry, double x = 0.0,
                            double yaw_rad = 0.0) {
  msg::RobotState s;
  s.source_id("robot");
  if (n != 0) s.header(header(n, stamp_of(n)));
  s.last_command_sequence(n);
  s.telemetry_sequence(telemetry);
  s.measured_ns(static_cast<std::uint64_t>(kStart) + telemetry * 10 * kMs);
  msg::MeasuredObject o;
  o.object("cylinder");
  o.T_world_object(pose_at(x, 0.0, 0.06, yaw_rad));
  s.objects().push_back(o);
  return s;
}

msg::CommandAck ack(std::uint64_t n, msg::CommandStatus status, const std::string& reason = "") {
  msg::CommandAck a;
  a.source_id("robot");
  a.header(header(n, stamp_of(n)));
  a.command_sequence(n);
  a.status(status);
  a.reason(reason);
  a.accepted_count(n);
  return a;
}

Eigen::Isometry3d at_x(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, 0.06);
  return T;
}

TEST(VizPredictive, RoundTripIsFromTheCommandToTheFirstTelemetryThatExecutedIt) {
  PredictiveDisplay dut;
  // Commands 1..3 seen at their glove stamps + 1 ms.
  for (std::uint64_t n = 1; n <= 3; ++n) {
    dut.on_command(n, stamp_of(n), static_cast<std::int64_t>(stamp_of(n)) + kMs);
  }
  json before = dut.on_robot_state(robot_state(0, 1), kStart + 500 * kMs);
  EXPECT_TRUE(before["round_trip_ms"].is_null()) << "no command executed yet";
  EXPECT_TRUE(before["round_trip_ms_p50"].is_null());
  EXPECT_EQ(before["round_trips"], 0);
  // Command 1 (seen at 11 ms) first reported at 1016 ms: 1005 ms.
  json first = dut.on_robot_state(robot_state(1, 2), kStart + 1016 * kMs);
  EXPECT_DOUBLE_EQ(first["round_trip_ms"].get<double>(), 1005.0);
  EXPECT_EQ(first["round_trips"], 1);
  EXPECT_EQ(first["command_sequence"], 1);
  // Reported again 10 ms later (no newer command arrived): not timed again.
  json again = dut.on_robot_state(robot_state(1, 3), kStart + 1026 * kMs);
  EXPECT_EQ(again["round_trips"], 1);
  EXPECT_DOUBLE_EQ(again["round_trip_ms"].get<double>(), 1005.0);
  // Command 3 (seen at 31 ms), 2 skipped by the robot's telemetry: 1030 - 31.
  json third = dut.on_robot_state(robot_state(3, 4), kStart + 1030 * kMs);
  EXPECT_DOUBLE_EQ(third["round_trip_ms"].get<double>(), 999.0);
  EXPECT_DOUBLE_EQ(third["round_trip_ms_p50"].get<double>(), 1005.0) << "the upper middle of two";
  EXPECT_EQ(third["round_trips"], 2);
}

TEST(VizPredictive, OnlyCommandsTheViewerSawAreTimedKnownBySequenceAndStamp) {
  PredictiveDisplay dut;
  dut.on_command(5, stamp_of(5), kStart);
  // Command 4 was never seen (lost on the best-effort reader).
  EXPECT_EQ(dut.on_robot_state(robot_state(4, 1), kStart + 900 * kMs)["round_trips"], 0);
  // A command 5 of another run (a glove started again): same number, other stamp.
  msg::RobotState other = robot_state(5, 2);
  other.header().source_stamp_ns(stamp_of(5) + 1);
  EXPECT_EQ(dut.on_robot_state(other, kStart + 950 * kMs)["round_trips"], 0);
  // The command seen: timed.
  const json timed = dut.on_robot_state(robot_state(5, 3), kStart + 1000 * kMs);
  EXPECT_EQ(timed["round_trips"], 1);
  EXPECT_DOUBLE_EQ(timed["round_trip_ms"].get<double>(), 1000.0);
  // Its slot reused PredictiveDisplay::kHistory commands later: command 5 is
  // forgotten, and its acknowledgement arriving now is not timed.
  const std::uint64_t later = 5 + PredictiveDisplay::kHistory;
  dut.on_command(later, stamp_of(later), kStart + 2000 * kMs);
  dut.on_ack(ack(5, msg::COMMAND_ACCEPTED), kStart + 2100 * kMs);
  const json forgotten = dut.on_robot_state(robot_state(5, 4), kStart + 2100 * kMs);
  EXPECT_EQ(forgotten["ack_round_trips"], 0);
  EXPECT_EQ(forgotten["ack"]["command_sequence"], 5) << "shown all the same";
}

TEST(VizPredictive, AcknowledgementsAreTimedAndTheLastOneIsShown) {
  PredictiveDisplay dut;
  EXPECT_TRUE(dut.on_robot_state(robot_state(0, 1), kStart)["ack"].is_null());
  dut.on_command(1, stamp_of(1), kStart + 10 * kMs);
  dut.on_command(2, stamp_of(2), kStart + 20 * kMs);
  dut.on_ack(ack(1, msg::COMMAND_ACCEPTED), kStart + 1011 * kMs);
  dut.on_ack(ack(2, msg::COMMAND_REJECTED, "index_pip: 3.1 rad beyond its limit 1.57"),
             kStart + 1022 * kMs);
  const json shown = dut.on_robot_state(robot_state(1, 2), kStart + 1030 * kMs);
  EXPECT_EQ(shown["ack_round_trips"], 2);
  EXPECT_DOUBLE_EQ(shown["ack_round_trip_ms"].get<double>(), 1002.0);
  EXPECT_DOUBLE_EQ(shown["ack_round_trip_ms_p50"].get<double>(), 1002.0);
  EXPECT_EQ(shown["ack"]["command_sequence"], 2);
  EXPECT_EQ(shown["ack"]["status"], "rejected");
  EXPECT_EQ(shown["ack"]["reason"], "index_pip: 3.1 rad beyond its limit 1.57");
  EXPECT_EQ(shown["ack"]["accepted_count"], 2);
}

TEST(VizPredictive, DivergenceForTheSameCommandLeavesTheLagOut) {
  PredictiveDisplay dut;
  // The VE carries the cylinder along +x, 1 mm per glove sample.
  for (std::uint64_t n = 1; n <= 100; ++n) {
    dut.on_ve_object("cylinder", n, stamp_of(n), at_x(0.001 * static_cast<double>(n)));
  }
  // The robot has executed command 40 and has the cylinder 2 mm short of
  // the VE's for that command, turned 0.1 rad about z.
  const json d = dut.on_robot_state(robot_state(40, 1, 0.038, 0.1), kStart)["divergence"];
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0]["object"], "cylinder");
  EXPECT_EQ(d[0]["sequence"], 40);
  EXPECT_NEAR(d[0]["position_m"].get<double>(), 0.002, 1e-12);
  EXPECT_NEAR(d[0]["angle_rad"].get<double>(), 0.1, 1e-9);
  // As shown now: the VE is at sample 100, 62 mm ahead.
  EXPECT_NEAR(d[0]["now_position_m"].get<double>(), 0.062, 1e-12);
  EXPECT_NEAR(d[0]["now_angle_rad"].get<double>(), 0.1, 1e-9);

  // No VE state of command 41 (lost): the last comparison found stays.
  msg::RobotState missing = robot_state(41, 2, 0.5);
  missing.header().source_stamp_ns(stamp_of(41) + 7);
  const json kept = dut.on_robot_state(missing, kStart)["divergence"];
  EXPECT_EQ(kept[0]["sequence"], 40);
  EXPECT_NEAR(kept[0]["position_m"].get<double>(), 0.002, 1e-12);
}

TEST(VizPredictive, DivergenceBeforeAnyComparisonIsNullAndOnlyForObjectsOfBoth) {
  PredictiveDisplay dut;
  EXPECT_EQ(dut.on_robot_state(robot_state(3, 1), kStart)["divergence"], json::array())
      << "no VE state of the cylinder yet";
  // The grasp service's first state: of no glove sample.
  dut.on_ve_object("cylinder", 0, 0, at_x(0.0));
  const json d = dut.on_robot_state(robot_state(3, 2, 0.01), kStart)["divergence"];
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(d[0]["sequence"].is_null());
  EXPECT_TRUE(d[0]["position_m"].is_null());
  EXPECT_NEAR(d[0]["now_position_m"].get<double>(), 0.01, 1e-12);
}

TEST(VizPredictive, RotationAngleOfHandSolvedCases) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(rotation_angle_rad(identity, quarter), M_PI / 2, 1e-12);
  EXPECT_NEAR(rotation_angle_rad(quarter, quarter), 0.0, 1e-7);
  // q and -q are the same rotation.
  const Eigen::Quaterniond minus(-quarter.w(), -quarter.x(), -quarter.y(), -quarter.z());
  EXPECT_NEAR(rotation_angle_rad(quarter, minus), 0.0, 1e-7);
  const Eigen::Quaterniond half(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(rotation_angle_rad(identity, half), M_PI, 1e-7);
  EXPECT_DOUBLE_EQ(position_distance_m({0, 0, 0}, {0.003, 0.004, 0}), 0.005);
}

// --- The exporter's robot channels ------------------------------------------

std::string metadata(const json& entity, const std::string& key) {
  for (const auto& kv : entity["metadata"]) {
    if (kv["key"] == key) return kv["value"];
  }
  return "";
}

class VizRobotChannels : public ::testing::Test {
 protected:
  VizRobotChannels() {
    for (const auto& c : hub.channels()) hub.subscribe(client, 100 + c.channel.id, c.channel.id);
    round();
  }

  msg::RobotState full_state(std::uint64_t n, std::uint64_t telemetry) const {
    msg::RobotState s = robot_state(n, telemetry, 0.02);
    for (const auto& l : hand.links()) {
      msg::LinkPose lp;
      lp.link(l.name);
      lp.T_world_link(pose_at(0.001 * static_cast<double>(l.index), 0.0, 0.3));
      s.links().push_back(lp);
    }
    return s;
  }

  std::multimap<std::uint32_t, std::pair<std::uint64_t, json>> round() {
    std::vector<OutgoingFrame> frames;
    hub.take_round(client, frames);
    std::multimap<std::uint32_t, std::pair<std::uint64_t, json>> out;
    for (const auto& f : frames) {
      out.emplace(f.channel_id, std::make_pair(f.timestamp_ns, json::parse(*f.payload)));
    }
    return out;
  }

  model::Model hand = model::Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  scene::Scene world = scene::load_scene(
      std::string(VDR_SOURCE_DIR) + "/deploy/scenes/cylinder_on_table.yaml", kModels);
  SceneBuilder scene{hand, world, kModels};
  Hub hub{channel_table(), 64};
  Exporter dut{hub, scene, kStart};
  std::uint64_t client = hub.add_client("test");
};

TEST_F(VizRobotChannels, TheRobotsFramesLiveUnderTheirOwnPrefix) {
  dut.on_robot_state(full_state(0, 1), kStart + 7);
  auto frames = round();
  ASSERT_EQ(frames.count(kRobotTfChannel), 1u);
  const auto& [stamp, payload] = frames.find(kRobotTfChannel)->second;
  EXPECT_EQ(stamp, static_cast<std::uint64_t>(kStart + 7)) << "the frame is stamped on reception";
  const json& transforms = payload["transforms"];
  ASSERT_EQ(transforms.size(), hand.links().size() + 1);
  for (std::size_t i = 0; i < hand.links().size(); ++i) {
    EXPECT_EQ(transforms[i]["child_frame_id"], "robot/" + hand.links()[i].name);
    EXPECT_EQ(transforms[i]["parent_frame_id"], "world");
    EXPECT_EQ(transforms[i]["translation"]["z"], 0.3);
  }
  EXPECT_EQ(transforms.back()["child_frame_id"], "robot/cylinder");
  EXPECT_EQ(transforms.back()["translation"]["x"], 0.02);
  EXPECT_EQ(transforms.back()["timestamp"],
            to_time_json(static_cast<std::uint64_t>(kStart) + 10 * kMs))
      << "data time: when the robot measured it";
  // The VE's /tf is untouched by the robot.
  EXPECT_EQ(frames.count(kTfChannel), 0u);
  ASSERT_EQ(frames.count(kRobotStateChannel), 1u);
  EXPECT_EQ(frames.find(kRobotStateChannel)->second.second["telemetry_sequence"], 1);
  ASSERT_EQ(frames.count(kPredictiveChannel), 1u);
}

TEST_F(VizRobotChannels, TheGhostIsTranslucentAndSentOnceWithTheFirstRobotState) {
  dut.on_robot_state(full_state(0, 1), kStart);
  auto frames = round();
  ASSERT_EQ(frames.count(kRobotSceneChannel), 1u) << "the ghost with the first RobotState";
  const json& entities = frames.find(kRobotSceneChannel)->second.second["entities"];
  std::size_t shaped = 0;
  for (const auto& l : hand.links()) shaped += !l.visuals.empty() || !l.collisions.empty();
  ASSERT_EQ(entities.size(), shaped + 1) << "hand links and the cylinder; no table";
  const json ghost = {
      {"r", kGhostRgba[0]}, {"g", kGhostRgba[1]}, {"b", kGhostRgba[2]}, {"a", kGhostRgba[3]}};
  ASSERT_LT(kGhostRgba[3], 1.0);
  std::size_t primitives = 0;
  for (const auto& e : entities) {
    const std::string id = e["id"];
    EXPECT_EQ(id.rfind("robot/", 0), 0u) << id;
    EXPECT_EQ(e["frame_id"], id);
    EXPECT_EQ(metadata(e, "kind"), id == "robot/cylinder" ? "robot_object" : "robot_hand") << id;
    for (const char* list : {"cubes", "spheres", "cylinders", "models"}) {
      for (const auto& p : e[list]) {
        EXPECT_EQ(p["color"], ghost) << id;
        ++primitives;
      }
    }
  }
  EXPECT_GT(primitives, entities.size() - 1);
  // The robot's contacts change from sample to sample: the ghost is not sent again.
  msg::RobotState touching = full_state(0, 2);
  msg::LinkContactForce c;
  c.link("index_tip");
  c.body("cylinder");
  c.normal_force_n(2.5);
  touching.contacts().push_back(c);
  dut.on_robot_state(touching, kStart);
  frames = round();
  EXPECT_EQ(frames.count(kRobotSceneChannel), 0u);
  ASSERT_EQ(frames.count(kRobotStateChannel), 1u);
  EXPECT_EQ(frames.find(kRobotStateChannel)->second.second["contacts"][0]["link"], "index_tip");
  // The VE's scene did not change with it.
  EXPECT_EQ(frames.count(kSceneChannel), 0u);
}

TEST_F(VizRobotChannels, AcknowledgementsAndRoundTripsReachTheirChannels) {
  msg::HandCommand command;
  command.header(header(1, stamp_of(1)));
  dut.on_hand_command(command, kStart + 10 * kMs);
  dut.on_command_ack(ack(1, msg::COMMAND_EXECUTING), kStart + 1010 * kMs);
  dut.on_robot_state(full_state(1, 1), kStart + 1015 * kMs);
  dut.publish_topic_stats(kStart + 1500 * kMs);
  auto frames = round();
  ASSERT_EQ(frames.count(kCommandAckChannel), 1u);
  EXPECT_EQ(frames.find(kCommandAckChannel)->second.second["status"], "executing");
  ASSERT_EQ(frames.count(kPredictiveChannel), 1u);
  const json& p = frames.find(kPredictiveChannel)->second.second;
  EXPECT_DOUBLE_EQ(p["round_trip_ms"].get<double>(), 1005.0);
  EXPECT_DOUBLE_EQ(p["ack_round_trip_ms"].get<double>(), 1000.0);
  EXPECT_EQ(p["ack"]["command_sequence"], 1);
  const json& topics = frames.find(kTopicStatsChannel)->second.second["topics"];
  ASSERT_EQ(topics.size(), vdr::topics::kAll.size());
  EXPECT_EQ(topics[7]["topic"], "vdr/RobotState");
  EXPECT_EQ(topics[7]["received"], 1);
  EXPECT_EQ(topics[8]["topic"], "vdr/CommandAck");
  EXPECT_EQ(topics[8]["received"], 1);
}

}  // namespace
}  // namespace vdr::viz
