#include <vdr/viz/exporter.hpp>

#include <vdr/topics/topics.hpp>
#include <vdr/viz/channels.hpp>
#include <vdr/viz/conversions.hpp>

#include <algorithm>
#include <iterator>

namespace vdr::viz {

namespace topics = topics;
using nlohmann::json;

namespace {
// Halves of grasp states kept while their partner may still come: a few
// cycles of the 100 Hz pipeline; an older half's partner was lost.
constexpr std::size_t kMaxPending = 16;

template <typename Map>
void keep_newest(Map& pending) {
  while (pending.size() > kMaxPending) pending.erase(pending.begin());
}

Eigen::Isometry3d to_isometry(const msg::Pose& pose) {
  const auto& p = pose.position_m();
  const auto& q = pose.orientation();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
  return T;
}
}  // namespace

Exporter::Exporter(Hub& hub, const SceneBuilder& scene, std::int64_t start_ns)
    : hub_(hub),
      scene_(scene),
      stats_(topics::names(), start_ns),
      hand_tf_(json::array()),
      start_ns_(static_cast<std::uint64_t>(std::max<std::int64_t>(start_ns, 0))) {
  std::lock_guard<std::mutex> lock(mutex_);
  const json objects = scene_.initial_object_transforms(start_ns_);
  for (const auto& t : objects) object_tf_[t["child_frame_id"].get<std::string>()] = t;
  const std::uint64_t frame_ns = frame_stamp(start_ns);
  publish_json(kSceneChannel, frame_ns, scene_.scene_update(in_contact_, start_ns_));
  publish_tf(frame_ns, start_ns_);
}

std::uint64_t Exporter::frame_stamp(std::int64_t reception_ns) {
  // A reader thread may hand over a sample received a little before the
  // one just published, and the system clock may step back: never go back.
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(reception_ns, 0));
  last_frame_ns_ = std::max(last_frame_ns_, t);
  return last_frame_ns_;
}

void Exporter::saw_stamp(std::uint64_t stamp_ns) {
  latest_stamp_ns_ = std::max(latest_stamp_ns_, stamp_ns);
}

void Exporter::publish_json(std::uint32_t channel, std::uint64_t frame_ns, const json& payload) {
  hub_.publish(channel, frame_ns, dump_payload(payload));
}

void Exporter::publish_tf(std::uint64_t frame_ns, std::uint64_t data_ns) {
  json transforms = hand_tf_;
  for (const auto& [name, t] : object_tf_) transforms.push_back(t);
  for (auto& t : scene_.support_transforms(data_ns)) transforms.push_back(std::move(t));
  publish_json(kTfChannel, frame_ns, {{"transforms", std::move(transforms)}});
}

