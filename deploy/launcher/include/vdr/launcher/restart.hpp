#pragma once
// Restart policies of services (docs/launcher.md, "Restarts"): whether an exit is followed by a
// new start, after which delay, and when the budget of restarts is spent. Pure arithmetic on
// times passed in by the caller, so that the supervisor's loop and the tests share it.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

namespace vdr::launcher {

enum class RestartMode { kNever, kOnFailure, kAlways };

// "never", "on-failure", "always".
std::string_view to_string(RestartMode mode);
std::optional<RestartMode> restart_mode_from_string(std::string_view text);

struct RestartPolicy {
  RestartMode mode = RestartMode::kNever;
  // Delay before the first restart; it doubles with every further restart of a run that died
  // young, up to backoff_max_s. A run that lived at least backoff_max_s was no crash loop: the
  // delay starts again from backoff_s. The default brings a killed service back well within a
  // second.
  double backoff_s = 0.1;
  double backoff_max_s = 5.0;
  // At most limit_count restarts within any limit_window_s seconds; one more exit is final.
  int limit_count = 5;
  double limit_window_s = 60.0;
};

// Whether the policy asks for a restart after an exit; `clean` is an exit with status 0.
// never: no; on-failure: unless clean; always: yes.
bool wants_restart(RestartMode mode, bool clean);

// The restarts of one service, in seconds on a monotonic clock of the caller's choosing.
class RestartBudget {
 public:
  explicit RestartBudget(const RestartPolicy& policy) : policy_(policy) {}

  // The delay before the next restart, for an exit at `now` of a run that lived `lived_s`;
  // nullopt when limit_count restarts already happened within (now - limit_window_s, now]: the
  // budget is spent.
  std::optional<double> next_delay(double now, double lived_s);
  // Records a restart performed at `at` (not earlier than the previous one).
  void record_restart(double at);
  // Restarts recorded so far, in all.
  int total() const { return total_; }
  // Restarts within (now - limit_window_s, now].
  int in_window(double now);

 private:
  void forget_before(double now);

  RestartPolicy policy_;
  std::deque<double> recent_;  // restart times inside the window, oldest first
  int total_ = 0;
  int streak_ = 0;  // restarts since the last run that lived at least backoff_max_s
};

}  // namespace vdr::launcher
