#include <vdr/launcher/cli.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <vdr/cli/checks.hpp>

#include <vdr/launcher/deployment.hpp>
#include <vdr/launcher/exit_codes.hpp>
#include <vdr/launcher/process.hpp>
#include <vdr/launcher/state.hpp>
#include <vdr/launcher/supervisor.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;

// Extra time `stop` and `start` give a supervisor beyond its own grace period to finish.
constexpr double kSupervisorMarginS = 5.0;
// Poll period while waiting for a process that is not our child to exit.
constexpr std::chrono::milliseconds kPollPeriod{20};

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok; 1 a service failed or needed SIGKILL; 2 bad command line; "
    "3 (status) not every service is running; 4 bad deployment file, program not found or "
    "unusable run directory; 5 --timeout expired.";

struct LaunchOptions {
  std::string file;
  int domain = 0;
  bool domain_set = false;
  std::string link;
  bool link_set = false;
  std::string security;
  bool security_set = false;
  std::string run_dir;
  std::string bin_dir;
  std::string models_dir;
  std::string deploy_dir;
  double timeout_s = 0.0;
  bool timeout_set = false;
  double grace_s = 5.0;
  bool quiet = false;
  std::vector<std::string> sets;  // "KEY=VALUE", checked by set_check()
};

// --set KEY=VALUE: KEY a variable name that is not one the launcher sets itself.
std::string set_check(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos) return "'" + text + "' is not KEY=VALUE";
  const std::string key = text.substr(0, equals);
  if (!is_variable_name(key)) return "'" + key + "' (in '" + text + "') is not a variable name";
  if (is_launcher_variable(key)) {
    return "'" + key +
           "' is set by the launcher itself (use --domain, --models-dir, --deploy-dir, "
           "--run-dir or --security)";
  }
  return {};
}

void add_launch_options(CLI::App& command, LaunchOptions& o) {
  command.add_option("deployment", o.file, "Deployment file (YAML)")->required();
  command.add_option("--domain", o.domain, "DDS domain id; overrides the file's 'domain'")
      ->check(CLI::Range(0, kMaxDomainId));
  command.add_option("--link", o.link,
                     "Space link for every service ($VDR_LINK): none, geo, iss, moon, etsvii or "
                     "custom:delay=S,jitter=S,loss=P,bw=BPS; overrides the file's 'link'");
  command.add_option("--security", o.security,
                     "DDS Security for every service: the directory deploy/security/vdr-pki "
                     "wrote (overrides the file's 'security'; \"none\": off; docs/security.md)");
  command.add_option("--run-dir", o.run_dir,
                     "Folder for logs and state.json (default: a new /tmp/vdr-run-<name>-<pid>)");
  command.add_option(
      "--bin-dir", o.bin_dir,
      "Where relative programs are looked up first (default: the folder of vdr-launch)");
  command.add_option("--models-dir", o.models_dir,
                     "Value of ${VDR_MODELS} (default: $VDR_MODELS, else <deploy-dir>/models)");
  command.add_option(
      "--deploy-dir", o.deploy_dir,
      "Value of ${VDR_DEPLOY} (default: $VDR_DEPLOY, else the source tree's deploy/)");
  command
      .add_option("--timeout", o.timeout_s, "Stop everything after this many seconds and exit 5")
      ->check(cli::finite_positive(cli::kMaxSeconds));
  command
      .add_option("--grace", o.grace_s, "Seconds from SIGTERM to SIGKILL when stopping (default 5)")
      ->check(cli::finite_range(0.0, 3600.0));
  command.add_flag("--quiet,-q", o.quiet, "Print only failures (and, for start, the run dir)");
  command
      .add_option("--set", o.sets,
                  "Set a variable for ${KEY} expansion and every service's environment, over the "
                  "launcher's environment (repeatable), e.g. --set VDR_VIZ_PORT=8090")
      ->type_name("KEY=VALUE")
      ->check(CLI::Validator(set_check, "KEY=VALUE"));
  command.footer(kExitCodesHelp);
}

void print_error(const std::string& message) {
  std::cerr << "vdr-launch: error: " << message << std::endl;
}

// Services and the supervisor write with write(2) to fds 0..2: they must be open, or a log file
// opened later would take their number.
void ensure_standard_fds() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
      if (::open("/dev/null", O_RDWR) < 0) return;
    }
  }
}

