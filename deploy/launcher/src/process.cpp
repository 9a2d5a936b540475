#include <vdr/launcher/process.hpp>

#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace vdr::launcher {

namespace fs = std::filesystem;

std::string signal_name(int signal_number) {
  if (signal_number >= SIGRTMIN && signal_number <= SIGRTMAX) {
    return signal_number == SIGRTMIN ? "SIGRTMIN"
                                     : "SIGRTMIN+" + std::to_string(signal_number - SIGRTMIN);
  }
  // glibc >= 2.32: abbreviation without the "SIG" prefix, nullptr when unknown.
  if (const char* abbreviation = ::sigabbrev_np(signal_number); abbreviation != nullptr) {
    return std::string("SIG") + abbreviation;
  }
  return "signal " + std::to_string(signal_number);
}

std::string describe_wait_status(int wait_status) {
  if (WIFEXITED(wait_status))
    return "exited with status " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    std::string text = "killed by signal " + signal_name(WTERMSIG(wait_status));
    if (WCOREDUMP(wait_status)) text += " (core dumped)";
    return text;
  }
  return "changed state (wait status " + std::to_string(wait_status) + ")";
}

namespace {

// Fields of /proc/<pid>/stat after the command name: state, then field 4 onwards.
struct ProcStat {
  char state = '?';
  pid_t process_group = 0;
  std::uint64_t start_ticks = 0;
};

std::optional<ProcStat> read_proc_stat(pid_t pid) {
  if (pid <= 0) return std::nullopt;
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  // The command name (field 2) is in parentheses and may itself hold spaces and ')'.
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 1));
  ProcStat stat;
  std::string skipped;
  fields >> stat.state >> skipped >> stat.process_group;
  for (int field = 6; field < 22; ++field) fields >> skipped;
  fields >> stat.start_ticks;
  if (!fields) return std::nullopt;
  return stat;
}

}  // namespace

std::optional<ProcessIdentity> identify_process(pid_t pid) {
  const auto stat = read_proc_stat(pid);
  if (!stat || stat->state == 'Z' || stat->state == 'X') return std::nullopt;
  return ProcessIdentity{pid, stat->start_ticks};
}

bool process_alive(const ProcessIdentity& process) {
  const auto now = identify_process(process.pid);
  return now && now->start_ticks == process.start_ticks;
}

std::vector<pid_t> process_group_members(pid_t pgid) {
  std::vector<pid_t> members;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    const auto stat = read_proc_stat(pid);
    if (stat && stat->process_group == pgid && stat->state != 'Z' && stat->state != 'X')
      members.push_back(pid);
  }
  return members;
}

std::vector<std::string> tail_lines(const fs::path& file, std::size_t count) {
  constexpr std::streamoff kMaxBytes = std::streamoff{64} * 1024;
  std::ifstream in(file, std::ios::binary);
  if (!in || count == 0) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > kMaxBytes ? size - kMaxBytes : 0;
  in.seekg(start);
  std::string text(static_cast<std::size_t>(size - start), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));

  std::vector<std::string> lines;
  std::size_t begin = 0;
  // A partial first line (cut by the 64 KiB window) is dropped.
  if (start > 0) {
    const std::size_t newline = text.find('\n');
    begin = newline == std::string::npos ? text.size() : newline + 1;
  }
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  if (lines.size() > count)
    lines.erase(lines.begin(), lines.end() - static_cast<std::ptrdiff_t>(count));
  return lines;
}

