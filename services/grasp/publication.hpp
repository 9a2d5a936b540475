#pragma once
// Who publishes the grasp service's GraspEvent and GraspStatus. A primary
// always does. A hot standby (--standby) computes the same cycles from the
// same inputs, writes ObjectState with a lower ownership strength (readers
// take the primary's while it lives), and holds its events back until the
// primary's GraspEvent writer loses its liveliness (MANUAL_BY_TOPIC, a lease
// of 250 ms): then it publishes the events the primary never did and goes on
// as the primary (docs/grasp.md, "Hot standby").

#include <vdr/service/service.hpp>

#include <vdr_idl/grasp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace vdr::grasp_service {

class Publication {
 public:
  // A standby waits `primary_wait` for a primary to appear before it takes
  // over by itself (a primary that never started).
  Publication(service::Service& svc, bool standby, std::chrono::nanoseconds primary_wait);

  // One event, numbered: published when active and the primary did not
  // publish that number itself, else held (standby).
  void event(const msg::GraspEvent& event);
  void status(const msg::GraspStatus& status);
  // A standby takes over when the primary is gone; called every cycle and
  // periodically (the skeleton's every()).
  void check();

  // Any thread (the grasp service's ObjectState listener asks it).
  bool active() const { return active_.load(); }
  // The highest event number the primary published (standby), 0 otherwise.
  std::uint64_t primary_last_event() const { return primary_last_.load(); }
  std::uint64_t held() const { return held_.size(); }

 private:
  void take_over(const std::string& why);

  service::Service& svc_;
  bool standby_;
  std::atomic<bool> active_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::nanoseconds primary_wait_;
  bool seen_primary_{false};
  std::atomic<std::uint64_t> primary_last_{0};
  // Standby: the primary's GraspEvent, for its numbers and its liveliness.
  std::optional<service::Listener<msg::GraspEvent>> primary_events_;
  // Made at the take-over on a standby, so that until then the standby's
  // reader sees the primary's writer alone.
  std::optional<service::Output<msg::GraspEvent>> events_;
  std::optional<service::Output<msg::GraspStatus>> statuses_;
  std::deque<msg::GraspEvent> held_;
};

}  // namespace vdr::grasp_service
