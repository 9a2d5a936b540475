#include <vdr/launcher/deployment.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <vdr/launcher/expand.hpp>
#include <vdr/yaml/yaml.hpp>

namespace vdr::launcher {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, 8> kDeploymentKeys{
    "name", "domain", "link", "env", "security", "discovery", "hosts", "services"};
constexpr std::array<std::string_view, 1> kSecurityKeys{"dir"};
constexpr std::array<std::string_view, 5> kHostKeys{"name", "address", "interface", "segment",
                                                    "discovery_server"};
constexpr std::array<std::string_view, 1> kDiscoveryServerKeys{"port"};
constexpr std::array<std::string_view, 15> kServiceKeys{"name",
                                                        "host",
                                                        "program",
                                                        "args",
                                                        "env",
                                                        "segment",
                                                        "critical",
                                                        "start_after_s",
                                                        "exit_ends_deployment",
                                                        "pass_domain",
                                                        "restart",
                                                        "restart_backoff_s",
                                                        "restart_backoff_max_s",
                                                        "restart_limit",
                                                        "identity"};
constexpr std::array<std::string_view, 2> kRestartLimitKeys{"count", "window_s"};
// Set by the launcher for every service; a file may neither set nor override them.
constexpr std::array<std::string_view, 13> kReservedEnv{"VDR_DEPLOYMENT",
                                                        "VDR_SERVICE",
                                                        "VDR_DOMAIN",
                                                        "VDR_SEGMENT",
                                                        "VDR_MODELS",
                                                        "VDR_DEPLOY",
                                                        "VDR_RUN_DIR",
                                                        "VDR_RUN_ID",
                                                        "VDR_HOST",
                                                        "VDR_DDS_INTERFACE",
                                                        "VDR_DISCOVERY_SERVERS",
                                                        "VDR_SECURITY_DIR",
                                                        "VDR_SECURITY_IDENTITY"};
// The supervisor's own log in the run directory is supervisor.log.
constexpr std::string_view kReservedServiceName = "supervisor";

template <std::size_t N>
std::string join(const std::array<std::string_view, N>& words) {
  std::string out;
  for (const auto word : words) {
    if (!out.empty()) out += ", ";
    out += word;
  }
  return out;
}

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& words, std::string_view word) {
  return std::find(words.begin(), words.end(), word) != words.end();
}

bool is_file_name_safe(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

// Dotted-quad IPv4, each part 0..255 without leading zeros.
bool is_ipv4(const std::string& text) {
  int parts = 0;
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t end = text.find('.', at);
    if (end == std::string::npos) end = text.size();
    const std::string part = text.substr(at, end - at);
    if (part.empty() || part.size() > 3 || (part.size() > 1 && part[0] == '0')) return false;
    if (!std::all_of(part.begin(), part.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; })) {
      return false;
    }
    if (std::stoi(part) > 255) return false;
    ++parts;
    at = end + 1;
  }
  return parts == 4;
}

bool is_env_name(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())) != 0) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

constexpr yaml::Raise kRaise = &yaml::raise<DeploymentError>;

using yaml::describe;

// Walks the YAML tree; every message carries "<file>:<line>:<column>: <key path>".
class Parser {
 public:
  explicit Parser(std::string file) : r_(std::move(file), kRaise, "deployment") {}