fs::path absolute_path(const std::string& path) { return fs::absolute(path).lexically_normal(); }

LaunchSettings make_settings(const LaunchOptions& o, const fs::path& run_dir) {
  LaunchSettings settings;
  settings.environment = current_environment();
  const auto env = [&settings](const std::string& key) -> std::string {
    const auto it = settings.environment.find(key);
    return it == settings.environment.end() ? std::string() : it->second;
  };
  for (const std::string& text : o.sets) {
    const std::size_t equals = text.find('=');
    settings.environment[text.substr(0, equals)] = text.substr(equals + 1);
  }
  if (o.domain_set) settings.domain_override = o.domain;
  if (o.link_set) settings.link_override = o.link;
  if (o.security_set) {
    settings.security_override =
        o.security == "none" ? std::string() : absolute_path(o.security).string();
  }
  settings.bin_dir = o.bin_dir.empty() ? self_executable().parent_path() : absolute_path(o.bin_dir);
  if (!o.deploy_dir.empty()) {
    settings.deploy_dir = absolute_path(o.deploy_dir);
  } else if (!env("VDR_DEPLOY").empty()) {
    settings.deploy_dir = absolute_path(env("VDR_DEPLOY"));
  } else {
    settings.deploy_dir = VDR_LAUNCHER_DEFAULT_DEPLOY_DIR;
  }
  if (!o.models_dir.empty()) {
    settings.models_dir = absolute_path(o.models_dir);
  } else if (!env("VDR_MODELS").empty()) {
    settings.models_dir = absolute_path(env("VDR_MODELS"));
  } else {
    settings.models_dir = settings.deploy_dir / "models";
  }
  settings.run_dir = run_dir;
  // The supervisor's pid and start time: unique on the host for every run.
  settings.run_id = std::to_string(::getpid()) + "-" +
                    std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::system_clock::now().time_since_epoch())
                                       .count());
  return settings;
}

// The run directory to use; `fresh` is set when it is a new default one that must not exist yet.
fs::path choose_run_dir(const LaunchOptions& o, const std::string& deployment_name, bool& fresh) {
  if (!o.run_dir.empty()) {
    fresh = false;
    return absolute_path(o.run_dir);
  }
  fresh = true;
  const std::string base = "/tmp/vdr-run-" + deployment_name + "-" + std::to_string(::getpid());
  fs::path candidate = base;
  for (int k = 2; fs::exists(candidate); ++k) candidate = base + "-" + std::to_string(k);
  return candidate;
}

void create_run_dir(const fs::path& run_dir, bool fresh) {
  if (fresh) {
    if (::mkdir(run_dir.c_str(), 0755) != 0) {
      throw std::runtime_error("cannot create the run directory " + run_dir.string() + ": " +
                               std::strerror(errno));
    }
    return;
  }
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec || !fs::is_directory(run_dir)) {
    throw std::runtime_error("cannot use the run directory " + run_dir.string() + ": " +
                             (ec ? ec.message() : std::string("not a directory")));
  }
}

struct Prepared {
  DeploymentPlan plan;
  SupervisorOptions supervisor;
};

// Everything that can be checked before a single process is started.
Prepared prepare(const LaunchOptions& o) {
  const DeploymentSpec spec = parse_deployment_file(o.file);
  bool fresh = false;
  const fs::path run_dir = choose_run_dir(o, spec.name, fresh);
  Prepared prepared{plan_deployment(spec, make_settings(o, run_dir)), {}};
  prepared.plan.file = absolute_path(o.file).string();
  create_run_dir(run_dir, fresh);
  prepared.supervisor.grace_s = o.grace_s;
  if (o.timeout_set) prepared.supervisor.timeout_s = o.timeout_s;
  prepared.supervisor.quiet = o.quiet;
  return prepared;
}

int command_run(const LaunchOptions& o) {
  try {
    const Prepared prepared = prepare(o);
    const RunDirLock lock(prepared.plan.run_dir);
    return run_supervisor(prepared.plan, prepared.supervisor, STDOUT_FILENO, -1);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitConfig;
  }
}

void wait_for_child(pid_t pid, int& status) {
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return;
  }
}

