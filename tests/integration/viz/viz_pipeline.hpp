#pragma once
// The grasp pipeline with the viewer, as real processes for the vdr-viz
// integration tests: vdr-launch runs deploy/deployments/viz.yaml (glove,
// kinematics, collision, force, grasp under lockstep QoS, and vdr-viz) on
// the test's DDS domain, while the test records every stage's output over
// DDS. The glove waits for a third HandCommand reader, the test's, created
// by release_glove() once the test's WebSocket clients are connected, so
// that the clients see the whole run.

#include "process.hpp"

#include <vdr/dds/dds.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace vdr::test {

// What the test's readers saw, filled by their callbacks.
struct PipelineRecording {
  std::mutex mutex;
  // HandState by source stamp: every link's pose (lockstep: every sample).
  std::map<std::uint64_t, msg::HandState> hand_states;
  std::vector<std::uint64_t> hand_sequences;     // in arrival order
  std::vector<double> hand_latency_ms;           // reception - glove source stamp
  std::vector<std::uint64_t> contact_sequences;  // ContactSet
  std::vector<std::uint64_t> force_sequences;    // ContactForces
  std::vector<std::uint64_t> status_sequences;   // GraspStatus
  std::map<std::uint64_t, msg::GraspStatus> statuses_by_sequence;
  std::map<std::uint64_t, msg::ObjectState>
      objects;  // by source stamp (keep last 1: may miss some)

  std::size_t statuses() {
    std::lock_guard<std::mutex> lock(mutex);
    return status_sequences.size();
  }
  std::size_t hands() {
    std::lock_guard<std::mutex> lock(mutex);
    return hand_sequences.size();
  }
};

class VizPipeline {
 public:
  // `extra_viz_args` are appended to vdr-viz's arguments (its --port is 0).
  VizPipeline(int domain, const std::string& name, std::vector<std::string> extra_viz_args = {});
  // Stops whatever still runs; keeps the test's folder when the test failed.
  ~VizPipeline();
  VizPipeline(const VizPipeline&) = delete;
  VizPipeline& operator=(const VizPipeline&) = delete;

  // Starts the deployment, waits for every stage's writer and for vdr-viz's
  // port. Reports fatal gtest failures; check HasFatalFailure() after it.
  void start();
  std::uint16_t viz_port() const { return viz_port_; }
  const std::string& dir() const { return dir_; }

  // The test's HandCommand reader: the glove starts publishing.
  void release_glove();
  // Waits for the glove's summary and for every stage to have handled every
  // sample. Fatal gtest failures as start().
  void wait_until_done();
  // Stops the deployment (SIGTERM) and checks that every service ended
  // cleanly and left nothing in /dev/shm. Fatal gtest failures as start().
  void stop();
  // wait_until_done(), then stop().
  void finish();

  std::uint64_t published() const { return published_; }
  PipelineRecording& recording() { return rec_; }
  std::string log(const std::string& service) const;

 private:
  int domain_;
  std::string dir_;
  std::vector<std::string> shm_before_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Participant> state_participant_;
  PipelineRecording rec_;
  std::unique_ptr<dds::Reader<msg::HandState>> hand_;
  std::unique_ptr<dds::Reader<msg::ContactSet>> contacts_;
  std::unique_ptr<dds::Reader<msg::ContactForces>> forces_;
  std::unique_ptr<dds::Reader<msg::GraspStatus>> statuses_;
  std::unique_ptr<dds::Reader<msg::ObjectState>> objects_;
  std::unique_ptr<dds::Reader<msg::HandCommand>> commands_;
  std::unique_ptr<Process> launcher_;
  std::uint16_t viz_port_{0};
  std::uint64_t published_{0};
  bool finished_{false};
};

// Every element of `sequences` is 1, 2, ..., `published`, in that order.
// Empty when so, else what is wrong.
std::string check_complete(const std::vector<std::uint64_t>& sequences, std::uint64_t published);

// Median of `values` (0 when empty).
double median(std::vector<double> values);

std::string read_text_file(const std::string& path);

}  // namespace vdr::test
