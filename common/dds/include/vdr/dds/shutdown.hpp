#pragma once
// Clean shutdown on SIGINT and SIGTERM: the handler only sets a flag; the
// program's loops poll it and unwind, so every DDS entity is deleted in order
// (no shared-memory segments or half-acknowledged samples left behind).

#include <chrono>
#include <functional>

namespace vdr::dds {

// Installs the handlers (idempotent). Call before creating any thread so that
// the signals are delivered to the main thread's handler.
void install_shutdown_handlers();
// True once SIGINT or SIGTERM arrived (or request_shutdown() was called).
bool shutdown_requested();
void request_shutdown();
// Calls `wake` once shutdown is requested (from a thread of the library's, never
// from the signal handler; at once when it already was), so that a thread
// blocked on a DDS WaitSet wakes for it instead of polling the flag. Returns
// an id for remove_shutdown_waker(), which must be called before whatever
// `wake` refers to is destroyed. `wake` must not block.
int add_shutdown_waker(std::function<void()> wake);
void remove_shutdown_waker(int id);
// Sleeps up to `duration`, returning early (true) when shutdown is requested.
bool sleep_or_shutdown(std::chrono::nanoseconds duration);
// The signal that asked for shutdown, 0 if none.
int shutdown_signal();

// The acknowledgement budget at exit. A service waits at exit for its reliable
// writers' samples to be acknowledged, but a reader that never acknowledges (a
// stalled process, a foreign reader that Fast DDS matched one-sidedly) must
// not hold it past the launcher's grace period (5 s by default, then
// SIGKILL). So all of a process's waits share one deadline: the budget,
// counted from the shutdown request (or from the first wait when none came).
// Default kDefaultExitAckBudget, half the launcher's default grace, leaving
// the rest for draining inputs and deleting the participant;
// $VDR_EXIT_ACK_BUDGET_S (seconds, 0..60) overrides it.
inline constexpr std::chrono::milliseconds kDefaultExitAckBudget{2500};
// The budget; throws std::invalid_argument naming $VDR_EXIT_ACK_BUDGET_S when it
// is not a number of seconds in 0..60. Participant's constructor calls it, so a
// bad value stops a program at start, not at exit.
std::chrono::milliseconds exit_ack_budget();
// What is left of the budget now (zero once spent). The first call without a
// shutdown request starts the budget. Never throws (a bad value counts as the default).
std::chrono::milliseconds exit_ack_budget_left();

}  // namespace vdr::dds
