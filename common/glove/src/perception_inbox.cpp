#include <vdr/glove/perception_inbox.hpp>

#include <vdr/stats/stats.hpp>

#include <time.h>

#include <limits>

namespace vdr::glove {
namespace {
std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000LL + now.tv_nsec;
}
}  // namespace

void PerceptionInbox::start(std::int64_t start_monotonic_ns, std::uint64_t start_system_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  start_monotonic_ns_ = start_monotonic_ns;
  start_system_ns_ = start_system_ns;
  started_ = true;
}

void PerceptionInbox::add(std::uint64_t source_stamp_ns, std::optional<double> force_n,
                          std::optional<bool> attached) {
  add(source_stamp_ns, force_n, attached, monotonic_ns());
}

void PerceptionInbox::add(std::uint64_t source_stamp_ns, std::optional<double> force_n,
                          std::optional<bool> attached, std::int64_t arrival_monotonic_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!started_) return;
  Perception p;
  p.arrival_s = static_cast<double>(arrival_monotonic_ns - start_monotonic_ns_) * 1e-9;
  p.command_time_s =
      static_cast<double>(static_cast<std::int64_t>(source_stamp_ns - start_system_ns_)) * 1e-9;
  p.fingertip_force_n = force_n;
  p.attached = attached;
  pending_.push_back(p);
  if (delays_s_.size() < kMaxDelays) delays_s_.push_back(p.arrival_s - p.command_time_s);
}

double PerceptionInbox::median_delay_s() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats::percentile_in_place(delays_s_, 0.5)
      .value_or(std::numeric_limits<double>::quiet_NaN());
}

void PerceptionInbox::drain_into(OperatorSource& model) {
  std::vector<Perception> batch;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch.swap(pending_);
  }
  for (const auto& p : batch) model.perceive(p);
}

}  // namespace vdr::glove
