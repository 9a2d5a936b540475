#pragma once
// A scripted grasp task: the paper's six segments (move, approach, grasp,
// translate, place, release), each a smooth motion of the wrist and of the
// hand closure towards a target.

#include <vdr/core/segment.hpp>
#include <vdr/glove/profile.hpp>
#include <vdr/glove/source.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace vdr::glove {

// The state at the end of a segment (and of the initial state).
struct ScenarioState {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};             // wrist, world frame
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  // wrist, unit
  double closure{0.0};                                             // commanded closure, 0..1
  std::vector<double> joint_closure;  // per ScenarioSource::joints(), 0..1
};

struct ScenarioSegment {
  core::Segment segment{core::Segment::kIdle};
  double start_s{0.0};     // source time at which the segment begins
  double duration_s{0.0};  // > 0
  ScenarioState end;       // reached exactly at start_s + duration_s
};

// YAML format (docs/glove.md): `profile:` (optional), `hand: {open: {joint:
// rad}, closed: {joint: rad}}`, `initial: {wrist: {position_m, rpy_rad},
// closure}`, `segments:` a list of {segment, duration_s, wrist (optional),
// closure (optional), closure_by_joint_prefix (optional)}. A joint's position
// is open + c * (closed - open) where c is its closure; c follows the
// segment's closure unless a closure_by_joint_prefix entry (longest matching
// prefix) names the joint.
class ScenarioSource final : public Source {
 public:
  // Throws GloveError naming the file, line and key: unknown key, unknown
  // segment, duration not > 0, closure outside [0, 1], open/closed joint sets
  // that differ, a prefix that matches no joint, malformed YAML.
  static ScenarioSource from_yaml_file(const std::string& path);
  static ScenarioSource from_yaml_string(const std::string& yaml, const std::string& source_name);

  // State at t_s, clamped into [0, duration_s()]. segment is the segment
  // whose [start_s, start_s + duration_s) contains t_s (the last one from its
  // start on), closure the commanded closure.
  std::optional<GloveSample> sample_at(double t_s) override;
  double duration_s() const override { return duration_s_; }
  // A scenario has no inputs to reject: always zero.
  const RejectCounts& rejects() const override { return rejects_; }
  std::string describe() const override;

  const std::vector<std::string>& joints() const { return joints_; }
  const std::vector<ScenarioSegment>& segments() const { return segments_; }
  const ScenarioState& initial() const { return initial_; }
  Profile profile() const { return profile_; }
  // Index into segments() of the segment active at t_s (clamped like sample_at).
  std::size_t segment_index_at(double t_s) const;

 private:
  ScenarioSource() = default;

  std::string source_;
  Profile profile_{Profile::kMinimumJerk};
  std::vector<std::string> joints_;  // from hand.open, file order
  std::vector<double> open_rad_;     // per joints_
  std::vector<double> closed_rad_;   // per joints_
  ScenarioState initial_;
  std::vector<ScenarioSegment> segments_;  // non-empty, contiguous in time from 0
  double duration_s_{0.0};                 // sum of segment durations, > 0
  RejectCounts rejects_;                   // stays zero
};

}  // namespace vdr::glove
