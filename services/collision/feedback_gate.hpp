#pragma once

// The collision stage's half of the closed loop HandState -> collision ->
// force -> grasp -> ObjectState -> collision. Before it places the objects
// for HandState k, collision waits until the objects' owner has answered the
// last HandState it handled: the owner's ObjectState derived from that
// sample. Without the wait, HandStates arriving in a burst (a jittered or
// repaired space link, a stage catching up) were each handled with the
// object where it was before the attach, while the hand lifted it: the
// contacts vanished and the grasp let go mid-carry.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

namespace vdr::collision_service {

class FeedbackGate {
 public:
  // An owner's ObjectState for the glove sample `sequence` was applied
  // (any thread).
  void applied(std::uint64_t sequence) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = std::max(latest_.value_or(0), sequence);
    }
    changed_.notify_all();
  }

  // Waits until an ObjectState for sample `sequence` or a later one was
  // applied, for at most `timeout`. True when it was.
  bool wait_for(std::uint64_t sequence, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout,
                             [&] { return latest_.has_value() && *latest_ >= sequence; });
  }

  std::optional<std::uint64_t> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::uint64_t> latest_;
};

}  // namespace vdr::collision_service
