#include <vdr/viz/exporter.hpp>

#include <vdr/dds/topics.hpp>
#include <vdr/viz/channels.hpp>
#include <vdr/viz/conversions.hpp>

#include <algorithm>

namespace vdr::viz {

namespace topics = dds::topics;
using nlohmann::json;

Exporter::Exporter(Hub& hub, const SceneBuilder& scene, std::int64_t start_ns)
    : hub_(hub),
      scene_(scene),
      stats_({topics::kHandCommand, topics::kHandState, topics::kContactSet, topics::kContactForces,
              topics::kGraspStatus, topics::kGraspEvent, topics::kObjectState},
             start_ns),
      hand_tf_(json::array()),
      start_ns_(static_cast<std::uint64_t>(std::max<std::int64_t>(start_ns, 0))) {
  std::lock_guard<std::mutex> lock(mutex_);
  const json objects = scene_.initial_object_transforms(start_ns_);
  for (const auto& t : objects) object_tf_[t["child_frame_id"].get<std::string>()] = t;
  publish_json(kSceneChannel, start_ns_, scene_.scene_update(in_contact_, start_ns_));
  publish_tf(start_ns_);
}

void Exporter::saw_stamp(std::uint64_t stamp_ns) {
  latest_stamp_ns_ = std::max(latest_stamp_ns_, stamp_ns);
}

void Exporter::publish_json(std::uint32_t channel, std::uint64_t stamp_ns, const json& payload) {
  hub_.publish(channel, stamp_ns, dump_payload(payload));
}

void Exporter::publish_tf(std::uint64_t stamp_ns) {
  json transforms = hand_tf_;
  for (const auto& [name, t] : object_tf_) transforms.push_back(t);
  for (auto& t : scene_.support_transforms(stamp_ns)) transforms.push_back(std::move(t));
  publish_json(kTfChannel, stamp_ns, {{"transforms", std::move(transforms)}});
}

void Exporter::on_hand_command(const msg::HandCommand& s, std::int64_t reception_ns) {
  stats_.record(topics::kHandCommand, reception_ns, s.header().source_stamp_ns());
}

void Exporter::on_hand_state(const msg::HandState& s, std::int64_t reception_ns) {
  const std::uint64_t stamp = s.header().source_stamp_ns();
  stats_.record(topics::kHandState, reception_ns, stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  saw_stamp(stamp);
  hand_tf_ = hand_transforms(s);
  publish_tf(stamp);
  if (hub_.wanted(kHandStateChannel)) publish_json(kHandStateChannel, stamp, hand_state_json(s));
}

void Exporter::on_contact_set(const msg::ContactSet& s, std::int64_t reception_ns) {
  const std::uint64_t stamp = s.header().source_stamp_ns();
  stats_.record(topics::kContactSet, reception_ns, stamp);
  std::set<std::string> touching;
  for (const auto& l : s.links_in_contact()) touching.insert(l.to_string());
  for (const auto& c : s.contacts()) {
    touching.insert(c.link().to_string());
    touching.insert(c.object().to_string());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  saw_stamp(stamp);
  if (touching != in_contact_) {
    in_contact_ = std::move(touching);
    publish_json(kSceneChannel, stamp, scene_.scene_update(in_contact_, stamp));
  }
  if (hub_.wanted(kContactSetChannel)) publish_json(kContactSetChannel, stamp, contact_set_json(s));
}

void Exporter::on_contact_forces(const msg::ContactForces& s, std::int64_t reception_ns) {
  const std::uint64_t stamp = s.header().source_stamp_ns();
  stats_.record(topics::kContactForces, reception_ns, stamp);
  if (hub_.wanted(kContactForcesChannel)) {
    publish_json(kContactForcesChannel, stamp, contact_forces_json(s));
  }
}

void Exporter::on_grasp_status(const msg::GraspStatus& s, std::int64_t reception_ns) {
  const std::uint64_t stamp = s.header().source_stamp_ns();
  stats_.record(topics::kGraspStatus, reception_ns, stamp);
  if (hub_.wanted(kGraspStatusChannel))
    publish_json(kGraspStatusChannel, stamp, grasp_status_json(s));
}

void Exporter::on_grasp_event(const msg::GraspEvent& s, std::int64_t reception_ns) {
  const std::uint64_t stamp = s.header().source_stamp_ns();
  stats_.record(topics::kGraspEvent, reception_ns, stamp);
  if (hub_.wanted(kGraspEventChannel)) publish_json(kGraspEventChannel, stamp, grasp_event_json(s));
}

void Exporter::on_object_state(const msg::ObjectState& s, std::int64_t reception_ns) {
  stats_.record(topics::kObjectState, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  // The grasp service's first state comes from no glove sample (stamp 0):
  // it is stamped like the newest sample seen.
  const std::uint64_t stamp = s.header().source_stamp_ns() != 0 ? s.header().source_stamp_ns()
                              : latest_stamp_ns_ != 0           ? latest_stamp_ns_
                                                                : start_ns_;
  saw_stamp(s.header().source_stamp_ns());
  json t = object_transform(s);
  t["timestamp"] = to_time_json(stamp);
  object_tf_[s.object_id().to_string()] = std::move(t);
  publish_tf(stamp);
  if (hub_.wanted(kObjectStateChannel))
    publish_json(kObjectStateChannel, stamp, object_state_json(s));
}

void Exporter::publish_topic_stats(std::int64_t now_ns) {
  const auto stamp = static_cast<std::uint64_t>(std::max<std::int64_t>(now_ns, 0));
  publish_json(kTopicStatsChannel, stamp, stats_.snapshot(now_ns));
}

std::set<std::string> Exporter::in_contact() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return in_contact_;
}

}  // namespace vdr::viz
