#include <vdr/launcher/supervisor.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <vdr/launcher/exit_codes.hpp>
#include <vdr/launcher/process.hpp>
#include <vdr/launcher/restart.hpp>
#include <vdr/launcher/state.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How long to wait for processes to vanish after SIGKILL before giving up on them.
constexpr std::chrono::seconds kKillWait{2};
// Upper bound of one poll(): the loop re-checks children and deadlines at least this often.
constexpr int kMaxPollMs = 1000;

std::string errno_text(int error) { return std::strerror(error); }

bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string format_seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

// Unbuffered lines to the output and, until closed, to the readiness pipe.
class Output {
 public:
  Output(int fd, int readiness_fd, bool quiet)
      : fd_(fd), readiness_fd_(readiness_fd), quiet_(quiet) {}
  ~Output() { close_readiness(); }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  void info(const std::string& line) {
    if (!quiet_) emit("vdr-launch: " + line + "\n");
  }
  void problem(const std::string& line) { emit("vdr-launch: " + line + "\n"); }
  // A line of a service's log, shown as it is.
  void quote(const std::string& line) { emit("  | " + line + "\n"); }

  void close_readiness() {
    if (readiness_fd_ >= 0) ::close(readiness_fd_);
    readiness_fd_ = -1;
  }

 private:
  void emit(const std::string& text) {
    if (fd_ >= 0) write_all(fd_, text);
    // A reader that went away (EPIPE: `start` was interrupted) only loses the copy.
    if (readiness_fd_ >= 0 && !write_all(readiness_fd_, text)) close_readiness();
  }

  int fd_;            // not owned
  int readiness_fd_;  // owned; -1 once closed
  bool quiet_;
};

// Blocks the signals the supervisor handles and hands them out through a signalfd, so no work is
// done in signal handlers at all. Restores the previous mask and dispositions on destruction.
class SignalChannel {
 public:
  SignalChannel() {
    sigemptyset(&handled_);
    for (const int s : kHandled) sigaddset(&handled_, s);
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    // SIGCHLD must not be SIG_IGN (children would be reaped by the kernel, statuses lost).
    for (std::size_t i = 0; i < kHandled.size(); ++i)
      ::sigaction(kHandled[i], &default_action, &saved_[i]);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    // Writing to a closed pipe (a vanished `start`, `| head`) must not kill the supervisor.
    ::sigaction(SIGPIPE, &ignore, &saved_pipe_);
    ::sigprocmask(SIG_BLOCK, &handled_, &saved_mask_);
    fd_ = ::signalfd(-1, &handled_, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd_ < 0) {
      const int error = errno;
      restore();
      throw std::runtime_error("cannot create a signalfd: " + errno_text(error));
    }
  }
  ~SignalChannel() {
    drain();
    ::close(fd_);
    restore();
  }
  SignalChannel(const SignalChannel&) = delete;
  SignalChannel& operator=(const SignalChannel&) = delete;

  int fd() const { return fd_; }

  // Signals received since the last call, in arrival order.
  std::vector<int> drain() {
    std::vector<int> out;
    signalfd_siginfo info{};
    while (true) {
      const ssize_t n = ::read(fd_, &info, sizeof info);
      if (n < 0 && errno == EINTR) continue;
      if (n != static_cast<ssize_t>(sizeof info)) break;
      out.push_back(static_cast<int>(info.ssi_signo));
    }
    return out;
  }

 private:
  static constexpr std::array<int, 4> kHandled{SIGINT, SIGTERM, SIGHUP, SIGCHLD};

  void restore() {
    ::sigprocmask(SIG_SETMASK, &saved_mask_, nullptr);
    for (std::size_t i = 0; i < kHandled.size(); ++i) ::sigaction(kHandled[i], &saved_[i], nullptr);
    ::sigaction(SIGPIPE, &saved_pipe_, nullptr);
  }

