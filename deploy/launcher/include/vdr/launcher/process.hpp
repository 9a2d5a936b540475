#pragma once
// Small POSIX helpers of the launcher: signal names, wait-status text, process identity (pid plus
// kernel start time, so a reused pid is never mistaken for the process we started), log tails,
// and starting a child process, which the supervisor, vdr-experiment and bench_pipeline share.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vdr::launcher {

// "SIGSEGV" for SIGSEGV, "SIGRTMIN+3" for real-time signals, "signal 99" for unknown numbers.
std::string signal_name(int signal_number);

// For a status from waitpid(): "exited with status 3", "killed by signal SIGSEGV" (plus
// " (core dumped)" when the kernel wrote a core).
std::string describe_wait_status(int wait_status);

// A process as the kernel knows it: pid plus its start time in clock ticks since boot
// (/proc/<pid>/stat, field 22).
struct ProcessIdentity {
  pid_t pid = 0;
  std::uint64_t start_ticks = 0;
};

// The identity of a live process; nullopt if there is no such pid (zombies count as gone).
std::optional<ProcessIdentity> identify_process(pid_t pid);
// True while that very process (same pid and start time) exists and has not exited.
bool process_alive(const ProcessIdentity& process);

// Live (not zombie) processes whose process group is `pgid`, from /proc.
std::vector<pid_t> process_group_members(pid_t pgid);

// The last `count` lines of a text file (reads at most the last 64 KiB); empty if unreadable.
std::vector<std::string> tail_lines(const std::filesystem::path& file, std::size_t count);

// Quotes a word for a POSIX shell when it needs it, so printed command lines can be pasted.
std::string shell_quote(const std::string& word);

// The absolute path of the running executable (/proc/self/exe).
std::filesystem::path self_executable();

// Seconds since the Unix epoch, wall clock (for state.json; durations use a steady clock).
double wall_clock_s();

// This process's environment, NAME -> value (entries without a name are left out).
std::map<std::string, std::string> current_environment();
// The "NAME=value" list of execve() for an environment.
std::vector<std::string> environment_entries(const std::map<std::string, std::string>& environment);

// The exit status (>= 0) of a wait status, or minus the signal that killed the process.
int exit_code(int wait_status);

// A program to start: `argv` includes argv[0]; `environment` is the complete "NAME=value" list;
// stdin reads /dev/null, stdout and stderr go to `log_path` (truncated, or appended to when
// `append_log`: a restarted service keeps the log of the run that died).
struct SpawnRequest {
  std::filesystem::path executable;
  std::vector<std::string> argv;
  std::vector<std::string> environment;
  std::filesystem::path log_path;
  bool append_log = false;
};

struct Spawned {
  pid_t pid = -1;     // > 0 on success
  std::string error;  // why not, otherwise ("cannot execute ...: No such file or directory")
};

// Forks and executes `request` in a process group of its own (a terminal's Ctrl-C reaches only the
// caller, and signalling the group reaches whatever the child spawned), with SIGTERM as its death
// signal should the calling thread die, default signal dispositions and no inherited descriptor
// beyond 0-2. Returns only once the exec has succeeded or failed, so that a bad path is an error
// here rather than an exit status 127 later.
Spawned spawn_process(const SpawnRequest& request);

// A child started with spawn_process() and reaped by this object. Not thread-safe.
class ChildProcess {
 public:
  // Throws std::runtime_error with spawn_process()'s error.
  explicit ChildProcess(SpawnRequest request);
  // A child still running is killed (SIGKILL to its group) and reaped.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  const std::filesystem::path& log_path() const { return request_.log_path; }
  // Its log as written so far.
  std::string log() const;
  bool running();
  // The wait status once it has ended; nullopt if it still runs after `timeout`.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  // To the process itself (not its group); nothing once it has ended.
  void signal(int signal_number);
  // SIGTERM; after `grace`, SIGKILL to its group. The wait status.
  int stop(std::chrono::milliseconds grace);

 private:
  SpawnRequest request_;
  pid_t pid_ = -1;                  // > 0: spawned
  std::optional<int> wait_status_;  // set once reaped
};

}  // namespace vdr::launcher
