#include <vdr/launcher/state.hpp>

#include <vdr/core/enum_names.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr auto kSupervisorNames =
    core::enum_names<SupervisorStatus>("starting", "running", "stopping", "stopped", "failed");
static_assert(kSupervisorNames.size() == static_cast<std::size_t>(SupervisorStatus::kFailed) + 1);
constexpr auto kServiceNames = core::enum_names<ServiceStatus>(
    "pending", "running", "exited", "not_started", "failed_to_start", "restarting");
static_assert(kServiceNames.size() == static_cast<std::size_t>(ServiceStatus::kRestarting) + 1);

template <typename Names>
auto enum_from(const Names& names, const std::string& text, const std::string& what) {
  if (const auto value = names.parse(text)) return *value;
  throw std::runtime_error(what + ": unknown status '" + text + "'");
}

json optional_json(const std::optional<int>& value) { return value ? json(*value) : json(nullptr); }
json optional_json(const std::optional<std::string>& value) {
  return value ? json(*value) : json(nullptr);
}

// Typed access with messages naming the key path.
class Reader {
 public:
  explicit Reader(std::string label) : label_(std::move(label)) {}

  const json& at(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) throw std::runtime_error(label_ + ": " + path + " is not an object");
    const auto it = object.find(key);
    if (it == object.end()) throw std::runtime_error(label_ + ": missing key " + join(path, key));
    return *it;
  }
  template <typename T>
  T get(const json& object, const std::string& key, const std::string& path) const {
    const json& value = at(object, key, path);
    try {
      return value.get<T>();
    } catch (const json::exception& e) {
      throw std::runtime_error(label_ + ": bad value of " + join(path, key) + ": " + e.what());
    }
  }
  template <typename T>
  std::optional<T> get_optional(const json& object, const std::string& key,
                                const std::string& path) const {
    if (at(object, key, path).is_null()) return std::nullopt;
    return get<T>(object, key, path);
  }
  // For keys added later: state files of an older supervisor lack them.
  template <typename T>
  T get_or(const json& object, const std::string& key, const std::string& path, T fallback) const {
    if (!object.is_object() || object.find(key) == object.end()) return fallback;
    return get<T>(object, key, path);
  }
  const std::string& label() const { return label_; }

 private:
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  std::string label_;
};

}  // namespace

std::string_view to_string(SupervisorStatus status) { return kSupervisorNames(status); }
std::string_view to_string(ServiceStatus status) { return kServiceNames(status); }

fs::path state_file_path(const fs::path& run_dir) { return run_dir / "state.json"; }

std::string format_state(const RunState& state) {
  json services = json::array();
  for (const ServiceState& s : state.services) {
    services.push_back({
        {"name", s.name},
        {"status", to_string(s.status)},
        {"pid", s.process.pid},
        {"start_ticks", s.process.start_ticks},
        {"started_at_s", s.started_at_s},
        {"exited_at_s", s.exited_at_s},
        {"exit_status", optional_json(s.exit_status)},
        {"signal", optional_json(s.signal)},
        {"error", s.error},
        {"stopped_by_launcher", s.stopped_by_launcher},
        {"killed_after_grace", s.killed_after_grace},
        {"critical", s.critical},
        {"exit_ends_deployment", s.exit_ends_deployment},
        {"restart", s.restart},
        {"restarts", s.restarts},
        {"last_exit", s.last_exit ? json{{"exit_status", optional_json(s.last_exit->exit_status)},
                                         {"signal", optional_json(s.last_exit->signal)},
                                         {"at_s", s.last_exit->at_s}}
                                  : json(nullptr)},
        {"restart_at_s", s.restart_at_s},
        {"segment", s.segment},
        {"log", s.log_path.string()},
        {"executable", s.executable.string()},
        {"argv", s.argv},
    });
  }
  const json root = {
      {"deployment", state.deployment},
      {"file", state.file},
      {"host", state.host},
      {"domain", state.domain},
      {"run_dir", state.run_dir.string()},
      {"status", to_string(state.status)},
      {"supervisor_pid", state.supervisor.pid},
      {"supervisor_start_ticks", state.supervisor.start_ticks},
      {"started_at_s", state.started_at_s},
      {"grace_s", state.grace_s},
      {"exit_code", optional_json(state.exit_code)},
      {"reason", state.reason},
      {"services", services},
  };
  return root.dump(2) + "\n";
}

