#include <vdr/glove/scenario_source.hpp>

#include <vdr/glove/error.hpp>

#include "pose.hpp"
#include "scenario_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vdr::glove {
namespace {

constexpr const char* kSegmentNames = "move, approach, grasp, translate, place, release";

}  // namespace

ScenarioSource ScenarioSource::from_yaml_file(const std::string& path) {
  return from_yaml_string(yaml::read_file(path, detail::kRaise), path);
}

ScenarioSource ScenarioSource::from_yaml_string(const std::string& yaml,
                                                const std::string& source_name) {
  const auto [r, root] = yaml::parse_document(yaml, source_name, detail::kRaise);
  r.check_keys(root, "", {"profile", "hand", "initial", "segments"});

  ScenarioSource dut;
  dut.source_ = source_name;
  dut.profile_ = detail::read_profile(r, root, dut.profile_);
  detail::read_hand_poses(r, root, dut.joints_, dut.open_rad_, dut.closed_rad_);

  // Initial state.
  dut.initial_.closure =
      detail::read_initial(r, root, dut.initial_.position_m, dut.initial_.orientation);
  dut.initial_.joint_closure.assign(dut.joints_.size(), dut.initial_.closure);

  // Segments.
  const YAML::Node list = r.require(root, "", "segments");
  r.require_sequence(list, "segments");
  if (list.size() == 0) r.fail(list, "segments", "at least one segment is required");
  const ScenarioState* previous = &dut.initial_;
  double start_s = 0.0;
  dut.segments_.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string path = yaml::index_path("segments", i);
    r.check_keys(item, path,
                 {"segment", "duration_s", "wrist", "closure", "closure_by_joint_prefix"});
    ScenarioSegment seg;
    const YAML::Node name_node = r.require(item, path, "segment");
    const std::string name = r.text(name_node, path + ".segment");
    const auto segment = core::segment_from_string(name);
    if (!segment || *segment == core::Segment::kIdle) {
      r.fail(name_node, path + ".segment",
             "unknown segment '" + name + "' (expected one of " + kSegmentNames + ")");
    }
    seg.segment = *segment;
    const YAML::Node duration_node = r.require(item, path, "duration_s");
    seg.duration_s = detail::read_duration(r, duration_node, path + ".duration_s", "duration");
    if (start_s + seg.duration_s > detail::max_duration_s()) {
      std::ostringstream problem;
      problem << "the segments up to this one last " << start_s + seg.duration_s << " s, beyond "
              << detail::max_duration_s() << " s, the longest a scripted source may last";
      r.fail(duration_node, path + ".duration_s", problem.str());
    }
    seg.start_s = start_s;

    seg.end = *previous;
    if (const YAML::Node w = item["wrist"]; w) {
      detail::read_wrist(r, w, path + ".wrist", false, seg.end.position_m, seg.end.orientation);
    }
    const bool has_closure = static_cast<bool>(item["closure"]);
    if (has_closure) seg.end.closure = detail::read_closure(r, item["closure"], path + ".closure");

    // Per joint: longest matching prefix override, else the segment's closure
    // (when given), else the previous value.
    std::vector<std::size_t> best_prefix_length(dut.joints_.size(), 0);
    std::vector<bool> overridden(dut.joints_.size(), false);
    if (const YAML::Node by_prefix = item["closure_by_joint_prefix"]; by_prefix) {
      const std::string ppath = path + ".closure_by_joint_prefix";
      r.check_unique_keys(by_prefix, ppath);
      for (const auto& entry : by_prefix) {
        const std::string prefix = entry.first.Scalar();
        const double c = detail::read_closure(r, entry.second, yaml::join_path(ppath, prefix));
        bool matched = false;
        for (std::size_t j = 0; j < dut.joints_.size(); ++j) {
          if (dut.joints_[j].compare(0, prefix.size(), prefix) != 0) continue;
          matched = true;
          if (!overridden[j] || prefix.size() > best_prefix_length[j]) {
            overridden[j] = true;
            best_prefix_length[j] = prefix.size();
            seg.end.joint_closure[j] = c;
          }
        }
        if (!matched)
          r.fail(entry.first, ppath, "prefix '" + prefix + "' matches no joint of hand.open");
      }
    }
    if (has_closure) {
      for (std::size_t j = 0; j < dut.joints_.size(); ++j) {
        if (!overridden[j]) seg.end.joint_closure[j] = seg.end.closure;
      }
    }
    start_s += seg.duration_s;
    dut.segments_.push_back(std::move(seg));
    previous = &dut.segments_.back().end;
  }
  dut.duration_s_ = start_s;
  return dut;
}

std::size_t ScenarioSource::segment_index_at(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const auto it =
      std::upper_bound(segments_.begin(), segments_.end(), t,
                       [](double v, const ScenarioSegment& s) { return v < s.start_s; });
  return static_cast<std::size_t>(it - segments_.begin()) - 1;  // segments_[0].start_s == 0 <= t
}

std::optional<GloveSample> ScenarioSource::sample_at(double t_s) {
  if (std::isnan(t_s)) throw std::invalid_argument("ScenarioSource::sample_at: t_s is NaN");
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const std::size_t index = segment_index_at(t);
  const ScenarioSegment& seg = segments_[index];
  const ScenarioState& from = index == 0 ? initial_ : segments_[index - 1].end;
  const ScenarioState& to = seg.end;
  const double s = profile_value(profile_, (t - seg.start_s) / seg.duration_s);

  GloveSample sample;
  sample.time_s = t;
  sample.segment = seg.segment;
  sample.closure = (1.0 - s) * from.closure + s * to.closure;
  sample.T_world_wrist = detail::make_pose(detail::lerp(from.position_m, to.position_m, s),
                                           detail::slerp(from.orientation, to.orientation, s));
  sample.joints.resize(joints_.size());
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const double c = (1.0 - s) * from.joint_closure[j] + s * to.joint_closure[j];
    sample.joints[j].joint = joints_[j];
    sample.joints[j].position_rad = open_rad_[j] + c * (closed_rad_[j] - open_rad_[j]);
  }
  return sample;
}

std::string ScenarioSource::describe() const {
  std::ostringstream out;
  out.precision(6);
  out << "scenario " << source_ << ": " << segments_.size() << " segments (";
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    out << (i == 0 ? "" : " ") << core::to_string(segments_[i].segment);
  }
  out << "), " << duration_s_ << " s, " << joints_.size() << " joints, " << kProfileNames(profile_);
  return out.str();
}

}  // namespace vdr::glove