  sigset_t handled_{};
  sigset_t saved_mask_{};
  std::array<struct sigaction, 4> saved_{};
  struct sigaction saved_pipe_ {};
  int fd_ = -1;  // signalfd for handled_, non-blocking
};

Spawned spawn(const ServicePlan& service, bool append_log) {
  SpawnRequest request{service.executable, service.argv, service.environment, service.log_path};
  request.append_log = append_log;
  return spawn_process(request);
}

enum class Phase { kRunning, kStopping, kKilling };
// Why the deployment ends; the first cause wins.
enum class Outcome { kNone, kFinished, kFailed, kTimeout, kSignalled };

class Supervision {
 public:
  Supervision(const DeploymentPlan& plan, const SupervisorOptions& options, int output_fd,
              int readiness_fd)
      : plan_(plan),
        options_(options),
        out_(output_fd, readiness_fd, options.quiet),
        pids_(plan.services.size(), 0),
        restart_due_(plan.services.size()),
        run_started_(plan.services.size()) {
    state_.deployment = plan.name;
    state_.file = plan.file;
    state_.domain = plan.domain;
    state_.run_dir = plan.run_dir;
    state_.grace_s = options.grace_s;
    state_.supervisor = identify_process(::getpid()).value_or(ProcessIdentity{::getpid(), 0});
    for (const ServicePlan& s : plan.services) {
      ServiceState service;
      service.name = s.name;
      service.critical = s.critical;
      service.exit_ends_deployment = s.exit_ends_deployment;
      service.restart = std::string(to_string(s.restart.mode));
      service.segment = s.segment ? std::string(to_string(*s.segment)) : std::string();
      service.log_path = s.log_path;
      service.executable = s.executable;
      service.argv = s.argv;
      state_.services.push_back(std::move(service));
      budgets_.emplace_back(s.restart);
    }
  }

  int run() {
    SignalChannel signals;
    launch_time_ = Clock::now();
    last_start_time_ = launch_time_;
    state_.started_at_s = wall_clock_s();
    save_state();
    out_.info("deployment " + plan_.name + " (" + plan_.file +
              "): " + std::to_string(plan_.services.size()) + " services, domain " +
              std::to_string(plan_.domain) +
              (plan_.link.empty() ? std::string() : ", link " + plan_.link) +
              (plan_.security_dir.empty() ? std::string()
                                          : ", secured by " + plan_.security_dir.string()) +
              ", run dir " + plan_.run_dir.string());

    while (true) {
      const Clock::time_point now = Clock::now();
      if (phase_ == Phase::kRunning) {
        start_due_services();
        restart_due_services();
        if (options_.timeout_s && now - launch_time_ >= seconds(*options_.timeout_s)) {
          out_.problem("timeout: the deployment ran for " + format_seconds(*options_.timeout_s) +
                       " s");
          begin_stop("timeout after " + format_seconds(*options_.timeout_s) + " s",
                     Outcome::kTimeout);
        }
      }
      if (phase_ == Phase::kRunning && !any_running() && !any_pending() && !any_restarting()) {
        begin_stop("every service has exited", Outcome::kNone);
      }
      if (phase_ == Phase::kStopping && now >= grace_deadline_) {
        escalate("did not stop within " + format_seconds(options_.grace_s) + " s");
      }
      if (phase_ == Phase::kKilling && now >= kill_deadline_) {
        for (std::size_t i = 0; i < pids_.size(); ++i) {
          if (pids_[i] != 0) {
            out_.problem("service " + plan_.services[i].name + " (pid " + std::to_string(pids_[i]) +
                         ") is still there after SIGKILL: giving up on it");
          }
        }
        break;
      }
      if (phase_ != Phase::kRunning && !any_running()) break;
      check_readiness(now);

      pollfd poll_fd{signals.fd(), POLLIN, 0};
      const int ready = ::poll(&poll_fd, 1, poll_timeout_ms(Clock::now()));
      if (ready < 0 && errno != EINTR)
        throw std::runtime_error("poll failed: " + errno_text(errno));
      for (const int signal_number : signals.drain()) {
        if (signal_number != SIGCHLD) on_signal(signal_number);
      }
      reap_children();
    }
    return finish();
  }