  DeploymentSpec parse(std::string_view yaml_text) {
    const YAML::Node root = yaml::parse(std::string(yaml_text), r_.source(), kRaise);
    if (!root.IsMap()) {
      r_.fail(root, "",
              "expected a map with keys " + join(kDeploymentKeys) + ", got " + describe(root));
    }
    DeploymentSpec spec;
    spec.file = r_.source();
    r_.check_keys(root, "", kDeploymentKeys);

    const YAML::Node name = r_.require(root, "", "name");
    spec.name = r_.scalar(name, "name");
    if (!is_file_name_safe(spec.name)) {
      r_.fail(
          name, "name",
          "'" + spec.name + "' is not a valid deployment name (letters, digits, '_', '-', '.')");
    }
    if (const YAML::Node domain = root["domain"]; domain) spec.domain = domain_id(domain, "domain");
    if (const YAML::Node link = root["link"]; link) {
      spec.link = text(link, "link");
      if (spec.link->text.empty())
        r_.fail(link, "link", "expected a link preset or custom:... text");
    }
    if (const YAML::Node security = root["security"]; security) {
      if (!security.IsMap()) {
        r_.fail(security, "security", "expected a map with key dir, got " + describe(security));
      }
      r_.check_keys(security, "security", kSecurityKeys);
      const YAML::Node dir = r_.require(security, "security", "dir");
      spec.security_dir = text(dir, "security.dir");
      if (spec.security_dir->text.empty()) {
        r_.fail(dir, "security.dir", "expected the directory deploy/security/vdr-pki wrote");
      }
    }
    if (const YAML::Node env = root["env"]; env) spec.env = environment(env, "env");
    const YAML::Node discovery = root["discovery"];
    if (discovery) {
      const std::string mode = discovery.IsScalar() ? discovery.Scalar() : std::string();
      if (mode == "multicast") {
        spec.discovery = DiscoveryMode::kMulticast;
      } else if (mode == "server") {
        spec.discovery = DiscoveryMode::kServer;
      } else {
        r_.fail(discovery, "discovery", "expected multicast or server, got " + describe(discovery));
      }
    }
    if (const YAML::Node hosts = root["hosts"]; hosts) spec.hosts = parse_hosts(hosts);
    if (spec.discovery == DiscoveryMode::kServer) {
      const bool any_server =
          std::any_of(spec.hosts.begin(), spec.hosts.end(),
                      [](const HostSpec& h) { return h.discovery_server_port.has_value(); });
      if (!any_server) {
        r_.fail(discovery, "discovery",
                "server needs at least one host with a discovery_server in hosts");
      }
    } else {
      for (std::size_t i = 0; i < spec.hosts.size(); ++i) {
        if (spec.hosts[i].discovery_server_port) {
          const std::string path = yaml::index_path("hosts", i) + " (" + spec.hosts[i].name + ")";
          r_.fail(root["hosts"][i]["discovery_server"], path + ".discovery_server",
                  "has no effect without discovery: server at the top of the file");
        }
      }
    }

    const YAML::Node services = r_.require(root, "", "services");
    if (!services.IsSequence() || services.size() == 0) {
      r_.fail(services, "services",
              "expected a non-empty list of services, got " +
                  (services.IsSequence() ? "an empty list" : describe(services)));
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < services.size(); ++i) {
      const std::string path = yaml::index_path("services", i);
      ServiceSpec service = parse_service(services[i], path);
      check_host(service, services[i], path, spec.hosts);
      if (!names.insert(service.name).second) {
        r_.fail(services[i]["name"], path + ".name",
                "duplicate service name '" + service.name + "'");
      }
      spec.services.push_back(std::move(service));
    }
    return spec;
  }

