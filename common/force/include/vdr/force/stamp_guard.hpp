#pragma once
// The force model's timeline against source stamps that cannot be trusted.
// ForceModel refuses a cycle that is not after the last accepted one, so a
// single sample stamped 10^6 s ahead would make every later one stale for
// good; this guard refuses such a stamp before it reaches the model, and
// restarts the model when stale cycles keep coming (the source's clock went
// back: a restarted source, a replay started again, or a stamp that slipped
// in within the tolerance).

#include <vdr/force/force_model.hpp>

#include <cstdint>
#include <vector>

namespace vdr::force {

struct StampGuardOptions {
  // A cycle stamped more than this ahead of the receiver's clock (s, >= 0) is
  // refused: the clock skew between hosts that is tolerated.
  double max_future_s{1.0};
  // After this many stale cycles in a row (>= 1), the model forgets its
  // history and takes the cycle as its first.
  int restart_after_stale{10};
};

enum class CycleVerdict {
  kComputed,   // handed to the model, which accepted it
  kStale,      // not after the last accepted cycle (a duplicate, out of order)
  kFuture,     // stamped beyond max_future_s ahead of the receiver's clock
  kRestarted,  // the stale run was long: the model was reset, then accepted it
};

class StampGuard {
 public:
  // `model` must outlive this.
  StampGuard(ForceModel& model, StampGuardOptions options);

  // ForceModel::update(time_s, contacts, out), unless time_s lies beyond
  // now_s + max_future_s (both s on one clock: the source stamps' system
  // clock). `out` is emptied unless the verdict is kComputed or kRestarted.
  // Throws SampleError as ForceModel::update does.
  CycleVerdict update(double time_s, double now_s, const std::vector<ContactSample>& contacts,
                      std::vector<ContactForceResult>& out);

  const StampGuardOptions& options() const { return options_; }

 private:
  ForceModel& model_;
  StampGuardOptions options_;
  int stale_run_{0};  // stale cycles since the last accepted one
};

}  // namespace vdr::force