 private:
  bool any_running() const {
    return std::any_of(pids_.begin(), pids_.end(), [](pid_t pid) { return pid != 0; });
  }
  bool any_pending() const {
    return std::any_of(state_.services.begin(), state_.services.end(),
                       [](const ServiceState& s) { return s.status == ServiceStatus::kPending; });
  }
  bool any_restarting() const {
    return std::any_of(state_.services.begin(), state_.services.end(), [](const ServiceState& s) {
      return s.status == ServiceStatus::kRestarting;
    });
  }
  // Seconds on the steady clock since the launch, the time base of the restart budgets.
  double since_launch(Clock::time_point t) const {
    return std::chrono::duration<double>(t - launch_time_).count();
  }

  void save_state() {
    try {
      write_state_file(state_);
    } catch (const std::exception& e) {
      // Supervision goes on without it: the services matter more than the status file.
      out_.problem(std::string("cannot write the state file: ") + e.what());
    }
  }

  void start_due_services() {
    for (std::size_t i = 0; i < plan_.services.size() && phase_ == Phase::kRunning; ++i) {
      if (state_.services[i].status != ServiceStatus::kPending) continue;
      if (Clock::now() < launch_time_ + seconds(plan_.services[i].start_after_s))
        break;  // sorted by delay
      start_service(i, false);
    }
  }

  void restart_due_services() {
    for (std::size_t i = 0; i < plan_.services.size() && phase_ == Phase::kRunning; ++i) {
      if (state_.services[i].status != ServiceStatus::kRestarting) continue;
      if (Clock::now() < restart_due_[i]) continue;
      start_service(i, true);
    }
  }

  void start_service(std::size_t index, bool restart) {
    const ServicePlan& plan = plan_.services[index];
    ServiceState& state = state_.services[index];
    if (restart) {
      kill_leftovers(index);  // should the ones killed at the exit still be there
      budgets_[index].record_restart(since_launch(Clock::now()));
      state.restarts = budgets_[index].total();
      state.restart_at_s = 0.0;
      state.exited_at_s = 0.0;
      state.exit_status.reset();
      state.signal.reset();
    }
    // A restart appends, so that the log still shows why the previous run died.
    const Spawned spawned = spawn(plan, restart);
    if (spawned.pid < 0) {
      state.status = ServiceStatus::kFailedToStart;
      state.error = spawned.error;
      out_.problem("cannot start service " + plan.name + ": " + spawned.error);
      any_failure_ = true;
      if (plan.critical || plan.exit_ends_deployment) {
        begin_stop("critical service " + plan.name + " could not be started", Outcome::kFailed);
      }
      save_state();
      return;
    }
    pids_[index] = spawned.pid;
    state.process = identify_process(spawned.pid).value_or(ProcessIdentity{spawned.pid, 0});
    state.status = ServiceStatus::kRunning;
    state.started_at_s = wall_clock_s();
    last_start_time_ = Clock::now();
    run_started_[index] = last_start_time_;
    std::string command;
    for (std::size_t a = 1; a < plan.argv.size(); ++a) command += " " + shell_quote(plan.argv[a]);
    if (restart) {
      out_.problem("restarted " + plan.name + " (pid " + std::to_string(spawned.pid) +
                   "), restart " + std::to_string(state.restarts));
    } else {
      out_.info("started " + plan.name + " (pid " + std::to_string(spawned.pid) +
                "): " + shell_quote(plan.executable.string()) + command);
    }
    save_state();
  }

