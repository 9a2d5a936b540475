#include <vdr/dds/shutdown.hpp>

#include <pthread.h>
#include <semaphore.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace vdr::dds {
namespace {
// Written by the signal handler: lock-free atomics only.
std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
// CLOCK_MONOTONIC ns of the first shutdown request (clock_gettime is async-signal-safe).
std::atomic<std::int64_t> g_requested_at_ns{0};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free &&
              std::atomic<std::int64_t>::is_always_lock_free);

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

void note_request() {
  std::int64_t none = 0;
  g_requested_at_ns.compare_exchange_strong(none, monotonic_ns());
  g_requested.store(true);
}

// The wakers: a signal handler may not take a lock or call into the
// middleware, so it posts a semaphore (async-signal-safe) and a thread of
// ours, with SIGINT/SIGTERM blocked, calls the wakers.
struct Wakers {
  std::mutex mutex;  // guards every member below
  std::map<int, std::function<void()>> wakers;
  int next_id{1};
  bool fired{false};  // the wakers were called for the request

  void fire() {
    std::lock_guard<std::mutex> lock(mutex);
    fired = true;
    for (auto& [id, wake] : wakers) wake();
  }
};
Wakers& wakers() {
  static Wakers* w = new Wakers;  // never destroyed: the watcher may outlive main's statics
  return *w;
}
sem_t g_signal_posted;
std::once_flag g_watcher_once;

void start_watcher() {
  std::call_once(g_watcher_once, [] {
    sem_init(&g_signal_posted, 0, 0);
    sigset_t block, previous;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, &previous);  // the watcher inherits the mask
    std::thread([] {
      while (sem_wait(&g_signal_posted) != 0) {
      }
      wakers().fire();
    }).detach();
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  });
}

extern "C" void on_signal(int sig) {
  const int saved_errno = errno;
  g_signal.store(sig);
  note_request();
  sem_post(&g_signal_posted);
  errno = saved_errno;
}
}  // namespace

void install_shutdown_handlers() {
  start_watcher();
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() { return g_requested.load(); }
void request_shutdown() {
  note_request();
  wakers().fire();
}

int add_shutdown_waker(std::function<void()> wake) {
  Wakers& w = wakers();
  std::lock_guard<std::mutex> lock(w.mutex);
  const int id = w.next_id++;
  if (w.fired || shutdown_requested()) wake();
  w.wakers.emplace(id, std::move(wake));
  return id;
}

void remove_shutdown_waker(int id) {
  Wakers& w = wakers();
  std::lock_guard<std::mutex> lock(w.mutex);
  w.wakers.erase(id);
}
int shutdown_signal() { return g_signal.load(); }

bool sleep_or_shutdown(std::chrono::nanoseconds duration) {
  // Short slices keep the reaction to a signal within 10 ms.
  const auto end = std::chrono::steady_clock::now() + duration;
  while (!shutdown_requested()) {
    const auto left = end - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    std::this_thread::sleep_for(
        std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(10)));
  }
  return true;
}

std::chrono::milliseconds exit_ack_budget() {
  const char* text = std::getenv("VDR_EXIT_ACK_BUDGET_S");
  if (text == nullptr || *text == '\0') return kDefaultExitAckBudget;
  char* end = nullptr;
  const double s = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(s) || s < 0 || s > 60) {
    throw std::invalid_argument(std::string("$VDR_EXIT_ACK_BUDGET_S='") + text +
                                "': expected seconds in 0..60 (default " +
                                std::to_string(kDefaultExitAckBudget.count()) + " ms)");
  }
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(s * 1000)));
}

std::chrono::milliseconds exit_ack_budget_left() {
  // Without a shutdown request (a source that ended), the first wait starts the budget.
  std::int64_t none = 0;
  g_requested_at_ns.compare_exchange_strong(none, monotonic_ns());
  const std::int64_t spent_ns = monotonic_ns() - g_requested_at_ns.load();
  std::chrono::milliseconds budget = kDefaultExitAckBudget;
  try {
    budget = exit_ack_budget();
  } catch (const std::invalid_argument&) {
    // Participant's constructor already refused it; at exit, never throw.
  }
  const std::int64_t left_ms = budget.count() - spent_ns / 1000000;
  return std::chrono::milliseconds(left_ms > 0 ? left_ms : 0);
}

}  // namespace vdr::dds