RunState parse_state(const std::string& json_text, const std::string& label) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(label + ": malformed JSON: " + e.what());
  }
  const Reader r(label);
  RunState state;
  state.deployment = r.get<std::string>(root, "deployment", "");
  state.file = r.get<std::string>(root, "file", "");
  // Absent in the state of launchers older than hosts: the whole deployment.
  if (root.is_object() && root.contains("host")) state.host = r.get<std::string>(root, "host", "");
  state.domain = r.get<int>(root, "domain", "");
  state.run_dir = r.get<std::string>(root, "run_dir", "");
  state.status =
      enum_from(kSupervisorNames, r.get<std::string>(root, "status", ""), label + ": status");
  state.supervisor.pid = r.get<pid_t>(root, "supervisor_pid", "");
  state.supervisor.start_ticks = r.get<std::uint64_t>(root, "supervisor_start_ticks", "");
  state.started_at_s = r.get<double>(root, "started_at_s", "");
  state.grace_s = r.get<double>(root, "grace_s", "");
  state.exit_code = r.get_optional<int>(root, "exit_code", "");
  state.reason = r.get<std::string>(root, "reason", "");
  const json& services = r.at(root, "services", "");
  if (!services.is_array()) throw std::runtime_error(label + ": services is not an array");
  for (std::size_t i = 0; i < services.size(); ++i) {
    const json& s = services[i];
    const std::string path = "services[" + std::to_string(i) + "]";
    ServiceState out;
    out.name = r.get<std::string>(s, "name", path);
    out.status = enum_from(kServiceNames, r.get<std::string>(s, "status", path),
                           label + ": " + path + ".status");
    out.process.pid = r.get<pid_t>(s, "pid", path);
    out.process.start_ticks = r.get<std::uint64_t>(s, "start_ticks", path);
    out.started_at_s = r.get<double>(s, "started_at_s", path);
    out.exited_at_s = r.get<double>(s, "exited_at_s", path);
    out.exit_status = r.get_optional<int>(s, "exit_status", path);
    out.signal = r.get_optional<std::string>(s, "signal", path);
    out.error = r.get<std::string>(s, "error", path);
    out.stopped_by_launcher = r.get<bool>(s, "stopped_by_launcher", path);
    out.killed_after_grace = r.get<bool>(s, "killed_after_grace", path);
    out.critical = r.get<bool>(s, "critical", path);
    out.exit_ends_deployment = r.get<bool>(s, "exit_ends_deployment", path);
    out.restart = r.get_or<std::string>(s, "restart", path, "never");
    out.restarts = r.get_or<int>(s, "restarts", path, 0);
    if (s.find("last_exit") != s.end() && !s.at("last_exit").is_null()) {
      const json& last = s.at("last_exit");
      const std::string last_path = path + ".last_exit";
      ExitRecord record;
      record.exit_status = r.get_optional<int>(last, "exit_status", last_path);
      record.signal = r.get_optional<std::string>(last, "signal", last_path);
      record.at_s = r.get<double>(last, "at_s", last_path);
      out.last_exit = record;
    }
    out.restart_at_s = r.get_or<double>(s, "restart_at_s", path, 0.0);
    out.segment = r.get<std::string>(s, "segment", path);
    out.log_path = r.get<std::string>(s, "log", path);
    out.executable = r.get<std::string>(s, "executable", path);
    out.argv = r.get<std::vector<std::string>>(s, "argv", path);
    state.services.push_back(std::move(out));
  }
  return state;
}

void write_state_file(const RunState& state) {
  const fs::path target = state_file_path(state.run_dir);
  const fs::path temporary = state.run_dir / "state.json.tmp";
  const std::string text = format_state(state);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(temporary.string() + ": cannot create: " + std::strerror(errno));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw std::runtime_error(temporary.string() + ": cannot write: " + std::strerror(error));
    }
    written += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    throw std::runtime_error(target.string() + ": cannot replace: " + std::strerror(errno));
  }
}

RunState read_state_file(const fs::path& run_dir) {
  const fs::path file = state_file_path(run_dir);
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error(file.string() + ": cannot open (is this a vdr-launch run directory?)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_state(text.str(), file.string());
}

}  // namespace vdr::launcher
