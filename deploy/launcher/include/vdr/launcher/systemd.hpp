#pragma once
// `vdr-launch export systemd FILE --host NAME`: one systemd unit per service of a host's share, for
// a machine that runs its share without a terminal (docs/deployment.md).

#include <string>
#include <vector>

#include <vdr/launcher/deployment.hpp>

namespace vdr::launcher {

struct SystemdUnit {
  std::string file_name;  // "vdr-<deployment>-<service>.service" or "...-<host>.target"
  std::string text;
};

// The units of `plan` (from plan_deployment() with a host): one .service per service, with its
// argv, environment, log file, restart policy (never: no, on-failure, always; RestartSec from the
// backoff, StartLimitBurst/StartLimitIntervalSec from the limit), start delay and `grace_s` as the
// stop timeout; every service after the host's discovery server; and one .target that wants them
// all. Units are named after the deployment and the host, so that several can live side by side.
// The run directory (working directory and logs) must exist. systemd 252 (Debian 12) restarts
// after a fixed RestartSec: the launcher's doubling backoff is not reproduced.
std::vector<SystemdUnit> systemd_units(const DeploymentPlan& plan, double grace_s);

// A word of ExecStart= or Environment=, quoted for systemd: "..." with \ and " escaped, % as %%
// and $ as $$ (no specifier or variable expansion).
std::string systemd_quote(const std::string& word);

}  // namespace vdr::launcher