  void check_readiness(Clock::time_point now) {
    if (ready_ || phase_ != Phase::kRunning || any_pending() || any_restarting()) return;
    if (now < last_start_time_ + seconds(options_.startup_window_s)) return;
    ready_ = true;
    state_.status = SupervisorStatus::kRunning;
    save_state();
    out_.info("deployment " + plan_.name + " is up");
    out_.close_readiness();
  }

  int poll_timeout_ms(Clock::time_point now) const {
    Clock::time_point next = now + std::chrono::milliseconds(kMaxPollMs);
    const auto consider = [&next](Clock::time_point t) { next = std::min(next, t); };
    if (phase_ == Phase::kRunning) {
      for (std::size_t i = 0; i < plan_.services.size(); ++i) {
        if (state_.services[i].status == ServiceStatus::kPending) {
          consider(launch_time_ + seconds(plan_.services[i].start_after_s));
          break;
        }
      }
      for (std::size_t i = 0; i < plan_.services.size(); ++i) {
        if (state_.services[i].status == ServiceStatus::kRestarting) consider(restart_due_[i]);
      }
      if (options_.timeout_s) consider(launch_time_ + seconds(*options_.timeout_s));
      if (!ready_) consider(last_start_time_ + seconds(options_.startup_window_s));
    } else if (phase_ == Phase::kStopping) {
      consider(grace_deadline_);
    } else {
      consider(kill_deadline_);
    }
    const auto wait = std::chrono::ceil<std::chrono::milliseconds>(next - now).count();
    return static_cast<int>(std::clamp<long long>(wait, 0, kMaxPollMs));
  }