 private:
  std::vector<HostSpec> parse_hosts(const YAML::Node& hosts) const {
    if (!hosts.IsSequence() || hosts.size() == 0) {
      r_.fail(hosts, "hosts",
              "expected a non-empty list of hosts, got " +
                  (hosts.IsSequence() ? "an empty list" : describe(hosts)));
    }
    std::vector<HostSpec> out;
    std::set<std::string> names;
    std::map<std::string, std::string> address_owner;
    int servers = 0;
    for (std::size_t i = 0; i < hosts.size(); ++i) {
      const std::string index_path = yaml::index_path("hosts", i);
      const YAML::Node node = hosts[i];
      if (!node.IsMap()) r_.fail(node, index_path, "expected a host map, got " + describe(node));
      HostSpec host;
      const YAML::Node name = r_.require(node, index_path, "name");
      host.name = r_.scalar(name, index_path + ".name");
      if (!is_file_name_safe(host.name)) {
        r_.fail(name, index_path + ".name",
                "'" + host.name + "' is not a valid host name (letters, digits, '_', '-', '.')");
      }
      const std::string path = index_path + " (" + host.name + ")";
      if (!names.insert(host.name).second) {
        r_.fail(name, index_path + ".name", "duplicate host name '" + host.name + "'");
      }
      host.location = where(node, path);
      r_.check_keys(node, path, kHostKeys);
      if (const YAML::Node v = node["address"]; v) {
        host.address = r_.scalar(v, path + ".address");
        host.address_location = where(v, path + ".address");
        if (!is_ipv4(host.address)) {
          r_.fail(v, path + ".address",
                  "expected an IPv4 address such as 192.168.1.10, got " + describe(v));
        }
        const auto [it, fresh] = address_owner.emplace(host.address, host.name);
        if (!fresh) {
          r_.fail(v, path + ".address",
                  "address " + host.address + " is also the address of host " + it->second);
        }
      }
      if (const YAML::Node v = node["interface"]; v) {
        if (node["address"]) {
          r_.fail(v, path + ".interface", "give either address or interface, not both");
        }
        host.interface = r_.scalar(v, path + ".interface");
        host.interface_location = where(v, path + ".interface");
        if (host.interface.empty() || host.interface.size() > 15 ||
            host.interface.find_first_of("/ :") != std::string::npos) {
          r_.fail(v, path + ".interface",
                  "expected a network interface name such as eth0, got " + describe(v));
        }
      }
      const YAML::Node segment = r_.require(node, path, "segment");
      const auto parsed =
          segment.IsScalar() ? link::link_segment_from_string(segment.Scalar()) : std::nullopt;
      if (!parsed)
        r_.fail(segment, path + ".segment", "expected ground or space, got " + describe(segment));
      host.segment = *parsed;
      if (const YAML::Node server = node["discovery_server"]; server) {
        const std::string server_path = path + ".discovery_server";
        if (!server.IsMap()) {
          r_.fail(server, server_path, "expected a map with key port, got " + describe(server));
        }
        r_.check_keys(server, server_path, kDiscoveryServerKeys);
        const YAML::Node port = r_.require(server, server_path, "port");
        int value = 0;
        if (!port.IsScalar() || !YAML::convert<int>::decode(port, value) || value < 1 ||
            value > 65535) {
          r_.fail(port, server_path + ".port",
                  "expected a UDP port, an integer in 1..65535, got " + describe(port));
        }
        if (host.address.empty()) {
          r_.fail(server, server_path,
                  "a discovery server host needs an address (the other hosts connect to it)");
        }
        if (++servers > kMaxDiscoveryServers) {
          r_.fail(server, server_path,
                  "more than " + std::to_string(kMaxDiscoveryServers) + " discovery servers");
        }
        host.discovery_server_port = value;
      }
      out.push_back(std::move(host));
    }
    return out;
  }

  // A service of a file with hosts names one of them, and a segment of its own only if it is
  // its host's; the host's segment becomes the service's.
  void check_host(ServiceSpec& service, const YAML::Node& node, const std::string& index_path,
                  const std::vector<HostSpec>& hosts) const {
    const std::string path = index_path + " (" + service.name + ")";
    if (service.name == kDiscoveryServerService) {
      r_.fail(node["name"], index_path + ".name",
              std::string("'") + kDiscoveryServerService +
                  "' is reserved for the discovery servers the launcher runs");
    }
    const YAML::Node host = node["host"];
    if (hosts.empty()) {
      if (host) r_.fail(host, path + ".host", "names a host, but the file has no hosts section");
      return;
    }
    if (!host) r_.fail(node, path, "missing key 'host' (every service names its host)");
    service.host = r_.scalar(host, path + ".host");
    const auto it = std::find_if(hosts.begin(), hosts.end(),
                                 [&](const HostSpec& h) { return h.name == service.host; });
    if (it == hosts.end()) {
      std::string known;
      for (const HostSpec& h : hosts) known += (known.empty() ? "" : ", ") + h.name;
      r_.fail(host, path + ".host", "unknown host '" + service.host + "' (hosts: " + known + ")");
    }
    if (service.segment && *service.segment != it->segment) {
      r_.fail(node["segment"], path + ".segment",
              std::string(to_string(*service.segment)) + " contradicts the segment of its host " +
                  it->name + " (" + std::string(to_string(it->segment)) +
                  "); leave it out to take the host's");
    }
    service.segment = it->segment;
  }

  std::string where(const YAML::Node& node, const std::string& path) const {
    return r_.where(node) + ": " + path;
  }

