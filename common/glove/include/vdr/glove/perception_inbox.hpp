#pragma once
// Feedback for the operator model: filled from the middleware's threads (the
// ContactForces and GraspStatus the glove's participant receives) and
// drained by the publishing loop, which alone uses the model. Times are on
// the source clock: s since the first tick.

#include <vdr/glove/operator_source.hpp>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace vdr::glove {

class PerceptionInbox {
 public:
  // Before start(), nothing is perceived: no command has been sent yet.
  // `start_monotonic_ns`: CLOCK_MONOTONIC at source time 0; `start_system_ns`:
  // the system clock at source time 0 (the first tick's stamp).
  void start(std::int64_t start_monotonic_ns, std::uint64_t start_system_ns);
  // Feedback that arrived at `arrival_monotonic_ns`, derived from the glove
  // sample stamped `source_stamp_ns` (its header's stamp). Thread-safe.
  void add(std::uint64_t source_stamp_ns, std::optional<double> force_n,
           std::optional<bool> attached, std::int64_t arrival_monotonic_ns);
  // The same, arriving now.
  void add(std::uint64_t source_stamp_ns, std::optional<double> force_n,
           std::optional<bool> attached);
  // Median of arrival - command time over the feedback so far: the round trip
  // the operator lives with (link both ways plus the stages), s; NaN if none.
  double median_delay_s();
  // Hands what arrived since the last call to the model, in arrival order.
  void drain_into(OperatorSource& model);

 private:
  std::mutex mutex_;                    // guards every member below
  bool started_{false};                 // set once by start(); feedback before it is dropped
  std::int64_t start_monotonic_ns_{0};  // CLOCK_MONOTONIC at source time 0
  std::uint64_t start_system_ns_{0};    // system clock at source time 0
  std::vector<Perception> pending_;     // not yet handed to the model, arrival order
  static constexpr std::size_t kMaxDelays = 1'000'000;
  std::vector<double> delays_s_;  // arrival - command time of each perception, s; <= kMaxDelays
};

}  // namespace vdr::glove
