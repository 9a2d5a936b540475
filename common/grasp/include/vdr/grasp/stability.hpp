#pragma once
// Hysteresis on the gating margins: the grasp becomes stable when every
// margin is >= +h (its own band), and stops being stable as soon as one is
// < -h. Margins inside the band keep the previous state, so forces that are
// noisy around a threshold do not make the verdict flicker. The hold times
// that sit on top of this live in GraspController.

#include <vdr/grasp/conditions.hpp>

#include <cstddef>
#include <string>
#include <utility>

namespace vdr::grasp {

class StabilityFilter {
 public:
  // Everything the filter holds: what a restarted or standby controller
  // resumes from (GraspController::Checkpoint).
  struct Snapshot {
    bool initialised{false};
    bool stable{false};
    double since_s{0.0};
    std::string reason;
  };

  // Starts not stable.
  StabilityFilter() = default;
  // Resumes from `snapshot` (checked by GraspController::resume).
  explicit StabilityFilter(Snapshot snapshot)
      : initialised_(snapshot.initialised),
        stable_(snapshot.stable),
        since_s_(snapshot.since_s),
        reason_(std::move(snapshot.reason)) {}
  Snapshot snapshot() const { return {initialised_, stable_, since_s_, reason_}; }

  // Applies one cycle's gates; returns true when the verdict changed.
  bool update(double time_s, const ConditionReport& report);

  bool stable() const { return stable_; }
  // Time of the last change of the verdict (or of the first update), s.
  double since_s() const { return since_s_; }
  // How long the current verdict has held at time_s, s.
  double held_for_s(double time_s) const { return initialised_ ? time_s - since_s_ : 0.0; }
  // Why the verdict last changed: the margin that left its band ("(b)
  // balance, capacity margin -0.31 N < -0.05 N"), or the margins when it
  // became stable.
  const std::string& reason() const { return reason_; }

 private:
  bool initialised_{false};  // update() has run at least once
  bool stable_{false};
  double since_s_{0.0};  // valid iff initialised_
  std::string reason_;
};

// "(b) balance, capacity 1.23 N" style text of one margin.
std::string describe_margin(const GateMargin& gate);
// The gating margins of `report`, comma separated.
std::string describe_margins(const ConditionReport& report);

}  // namespace vdr::grasp