void Exporter::on_hand_command(const msg::HandCommand& s, std::int64_t reception_ns) {
  stats_.record(topics::kHandCommand, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  predictive_.on_command(s.header().sequence_number(), s.header().source_stamp_ns(), reception_ns);
}

void Exporter::on_hand_state(const msg::HandState& s, std::int64_t reception_ns) {
  const std::uint64_t stamp = s.header().source_stamp_ns();
  stats_.record(topics::kHandState, reception_ns, stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  saw_stamp(stamp);
  hand_tf_ = hand_transforms(s);
  publish_tf(frame_ns, stamp);
  if (hub_.wanted(kHandStateChannel)) publish_json(kHandStateChannel, frame_ns, hand_state_json(s));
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
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  saw_stamp(stamp);
  if (touching != in_contact_) {
    in_contact_ = std::move(touching);
    publish_json(kSceneChannel, frame_ns, scene_.scene_update(in_contact_, stamp));
  }
  if (hub_.wanted(kContactSetChannel)) {
    publish_json(kContactSetChannel, frame_ns, contact_set_json(s));
  }
}

void Exporter::on_contact_forces(const msg::ContactForces& s, std::int64_t reception_ns) {
  stats_.record(topics::kContactForces, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  if (hub_.wanted(kContactForcesChannel)) {
    publish_json(kContactForcesChannel, frame_ns, contact_forces_json(s));
  }
}

void Exporter::on_grasp_event(const msg::GraspEvent& s, std::int64_t reception_ns) {
  stats_.record(topics::kGraspEvent, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  if (hub_.wanted(kGraspEventChannel)) {
    publish_json(kGraspEventChannel, frame_ns, grasp_event_json(s));
  }
}

void Exporter::on_grasp_status(const msg::GraspStatus& s, std::int64_t reception_ns) {
  const std::uint64_t sequence = s.header().sequence_number();
  stats_.record(topics::kGraspStatus, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  restart_if_new_run(sequence, s.header().source_stamp_ns());
  status_seen_ = true;
  if (sequence <= state_sequence_) return;  // a newer state is shown already
  pending_status_[sequence] = PendingStatus{grasp_status_json(s)};
  keep_newest(pending_status_);
  try_pair(sequence, frame_ns);
}

void Exporter::on_object_state(const msg::ObjectState& s, std::int64_t reception_ns) {
  const std::uint64_t sequence = s.header().sequence_number();
  stats_.record(topics::kObjectState, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  // Every VE state, also one a newer state shown already supersedes: the
  // robot's telemetry is compared with the VE's state of its command.
  predictive_.on_ve_object(s.object_id().to_string(), sequence, s.header().source_stamp_ns(),
                           to_isometry(s.T_world_object()));
  // The grasp service's first state comes from no glove sample (stamp 0):
  // its transform is stamped like the newest sample seen.
  const std::uint64_t stamp = s.header().source_stamp_ns() != 0 ? s.header().source_stamp_ns()
                              : latest_stamp_ns_ != 0           ? latest_stamp_ns_
                                                                : start_ns_;
  saw_stamp(s.header().source_stamp_ns());
  // A grasp service's first state (sequence 0) starts a run.
  if (sequence == 0) status_seen_ = false;
  restart_if_new_run(sequence, s.header().source_stamp_ns());
  PendingObject object{s.object_id().to_string(), stamp, object_state_json(s), object_transform(s)};
  object.transform["timestamp"] = to_time_json(stamp);
  if (state_sequence_ != 0 && sequence <= state_sequence_) return;
  if (!status_seen_) {
    // No status to pair with (yet): the object alone is the state, until
    // a status of its sample (or a later one) comes.
    publish_state(sequence, nullptr, object, frame_ns);
  }
  pending_object_[sequence] = std::move(object);
  keep_newest(pending_object_);
  try_pair(sequence, frame_ns);
}

void Exporter::restart_if_new_run(std::uint64_t sequence, std::uint64_t source_stamp_ns) {
  // An older sequence number with a newer glove stamp: the pipeline started
  // again (sequences count from 1) while this viewer stayed up. A late half
  // of the same run has an older stamp too.
  const bool new_run =
      sequence == 0 || (sequence < state_sequence_ && source_stamp_ns > state_source_stamp_ns_);
  if (!new_run) return;
  state_sequence_ = 0;
  state_source_stamp_ns_ = 0;
  pending_status_.clear();
  pending_object_.clear();
}

void Exporter::try_pair(std::uint64_t sequence, std::uint64_t frame_ns) {
  const auto status = pending_status_.find(sequence);
  const auto object = pending_object_.find(sequence);
  if (status == pending_status_.end() || object == pending_object_.end()) return;
  publish_state(sequence, &status->second, object->second, frame_ns);
  // This state and everything older is done with.
  pending_status_.erase(pending_status_.begin(), std::next(status));
  pending_object_.erase(pending_object_.begin(), std::next(object));
}

void Exporter::publish_state(std::uint64_t sequence, const PendingStatus* status,
                             const PendingObject& object, std::uint64_t frame_ns) {
  if (status != nullptr) {
    state_sequence_ = sequence;
    state_source_stamp_ns_ = object.stamp_ns;
  }
  object_tf_[object.object_id] = object.transform;
  publish_tf(frame_ns, object.stamp_ns);
  publish_json(kObjectStateChannel, frame_ns, object.payload);
  if (status != nullptr) publish_json(kGraspStatusChannel, frame_ns, status->payload);
  publish_json(kGraspStateChannel, frame_ns,
               {{"sequence", sequence},
                {"status", status != nullptr ? status->payload : json(nullptr)},
                {"object", object.payload},
                {"transform", object.transform}});
}

void Exporter::on_robot_state(const msg::RobotState& s, std::int64_t reception_ns) {
  stats_.record(topics::kRobotState, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  const json predictive = predictive_.on_robot_state(s, reception_ns);
  if (!ghost_published_) {
    ghost_published_ = true;
    publish_json(kRobotSceneChannel, frame_ns, scene_.ghost_scene_update(s.measured_ns()));
  }
  publish_json(kRobotTfChannel, frame_ns, {{"transforms", robot_transforms(s)}});
  if (hub_.wanted(kRobotStateChannel)) {
    publish_json(kRobotStateChannel, frame_ns, robot_state_json(s));
  }
  publish_json(kPredictiveChannel, frame_ns, predictive);
}

void Exporter::on_command_ack(const msg::CommandAck& s, std::int64_t reception_ns) {
  stats_.record(topics::kCommandAck, reception_ns, s.header().source_stamp_ns());
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_ns = frame_stamp(reception_ns);
  predictive_.on_ack(s, reception_ns);
  if (hub_.wanted(kCommandAckChannel)) {
    publish_json(kCommandAckChannel, frame_ns, command_ack_json(s));
  }
}

void Exporter::publish_topic_stats(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  publish_json(kTopicStatsChannel, frame_stamp(now_ns), stats_.snapshot(now_ns));
}

std::set<std::string> Exporter::in_contact() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return in_contact_;
}

}  // namespace vdr::viz
