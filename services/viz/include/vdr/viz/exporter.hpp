#pragma once
// From DDS samples to channel frames: converts each sample, keeps what the
// frames are assembled from (the latest hand and object transforms, the set
// of frames in contact), and publishes on the hub. Runs on the DDS threads;
// each call takes one short lock and never touches a socket.
//
// One grasp state at a time: a GraspStatus and the ObjectState of the same
// glove sample (header sequence number) are held until both have arrived,
// then published together — /vdr/grasp_state (both in one message),
// /vdr/grasp_status, /vdr/object_state and the object's /tf transform — so
// that no channel ever shows a status with another sample's parent frame.
// Until the first GraspStatus arrives (the grasp service's initial
// ObjectState, a viewer started after the run) an ObjectState is published
// alone, with "status": null. A pipeline started again while the viewer
// stays up (sequence numbers from 0 or 1 again, newer stamps) starts afresh.
//
// Frame timestamps (the message time of the Foxglove protocol) are the
// reception time of the sample, clamped so that they never decrease across
// everything this exporter publishes: on every channel, and on every
// connection, they never go backwards. The data keeps its own time: the
// transforms' and entities' `timestamp`s are the glove sample's source stamp.
//
// The robot across the link (RobotState, CommandAck of vdr-robot) goes to
// channels of its own, its frames under robot/: /robot/tf, the ghost's
// geometry on /robot/scene (once, with the first RobotState), /robot/state,
// /robot/command_ack, and /robot/predictive with the round trip, the last
// acknowledgement and the objects' divergence (PredictiveDisplay). The
// robot's data time is its measured_ns.

#include <vdr/viz/hub.hpp>
#include <vdr/viz/predictive.hpp>
#include <vdr/viz/scene_builder.hpp>
#include <vdr/viz/topic_stats.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>
#include <vdr_idl/robot.h>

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

  // `reception_ns`: when the sample arrived (system clock, ns since the Unix
  // epoch): the topic statistics, the round trips, and the frames' timestamps.
  // A command is only counted and remembered for the round trip.
  void on_hand_command(const msg::HandCommand& s, std::int64_t reception_ns);
  // /tf (every link, and the objects and supports) and /vdr/hand_state.
  void on_hand_state(const msg::HandState& s, std::int64_t reception_ns);
  // /vdr/contact_set; /scene again when the set of frames in contact changed.
  void on_contact_set(const msg::ContactSet& s, std::int64_t reception_ns);
  void on_contact_forces(const msg::ContactForces& s, std::int64_t reception_ns);
  void on_grasp_event(const msg::GraspEvent& s, std::int64_t reception_ns);
  // The grasp state: see above.
  void on_grasp_status(const msg::GraspStatus& s, std::int64_t reception_ns);
  void on_object_state(const msg::ObjectState& s, std::int64_t reception_ns);
  // /robot/tf, /robot/scene (the first time), /robot/state, /robot/predictive.
  void on_robot_state(const msg::RobotState& s, std::int64_t reception_ns);
  // /robot/command_ack; the acknowledgement /robot/predictive shows next.
  void on_command_ack(const msg::CommandAck& s, std::int64_t reception_ns);
  // /vdr/topic_stats, stamped `now_ns` (clamped like the rest).
  void publish_topic_stats(std::int64_t now_ns);

  // Names in contact of the last ContactSet: hand links, and the objects
  // and supports touched (or touching).
  std::set<std::string> in_contact() const;

 private:
  // The converted halves of a grasp state, waiting for each other.
  struct PendingStatus {
    nlohmann::json payload;  // /vdr/grasp_status
  };
  struct PendingObject {
    std::string object_id;
    std::uint64_t stamp_ns;    // the glove sample's source stamp (see on_object_state)
    nlohmann::json payload;    // /vdr/object_state
    nlohmann::json transform;  // parent -> object, stamped
  };

  // Everything below: mutex_ held.
  // The frame timestamp for a sample received at `reception_ns`.
  std::uint64_t frame_stamp(std::int64_t reception_ns);
  void publish_tf(std::uint64_t frame_ns, std::uint64_t data_ns);
  void saw_stamp(std::uint64_t stamp_ns);
  void publish_json(std::uint32_t channel, std::uint64_t frame_ns, const nlohmann::json& payload);
  // Forgets the states of a previous run of the pipeline (see the .cpp).
  void restart_if_new_run(std::uint64_t sequence, std::uint64_t source_stamp_ns);
  // Publishes the state of `sequence` when both halves are there.
  void try_pair(std::uint64_t sequence, std::uint64_t frame_ns);
  void publish_state(std::uint64_t sequence, const PendingStatus* status,
                     const PendingObject& object, std::uint64_t frame_ns);

  Hub& hub_;
  const SceneBuilder& scene_;
  TopicStatsTracker stats_;
  mutable std::mutex mutex_;  // guards everything below; taken before the hub's
  nlohmann::json hand_tf_;    // array: world -> link of the latest HandState
  std::map<std::string, nlohmann::json> object_tf_;  // by object: parent -> object, latest
  std::set<std::string> in_contact_;
  const std::uint64_t start_ns_;
  std::uint64_t latest_stamp_ns_{0};  // newest source stamp seen; 0 before the first
  std::uint64_t last_frame_ns_{0};    // the newest frame timestamp handed to the hub
  // By header sequence number, newer than state_sequence_; a few cycles at most.
  std::map<std::uint64_t, PendingStatus> pending_status_;
  std::map<std::uint64_t, PendingObject> pending_object_;
  std::uint64_t state_sequence_{0};         // of the last grasp state published; 0: none yet
  std::uint64_t state_source_stamp_ns_{0};  // its glove sample's source stamp
  bool status_seen_{false};                 // a GraspStatus arrived: from now on only pairs
  PredictiveDisplay predictive_;
  bool ghost_published_{false};  // /robot/scene went out (with the first RobotState)
};

}  // namespace vdr::viz