std::string shell_quote(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_-./:=+,@%") == std::string::npos;
  if (plain) return word;
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

fs::path self_executable() { return fs::read_symlink("/proc/self/exe"); }

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::map<std::string, std::string> current_environment() {
  std::map<std::string, std::string> out;
  for (char** entry = environ; entry != nullptr && *entry != nullptr; ++entry) {
    const std::string text(*entry);
    const std::size_t equals = text.find('=');
    if (equals == std::string::npos || equals == 0) continue;
    out.emplace(text.substr(0, equals), text.substr(equals + 1));
  }
  return out;
}

std::vector<std::string> environment_entries(
    const std::map<std::string, std::string>& environment) {
  std::vector<std::string> out;
  out.reserve(environment.size());
  for (const auto& [name, value] : environment) out.push_back(name + "=" + value);
  return out;
}

int exit_code(int wait_status) {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -WTERMSIG(wait_status);
}

namespace {

std::string errno_text(int error) { return std::strerror(error); }

// What went wrong in a child between fork() and execve(), sent back through a CLOEXEC pipe.
struct ChildFailure {
  int step = 0;
  int error = 0;
};
enum ChildStep : int {
  kStepProcessGroup = 1,
  kStepDeathSignal,
  kStepParentGone,
  kStepRedirect,
  kStepExec
};

std::string describe(const ChildFailure& failure, const SpawnRequest& request) {
  const std::string why = errno_text(failure.error);
  switch (failure.step) {
    case kStepProcessGroup:
      return "setpgid failed: " + why;
    case kStepDeathSignal:
      return "prctl(PR_SET_PDEATHSIG) failed: " + why;
    case kStepParentGone:
      return "the parent exited during the start";
    case kStepRedirect:
      return "cannot redirect stdin/stdout/stderr: " + why;
    case kStepExec:
      return "cannot execute " + request.executable.string() + ": " + why;
    default:
      return "unknown failure in the child";
  }
}

// Runs in the child between fork() and execve(): async-signal-safe calls only, no allocation.
[[noreturn]] void exec_child(const char* path, char* const argv[], char* const envp[], int log_fd,
                             int null_fd, int report_fd, pid_t parent_pid) {
  const auto fail = [report_fd](int step) {
    const ChildFailure failure{step, errno};
    [[maybe_unused]] const ssize_t n = ::write(report_fd, &failure, sizeof failure);
    ::_exit(127);
  };
  // Own process group: the terminal's Ctrl-C reaches only the parent, and stopping the child
  // reaches whatever it spawned.
  if (::setpgid(0, 0) != 0) fail(kStepProcessGroup);
  // If the parent dies (even by SIGKILL), the child gets SIGTERM.
  if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) fail(kStepDeathSignal);
  // The parent may have died before prctl(): then no death signal would ever come.
  if (::getppid() != parent_pid) {
    errno = ESRCH;
    fail(kStepParentGone);
  }
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  for (const int s :
       {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD, SIGPIPE, SIGTSTP, SIGTTIN, SIGTTOU}) {
    ::sigaction(s, &default_action, nullptr);
  }
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (::dup2(null_fd, STDIN_FILENO) < 0 || ::dup2(log_fd, STDOUT_FILENO) < 0 ||
      ::dup2(log_fd, STDERR_FILENO) < 0) {
    fail(kStepRedirect);
  }
  // No descriptor of the parent (or of whoever started it) leaks into the child.
  if (::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC) != 0) {
    for (int fd = 3; fd < 4096; ++fd) ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }
  ::execve(path, argv, envp);
  fail(kStepExec);
  ::_exit(127);
}

std::vector<char*> pointers(const std::vector<std::string>& words) {
  std::vector<char*> out;
  out.reserve(words.size() + 1);
  for (const std::string& w : words) out.push_back(const_cast<char*>(w.c_str()));
  out.push_back(nullptr);
  return out;
}

// The wait status of `pid`, once it has ended.
int wait_blocking(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

Spawned spawn_process(const SpawnRequest& request) {
  // Everything the child needs is prepared here: after fork() it may not allocate.
  const std::vector<char*> argv = pointers(request.argv);
  const std::vector<char*> envp = pointers(request.environment);
  const int log_fd =
      ::open(request.log_path.c_str(),
             O_WRONLY | O_CREAT | O_CLOEXEC | (request.append_log ? O_APPEND : O_TRUNC), 0644);
  if (log_fd < 0)
    return {-1, "cannot open its log " + request.log_path.string() + ": " + errno_text(errno)};
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int report[2] = {-1, -1};
  if (null_fd < 0 || ::pipe2(report, O_CLOEXEC) != 0) {
    const int error = errno;
    ::close(log_fd);
    if (null_fd >= 0) ::close(null_fd);
    return {-1, "cannot prepare the child: " + errno_text(error)};
  }
  const pid_t parent_pid = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(report[0]);
    exec_child(request.executable.c_str(), argv.data(), envp.data(), log_fd, null_fd, report[1],
               parent_pid);
  }
  const int fork_error = errno;
  ::close(report[1]);
  ::close(log_fd);
  ::close(null_fd);
  if (pid < 0) {
    ::close(report[0]);
    return {-1, "fork failed: " + errno_text(fork_error)};
  }
  // Also done here, so the group exists whichever of the two runs first (EACCES: already exec'd).
  ::setpgid(pid, pid);
  ChildFailure failure;
  ssize_t n = 0;
  do {
    n = ::read(report[0], &failure, sizeof failure);
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof failure)) {
    wait_blocking(pid);
    return {-1, describe(failure, request)};
  }
  return {pid, {}};
}

ChildProcess::ChildProcess(SpawnRequest request) : request_(std::move(request)) {
  const Spawned spawned = spawn_process(request_);
  if (spawned.pid < 0) throw std::runtime_error(spawned.error);
  pid_ = spawned.pid;
}

ChildProcess::~ChildProcess() {
  if (wait_status_) return;
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
  wait_blocking(pid_);
}

std::string ChildProcess::log() const {
  std::ifstream in(request_.log_path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool ChildProcess::running() {
  if (wait_status_) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) wait_status_ = status;
  return !wait_status_;
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return wait_status_;
}

void ChildProcess::signal(int signal_number) {
  if (running()) ::kill(pid_, signal_number);
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  if (const auto status = wait_for(grace)) return *status;
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
  wait_status_ = wait_blocking(pid_);
  return *wait_status_;
}

}  // namespace vdr::launcher