  SourceText text(const YAML::Node& node, const std::string& path) const {
    return SourceText{r_.scalar(node, path), where(node, path)};
  }

  int domain_id(const YAML::Node& node, const std::string& path) const {
    int value = -1;
    if (!node.IsScalar() || !YAML::convert<int>::decode(node, value) || value < 0 ||
        value > kMaxDomainId) {
      r_.fail(node, path,
              "expected a DDS domain id, an integer in 0.." + std::to_string(kMaxDomainId) +
                  ", got " + describe(node));
    }
    return value;
  }

  double seconds(const YAML::Node& node, const std::string& path) const {
    double value = -1.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value) ||
        value < 0.0) {
      r_.fail(node, path, "expected a finite number of seconds >= 0, got " + describe(node));
    }
    return value;
  }

  std::vector<std::pair<std::string, SourceText>> environment(const YAML::Node& node,
                                                              const std::string& path) const {
    if (!node.IsMap()) {
      r_.fail(node, path, "expected a map of variable names to values, got " + describe(node));
    }
    r_.remember_keys(node);
    std::vector<std::pair<std::string, SourceText>> out;
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar() || !is_env_name(key.Scalar())) {
        r_.fail(key, path,
                "invalid environment variable name " + describe(key) +
                    " (letters, digits and '_', not starting with a digit)");
      }
      const std::string& name = key.Scalar();
      if (contains(kReservedEnv, name)) {
        r_.fail(key, path, "'" + name + "' is set by the launcher and cannot be set in the file");
      }
      if (!seen.insert(name).second) r_.fail(key, path, "duplicate key '" + name + "'");
      out.emplace_back(name, text(it->second, path + "." + name));
    }
    return out;
  }

  ServiceSpec parse_service(const YAML::Node& node, const std::string& index_path) const {
    if (!node.IsMap()) {
      r_.fail(node, index_path, "expected a service map, got " + describe(node));
    }
    ServiceSpec service;
    const YAML::Node name = r_.require(node, index_path, "name");
    service.name = r_.scalar(name, index_path + ".name");
    if (!is_file_name_safe(service.name)) {
      r_.fail(
          name, index_path + ".name",
          "'" + service.name + "' is not a valid service name (letters, digits, '_', '-', '.')");
    }
    if (service.name == kReservedServiceName) {
      r_.fail(name, index_path + ".name", "'supervisor' is reserved for the launcher's own log");
    }
    // From here on the path names the service, which is easier to find in a long file.
    const std::string path = index_path + " (" + service.name + ")";
    service.location = where(node, path);
    r_.check_keys(node, path, kServiceKeys);

    service.program = text(r_.require(node, path, "program"), path + ".program");
    if (service.program.text.empty()) {
      r_.fail(node["program"], path + ".program", "must not be empty");
    }

    if (const YAML::Node args = node["args"]; args) {
      if (!args.IsSequence()) {
        r_.fail(args, path + ".args", "expected a list of strings, got " + describe(args));
      }
      for (std::size_t i = 0; i < args.size(); ++i) {
        service.args.push_back(text(args[i], yaml::index_path(path + ".args", i)));
      }
    }
    if (const YAML::Node env = node["env"]; env) service.env = environment(env, path + ".env");
    if (const YAML::Node segment = node["segment"]; segment) {
      const auto parsed =
          segment.IsScalar() ? link::link_segment_from_string(segment.Scalar()) : std::nullopt;
      if (!parsed)
        r_.fail(segment, path + ".segment", "expected ground or space, got " + describe(segment));
      service.segment = parsed;
    }
    if (const YAML::Node v = node["critical"]; v)
      service.critical = r_.boolean(v, path + ".critical");
    if (const YAML::Node v = node["exit_ends_deployment"]; v) {
      service.exit_ends_deployment = r_.boolean(v, path + ".exit_ends_deployment");
    }
    if (const YAML::Node v = node["pass_domain"]; v)
      service.pass_domain = r_.boolean(v, path + ".pass_domain");
    if (const YAML::Node v = node["start_after_s"]; v)
      service.start_after_s = seconds(v, path + ".start_after_s");
    if (const YAML::Node v = node["identity"]; v) {
      service.identity = r_.scalar(v, path + ".identity");
      if (!is_file_name_safe(service.identity)) {
        r_.fail(v, path + ".identity",
                "'" + service.identity +
                    "' is not a valid identity name (letters, digits, '_', '-', '.')");
      }
    }

    service.restart = restart_policy(node, path, service.exit_ends_deployment);

    if (service.pass_domain) {
      for (const SourceText& arg : service.args) {
        if (arg.text == "--domain" || arg.text.rfind("--domain=", 0) == 0) {
          throw DeploymentError(
              arg.location +
              ": the launcher passes --domain itself (set pass_domain: false to pass your own)");
        }
      }
    }
    return service;
  }

  RestartPolicy restart_policy(const YAML::Node& service, const std::string& path,
                               bool exit_ends_deployment) const {
    RestartPolicy policy;
    const YAML::Node mode = service["restart"];
    if (mode) {
      const auto parsed = mode.IsScalar() ? restart_mode_from_string(mode.Scalar()) : std::nullopt;
      if (!parsed) {
        r_.fail(mode, path + ".restart",
                "expected never, on-failure or always, got " + describe(mode));
      }
      policy.mode = *parsed;
      if (policy.mode == RestartMode::kAlways && exit_ends_deployment) {
        r_.fail(mode, path + ".restart",
                "always contradicts exit_ends_deployment: true (its clean exit ends the "
                "deployment); use on-failure");
      }
    }
    // Settings that only a restarting service uses are refused elsewhere, lest a file look as if
    // it restarted a service that it does not.
    for (const std::string_view key :
         {"restart_backoff_s", "restart_backoff_max_s", "restart_limit"}) {
      const YAML::Node v = service[std::string(key)];
      if (v && policy.mode == RestartMode::kNever) {
        r_.fail(v, path + "." + std::string(key),
                "has no effect without restart: on-failure or always");
      }
    }
    if (const YAML::Node v = service["restart_backoff_s"]; v) {
      policy.backoff_s = seconds(v, path + ".restart_backoff_s");
      policy.backoff_max_s = std::max(policy.backoff_max_s, policy.backoff_s);
    }
    if (const YAML::Node v = service["restart_backoff_max_s"]; v) {
      policy.backoff_max_s = seconds(v, path + ".restart_backoff_max_s");
      if (policy.backoff_max_s < policy.backoff_s) {
        r_.fail(v, path + ".restart_backoff_max_s",
                "must not be less than restart_backoff_s (" +
                    yaml::format_number(policy.backoff_s) + "), got " + describe(v));
      }
    }
    if (const YAML::Node limit = service["restart_limit"]; limit) {
      const std::string limit_path = path + ".restart_limit";
      if (!limit.IsMap()) {
        r_.fail(limit, limit_path,
                "expected a map with keys count and window_s, got " + describe(limit));
      }
      r_.check_keys(limit, limit_path, kRestartLimitKeys);
      if (const YAML::Node count = limit["count"]; count) {
        int value = 0;
        if (!count.IsScalar() || !YAML::convert<int>::decode(count, value) || value < 1) {
          r_.fail(count, limit_path + ".count",
                  "expected an integer >= 1 (restarts), got " + describe(count));
        }
        policy.limit_count = value;
      }
      if (const YAML::Node window = limit["window_s"]; window) {
        double value = 0.0;
        if (!window.IsScalar() || !YAML::convert<double>::decode(window, value) ||
            !std::isfinite(value) || value <= 0.0) {
          r_.fail(window, limit_path + ".window_s",
                  "expected a finite number of seconds > 0, got " + describe(window));
        }
        policy.limit_window_s = value;
      }
    }
    return policy;
  }

  yaml::Reader r_;
};