// Waits until `process` has exited or `timeout_s` passed; true when it is gone.
bool wait_until_gone(const ProcessIdentity& process, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (process_alive(process)) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(kPollPeriod);
  }
  return true;
}

// The detached supervisor: a session of its own, output to <run-dir>/supervisor.log. It keeps
// the working directory, so services see relative paths in their arguments as `run` would.
int detached_supervisor(const Prepared& prepared, int readiness_fd) {
  const int null_fd = ::open("/dev/null", O_RDONLY);
  const fs::path log = prepared.plan.run_dir / "supervisor.log";
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (null_fd < 0 || log_fd < 0 || ::dup2(null_fd, STDIN_FILENO) < 0 ||
      ::dup2(log_fd, STDOUT_FILENO) < 0 || ::dup2(log_fd, STDERR_FILENO) < 0) {
    return kExitFailed;
  }
  ::close(null_fd);
  ::close(log_fd);
  try {
    return run_supervisor(prepared.plan, prepared.supervisor, STDOUT_FILENO, readiness_fd);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailed;
  }
}

int command_start(const LaunchOptions& o) {
  std::optional<Prepared> prepared;
  std::optional<RunDirLock> lock;
  try {
    prepared.emplace(prepare(o));
    lock.emplace(prepared->plan.run_dir);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitConfig;
  }
  const fs::path run_dir = prepared->plan.run_dir;
  int report[2] = {-1, -1};
  if (::pipe2(report, O_CLOEXEC) != 0) {
    print_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    return kExitFailed;
  }
  std::cout.flush();
  std::cerr.flush();
  const pid_t child = ::fork();
  if (child < 0) {
    print_error(std::string("fork failed: ") + std::strerror(errno));
    return kExitFailed;
  }
  if (child == 0) {
    // Double fork: the supervisor is neither our child nor a session leader's child, so it
    // outlives this command and its terminal.
    ::close(report[0]);
    if (::setsid() < 0) ::_exit(kExitFailed);
    const pid_t daemon = ::fork();
    if (daemon != 0) ::_exit(daemon < 0 ? kExitFailed : kExitOk);
    return detached_supervisor(*prepared, report[1]);
  }
  ::close(report[1]);
  int status = 0;
  wait_for_child(child, status);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ::close(report[0]);
    print_error("cannot detach the supervisor (" + describe_wait_status(status) + ")");
    return kExitFailed;
  }
  // The supervisor's lines until the deployment is up (or over); EOF marks either.
  std::array<char, 4096> buffer{};
  while (true) {
    const ssize_t n = ::read(report[0], buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    std::cout.write(buffer.data(), n);
  }
  std::cout.flush();
  ::close(report[0]);

  try {
    RunState state = read_state_file(run_dir);
    if (state.status == SupervisorStatus::kRunning) {
      std::cout << run_dir.string() << std::endl;
      return kExitOk;
    }
    if (!state.exit_code) {
      // Stopping already: wait for its verdict.
      if (!wait_until_gone(state.supervisor, state.grace_s + kSupervisorMarginS)) {
        print_error("the supervisor (pid " + std::to_string(state.supervisor.pid) +
                    ") is still stopping; see " + (run_dir / "supervisor.log").string());
        return kExitFailed;
      }
      state = read_state_file(run_dir);
    }
    if (!state.exit_code) {
      print_error("the supervisor exited without a verdict; see " +
                  (run_dir / "supervisor.log").string());
      return kExitFailed;
    }
    // The verdict is written just before the supervisor exits: let it finish,
    // so that nothing of this deployment runs once start has reported.
    wait_until_gone(state.supervisor, kSupervisorMarginS);
    if (*state.exit_code == kExitOk) {
      if (!o.quiet)
        std::cout << "vdr-launch: deployment " << state.deployment << " already finished"
                  << std::endl;
      std::cout << run_dir.string() << std::endl;
      return kExitOk;
    }
    print_error("deployment " + state.deployment + " failed to start (" + state.reason +
                "); logs in " + run_dir.string());
    return *state.exit_code;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailed;
  }
}

std::string format_duration(double seconds) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << std::max(0.0, seconds) << " s";
  return out.str();
}

