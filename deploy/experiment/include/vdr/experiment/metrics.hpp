#pragma once
// What one run of the space-link experiment recorded (in plain types, no DDS)
// and the figures computed from it: force and penetration overshoot, time to
// a stable grasp, success, spurious grasp transitions. docs/experiments.md
// defines each.

#include <vdr/core/segment.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace vdr::experiment {

// One ContactForces sample: the fingertip contact force of one glove sample.
struct ForceRecord {
  std::uint64_t sequence{0};      // glove sample it derives from
  std::int64_t stamp_ns{0};       // that sample's source stamp, ns since the Unix epoch
  double fingertip_force_n{0.0};  // sum of the normal forces of the fingertips on the object, N
};

struct TipDepth {
  std::string link;     // a fingertip link
  double depth_m{0.0};  // its overlap with the object, m (the deepest, if it has several contacts)
};

// One ContactSet sample, reduced to the fingertips on the object.
struct ContactRecord {
  std::uint64_t sequence{0};
  std::int64_t stamp_ns{0};
  std::vector<TipDepth> tips;  // the fingertips touching the object, each once
  double max_depth_m() const;  // deepest of them, m; 0 when none
};

using core::EventKind;

struct EventRecord {
  std::uint64_t sequence{0};
  std::int64_t stamp_ns{0};
  EventKind kind{EventKind::kSegmentChanged};
  std::uint64_t event_number{0};  // 1, 2, 3, ... per object over the run (GraspEvent)
};

// The GraspEvents' numbers against 1, 2, 3, ...: a restarted grasp service
// continues the count, so a lost event is a gap and one published twice a
// duplicate (docs/grasp.md, "Surviving a restart").
struct EventSequence {
  std::size_t events{0};      // received
  std::uint64_t last{0};      // highest number received; 0: none
  std::size_t missing{0};     // numbers in 1..last never received
  std::size_t duplicates{0};  // receptions of a number received before
  std::size_t unnumbered{0};  // numbered 0 (the count starts at 1)
  bool ok() const { return missing == 0 && duplicates == 0 && unnumbered == 0; }
  // "1..8 ok", "1..9: 1 missing, 2 duplicates", "none".
  std::string describe() const;
};
EventSequence check_event_sequence(const std::vector<EventRecord>& events);

struct ObjectRecord {
  std::uint64_t sequence{0};                            // 0: the grasp service's initial state
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};  // T_world_object's origin
  std::string parent_frame;                             // "world" or a hand link
  bool attached{false};
  bool resting{false};
};

struct RunRecording {
  std::vector<ForceRecord> forces;      // in arrival order
  std::vector<ContactRecord> contacts;  // in arrival order
  std::vector<EventRecord> events;      // in arrival order
  std::vector<ObjectRecord> objects;    // in arrival order (the initial state first, normally)
};

// What the operator was told to do, from its parameter file.
struct RunTask {
  double target_force_n{0.0};  // the operator's target fingertip force, N
  // Where the object should end, relative to where it started: the carry
  // (the lift and the place cancel), world frame, m.
  Eigen::Vector3d commanded_displacement_m{Eigen::Vector3d::Zero()};
  // Largest distance between the displacement reached and the commanded one, m.
  double displacement_tolerance_m{0.002};
};

// Every figure is NaN when the run gives no value for it (e.g. no attach).
struct RunMetrics {
  // Largest fingertip force of the run, and that minus the target, N.
  double peak_force_n{0.0};
  double force_overshoot_n{0.0};
  // Deepest fingertip overlap of the run, m.
  double max_depth_m{0.0};
  // The deepest overlap in the ContactSet of the first sample whose force
  // reached the target, m.
  double depth_at_target_m{0.0};
  // How much deeper a fingertip went after the force first reached the
  // target: over the fingertips, the largest of (its deepest overlap after
  // that sample - its overlap at that sample, 0 if it was not touching), m.
  double penetration_overshoot_m{0.0};
  // First fingertip contact -> first ATTACHED event, on the glove samples'
  // source stamps, s.
  double time_to_stable_s{0.0};
  // Source stamp of the first ContactSet with a fingertip on the object.
  std::optional<std::int64_t> first_contact_stamp_ns;
  int attach_count{0};
  int detach_count{0};
  // Attach and detach events beyond the one pair.
  int spurious_transitions{0};
  EventSequence event_sequence;
  // Final object state against its initial state.
  bool object_resting{false};
  bool object_under_world{false};
  Eigen::Vector3d displacement_m{
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  double displacement_error_m{0.0};  // |displacement - commanded|
  // Resting under the world, displaced as commanded within the tolerance,
  // attached exactly once.
  bool success{false};
  std::string failure;  // why not success; empty on success
};

// Throws std::invalid_argument for a non-finite or non-positive target or a
// negative tolerance.
RunMetrics compute_metrics(const RunRecording& recording, const RunTask& task);

}  // namespace vdr::experiment