bool is_executable_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

using Scope = std::map<std::string, std::string>;

VariableLookup lookup_in(const Scope& scope) {
  return [&scope](const std::string& name) -> std::optional<std::string> {
    const auto it = scope.find(name);
    if (it == scope.end()) return std::nullopt;
    return it->second;
  };
}

// The IPv4 address participants of `host` bind to on this machine: its address, which must be
// one of this machine's, or that of its interface; empty when the host names neither.
std::string host_address(const HostSpec& host,
                         const std::map<std::string, std::string>& interfaces) {
  std::string local;
  for (const auto& [name, address] : interfaces)
    local += (local.empty() ? "" : ", ") + name + " " + address;
  if (local.empty()) local = "none";
  if (!host.interface.empty()) {
    const auto it = interfaces.find(host.interface);
    if (it == interfaces.end()) {
      throw DeploymentError(host.interface_location + ": this machine has no interface '" +
                            host.interface + "' with an IPv4 address (it has: " + local + ")");
    }
    return it->second;
  }
  if (host.address.empty()) return {};
  for (const auto& entry : interfaces) {
    if (entry.second == host.address) return host.address;
  }
  throw DeploymentError(host.address_location + ": " + host.address +
                        " is not an address of this machine (wrong --host?; it has: " + local +
                        ")");
}