std::string describe_end(const ServiceState& s) {
  std::string text = s.exit_status ? "exited with status " + std::to_string(*s.exit_status)
                                   : "killed by signal " + s.signal.value_or("?");
  if (s.killed_after_grace) {
    text += " (SIGKILL after the grace period)";
  } else if (s.stopped_by_launcher) {
    text += " (stopped)";
  }
  return text;
}

// "restarts 2 (on-failure), last exit: killed by signal SIGKILL 3.5 s ago", or empty for a
// service that may not restart and never did.
std::string describe_restarts(const ServiceState& s, double now) {
  if (s.restart == "never" && s.restarts == 0) return {};
  std::string text = "restarts " + std::to_string(s.restarts) + " (" + s.restart + ")";
  if (s.last_exit) {
    text += ", last exit: ";
    text += s.last_exit->exit_status
                ? "exited with status " + std::to_string(*s.last_exit->exit_status)
                : "killed by signal " + s.last_exit->signal.value_or("?");
    text += " " + format_duration(now - s.last_exit->at_s) + " ago";
  }
  return text;
}

int command_status(const std::string& run_dir_text) {
  RunState state;
  try {
    state = read_state_file(absolute_path(run_dir_text));
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitConfig;
  }
  const bool supervisor_alive = process_alive(state.supervisor);
  std::string supervisor = std::string(to_string(state.status));
  if (state.exit_code) supervisor += " (exit code " + std::to_string(*state.exit_code) + ")";
  if (!supervisor_alive && !state.exit_code) supervisor = "gone (was " + supervisor + ")";
  std::cout << "deployment " << state.deployment << " (" << state.file << "), domain "
            << state.domain << ": supervisor pid " << state.supervisor.pid << " " << supervisor
            << "\n";
  if (!state.reason.empty()) std::cout << "  reason: " << state.reason << "\n";

  const double now = wall_clock_s();
  bool all_running = supervisor_alive;
  struct Row {
    std::string name, pid, what, time, log, restarts;
  };
  std::vector<Row> rows;
  for (const ServiceState& s : state.services) {
    Row row{s.name,
            s.process.pid > 0 ? std::to_string(s.process.pid) : "-",
            "",
            "",
            s.log_path.string(),
            describe_restarts(s, now)};
    switch (s.status) {
      case ServiceStatus::kPending:
        row.what = "pending";
        break;
      case ServiceStatus::kRunning:
        if (process_alive(s.process)) {
          row.what = "running";
          row.time = "up " + format_duration(now - s.started_at_s);
        } else {
          row.what = "gone";
        }
        break;
      case ServiceStatus::kExited:
        row.what = describe_end(s);
        row.time = "ran " + format_duration(s.exited_at_s - s.started_at_s);
        break;
      case ServiceStatus::kNotStarted:
        row.what = "not started";
        break;
      case ServiceStatus::kFailedToStart:
        row.what = "failed to start: " + s.error;
        break;
      case ServiceStatus::kRestarting:
        row.what = "restarting";
        row.pid = "-";  // the recorded one is the dead run's
        row.time = "in " + format_duration(s.restart_at_s - now);
        break;
    }
    all_running = all_running && row.what == "running";
    rows.push_back(std::move(row));
  }
  std::size_t widths[4] = {0, 0, 0, 0};
  for (const Row& r : rows) {
    widths[0] = std::max(widths[0], r.name.size());
    widths[1] = std::max(widths[1], r.pid.size());
    widths[2] = std::max(widths[2], r.what.size());
    widths[3] = std::max(widths[3], r.time.size());
  }
  for (const Row& r : rows) {
    std::cout << "  " << std::left << std::setw(static_cast<int>(widths[0])) << r.name << "  pid "
              << std::setw(static_cast<int>(widths[1])) << r.pid << "  "
              << std::setw(static_cast<int>(widths[2])) << r.what << "  "
              << std::setw(static_cast<int>(widths[3])) << r.time << "  " << r.log << "\n";
    if (!r.restarts.empty()) std::cout << "    " << r.restarts << "\n";
  }
  std::cout.flush();
  return all_running ? kExitOk : kExitNotRunning;
}

