#include <vdr/launcher/restart.hpp>

#include <vdr/core/enum_names.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace vdr::launcher {
namespace {

constexpr auto kModeNames = core::enum_names<RestartMode>("never", "on-failure", "always");
static_assert(kModeNames.size() == static_cast<std::size_t>(RestartMode::kAlways) + 1);

}  // namespace

std::string_view to_string(RestartMode mode) { return kModeNames(mode); }

std::optional<RestartMode> restart_mode_from_string(std::string_view text) {
  return kModeNames.parse(text);
}

bool wants_restart(RestartMode mode, bool clean) {
  switch (mode) {
    case RestartMode::kNever:
      return false;
    case RestartMode::kOnFailure:
      return !clean;
    case RestartMode::kAlways:
      return true;
  }
  return false;
}

void RestartBudget::forget_before(double now) {
  while (!recent_.empty() && recent_.front() <= now - policy_.limit_window_s) recent_.pop_front();
}

int RestartBudget::in_window(double now) {
  forget_before(now);
  return static_cast<int>(recent_.size());
}

std::optional<double> RestartBudget::next_delay(double now, double lived_s) {
  if (in_window(now) >= policy_.limit_count) return std::nullopt;
  if (lived_s >= policy_.backoff_max_s) streak_ = 0;
  // ldexp of a long streak is only inf, which min() caps.
  return std::min(policy_.backoff_max_s, std::ldexp(policy_.backoff_s, streak_));
}

void RestartBudget::record_restart(double at) {
  recent_.push_back(at);
  ++total_;
  ++streak_;
}

}  // namespace vdr::launcher