// "<id>:<segment>@<address>:<port>" of every discovery server, comma-separated, ids in file order
// (the format of $VDR_DISCOVERY_SERVERS, vdr/dds/dds.hpp).
std::string server_list(const std::vector<HostSpec>& hosts) {
  std::string out;
  int id = 0;
  for (const HostSpec& h : hosts) {
    if (!h.discovery_server_port) continue;
    if (!out.empty()) out += ",";
    out += std::to_string(id++) + ":" + std::string(to_string(h.segment)) + "@" + h.address + ":" +
           std::to_string(*h.discovery_server_port);
  }
  return out;
}

int server_id(const std::vector<HostSpec>& hosts, const HostSpec& host) {
  int id = 0;
  for (const HostSpec& h : hosts) {
    if (&h == &host) return id;
    if (h.discovery_server_port) ++id;
  }
  return id;
}

// The launcher's own service on a discovery server host: vdr-discovery-server, on the host's
// segment and link like any service, restarted whenever it ends.
ServicePlan discovery_server_plan(const DeploymentSpec& spec, const HostSpec& host,
                                  const DeploymentPlan& plan, const LaunchSettings& settings,
                                  const Scope& deployment_scope, const Scope& deployment_env) {
  Scope full = deployment_scope;
  for (const auto& [key, value] : deployment_env) full[key] = value;
  full["VDR_SERVICE"] = kDiscoveryServerService;
  full["VDR_SEGMENT"] = std::string(to_string(host.segment));
  ServicePlan out;
  out.name = kDiscoveryServerService;
  out.host = host.name;
  out.segment = host.segment;
  out.restart.mode = RestartMode::kAlways;
  out.log_path = settings.run_dir / (out.name + ".log");
  const auto path_it = full.find("PATH");
  const auto executable = resolve_program(kDiscoveryServerProgram, settings.bin_dir,
                                          path_it == full.end() ? std::string() : path_it->second);
  if (!executable) {
    throw DeploymentError(host.location + ".discovery_server: program '" + kDiscoveryServerProgram +
                          "' not found: not an executable file in the " + "bin dir " +
                          settings.bin_dir.string() + " nor on PATH");
  }
  out.executable = *executable;
  out.argv = {kDiscoveryServerProgram,
              "--id",
              std::to_string(server_id(spec.hosts, host)),
              "--address",
              host.address,
              "--port",
              std::to_string(*host.discovery_server_port),
              "--domain",
              std::to_string(plan.domain)};
  for (const auto& [key, value] : full) out.environment.push_back(key + "=" + value);
  return out;
}

}  // namespace

std::string_view to_string(DiscoveryMode mode) {
  return mode == DiscoveryMode::kServer ? "server" : "multicast";
}

bool is_variable_name(const std::string& name) { return is_env_name(name); }

bool is_launcher_variable(const std::string& name) { return contains(kReservedEnv, name); }

DeploymentSpec parse_deployment(std::string_view yaml_text, const std::string& file_label) {
  return Parser(file_label).parse(yaml_text);
}

DeploymentSpec parse_deployment_file(const fs::path& file) {
  return parse_deployment(yaml::read_file(file.string(), kRaise), file.string());
}

