// From samples to frames: /tf holds every link, the objects in their parent
// frames and the supports; /scene comes again only when the set of frames in
// contact changes; events queue; topic statistics count and time samples.

#include <vdr/viz/channels.hpp>
#include <vdr/viz/exporter.hpp>
#include <vdr/viz/topic_stats.hpp>

#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>

#include <gtest/gtest.h>

#include <map>

namespace vdr::viz {
namespace {

using nlohmann::json;
const std::string kModels = VDR_MODELS_DIR;
constexpr std::int64_t kStart = 1'000'000'000'000'000'000;

msg::Header header(std::uint64_t sequence, std::uint64_t stamp_ns) {
  msg::Header h;
  h.sequence_number(sequence);
  h.source_stamp_ns(stamp_ns);
  return h;
}

msg::Pose pose_at(double x, double y, double z) {
  msg::Pose p;
  p.position_m().x(x);
  p.position_m().y(y);
  p.position_m().z(z);
  p.orientation().w(1.0);
  return p;
}

class VizExporter : public ::testing::Test {
 protected:
  VizExporter() {
    for (const auto& c : hub.channels()) hub.subscribe(client, 100 + c.channel.id, c.channel.id);
  }

  msg::HandState hand_state(std::uint64_t sequence, std::uint64_t stamp) const {
    msg::HandState s;
    s.header(header(sequence, stamp));
    for (const auto& l : hand.links()) {
      msg::LinkPose lp;
      lp.link(l.name);
      lp.T_world_link(
          pose_at(0.001 * static_cast<double>(l.index), static_cast<double>(sequence), 0));
      s.links().push_back(lp);
    }
    return s;
  }

