#pragma once
// <run-dir>/state.json: what the supervisor is doing, rewritten (atomically, by rename) on every
// change. `status` and `stop` read it; nothing else writes it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <vdr/launcher/process.hpp>

namespace vdr::launcher {

// Life of the supervisor: starting -> running -> stopping -> stopped | failed.
enum class SupervisorStatus { kStarting, kRunning, kStopping, kStopped, kFailed };
// Life of a service: pending -> running -> exited; not_started if the deployment ended first,
// failed_to_start if the program could not be executed; restarting between an exit and the
// restart its policy asked for (then running again).
enum class ServiceStatus { kPending, kRunning, kExited, kNotStarted, kFailedToStart, kRestarting };

std::string_view to_string(SupervisorStatus status);
std::string_view to_string(ServiceStatus status);

// How a run of a service ended.
struct ExitRecord {
  std::optional<int> exit_status;     // set when it exited normally
  std::optional<std::string> signal;  // "SIGKILL" etc. when a signal ended it
  double at_s = 0.0;                  // wall clock (Unix epoch)
};

struct ServiceState {
  std::string name;
  ServiceStatus status = ServiceStatus::kPending;
  ProcessIdentity process;    // pid 0 until started
  double started_at_s = 0.0;  // wall clock (Unix epoch), 0 until started
  // The current run: cleared by a restart.
  double exited_at_s = 0.0;           // wall clock, 0 until exited
  std::optional<int> exit_status;     // set when it exited normally
  std::optional<std::string> signal;  // "SIGTERM" etc. when a signal ended it
  std::string error;                  // why it failed to start, else empty
  bool stopped_by_launcher = false;   // the launcher sent it SIGTERM
  bool killed_after_grace = false;    // ... and SIGKILL when the grace period ran out
  bool critical = true;
  bool exit_ends_deployment = false;
  std::string restart = "never";        // its policy: never, on-failure, always
  int restarts = 0;                     // restarts performed so far
  std::optional<ExitRecord> last_exit;  // of its latest run that ended, kept across restarts
  double restart_at_s = 0.0;            // wall clock of the planned restart while restarting
  std::string segment;                  // "ground", "space" or empty
  std::filesystem::path log_path;
  std::filesystem::path executable;
  std::vector<std::string> argv;
};

struct RunState {
  std::string deployment;
  std::string file;
  std::string host;  // the host whose share runs (vdr-launch --host), empty: the whole deployment
  int domain = 0;
  std::filesystem::path run_dir;
  SupervisorStatus status = SupervisorStatus::kStarting;
  ProcessIdentity supervisor;
  double started_at_s = 0.0;
  double grace_s = 5.0;
  std::optional<int> exit_code;        // set once the supervisor has finished
  std::string reason;                  // why it stopped (or is stopping), empty while running
  std::vector<ServiceState> services;  // in start order
};

// <run_dir>/state.json
std::filesystem::path state_file_path(const std::filesystem::path& run_dir);

// Serialises to JSON text; parse_state() is its inverse.
std::string format_state(const RunState& state);
// Throws std::runtime_error naming `label` and the offending key on malformed input.
RunState parse_state(const std::string& json_text, const std::string& label);

// Writes <run_dir>/state.json via a temporary file and rename(), so readers never see half a file.
void write_state_file(const RunState& state);
// Throws std::runtime_error naming the file when it is missing or malformed.
RunState read_state_file(const std::filesystem::path& run_dir);

}  // namespace vdr::launcher
