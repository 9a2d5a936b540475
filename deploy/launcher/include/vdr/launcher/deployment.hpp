#pragma once
// A deployment file (YAML) describes which services run as separate processes, with which
// arguments and environment. Loading happens in two steps:
//   parse_deployment*()  structure and types, nothing outside the file is consulted;
//   plan_deployment()    ${VAR} expansion, program lookup, final argv and environment.
// Every error is a DeploymentError whose message starts with "<file>:<line>:<column>: <key path>:".

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <vdr/launcher/restart.hpp>
#include <vdr/link/link.hpp>

namespace vdr::launcher {

class DeploymentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which side of the space link a service runs on: the segments of vdr_link, with their names
// (link::to_string(), link::link_segment_from_string()).
using link::LinkSegment;

// Text from the file that may hold ${VAR} references, with the place it came from.
struct SourceText {
  std::string text;
  // "<file>:<line>:<column>: <key path>", the prefix of every error about this text.
  std::string location;
};

struct ServiceSpec {
  std::string name;  // unique in the deployment; [A-Za-z0-9_.-]+ (it names the log file)
  SourceText program;
  std::vector<SourceText> args;
  std::vector<std::pair<std::string, SourceText>> env;  // in file order, keys unique
  std::optional<LinkSegment> segment;
  bool critical = true;
  bool exit_ends_deployment = false;
  // Append "--domain <id>" to the arguments (off for programs that do not speak DDS).
  bool pass_domain = true;
  double start_after_s = 0.0;  // >= 0, counted from the start of the deployment
  RestartPolicy restart;       // restart, restart_backoff_s, restart_backoff_max_s, restart_limit
  std::string location;        // of the service's mapping
  // Its DDS Security identity in the deployment's security dir; empty: the service's name.
  std::string identity;
};

struct DeploymentSpec {
  std::string file;  // as given, used in messages
  std::string name;  // [A-Za-z0-9_.-]+ (it names the default run directory)
  int domain = 0;    // DDS domain id, 0..232
  // The space link between the segments (docs/space_link.md): a preset or "custom:..." text that
  // every service gets as $VDR_LINK (a service's own env may still set VDR_LINK). Checked by each
  // service when it creates its participant.
  std::optional<SourceText> link;
  // `security: {dir: ...}`: DDS Security for every service (docs/security.md), the directory
  // deploy/security/vdr-pki wrote. Each service gets $VDR_SECURITY_DIR and
  // $VDR_SECURITY_IDENTITY (its `identity`, else its name).
  std::optional<SourceText> security_dir;
  std::vector<std::pair<std::string, SourceText>> env;
  std::vector<ServiceSpec> services;  // in file order, at least one
};

// Highest DDS domain id that the default RTPS port mapping allows.
inline constexpr int kMaxDomainId = 232;

// Parses YAML text; `file_label` names the input in messages.
DeploymentSpec parse_deployment(std::string_view yaml_text, const std::string& file_label);
// [A-Za-z_][A-Za-z0-9_]*, the names ${...} and env keys may use.
bool is_variable_name(const std::string& name);
// The variables the launcher sets for every service (VDR_DEPLOYMENT, VDR_SERVICE, VDR_DOMAIN,
// VDR_SEGMENT, VDR_MODELS, VDR_DEPLOY, VDR_RUN_DIR, VDR_RUN_ID, VDR_SECURITY_DIR,
// VDR_SECURITY_IDENTITY): neither a file nor --set may set them.
bool is_launcher_variable(const std::string& name);

// Reads and parses a file; a missing or unreadable file is a DeploymentError too.
DeploymentSpec parse_deployment_file(const std::filesystem::path& file);

// Where and how a deployment is started. Paths should be absolute (the plan's are made so).
struct LaunchSettings {
  std::optional<int> domain_override;
  // Replaces the file's `link` (e.g. from `vdr-launch run --link moon`).
  std::optional<std::string> link_override;
  // Replaces the file's `security.dir` (`vdr-launch run --security DIR`); empty: security off.
  std::optional<std::string> security_override;
  std::filesystem::path bin_dir;     // relative programs are looked up here first
  std::filesystem::path models_dir;  // ${VDR_MODELS}
  std::filesystem::path deploy_dir;  // ${VDR_DEPLOY}
  std::filesystem::path run_dir;     // ${VDR_RUN_DIR}; logs and state.json go here
  // ${VDR_RUN_ID}: one value per `vdr-launch run`/`start`, the same for every restart of a
  // service within it (a service that keeps state across its restarts tells its own run's
  // files from an older run's in a reused run directory by it).
  std::string run_id;
  // The launcher's own environment: the base of every service's environment, source of
  // ${VAR} expansion and of PATH for the program lookup.
  std::map<std::string, std::string> environment;
};

struct ServicePlan {
  std::string name;
  std::filesystem::path executable;  // absolute, exists and is executable
  // argv[0] is the program as written in the file; "--domain <id>" is last when pass_domain.
  std::vector<std::string> argv;
  std::vector<std::string> environment;  // "KEY=value", sorted by key, keys unique
  std::optional<LinkSegment> segment;
  bool critical = true;
  bool exit_ends_deployment = false;
  double start_after_s = 0.0;
  RestartPolicy restart;
  std::filesystem::path log_path;  // <run_dir>/<name>.log
};

struct DeploymentPlan {
  std::string file;
  std::string name;
  int domain = 0;
  std::string link;  // what every service gets as $VDR_LINK; empty: none set by the deployment
  // Absolute; what every service gets as $VDR_SECURITY_DIR; empty: not secured.
  std::filesystem::path security_dir;
  std::filesystem::path run_dir;
  // In start order: by start_after_s, ties in file order.
  std::vector<ServicePlan> services;
};

// Expands variables, resolves programs and builds each service's argv and environment.
// Environment of a service, later entries winning: the launcher's environment, the deployment's
// env, VDR_LINK from `link` (or settings.link_override), the service's env, then VDR_DEPLOYMENT,
// VDR_SERVICE, VDR_DOMAIN, VDR_SEGMENT (if set), VDR_MODELS, VDR_DEPLOY, VDR_RUN_DIR, and when
// secured VDR_SECURITY_DIR and VDR_SECURITY_IDENTITY (the identity's folder must exist in it). The
// file may not set those VDR_* keys itself.
DeploymentPlan plan_deployment(const DeploymentSpec& spec, const LaunchSettings& settings);

// Absolute path of the program: `program` itself when absolute; else <bin_dir>/<program> when that
// is an executable file; else, for a bare name, the first executable match on `search_path`
// (a PATH-style, colon-separated list). nullopt when there is none.
std::optional<std::filesystem::path> resolve_program(const std::string& program,
                                                     const std::filesystem::path& bin_dir,
                                                     const std::string& search_path);

}  // namespace vdr::launcher