  // Frames of one round, by channel.
  std::multimap<std::uint32_t, std::pair<std::uint64_t, json>> round() {
    std::vector<OutgoingFrame> frames;
    hub.take_round(client, frames);
    std::multimap<std::uint32_t, std::pair<std::uint64_t, json>> out;
    for (const auto& f : frames) {
      EXPECT_EQ(f.subscription_id, 100 + f.channel_id);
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

std::map<std::string, json> transforms_by_child(const json& tf) {
  std::map<std::string, json> out;
  for (const auto& t : tf["transforms"]) out[t["child_frame_id"].get<std::string>()] = t;
  return out;
}

TEST_F(VizExporter, ANewSubscriberGetsTheSceneAndTheStartPosesAtOnce) {
  // The fixture subscribed after the exporter published: the latched frames.
  auto frames = round();
  ASSERT_EQ(frames.count(kSceneChannel), 1u);
  ASSERT_EQ(frames.count(kTfChannel), 1u);
  EXPECT_EQ(frames.find(kSceneChannel)->second.first, static_cast<std::uint64_t>(kStart));
  const auto tf = transforms_by_child(frames.find(kTfChannel)->second.second);
  EXPECT_EQ(tf.size(), 2u);
  EXPECT_EQ(tf.at("cylinder")["parent_frame_id"], "world");
  EXPECT_EQ(tf.at("cylinder")["translation"]["z"], 0.06);
  EXPECT_EQ(tf.at("table")["parent_frame_id"], "world");
}

TEST_F(VizExporter, EveryLinkOfAHandStateIsInTf) {
  round();
  dut.on_hand_state(hand_state(7, 5'000'000'000ull), 0);
  auto frames = round();
  ASSERT_EQ(frames.count(kTfChannel), 1u);
  const auto& [stamp, payload] = frames.find(kTfChannel)->second;
  EXPECT_EQ(stamp, 5'000'000'000ull);
  const auto tf = transforms_by_child(payload);
  EXPECT_EQ(tf.size(), hand.links().size() + 2);
  for (const auto& l : hand.links()) {
    const json& t = tf.at(l.name);
    EXPECT_EQ(t["parent_frame_id"], "world");
    EXPECT_EQ(t["timestamp"], (json{{"sec", 5}, {"nsec", 0}}));
    EXPECT_EQ(t["translation"]["x"], 0.001 * static_cast<double>(l.index));
    EXPECT_EQ(t["translation"]["y"], 7.0);
  }
  ASSERT_EQ(frames.count(kHandStateChannel), 1u);
  EXPECT_EQ(frames.find(kHandStateChannel)->second.second["sequence"], 7);
}

TEST_F(VizExporter, AHeldObjectHangsFromThePalmWithTheLatestHand) {
  round();
  dut.on_hand_state(hand_state(1, 10), 0);
  msg::ObjectState o;
  o.header(header(1, 10));
  o.object_id("cylinder");
  o.parent_frame("palm");
  o.attached(true);
  o.T_parent_object(pose_at(0.05, 0.0, -0.04));
  o.T_world_object(pose_at(0.0, 0.0, 0.2));
  dut.on_object_state(o, 0);
  auto frames = round();
  // Coalesced: the newest /tf (from the ObjectState) holds the hand as well.
  ASSERT_EQ(frames.count(kTfChannel), 1u);
  const auto tf = transforms_by_child(frames.find(kTfChannel)->second.second);
  EXPECT_EQ(tf.size(), hand.links().size() + 2);
  EXPECT_EQ(tf.at("cylinder")["parent_frame_id"], "palm");
  EXPECT_EQ(tf.at("cylinder")["translation"], (json{{"x", 0.05}, {"y", 0.0}, {"z", -0.04}}));
  EXPECT_EQ(tf.at("palm")["translation"]["y"], 1.0);
  ASSERT_EQ(frames.count(kObjectStateChannel), 1u);
  EXPECT_EQ(frames.find(kObjectStateChannel)->second.second["parent_frame"], "palm");
}

TEST_F(VizExporter, TheFirstObjectStateWithoutStampTakesTheNewestSamplesStamp) {
  round();
  dut.on_hand_state(hand_state(3, 30), 0);
  msg::ObjectState o;
  o.object_id("cylinder");
  o.parent_frame("world");
  o.T_parent_object(pose_at(0, 0, 0.06));
  dut.on_object_state(o, 0);
  auto frames = round();
  const auto& [stamp, payload] = frames.find(kTfChannel)->second;
  EXPECT_EQ(stamp, 30u);
  EXPECT_EQ(transforms_by_child(payload).at("cylinder")["timestamp"],
            (json{{"sec", 0}, {"nsec", 30}}));
}

TEST_F(VizExporter, SceneIsSentAgainOnlyWhenTheContactSetChanges) {
  round();
  msg::ContactSet c;
  c.header(header(1, 100));
  msg::Contact contact;
  contact.link("index_tip");
  contact.object("cylinder");
  c.contacts().push_back(contact);
  c.links_in_contact().push_back("index_tip");
  dut.on_contact_set(c, 0);
  auto frames = round();
  ASSERT_EQ(frames.count(kSceneChannel), 1u);
  ASSERT_EQ(frames.count(kContactSetChannel), 1u);
  bool red = false;
  for (const auto& e : frames.find(kSceneChannel)->second.second["entities"]) {
    if (e["id"] == "index_tip")
      red = e["spheres"][0]["color"]["r"] == 1.0 && e["spheres"][0]["color"]["g"] == 0.0;
  }
  EXPECT_TRUE(red);
  EXPECT_EQ(dut.in_contact(), (std::set<std::string>{"cylinder", "index_tip"}));

  c.header(header(2, 200));
  dut.on_contact_set(c, 0);
  frames = round();
  EXPECT_EQ(frames.count(kSceneChannel), 0u) << "same contacts: no new scene";
  EXPECT_EQ(frames.count(kContactSetChannel), 1u);

  c.contacts().clear();
  c.links_in_contact().clear();
  c.header(header(3, 300));
  dut.on_contact_set(c, 0);
  frames = round();
  ASSERT_EQ(frames.count(kSceneChannel), 1u);
  EXPECT_EQ(frames.find(kSceneChannel)->second.first, 300u);
  EXPECT_TRUE(dut.in_contact().empty());
}

TEST_F(VizExporter, EventsQueueWhileStatusesCoalesce) {
  round();
  for (std::uint64_t i = 1; i <= 3; ++i) {
    msg::GraspEvent e;
    e.header(header(i, i));
    e.kind(msg::EVENT_SEGMENT_CHANGED);
    dut.on_grasp_event(e, 0);
    msg::GraspStatus s;
    s.header(header(i, i));
    dut.on_grasp_status(s, 0);
    msg::ContactForces f;
    f.header(header(i, i));
    dut.on_contact_forces(f, 0);
  }
  auto frames = round();
  EXPECT_EQ(frames.count(kGraspEventChannel), 3u);
  ASSERT_EQ(frames.count(kGraspStatusChannel), 1u);
  EXPECT_EQ(frames.find(kGraspStatusChannel)->second.second["sequence"], 3);
  ASSERT_EQ(frames.count(kContactForcesChannel), 1u);
  EXPECT_EQ(frames.find(kContactForcesChannel)->second.second["sequence"], 3);
}

TEST_F(VizExporter, TopicStatsCountEveryTopicAndTheLatencyFromTheGloveSample) {
  round();
  msg::HandCommand cmd;
  cmd.header(header(1, kStart + 1'000'000));
  dut.on_hand_command(cmd, kStart + 3'000'000);  // 2 ms after the glove sample
  dut.on_hand_state(hand_state(1, kStart + 1'000'000), kStart + 5'000'000);
  dut.publish_topic_stats(kStart + 500'000'000);
  auto frames = round();
  ASSERT_EQ(frames.count(kTopicStatsChannel), 1u);
  const json& topics = frames.find(kTopicStatsChannel)->second.second["topics"];
  ASSERT_EQ(topics.size(), 7u);
  EXPECT_EQ(topics[0]["topic"], "vdr/HandCommand");
  EXPECT_EQ(topics[0]["received"], 1);
  EXPECT_DOUBLE_EQ(topics[0]["latency_ms_last"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(topics[0]["rate_hz"].get<double>(), 2.0);
  EXPECT_EQ(topics[1]["topic"], "vdr/HandState");
  EXPECT_DOUBLE_EQ(topics[1]["latency_ms_p50"].get<double>(), 4.0);
  EXPECT_EQ(topics[6]["topic"], "vdr/ObjectState");
  EXPECT_EQ(topics[6]["received"], 0);
}

TEST(VizTopicStats, MedianOfTheLastWindowAndRateSinceTheLastSnapshot) {
  TopicStatsTracker dut({"a", "b"}, 0);
  // 300 samples, latency i ms: the window keeps the last 256 (44..299).
  for (int i = 0; i < 300; ++i) {
    dut.record("a", 1'000'000'000 + static_cast<std::int64_t>(i) * 1'000'000, 1'000'000'000);
  }
  dut.record("b", 5, 0);  // no source stamp: counted, no latency
  const json s = dut.snapshot(2'000'000'000);
  EXPECT_EQ(s["topics"][0]["received"], 300);
  EXPECT_DOUBLE_EQ(s["topics"][0]["rate_hz"].get<double>(), 150.0);
  EXPECT_DOUBLE_EQ(s["topics"][0]["latency_ms_p50"].get<double>(), 44.0 + 128.0);
  EXPECT_DOUBLE_EQ(s["topics"][0]["latency_ms_last"].get<double>(), 299.0);
  EXPECT_EQ(s["topics"][1]["received"], 1);
  EXPECT_DOUBLE_EQ(s["topics"][1]["latency_ms_p50"].get<double>(), 0.0);
  const json next = dut.snapshot(3'000'000'000);
  EXPECT_DOUBLE_EQ(next["topics"][0]["rate_hz"].get<double>(), 0.0);
  EXPECT_EQ(next["topics"][0]["received"], 300);
  EXPECT_THROW(dut.record("c", 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace vdr::viz