// Stops services whose supervisor is gone (it was killed): SIGTERM, grace, SIGKILL.
int stop_orphans(const RunState& state) {
  std::vector<const ServiceState*> alive;
  for (const ServiceState& s : state.services) {
    if (s.status == ServiceStatus::kRunning && process_alive(s.process)) alive.push_back(&s);
  }
  if (alive.empty()) {
    std::cout << "vdr-launch: nothing to stop" << std::endl;
    return kExitOk;
  }
  for (auto it = alive.rbegin(); it != alive.rend(); ++it) ::kill(-(*it)->process.pid, SIGTERM);
  bool clean = true;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(state.grace_s);
  for (const ServiceState* s : alive) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (wait_until_gone(s->process, std::max(0.0, left))) {
      std::cout << "vdr-launch: service " << s->name << " stopped" << std::endl;
      continue;
    }
    clean = false;
    std::cout << "vdr-launch: service " << s->name << " did not stop within " << state.grace_s
              << " s: sending SIGKILL" << std::endl;
    ::kill(-s->process.pid, SIGKILL);
  }
  return clean ? kExitOk : kExitFailed;
}

int command_stop(const std::string& run_dir_text) {
  const fs::path run_dir = absolute_path(run_dir_text);
  RunState state;
  try {
    state = read_state_file(run_dir);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitConfig;
  }
  if (!process_alive(state.supervisor)) {
    std::cout << "vdr-launch: the supervisor of " << state.deployment << " is not running ("
              << to_string(state.status) << ")" << std::endl;
    return stop_orphans(state);
  }
  std::cout << "vdr-launch: stopping deployment " << state.deployment << " (supervisor pid "
            << state.supervisor.pid << ")" << std::endl;
  if (::kill(state.supervisor.pid, SIGTERM) != 0 && errno != ESRCH) {
    print_error("cannot signal the supervisor (pid " + std::to_string(state.supervisor.pid) +
                "): " + std::strerror(errno));
    return kExitFailed;
  }
  if (!wait_until_gone(state.supervisor, state.grace_s + kSupervisorMarginS)) {
    print_error("the supervisor (pid " + std::to_string(state.supervisor.pid) +
                ") did not exit; see " + (run_dir / "supervisor.log").string());
    return kExitFailed;
  }
  try {
    state = read_state_file(run_dir);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailed;
  }
  for (const ServiceState& s : state.services) {
    std::string what = std::string(to_string(s.status));
    if (s.status == ServiceStatus::kExited) what = describe_end(s);
    std::cout << "  " << s.name << ": " << what << "\n";
  }
  const int code = state.exit_code.value_or(kExitFailed);
  std::cout << "vdr-launch: deployment " << state.deployment << " stopped: exit code " << code
            << std::endl;
  return code;
}

}  // namespace

int run_cli(int argc, char** argv) {
  ensure_standard_fds();
  CLI::App app{"Starts the services of a VDR deployment as separate processes and supervises them.",
               "vdr-launch"};
  app.require_subcommand(1);
  app.footer(kExitCodesHelp);

  LaunchOptions run_options;
  CLI::App* run = app.add_subcommand(
      "run", "Run a deployment in the foreground until it ends (Ctrl-C stops it)");
  add_launch_options(*run, run_options);

  LaunchOptions start_options;
  CLI::App* start = app.add_subcommand(
      "start", "Start a deployment in the background; print its run dir once every service is up");
  add_launch_options(*start, start_options);

  std::string status_dir;
  CLI::App* status = app.add_subcommand(
      "status", "Show each service of a started deployment (exit 3 unless all run)");
  status->add_option("run-dir", status_dir, "Run directory printed by start")->required();
  status->footer(kExitCodesHelp);

  std::string stop_dir;
  CLI::App* stop =
      app.add_subcommand("stop", "Stop a started deployment and report how each service ended");
  stop->add_option("run-dir", stop_dir, "Run directory printed by start")->required();
  stop->footer(kExitCodesHelp);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  for (LaunchOptions* o : {&run_options, &start_options}) {
    CLI::App* command = o == &run_options ? run : start;
    o->domain_set = command->count("--domain") > 0;
    o->link_set = command->count("--link") > 0;
    o->security_set = command->count("--security") > 0;
    o->timeout_set = command->count("--timeout") > 0;
  }
  if (*run) return command_run(run_options);
  if (*start) return command_start(start_options);
  if (*status) return command_status(status_dir);
  return command_stop(stop_dir);
}

}  // namespace vdr::launcher
