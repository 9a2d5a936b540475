#pragma once
// What vdr-experiment needs from a topology (a deployment file), checked
// before any run, and the vdr-launch command of one run. No processes are
// started here: the program spawns the command with the launcher's
// ChildProcess.

#include <vdr/experiment/metrics.hpp>
#include <vdr/experiment/sweep.hpp>
#include <vdr/glove/operator_source.hpp>
#include <vdr/launcher/process.hpp>

#include <vdr/launcher/restart.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vdr::experiment {

// Where the deployments, models and programs are, and where results go.
struct Folders {
  std::filesystem::path deploy_dir;  // has deployments/, models/
  std::filesystem::path models_dir;  // empty: <deploy_dir>/models
  std::filesystem::path bin_dir;     // vdr-launch and the services
  std::filesystem::path out;         // runs/<run>/ below it
};

struct TopologyService {
  std::string name;
  launcher::RestartMode restart{launcher::RestartMode::kNever};
};

// What a topology's deployment says about the experiment.
struct Topology {
  std::string name;                     // as given on the command line
  std::filesystem::path file;           // the deployment
  std::string recorder_segment;         // the grasp service's
  std::filesystem::path operator_file;  // the glove's --operator
  glove::OperatorConfig op;
  RunTask task;
  // The glove and the grasp service are in different segments: the
  // operator's perception crosses the link (a round trip per perception).
  bool operator_loop_crosses_link{false};
  std::vector<TopologyService> services;  // in start order
};

// Resolves `name` (a name in <deploy_dir>/deployments/ or a .yaml path) and
// checks that it is an operator experiment: a vdr-glove with --source
// operator --operator FILE that ends the deployment, a vdr-grasp with a
// segment, and no service whose VDR_LINK the deployment fixes (the
// experiment sets each run's). Throws OptionError naming the file and the
// service; the deployment's and the operator file's own errors pass through.
// `environment`: the one the runs will have (a marker replaces VDR_LINK).
Topology load_topology(const std::string& name, const Folders& folders,
                       std::map<std::string, std::string> environment);

// The vdr-launch command of `run`: the deployment on the run's domain with
// its link (VDR_LINK; VDR_SEGMENT left out, each service gets its own from
// the deployment), run directory <out>/runs/<run>, log launcher.log there.
launcher::SpawnRequest launch_request(const PlannedRun& run, const Topology& topology,
                                      const Folders& folders, double timeout_s,
                                      const std::map<std::string, std::string>& environment);

}  // namespace vdr::experiment
