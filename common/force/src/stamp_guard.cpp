#include <vdr/force/stamp_guard.hpp>

#include <stdexcept>

namespace vdr::force {

StampGuard::StampGuard(ForceModel& model, StampGuardOptions options)
    : model_(model), options_(options) {
  if (!(options_.max_future_s >= 0.0) || options_.restart_after_stale < 1) {
    throw std::invalid_argument(
        "StampGuard: max_future_s must be >= 0 and restart_after_stale >= 1");
  }
}

CycleVerdict StampGuard::update(double time_s, double now_s,
                                const std::vector<ContactSample>& contacts,
                                std::vector<ContactForceResult>& out) {
  // Written so that a NaN time fails the comparison and reaches the model's own check.
  if (time_s - now_s > options_.max_future_s) {
    out.clear();
    return CycleVerdict::kFuture;
  }
  if (model_.update(time_s, contacts, out)) {
    stale_run_ = 0;
    return CycleVerdict::kComputed;
  }
  if (++stale_run_ < options_.restart_after_stale) return CycleVerdict::kStale;
  model_.reset();
  stale_run_ = 0;
  model_.update(time_s, contacts, out);  // the first cycle of a reset model is never stale
  return CycleVerdict::kRestarted;
}

}  // namespace vdr::force
