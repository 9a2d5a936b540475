#pragma once
// The recorder of one run: a DDS participant placed in the segment where the
// grasp service runs, so that it sees the virtual environment's truth
// undelayed, and the reduction of each sample to the plain records of
// metrics.hpp. Private to vdr-experiment.

#include <vdr/dds/dds.hpp>  // also declares the vdr::msg types
#include <vdr/experiment/metrics.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace vdr::experiment {

struct RecorderConfig {
  int domain{0};
  std::string segment;    // "ground" or "space": the grasp service's
  link::LinkConfig link;  // the run's link, as every service has it
  std::string object;     // the grasped object
  std::vector<std::string> fingertip_links;
};

class Recorder {
 public:
  explicit Recorder(const RecorderConfig& config);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Waits until every stage's writer (ContactSet, ContactForces, GraspStatus,
  // GraspEvent, ObjectState) has matched, polling `keep_waiting` (false: give
  // up). Returns the topics still unmatched (empty: all matched).
  std::vector<std::string> wait_for_writers(std::chrono::steady_clock::time_point deadline,
                                            const std::function<bool()>& keep_waiting);
  // Creates the HandCommand reader, which the glove counts among the readers
  // it waits for: the first command then goes out into a recorded loop.
  void open_command_gate();

  // What was recorded so far.
  RunRecording recording();
  std::size_t statuses() const;
  // When the first ContactSet with a fingertip on the object arrived here;
  // nullopt before.
  std::optional<std::chrono::steady_clock::time_point> first_contact_at() const;
  // When the first ATTACHED GraspEvent of the object arrived here; nullopt before.
  std::optional<std::chrono::steady_clock::time_point> first_attach_at() const;
  // Median latency of HandCommand at this participant (reception - source
  // stamp), s; NaN without commands.
  double median_command_latency_s();

 private:
  struct Readers;
  RecorderConfig config_;
  mutable std::mutex mutex_;  // guards the fields below
  RunRecording recording_;
  std::size_t statuses_{0};
  std::optional<std::chrono::steady_clock::time_point> first_contact_at_;
  std::optional<std::chrono::steady_clock::time_point> first_attach_at_;
  std::vector<double> command_latency_s_;
  std::unique_ptr<dds::Participant> participant_;  // non-null; outlives readers_
  std::unique_ptr<Readers> readers_;               // non-null
};

}  // namespace vdr::experiment