std::optional<fs::path> resolve_program(const std::string& program, const fs::path& bin_dir,
                                        const std::string& search_path) {
  const fs::path as_written(program);
  if (as_written.is_absolute()) {
    if (is_executable_file(as_written)) return as_written.lexically_normal();
    return std::nullopt;
  }
  const fs::path in_bin = fs::absolute(bin_dir / as_written).lexically_normal();
  if (is_executable_file(in_bin)) return in_bin;
  if (program.find('/') != std::string::npos) return std::nullopt;
  std::size_t begin = 0;
  while (begin <= search_path.size()) {
    std::size_t end = search_path.find(':', begin);
    if (end == std::string::npos) end = search_path.size();
    // POSIX: an empty PATH entry means the current directory.
    const fs::path dir =
        end == begin ? fs::path(".") : fs::path(search_path.substr(begin, end - begin));
    const fs::path candidate = fs::absolute(dir / as_written).lexically_normal();
    if (is_executable_file(candidate)) return candidate;
    begin = end + 1;
  }
  return std::nullopt;
}

DeploymentPlan plan_deployment(const DeploymentSpec& spec, const LaunchSettings& settings) {
  DeploymentPlan plan;
  plan.file = spec.file;
  plan.name = spec.name;
  plan.domain = settings.domain_override.value_or(spec.domain);
  if (plan.domain < 0 || plan.domain > kMaxDomainId) {
    throw DeploymentError(spec.file + ": domain " + std::to_string(plan.domain) +
                          " is out of range 0.." + std::to_string(kMaxDomainId));
  }
  plan.run_dir = settings.run_dir;

  const HostSpec* own_host = nullptr;
  if (settings.host) {
    if (spec.hosts.empty()) {
      throw DeploymentError(spec.file + ": --host " + *settings.host +
                            ": the file has no hosts section");
    }
    for (const HostSpec& h : spec.hosts) {
      if (h.name == *settings.host) own_host = &h;
    }
    if (own_host == nullptr) {
      std::string known;
      for (const HostSpec& h : spec.hosts) known += (known.empty() ? "" : ", ") + h.name;
      throw DeploymentError(spec.file + ": --host " + *settings.host +
                            ": no such host (hosts: " + known + ")");
    }
    plan.host = own_host->name;
    plan.address = host_address(*own_host, settings.interfaces);
    if (spec.discovery == DiscoveryMode::kServer) plan.discovery_servers = server_list(spec.hosts);
  }

  // Scope of the deployment's env values: the launcher's environment plus the built-ins.
  Scope deployment_scope = settings.environment;
  deployment_scope["VDR_DEPLOYMENT"] = spec.name;
  deployment_scope["VDR_DOMAIN"] = std::to_string(plan.domain);
  deployment_scope["VDR_MODELS"] = settings.models_dir.string();
  deployment_scope["VDR_DEPLOY"] = settings.deploy_dir.string();
  deployment_scope["VDR_RUN_DIR"] = settings.run_dir.string();
  if (!settings.run_id.empty()) deployment_scope["VDR_RUN_ID"] = settings.run_id;
  Scope deployment_env;
  for (const auto& [key, value] : spec.env)
    deployment_env[key] = expand_variables(value, lookup_in(deployment_scope));
  if (settings.link_override) {
    plan.link = *settings.link_override;
  } else if (spec.link) {
    plan.link = expand_variables(*spec.link, lookup_in(deployment_scope));
  }
  if (!plan.link.empty()) deployment_env["VDR_LINK"] = plan.link;
  std::string security_location = spec.file + ": --security";
  if (settings.security_override) {
    if (!settings.security_override->empty()) plan.security_dir = *settings.security_override;
  } else if (spec.security_dir) {
    plan.security_dir = expand_variables(*spec.security_dir, lookup_in(deployment_scope));
    security_location = spec.security_dir->location;
    if (plan.security_dir.empty())
      throw DeploymentError(security_location + ": the directory expands to nothing");
  }
  if (!plan.security_dir.empty()) {
    plan.security_dir = fs::absolute(plan.security_dir).lexically_normal();
    std::error_code ec;
    if (!fs::is_directory(plan.security_dir, ec)) {
      throw DeploymentError(security_location + ": " + plan.security_dir.string() +
                            " is not a directory (create it with deploy/security/vdr-pki --out " +
                            plan.security_dir.string() + " --deployment " + spec.file + ")");
    }
    if (spec.discovery == DiscoveryMode::kServer) {
      throw DeploymentError(security_location +
                            ": DDS Security with 'discovery: server' is not supported yet: the "
                            "discovery servers have no identity, so no secured participant would "
                            "discover another (docs/security.md)");
    }
  }
  if (own_host != nullptr) {
    deployment_scope["VDR_HOST"] = own_host->name;
    if (!plan.address.empty()) deployment_scope["VDR_DDS_INTERFACE"] = plan.address;
    if (!plan.discovery_servers.empty())
      deployment_scope["VDR_DISCOVERY_SERVERS"] = plan.discovery_servers;
  }

  if (own_host != nullptr && own_host->discovery_server_port) {
    plan.services.push_back(
        discovery_server_plan(spec, *own_host, plan, settings, deployment_scope, deployment_env));
  }

  for (const ServiceSpec& service : spec.services) {
    if (own_host != nullptr && service.host != own_host->name) continue;
    Scope service_scope = deployment_scope;
    for (const auto& [key, value] : deployment_env) service_scope[key] = value;
    service_scope["VDR_SERVICE"] = service.name;
    if (service.segment) service_scope["VDR_SEGMENT"] = std::string(to_string(*service.segment));

    Scope full = service_scope;
    for (const auto& [key, value] : service.env)
      full[key] = expand_variables(value, lookup_in(service_scope));
    if (!plan.security_dir.empty()) {
      const std::string identity = service.identity.empty() ? service.name : service.identity;
      const fs::path folder = plan.security_dir / "identities" / identity;
      std::error_code ec;
      if (!fs::is_directory(folder, ec)) {
        throw DeploymentError(service.location + ": no DDS Security identity '" + identity + "': " +
                              folder.string() + " is missing (run deploy/security/vdr-pki --out " +
                              plan.security_dir.string() + " --deployment " + spec.file + ")");
      }
      full["VDR_SECURITY_DIR"] = plan.security_dir.string();
      full["VDR_SECURITY_IDENTITY"] = identity;
    }

    ServicePlan out;
    out.name = service.name;
    out.host = service.host;
    out.segment = service.segment;
    out.critical = service.critical;
    out.exit_ends_deployment = service.exit_ends_deployment;
    out.start_after_s = service.start_after_s;
    out.restart = service.restart;
    out.log_path = settings.run_dir / (service.name + ".log");

    const std::string program = expand_variables(service.program, lookup_in(full));
    if (program.empty())
      throw DeploymentError(service.program.location + ": the program expands to nothing");
    const auto path_it = full.find("PATH");
    const std::string search_path = path_it == full.end() ? std::string() : path_it->second;
    const auto executable = resolve_program(program, settings.bin_dir, search_path);
    if (!executable) {
      std::string where;
      if (fs::path(program).is_absolute()) {
        where = "it is not an executable file";
      } else if (program.find('/') != std::string::npos) {
        where = "not an executable file in the bin dir " + settings.bin_dir.string();
      } else {
        where =
            "not an executable file in the bin dir " + settings.bin_dir.string() + " nor on PATH";
      }
      throw DeploymentError(service.program.location + ": program '" + program +
                            "' not found: " + where);
    }
    out.executable = *executable;
    out.argv.push_back(program);
    for (const SourceText& arg : service.args)
      out.argv.push_back(expand_variables(arg, lookup_in(full)));
    if (service.pass_domain) {
      out.argv.emplace_back("--domain");
      out.argv.push_back(std::to_string(plan.domain));
    }
    for (const auto& [key, value] : full) {
      std::string entry = key;
      entry.append("=").append(value);
      out.environment.push_back(std::move(entry));
    }
    plan.services.push_back(std::move(out));
  }
  if (plan.services.empty()) {
    throw DeploymentError(spec.file + ": host " + plan.host + " has no services");
  }
  std::stable_sort(
      plan.services.begin(), plan.services.end(),
      [](const ServicePlan& a, const ServicePlan& b) { return a.start_after_s < b.start_after_s; });
  return plan;
}

}  // namespace vdr::launcher
