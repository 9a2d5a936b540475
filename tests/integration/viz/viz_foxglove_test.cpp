// vdr-viz through a real Foxglove client: the grasp pipeline runs as
// separate processes (deploy/deployments/viz.yaml), vdr-viz exports it, and
// foxglove_client.mjs (Node.js, @foxglove/ws-protocol's FoxgloveClient over
// `ws`) subscribes to every channel and checks the protocol, the scene and
// the channels itself. This test then compares every FrameTransforms the
// client decoded with the pipeline's own samples, read here over DDS: each
// hand link's pose equals that link's pose in the HandState of the same
// glove sample, and the cylinder hangs from the frame the ObjectState of
// that sample names, at its T_parent_object; every /vdr/grasp_state holds the
// GraspStatus the grasp service published for its sample, and that sample's
// ObjectState. vdr-viz runs with a token (--token-file), which the client
// gives in its URL (?token=), as Foxglove Studio would.

#include "viz_pipeline.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

namespace vdr {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

const std::string kTestDir = std::string(VDR_SOURCE_DIR) + "/tests/integration/viz";

std::uint64_t stamp_of(const json& t) {
  return t["sec"].get<std::uint64_t>() * 1'000'000'000ULL + t["nsec"].get<std::uint64_t>();
}

bool same_pose(const json& t, const msg::Pose& p) {
  const json& tr = t["translation"];
  const json& r = t["rotation"];
  return tr["x"] == p.position_m().x() && tr["y"] == p.position_m().y() &&
         tr["z"] == p.position_m().z() && r["x"] == p.orientation().x() &&
         r["y"] == p.orientation().y() && r["z"] == p.orientation().z() &&
         r["w"] == p.orientation().w();
}

TEST(VizFoxglove, FrameTransformsMatchThePipelinesHandStates) {
  namespace fs = std::filesystem;
  ASSERT_TRUE(fs::exists(kTestDir + "/node_modules/@foxglove/ws-protocol/package.json") &&
              fs::exists(kTestDir + "/node_modules/@foxglove/schemas/package.json") &&
              fs::exists(kTestDir + "/node_modules/ws/package.json"))
      << "the Node.js packages of this test are not installed: run `npm ci --prefix "
         "tests/integration/viz` in the source tree";
  ASSERT_TRUE(fs::exists(VDR_NODE)) << "Node.js (node) was not found when configuring; install "
                                       "nodejs and configure again";

  const std::string token = "7c1e5b9a0d2f4e68b3a9c1d7e5f20b84";
  const std::string token_dir = test::make_temp_dir("vdr-viz-foxglove-token");
  std::ofstream(token_dir + "/token") << token << "\n";
  fs::permissions(token_dir + "/token", fs::perms::owner_read | fs::perms::owner_write);
  test::VizPipeline pipeline(VDR_TEST_DOMAIN, "vdr-viz-foxglove-test",
                             {"--token-file", token_dir + "/token"});
  SCOPED_TRACE("logs in " + pipeline.dir());
  ASSERT_NO_FATAL_FAILURE(pipeline.start());

  const std::string out_path = pipeline.dir() + "/client.json";
  test::Process client(
      {VDR_NODE, kTestDir + "/foxglove_client.mjs", "--url",
       "ws://127.0.0.1:" + std::to_string(pipeline.viz_port()) + "/?token=" + token, "--out",
       out_path, "--quiet-s", "3", "--max-s", "120"},
      pipeline.dir() + "/client.log");
  const auto subscribed_deadline = std::chrono::steady_clock::now() + 30s;
  while (client.log().find("subscribed to 15 channels") == std::string::npos &&
         std::chrono::steady_clock::now() < subscribed_deadline && client.running()) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_NE(client.log().find("subscribed to 15 channels"), std::string::npos) << client.log();

  pipeline.release_glove();
  // The client ends by itself once /tf is quiet after the run.
  const auto client_status = client.wait(150s);
  ASSERT_NO_FATAL_FAILURE(pipeline.finish());
  ASSERT_TRUE(client_status.has_value()) << "the Foxglove client did not end:\n" << client.log();
  std::cout << client.log();
  EXPECT_EQ(*client_status, 0) << client.log();
  const std::string report = test::read_text_file(out_path);
  ASSERT_FALSE(report.empty()) << client.log();
  const json received = json::parse(report);

  // Nothing is lost or reordered upstream for a viewer.
  auto& rec = pipeline.recording();
  EXPECT_EQ(test::check_complete(rec.hand_sequences, pipeline.published()), "");

  std::set<std::string> hand_links;
  for (const auto& l : rec.hand_states.begin()->second.links())
    hand_links.insert(l.link().to_string());
  ASSERT_EQ(hand_links.size(), 26u);

  std::size_t with_hand = 0, links_checked = 0, objects_checked = 0, held = 0;
  std::uint64_t previous_stamp = 0;
  for (const auto& message : received["tf"]) {
    const std::uint64_t message_stamp = std::stoull(message["timestamp"].get<std::string>());
    std::map<std::string, json> by_child;
    for (const auto& t : message["transforms"]) {
      EXPECT_TRUE(by_child.emplace(t["child_frame_id"].get<std::string>(), t).second)
          << "frame twice: " << t["child_frame_id"];
    }
    ASSERT_EQ(by_child.count("table"), 1u);
    EXPECT_EQ(by_child["table"]["parent_frame_id"], "world");
    ASSERT_EQ(by_child.count("cylinder"), 1u);
    std::size_t links = 0;
    for (const auto& name : hand_links) links += by_child.count(name);
    if (links == 0) continue;  // before the first HandState: objects and supports only
    ASSERT_EQ(links, hand_links.size()) << "a /tf message with some of the links";
    ++with_hand;
    // Every link carries the stamp of one HandState, and its pose.
    const std::uint64_t hand_stamp = stamp_of(by_child["palm"]["timestamp"]);
    EXPECT_GE(hand_stamp, previous_stamp) << "/tf went back in time";
    previous_stamp = hand_stamp;
    const auto state = rec.hand_states.find(hand_stamp);
    ASSERT_NE(state, rec.hand_states.end()) << "no HandState with the stamp " << hand_stamp;
    for (const auto& l : state->second.links()) {
      const json& t = by_child.at(l.link().to_string());
      EXPECT_EQ(t["parent_frame_id"], "world");
      EXPECT_EQ(stamp_of(t["timestamp"]), hand_stamp);
      EXPECT_TRUE(same_pose(t, l.T_world_link()))
          << l.link().to_string() << " at " << hand_stamp << ": " << t.dump();
      ++links_checked;
    }
    // The cylinder in its parent frame, as the grasp service placed it.
    const json& cylinder = by_child["cylinder"];
    const std::uint64_t object_stamp = stamp_of(cylinder["timestamp"]);
    // Message time: when vdr-viz received the sample, after the glove took it.
    EXPECT_GE(message_stamp, hand_stamp);
    EXPECT_GE(message_stamp, object_stamp);
    if (cylinder["parent_frame_id"] == "palm") ++held;
    const auto object = rec.objects.find(object_stamp);
    if (object != rec.objects.end()) {
      EXPECT_EQ(cylinder["parent_frame_id"], object->second.parent_frame().to_string())
          << object_stamp;
      EXPECT_TRUE(same_pose(cylinder, object->second.T_parent_object()))
          << "cylinder at " << object_stamp << ": " << cylinder.dump();
      ++objects_checked;
    }
  }
  std::cout << "/tf messages with the hand: " << with_hand << " of " << received["tf"].size()
            << ", link poses compared: " << links_checked
            << ", object poses compared: " << objects_checked << ", held by the palm in " << held
            << "\n";
  // Each grasp state the client got is the grasp service's own: the status of
  // its sample as published, with that sample's object state.
  std::size_t states_checked = 0, objects_in_states = 0, attached_states = 0;
  for (const auto& state : received["grasp_states"]) {
    if (state["status"].is_null()) continue;  // the initial object state, before any status
    const std::uint64_t sequence = state["sequence"].get<std::uint64_t>();
    const auto status = rec.statuses_by_sequence.find(sequence);
    ASSERT_NE(status, rec.statuses_by_sequence.end()) << "no GraspStatus " << sequence;
    EXPECT_EQ(state["status"]["attached"], status->second.attached()) << sequence;
    EXPECT_EQ(state["status"]["parent_frame"], status->second.parent_frame().to_string())
        << sequence;
    EXPECT_EQ(state["object"]["parent_frame"], status->second.parent_frame().to_string())
        << sequence;
    EXPECT_EQ(state["object"]["attached"], status->second.attached()) << sequence;
    const auto object = rec.objects.find(stamp_of(state["transform"]["timestamp"]));
    if (object != rec.objects.end()) {
      EXPECT_EQ(object->second.header().sequence_number(), sequence);
      EXPECT_EQ(state["object"]["parent_frame"], object->second.parent_frame().to_string());
      EXPECT_TRUE(same_pose(state["transform"], object->second.T_parent_object())) << sequence;
      ++objects_in_states;
    }
    attached_states += state["object"]["attached"].get<bool>() ? 1 : 0;
    ++states_checked;
  }
  std::cout << "grasp states compared with the grasp service's samples: " << states_checked << " ("
            << attached_states << " attached), with their ObjectState: " << objects_in_states
            << "\n";
  EXPECT_GT(states_checked, 100u);
  EXPECT_GT(attached_states, 20u);
  EXPECT_GT(objects_in_states, 50u);
  // The run lasts 13 s at 100 Hz; the client gets at most 60 rounds a second.
  EXPECT_GT(with_hand, 100u);
  EXPECT_LE(with_hand, pipeline.published());
  EXPECT_GT(objects_checked, 50u);
  EXPECT_GT(held, 20u) << "the cylinder never hung from the palm";
  // The scene at subscription: every link with a shape, the cylinder and the table.
  EXPECT_GT(received["first_scene_entities"].get<int>(), 2);
  std::set<std::string> red;
  for (const auto& l : received["red_links"]) red.insert(l.get<std::string>());
  for (const char* tip : {"thumb_tip", "index_tip", "middle_tip"}) {
    EXPECT_EQ(red.count(tip), 1u) << tip << " never turned red";
  }
}

}  // namespace
}  // namespace vdr
