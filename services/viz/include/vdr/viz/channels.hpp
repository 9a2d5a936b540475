#pragma once
// The fifteen channels vdr-viz advertises (docs/viz.md): ids, topics, schema
// names and JSON Schemas, and how each one queues.

#include <vdr/viz/hub.hpp>

#include <cstdint>
#include <vector>

namespace vdr::viz {

// Channel ids, fixed so that logs and tests can name them.
enum ChannelId : std::uint32_t {
  kTfChannel = 1,             // /tf                  foxglove.FrameTransforms
  kSceneChannel = 2,          // /scene               foxglove.SceneUpdate
  kHandStateChannel = 3,      // /vdr/hand_state      vdr.HandState
  kContactSetChannel = 4,     // /vdr/contact_set     vdr.ContactSet
  kContactForcesChannel = 5,  // /vdr/contact_forces  vdr.ContactForces
  kGraspStatusChannel = 6,    // /vdr/grasp_status    vdr.GraspStatus
  kGraspEventChannel = 7,     // /vdr/grasp_event     vdr.GraspEvent (queued, never coalesced)
  kObjectStateChannel = 8,    // /vdr/object_state    vdr.ObjectState
  kTopicStatsChannel = 9,     // /vdr/topic_stats     vdr.TopicStats
  kGraspStateChannel = 10,    // /vdr/grasp_state     vdr.GraspState (status + object, one sample)
  // The robot across the link (vdr-robot's RobotState and CommandAck), its
  // frames under robot/ (docs/viz.md, "Predictive display").
  kRobotTfChannel = 11,     // /robot/tf           foxglove.FrameTransforms
  kRobotSceneChannel = 12,  // /robot/scene        foxglove.SceneUpdate (the ghost)
  kRobotStateChannel = 13,  // /robot/state        vdr.RobotState
  kCommandAckChannel = 14,  // /robot/command_ack  vdr.CommandAck
  kPredictiveChannel = 15,  // /robot/predictive   vdr.PredictiveDisplay
};

// Every channel, in id order. Events queue; every other channel coalesces
// and is latched (a new subscriber gets its last frame at once: the current
// state of the scene, the hand and the grasp).
std::vector<HubChannel> channel_table();

}  // namespace vdr::viz
