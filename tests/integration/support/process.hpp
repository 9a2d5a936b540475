#pragma once
// Real processes for multi-process tests: spawn with a log file, wait with a
// hard timeout, signal. The exit status is the verdict.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace vdr::test {

class Process {
 public:
  // Starts `argv` (argv[0] is a path) with stdout and stderr appended to
  // `log_path` and stdin from /dev/null. Throws std::runtime_error.
  Process(const std::vector<std::string>& argv, const std::string& log_path);
  // Kills (SIGKILL) and reaps the process if it still runs.
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  // Exit code (>= 0), or -signal when killed by a signal; nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  const std::string& log_path() const { return log_path_; }
  std::string log() const;

 private:
  pid_t pid_{-1};
  std::optional<int> status_;  // set once reaped
  std::string log_path_;
};

// A fresh directory under /tmp for one test's files.
std::string make_temp_dir(const std::string& prefix);

// The value of ` key=<digits>` in a service's log (its summary line), e.g.
// summary_value(log, "processed"); empty when the log has none.
std::string summary_value(const std::string& log, const std::string& key);
// Names of the entries of /dev/shm that Fast DDS creates.
std::vector<std::string> fastdds_shm_entries();
// A UDP port that was free a moment ago.
int free_udp_port();

}  // namespace vdr::test
