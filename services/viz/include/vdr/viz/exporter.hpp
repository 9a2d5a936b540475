#pragma once
// From DDS samples to channel frames: converts each sample, keeps what the
// frames are assembled from (the latest hand and object transforms, the set
// of frames in contact), and publishes on the hub. Runs on the DDS threads;
// each call takes one short lock and never touches a socket.

#include <vdr/viz/hub.hpp>
#include <vdr/viz/scene_builder.hpp>
#include <vdr/viz/topic_stats.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>

namespace vdr::viz {

class Exporter {
 public:
  // `hub` (with channel_table()'s channels) and `scene` must outlive this.
  // `start_ns`: system clock, ns since the Unix epoch; the stamp of what is
  // published before any glove sample: the first /scene and /tf (supports,
  // objects at their start poses), latched for the first subscribers.
  Exporter(Hub& hub, const SceneBuilder& scene, std::int64_t start_ns);

  // `reception_ns`: when the sample arrived (the reader's clock), for the
  // topic statistics.
  void on_hand_command(const msg::HandCommand& s, std::int64_t reception_ns);
  // /tf (every link, and the objects and supports) and /vdr/hand_state.
  void on_hand_state(const msg::HandState& s, std::int64_t reception_ns);
  // /vdr/contact_set; /scene again when the set of frames in contact changed.
  void on_contact_set(const msg::ContactSet& s, std::int64_t reception_ns);
  void on_contact_forces(const msg::ContactForces& s, std::int64_t reception_ns);
  void on_grasp_status(const msg::GraspStatus& s, std::int64_t reception_ns);
  void on_grasp_event(const msg::GraspEvent& s, std::int64_t reception_ns);
  // /tf (the object in its parent frame) and /vdr/object_state.
  void on_object_state(const msg::ObjectState& s, std::int64_t reception_ns);
  // /vdr/topic_stats, stamped `now_ns`.
  void publish_topic_stats(std::int64_t now_ns);

  // Names in contact of the last ContactSet: hand links, and the objects
  // and supports touched (or touching).
  std::set<std::string> in_contact() const;

 private:
  void publish_tf(std::uint64_t stamp_ns);  // mutex_ held
  void saw_stamp(std::uint64_t stamp_ns);   // mutex_ held
  void publish_json(std::uint32_t channel, std::uint64_t stamp_ns, const nlohmann::json& payload);

  Hub& hub_;
  const SceneBuilder& scene_;
  TopicStatsTracker stats_;
  mutable std::mutex mutex_;  // guards everything below; taken before the hub's
  nlohmann::json hand_tf_;    // array: world -> link of the latest HandState
  std::map<std::string, nlohmann::json> object_tf_;  // by object: parent -> object, latest
  std::set<std::string> in_contact_;
  const std::uint64_t start_ns_;
  std::uint64_t latest_stamp_ns_{0};  // newest source stamp seen; 0 before the first
};

}  // namespace vdr::viz
