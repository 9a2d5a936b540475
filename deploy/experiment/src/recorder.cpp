#include "recorder.hpp"

#include <vdr/stats/stats.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace vdr::experiment {
namespace {

using dds::QosClass;
using dds::SampleInfo;

bool is_fingertip(const std::vector<std::string>& tips, const std::string& link) {
  return std::find(tips.begin(), tips.end(), link) != tips.end();
}

EventKind event_kind(msg::GraspEventKind kind) {
  switch (kind) {
    case msg::EVENT_ATTACHED:
      return EventKind::kAttached;
    case msg::EVENT_DETACHED:
      return EventKind::kDetached;
    case msg::EVENT_OBJECT_RESTING:
      return EventKind::kObjectResting;
    case msg::EVENT_SEGMENT_CHANGED:
      break;
  }
  return EventKind::kSegmentChanged;
}

}  // namespace

struct Recorder::Readers {
  dds::Reader<msg::ContactSet> contacts;
  dds::Reader<msg::ContactForces> forces;
  dds::Reader<msg::GraspStatus> statuses;
  dds::Reader<msg::GraspEvent> events;
  dds::Reader<msg::ObjectState> objects;
  std::unique_ptr<dds::Reader<msg::HandCommand>> commands;  // null until the gate opens
};

Recorder::Recorder(const RecorderConfig& config) : config_(config) {
  dds::ParticipantConfig pc;
  pc.domain_id = config.domain;
  pc.name = "vdr-experiment:recorder";
  pc.segment = config.segment;
  pc.link = config.link;
  participant_ = std::make_unique<dds::Participant>(pc);
  dds::Participant& p = *participant_;
  const auto& tips = config_.fingertip_links;
  const std::string object = config_.object;
  // Stream topics with the monitor class (it matches any writer without
  // changing what the writer does); events reliable and replayed; ObjectState
  // needs the state class (exclusive ownership must match, docs/qos.md).
  readers_.reset(new Readers{
      dds::Reader<msg::ContactSet>(
          p, topics::kContactSet, QosClass::kMonitor,
          [this, tips, object](const msg::ContactSet& s, const SampleInfo&) {
            ContactRecord r;
            r.sequence = s.header().sequence_number();
            r.stamp_ns = static_cast<std::int64_t>(s.header().source_stamp_ns());
            for (const auto& c : s.contacts()) {
              const std::string link = c.link().to_string();
              if (c.object() != object || !is_fingertip(tips, link)) continue;
              auto it = std::find_if(r.tips.begin(), r.tips.end(),
                                     [&](const TipDepth& t) { return t.link == link; });
              if (it == r.tips.end()) {
                r.tips.push_back({link, c.depth_m()});
              } else {
                it->depth_m = std::max(it->depth_m, c.depth_m());
              }
            }
            std::lock_guard<std::mutex> lock(mutex_);
            if (!r.tips.empty() && !first_contact_at_) {
              first_contact_at_ = std::chrono::steady_clock::now();
            }
            recording_.contacts.push_back(r);
          }),
      dds::Reader<msg::ContactForces>(
          p, topics::kContactForces, QosClass::kMonitor,
          [this, tips, object](const msg::ContactForces& s, const SampleInfo&) {
            ForceRecord r;
            r.sequence = s.header().sequence_number();
            r.stamp_ns = static_cast<std::int64_t>(s.header().source_stamp_ns());
            for (const auto& f : s.forces()) {
              if (f.object() == object && is_fingertip(tips, f.link().to_string())) {
                r.fingertip_force_n += f.normal_force_n();
              }
            }
            std::lock_guard<std::mutex> lock(mutex_);
            recording_.forces.push_back(r);
          }),
      dds::Reader<msg::GraspStatus>(p, topics::kGraspStatus, QosClass::kMonitor,
                                    [this](const msg::GraspStatus&, const SampleInfo&) {
                                      std::lock_guard<std::mutex> lock(mutex_);
                                      ++statuses_;
                                    }),
      dds::Reader<msg::GraspEvent>(p, topics::kGraspEvent, QosClass::kEvent,
                                   [this, object](const msg::GraspEvent& s, const SampleInfo&) {
                                     if (s.object() != object) return;
                                     EventRecord r;
                                     r.sequence = s.header().sequence_number();
                                     r.stamp_ns =
                                         static_cast<std::int64_t>(s.header().source_stamp_ns());
                                     r.kind = event_kind(s.kind());
                                     r.event_number = s.event_number();
                                     std::lock_guard<std::mutex> lock(mutex_);
                                     if (r.kind == EventKind::kAttached && !first_attach_at_) {
                                       first_attach_at_ = std::chrono::steady_clock::now();
                                     }
                                     recording_.events.push_back(r);
                                   }),
      dds::Reader<msg::ObjectState>(p, topics::kObjectState, QosClass::kState,
                                    [this, object](const msg::ObjectState& s, const SampleInfo&) {
                                      if (s.object_id() != object) return;
                                      ObjectRecord r;
                                      r.sequence = s.header().sequence_number();
                                      const auto& t = s.T_world_object().position_m();
                                      r.position_m = Eigen::Vector3d(t.x(), t.y(), t.z());
                                      r.parent_frame = s.parent_frame().to_string();
                                      r.attached = s.attached();
                                      r.resting = s.resting();
                                      std::lock_guard<std::mutex> lock(mutex_);
                                      recording_.objects.push_back(r);
                                    }),
      nullptr});
}

Recorder::~Recorder() {
  readers_.reset();
  participant_.reset();
}

std::vector<std::string> Recorder::wait_for_writers(std::chrono::steady_clock::time_point deadline,
                                                    const std::function<bool()>& keep_waiting) {
  using namespace std::chrono_literals;
  const auto missing = [&] {
    std::vector<std::string> out;
    if (readers_->contacts.stats().matched_writers < 1) out.push_back(topics::kContactSet);
    if (readers_->forces.stats().matched_writers < 1) out.push_back(topics::kContactForces);
    if (readers_->statuses.stats().matched_writers < 1) out.push_back(topics::kGraspStatus);
    if (readers_->events.stats().matched_writers < 1) out.push_back(topics::kGraspEvent);
    if (readers_->objects.stats().matched_writers < 1) out.push_back(topics::kObjectState);
    return out;
  };
  std::vector<std::string> left = missing();
  while (!left.empty() && std::chrono::steady_clock::now() < deadline && keep_waiting()) {
    std::this_thread::sleep_for(50ms);
    left = missing();
  }
  return left;
}

void Recorder::open_command_gate() {
  if (readers_->commands) return;
  readers_->commands = std::make_unique<dds::Reader<msg::HandCommand>>(
      *participant_, topics::kHandCommand, QosClass::kMonitor,
      [this](const msg::HandCommand& s, const SampleInfo& info) {
        const double latency_s =
            static_cast<double>(info.reception_stamp_ns -
                                static_cast<std::int64_t>(s.header().source_stamp_ns())) *
            1e-9;
        std::lock_guard<std::mutex> lock(mutex_);
        command_latency_s_.push_back(latency_s);
      });
}

RunRecording Recorder::recording() {
  std::lock_guard<std::mutex> lock(mutex_);
  return recording_;
}

std::size_t Recorder::statuses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return statuses_;
}

std::optional<std::chrono::steady_clock::time_point> Recorder::first_contact_at() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return first_contact_at_;
}

std::optional<std::chrono::steady_clock::time_point> Recorder::first_attach_at() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return first_attach_at_;
}

double Recorder::median_command_latency_s() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats::median(command_latency_s_).value_or(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace vdr::experiment