  void reap_children() {
    while (true) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid < 0 && errno == EINTR) continue;
      if (pid <= 0) return;
      const auto it = std::find(pids_.begin(), pids_.end(), pid);
      if (it != pids_.end()) on_exit(static_cast<std::size_t>(it - pids_.begin()), status);
    }
  }

  void on_exit(std::size_t index, int wait_status) {
    const ServicePlan& plan = plan_.services[index];
    ServiceState& state = state_.services[index];
    pids_[index] = 0;
    state.status = ServiceStatus::kExited;
    state.exited_at_s = wall_clock_s();
    if (WIFEXITED(wait_status)) state.exit_status = WEXITSTATUS(wait_status);
    if (WIFSIGNALED(wait_status)) state.signal = signal_name(WTERMSIG(wait_status));
    state.last_exit = ExitRecord{state.exit_status, state.signal, state.exited_at_s};
    const std::string what = describe_wait_status(wait_status);
    const bool clean = state.exit_status == 0;

    if (phase_ != Phase::kRunning) {
      out_.info("service " + plan.name + " stopped: " + what);
    } else if (plan.exit_ends_deployment && clean) {
      out_.info("service " + plan.name + " " + what + ": its exit ends the deployment");
      begin_stop("service " + plan.name + " finished", Outcome::kFinished);
    } else {
      const bool restart = wants_restart(plan.restart.mode, clean);
      // A clean exit is a failure only for a critical service, which was meant
      // to run (docs/launcher.md); restart: always restarts it instead.
      if (clean && (restart || !plan.critical)) {
        out_.info("service " + plan.name + " " + what);
      } else {
        any_failure_ = true;
        report_failure(plan, what);
      }
      std::string ending = "service " + plan.name + " " + what;
      if (restart) {
        const Clock::time_point now = Clock::now();
        RestartBudget& budget = budgets_[index];
        const double lived = std::chrono::duration<double>(now - run_started_[index]).count();
        if (const std::optional<double> delay = budget.next_delay(since_launch(now), lived)) {
          kill_leftovers(index);
          restart_due_[index] = now + seconds(*delay);
          state.status = ServiceStatus::kRestarting;
          state.restart_at_s = state.exited_at_s + *delay;
          out_.problem("restarting service " + plan.name + " in " + format_seconds(*delay) +
                       " s (restart " + std::to_string(budget.total() + 1) + "; limit " +
                       std::to_string(plan.restart.limit_count) + " within " +
                       format_seconds(plan.restart.limit_window_s) + " s)");
          save_state();
          return;
        }
        const std::string spent =
            "restart limit spent (" + std::to_string(budget.in_window(since_launch(now))) +
            " restarts within " + format_seconds(plan.restart.limit_window_s) + " s)";
        out_.problem("service " + plan.name + ": " + spent);
        ending += ": " + spent;
        any_failure_ = true;
      }
      if (plan.critical || plan.exit_ends_deployment) {
        out_.problem("critical service " + plan.name + " failed: stopping the deployment");
        begin_stop(ending, Outcome::kFailed);
      } else {
        out_.problem("service " + plan.name + " is not critical: the deployment goes on");
      }
    }
    save_state();
  }

  // What a dead run left in its process group must not meet the next run (ports, files): it is
  // killed when the restart is scheduled, so that it is gone by the time the restart comes.
  void kill_leftovers(std::size_t index) {
    if (!group_alive(index)) return;
    out_.problem("service " + plan_.services[index].name +
                 " left processes in its process group: killing them before the restart");
    ::kill(-state_.services[index].process.pid, SIGKILL);
  }

  // The exit and the tail of the service's log.
  void report_failure(const ServicePlan& plan, const std::string& what) {
    out_.problem("service " + plan.name + " " + what);
    const std::vector<std::string> tail = tail_lines(plan.log_path, options_.log_tail_lines);
    if (tail.empty()) {
      out_.problem("its log " + plan.log_path.string() + " is empty");
    } else {
      const std::string lines = tail.size() == 1 ? "line" : std::to_string(tail.size()) + " lines";
      out_.problem("last " + lines + " of " + plan.log_path.string() + ":");
      for (const std::string& line : tail) out_.quote(line);
    }
  }

  void on_signal(int signal_number) {
    const std::string name = signal_name(signal_number);
    if (phase_ == Phase::kRunning) {
      out_.info("received " + name + ": stopping the deployment");
      begin_stop("received " + name, Outcome::kSignalled);
    } else if (phase_ == Phase::kStopping) {
      escalate("still running when " + name + " came a second time");
    }
  }

  // True when the process group of a started service still has live members (zombies that
  // belong to another parent do not count: they cannot be signalled away).
  bool group_alive(std::size_t index) const {
    const pid_t pid = state_.services[index].process.pid;
    return pid > 0 && ::kill(-pid, 0) == 0 && !process_group_members(pid).empty();
  }

  void begin_stop(const std::string& reason, Outcome outcome) {
    if (phase_ != Phase::kRunning) return;
    phase_ = Phase::kStopping;
    outcome_ = outcome;
    state_.reason = reason;
    state_.status = SupervisorStatus::kStopping;
    for (ServiceState& s : state_.services) {
      if (s.status == ServiceStatus::kPending) s.status = ServiceStatus::kNotStarted;
      // A restart that has not happened yet does not happen: the exit is the service's last.
      if (s.status == ServiceStatus::kRestarting) {
        s.status = ServiceStatus::kExited;
        s.restart_at_s = 0.0;
      }
    }
    const auto running =
        std::count_if(pids_.begin(), pids_.end(), [](pid_t pid) { return pid != 0; });
    if (running > 0) {
      out_.info("stopping " + std::to_string(running) + " service(s): SIGTERM, SIGKILL after " +
                format_seconds(options_.grace_s) + " s");
    }
    // Reverse start order: consumers go before the producers they depend on. Groups whose leader
    // already exited get it too, for whatever the leader left behind.
    for (std::size_t i = plan_.services.size(); i-- > 0;) {
      if (pids_[i] != 0) state_.services[i].stopped_by_launcher = true;
      if (pids_[i] != 0 || group_alive(i)) ::kill(-state_.services[i].process.pid, SIGTERM);
    }
    grace_deadline_ = Clock::now() + seconds(options_.grace_s);
    save_state();
  }

  void escalate(const std::string& why) {
    phase_ = Phase::kKilling;
    for (std::size_t i = plan_.services.size(); i-- > 0;) {
      if (pids_[i] != 0) {
        out_.problem("service " + plan_.services[i].name + " " + why + ": sending SIGKILL");
        state_.services[i].killed_after_grace = true;
        unclean_stop_ = true;
      }
      if (pids_[i] != 0 || group_alive(i)) ::kill(-state_.services[i].process.pid, SIGKILL);
    }
    kill_deadline_ = Clock::now() + kKillWait;
    save_state();
  }

  int exit_code() const {
    switch (outcome_) {
      case Outcome::kFailed:
        return kExitFailed;
      case Outcome::kTimeout:
        return kExitTimeout;
      case Outcome::kFinished:
      case Outcome::kSignalled:
        return unclean_stop_ ? kExitFailed : kExitOk;
      case Outcome::kNone:
        break;
    }
    return any_failure_ || unclean_stop_ ? kExitFailed : kExitOk;
  }

  int finish() {
    // Processes that a service left in its group outlive it; they do not outlive the deployment.
    for (std::size_t i = 0; i < plan_.services.size(); ++i) {
      if (pids_[i] == 0 && group_alive(i)) {
        out_.problem("service " + plan_.services[i].name +
                     " left processes in its process group: killing them");
        ::kill(-state_.services[i].process.pid, SIGKILL);
      }
    }
    const int code = exit_code();
    state_.exit_code = code;
    state_.status = code == kExitOk ? SupervisorStatus::kStopped : SupervisorStatus::kFailed;
    save_state();
    out_.info("deployment " + plan_.name + " ended (" + state_.reason + "): exit code " +
              std::to_string(code));
    out_.close_readiness();
    return code;
  }

  const DeploymentPlan& plan_;
  const SupervisorOptions options_;
  Output out_;
  RunState state_;           // services in the order of plan_.services
  std::vector<pid_t> pids_;  // per service: its pid while it is an unreaped child, else 0
  std::vector<RestartBudget> budgets_;          // per service
  std::vector<Clock::time_point> restart_due_;  // per service, valid while restarting
  std::vector<Clock::time_point> run_started_;  // per service, start of its current run
  Phase phase_ = Phase::kRunning;
  Outcome outcome_ = Outcome::kNone;
  bool any_failure_ = false;   // some service failed, critical or not
  bool unclean_stop_ = false;  // some service needed SIGKILL
  bool ready_ = false;         // readiness was signalled (and the readiness pipe closed)
  Clock::time_point launch_time_;
  Clock::time_point last_start_time_;
  Clock::time_point grace_deadline_;  // valid in kStopping
  Clock::time_point kill_deadline_;   // valid in kKilling
};

}  // namespace

int run_supervisor(const DeploymentPlan& plan, const SupervisorOptions& options, int output_fd,
                   int readiness_fd) {
  Supervision supervision(plan, options, output_fd, readiness_fd);
  return supervision.run();
}

RunDirLock::RunDirLock(const fs::path& run_dir) {
  const fs::path file = run_dir / "supervisor.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(file.string() + ": cannot open: " + errno_text(errno));
  int result = 0;
  do {
    result = ::flock(fd_, LOCK_EX | LOCK_NB);
  } while (result != 0 && errno == EINTR);
  if (result != 0) {
    const int error = errno;
    ::close(fd_);
    if (error == EWOULDBLOCK) {
      throw std::runtime_error("run directory " + run_dir.string() +
                               " is in use by a running supervisor");
    }
    throw std::runtime_error(file.string() + ": cannot lock: " + errno_text(error));
  }
}

RunDirLock::~RunDirLock() { ::close(fd_); }

}  // namespace vdr::launcher
