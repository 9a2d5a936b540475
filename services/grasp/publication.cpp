#include "publication.hpp"

#include <vdr/topics/topics.hpp>

#include <sstream>

namespace vdr::grasp_service {

Publication::Publication(service::Service& svc, bool standby, std::chrono::nanoseconds primary_wait)
    : svc_(svc),
      standby_(standby),
      active_(!standby),
      started_(std::chrono::steady_clock::now()),
      primary_wait_(primary_wait) {
  if (standby_) {
    primary_events_.emplace(svc_, topics::kGraspEvent,
                            [this](const msg::GraspEvent& e, const dds::SampleInfo&) {
                              std::uint64_t last = primary_last_.load();
                              while (e.event_number() > last &&
                                     !primary_last_.compare_exchange_weak(last, e.event_number())) {
                              }
                            });
  } else {
    events_.emplace(svc_, topics::kGraspEvent);
    statuses_.emplace(svc_, topics::kGraspStatus);
  }
}

void Publication::event(const msg::GraspEvent& event) {
  if (!active_) {
    held_.push_back(event);
    // What the primary published is no longer needed.
    while (!held_.empty() && held_.front().event_number() <= primary_last_.load())
      held_.pop_front();
    return;
  }
  // A standby that took over while behind the primary: the primary published this one.
  if (event.event_number() <= primary_last_.load()) return;
  events_->write(event);
}

void Publication::status(const msg::GraspStatus& status) {
  if (active_) statuses_->write(status);
}

void Publication::check() {
  if (active_) return;
  const int alive = primary_events_->stats().alive_writers;
  if (alive > 0) {
    seen_primary_ = true;
    return;
  }
  if (seen_primary_) {
    take_over("the primary's GraspEvent writer lost its liveliness");
  } else if (std::chrono::steady_clock::now() - started_ >= primary_wait_) {
    take_over("no primary appeared within the wait");
  }
}

void Publication::take_over(const std::string& why) {
  active_ = true;
  events_.emplace(svc_, topics::kGraspEvent);
  statuses_.emplace(svc_, topics::kGraspStatus);
  const std::uint64_t primary_last = primary_last_.load();
  std::uint64_t published = 0;
  for (const auto& e : held_) {
    if (e.event_number() > primary_last) {
      events_->write(e);
      ++published;
    }
  }
  held_.clear();
  std::ostringstream line;
  line << "taking over as the primary (" << why << "): the primary's last event was #"
       << primary_last << ", " << published << " held event(s) published";
  svc_.log(line.str());
}

}  // namespace vdr::grasp_service
