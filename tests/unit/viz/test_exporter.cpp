// From samples to frames: /tf holds every link, the objects in their parent
// frames and the supports; /scene comes again only when the set of frames in
// contact changes; events queue; topic statistics count and time samples.

#include <vdr/viz/channels.hpp>
#include <vdr/viz/exporter.hpp>
#include <vdr/viz/topic_stats.hpp>

#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/topics/topics.hpp>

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
  dut.on_hand_state(hand_state(7, 5'000'000'000ull), kStart + 9);
  auto frames = round();
  ASSERT_EQ(frames.count(kTfChannel), 1u);
  const auto& [stamp, payload] = frames.find(kTfChannel)->second;
  EXPECT_EQ(stamp, static_cast<std::uint64_t>(kStart + 9)) << "the frame is stamped on reception";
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

msg::ObjectState object_state(std::uint64_t sequence, std::uint64_t stamp, bool attached) {
  msg::ObjectState o;
  o.header(header(sequence, stamp));
  o.object_id("cylinder");
  o.parent_frame(attached ? "palm" : "world");
  o.attached(attached);
  o.T_parent_object(attached ? pose_at(0.05, 0.0, -0.04) : pose_at(0.0, 0.0, 0.06));
  o.T_world_object(pose_at(0.0, 0.0, attached ? 0.2 : 0.06));
  return o;
}

msg::GraspStatus grasp_status(std::uint64_t sequence, std::uint64_t stamp, bool attached) {
  msg::GraspStatus s;
  s.header(header(sequence, stamp));
  s.object("cylinder");
  s.attached(attached);
  s.parent_frame(attached ? "palm" : "world");
  s.segment(attached ? msg::SEGMENT_TRANSLATE : msg::SEGMENT_GRASP);
  return s;
}

TEST_F(VizExporter, AHeldObjectHangsFromThePalmWithTheLatestHand) {
  round();
  dut.on_hand_state(hand_state(1, 10), 0);
  dut.on_object_state(object_state(1, 10, true), 0);
  dut.on_grasp_status(grasp_status(1, 10, true), 0);
  auto frames = round();
  // Coalesced: the newest /tf (from the grasp state) holds the hand as well.
  ASSERT_EQ(frames.count(kTfChannel), 1u);
  const auto tf = transforms_by_child(frames.find(kTfChannel)->second.second);
  EXPECT_EQ(tf.size(), hand.links().size() + 2);
  EXPECT_EQ(tf.at("cylinder")["parent_frame_id"], "palm");
  EXPECT_EQ(tf.at("cylinder")["translation"], (json{{"x", 0.05}, {"y", 0.0}, {"z", -0.04}}));
  EXPECT_EQ(tf.at("palm")["translation"]["y"], 1.0);
  ASSERT_EQ(frames.count(kObjectStateChannel), 1u);
  EXPECT_EQ(frames.find(kObjectStateChannel)->second.second["parent_frame"], "palm");
}

// Status, parent frame, attached flag and object pose shown together come
// from one glove sample: the halves wait for each other, in either order.
TEST_F(VizExporter, StatusAndObjectStateArePublishedTogetherOnlyFromTheSameSample) {
  round();
  // ObjectState 1 then GraspStatus 1 (the grasp service's order). Before any
  // status the object alone is the state; then the pair replaces it.
  dut.on_object_state(object_state(1, 10, false), 100);
  auto frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  EXPECT_TRUE(frames.find(kGraspStateChannel)->second.second["status"].is_null());
  dut.on_grasp_status(grasp_status(1, 10, false), 101);
  frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  json state = frames.find(kGraspStateChannel)->second.second;
  EXPECT_EQ(state["sequence"], 1);
  EXPECT_EQ(state["status"]["sequence"], 1);
  EXPECT_EQ(state["object"]["parent_frame"], "world");
  EXPECT_EQ(frames.count(kGraspStatusChannel), 1u);
  EXPECT_EQ(frames.count(kObjectStateChannel), 1u);

  // From now on only pairs. The status of sample 2 comes first, then its
  // object state; an object state of sample 3 whose status is lost never
  // shows up.
  dut.on_grasp_status(grasp_status(2, 20, true), 102);
  EXPECT_EQ(round().size(), 0u) << "half a state is not shown";
  dut.on_object_state(object_state(3, 30, true), 103);
  EXPECT_EQ(round().size(), 0u);
  dut.on_object_state(object_state(2, 20, true), 104);
  frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  state = frames.find(kGraspStateChannel)->second.second;
  EXPECT_EQ(state["sequence"], 2);
  EXPECT_EQ(state["status"]["attached"], true);
  EXPECT_EQ(state["status"]["parent_frame"], "palm");
  EXPECT_EQ(state["object"]["attached"], true);
  EXPECT_EQ(state["object"]["parent_frame"], "palm");
  EXPECT_EQ(state["transform"]["parent_frame_id"], "palm");
  EXPECT_EQ(state["transform"]["timestamp"], (json{{"sec", 0}, {"nsec", 20}}));
  const auto tf = transforms_by_child(frames.find(kTfChannel)->second.second);
  EXPECT_EQ(tf.at("cylinder"), state["transform"]);
  EXPECT_EQ(frames.find(kGraspStatusChannel)->second.second["parent_frame"], "palm");
  EXPECT_EQ(frames.find(kObjectStateChannel)->second.second["parent_frame"], "palm");

  // Sample 4 pairs; the late status of 3 (older than the state shown) is ignored.
  dut.on_object_state(object_state(4, 40, false), 105);
  dut.on_grasp_status(grasp_status(4, 40, false), 106);
  dut.on_grasp_status(grasp_status(3, 30, true), 107);
  frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  EXPECT_EQ(frames.find(kGraspStateChannel)->second.second["sequence"], 4);
  EXPECT_EQ(frames.find(kGraspStatusChannel)->second.second["sequence"], 4);
  EXPECT_EQ(
      transforms_by_child(frames.find(kTfChannel)->second.second).at("cylinder")["parent_frame_id"],
      "world");
}

TEST_F(VizExporter, BeforeAnyStatusTheObjectStateAloneIsTheState) {
  round();
  dut.on_hand_state(hand_state(3, 30), 0);
  msg::ObjectState o = object_state(0, 0, false);  // the grasp service's first: no sample
  dut.on_object_state(o, 0);
  auto frames = round();
  const auto& [stamp, payload] = frames.find(kTfChannel)->second;
  EXPECT_EQ(transforms_by_child(payload).at("cylinder")["timestamp"],
            (json{{"sec", 0}, {"nsec", 30}}))
      << "stamped like the newest sample seen";
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  const json& state = frames.find(kGraspStateChannel)->second.second;
  EXPECT_TRUE(state["status"].is_null());
  EXPECT_EQ(state["object"]["parent_frame"], "world");
  EXPECT_EQ(frames.count(kGraspStatusChannel), 0u);
}

// The viewer stays up across runs: a new grasp service (first state with
// sequence 0) or newer glove samples with lower sequence numbers start afresh.
TEST_F(VizExporter, APipelineStartedAgainIsShownFromItsFirstState) {
  round();
  for (std::uint64_t i = 1; i <= 50; ++i) {
    dut.on_object_state(object_state(i, i * 10, i > 20), 0);
    dut.on_grasp_status(grasp_status(i, i * 10, i > 20), 0);
  }
  EXPECT_EQ(round().find(kGraspStateChannel)->second.second["sequence"], 50);
  // A new run without its initial state (a viewer that missed it): newer stamps.
  dut.on_object_state(object_state(1, 10'000, false), 0);
  dut.on_grasp_status(grasp_status(1, 10'000, false), 0);
  auto frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  EXPECT_EQ(frames.find(kGraspStateChannel)->second.second["sequence"], 1);
  EXPECT_EQ(frames.find(kGraspStateChannel)->second.second["object"]["attached"], false);
  // And one with it.
  dut.on_object_state(object_state(2, 10'010, true), 0);
  dut.on_grasp_status(grasp_status(2, 10'010, true), 0);
  round();
  dut.on_object_state(object_state(0, 0, false), 0);
  frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  EXPECT_TRUE(frames.find(kGraspStateChannel)->second.second["status"].is_null());
  dut.on_object_state(object_state(1, 20'000, false), 0);
  dut.on_grasp_status(grasp_status(1, 20'000, false), 0);
  frames = round();
  ASSERT_EQ(frames.count(kGraspStateChannel), 1u);
  EXPECT_EQ(frames.find(kGraspStateChannel)->second.second["status"]["sequence"], 1);
}

// The message time is the reception time, never decreasing on any channel
// whatever the order and the stamps of the samples.
TEST_F(VizExporter, FrameTimestampsNeverGoBack) {
  round();
  std::map<std::uint32_t, std::uint64_t> last;
  std::uint64_t last_any = 0;
  const auto check = [&] {
    std::vector<OutgoingFrame> frames;
    hub.take_round(client, frames);
    for (const auto& f : frames) {
      EXPECT_GE(f.timestamp_ns, last[f.channel_id]) << "channel " << f.channel_id;
      EXPECT_GE(f.timestamp_ns, last_any) << "channel " << f.channel_id << " behind another";
      last[f.channel_id] = f.timestamp_ns;
      last_any = f.timestamp_ns;
    }
  };
  // Source stamps jump back and forth; receptions are out of order, and the
  // topic statistics come on the system clock in between.
  const std::int64_t t = kStart + 1'000'000'000;
  dut.on_hand_state(hand_state(2, 200), t + 50);
  check();
  dut.on_hand_state(hand_state(1, 100), t + 40);  // received "earlier" on another thread
  check();
  dut.on_object_state(object_state(1, 100, false), t + 30);
  dut.on_grasp_status(grasp_status(1, 100, false), t + 60);
  check();
  dut.publish_topic_stats(t + 1'000);
  check();
  dut.on_hand_state(hand_state(3, 300), t + 70);
  check();
  const std::uint64_t stats_stamp = last.at(kTopicStatsChannel);
  EXPECT_EQ(last.at(kTfChannel), stats_stamp) << "clamped to the newest frame";
  dut.on_hand_state(hand_state(4, 400), t + 2'000);
  check();
  EXPECT_EQ(last.at(kTfChannel), static_cast<std::uint64_t>(t + 2'000));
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
  dut.on_contact_set(c, kStart + 5);
  frames = round();
  ASSERT_EQ(frames.count(kSceneChannel), 1u);
  // Message time: the reception; the entities keep the sample's own time.
  EXPECT_EQ(frames.find(kSceneChannel)->second.first, static_cast<std::uint64_t>(kStart + 5));
  EXPECT_EQ(frames.find(kSceneChannel)->second.second["entities"][0]["timestamp"],
            (json{{"sec", 0}, {"nsec", 300}}));
  EXPECT_TRUE(dut.in_contact().empty());
}

TEST_F(VizExporter, EventsQueueWhileStatusesCoalesce) {
  round();
  for (std::uint64_t i = 1; i <= 3; ++i) {
    msg::GraspEvent e;
    e.header(header(i, i));
    e.kind(msg::EVENT_SEGMENT_CHANGED);
    dut.on_grasp_event(e, 0);
    dut.on_object_state(object_state(i, i, false), 0);
    dut.on_grasp_status(grasp_status(i, i, false), 0);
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
  ASSERT_EQ(topics.size(), vdr::topics::kAll.size());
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
