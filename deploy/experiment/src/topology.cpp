#include <vdr/experiment/topology.hpp>

#include <vdr/launcher/deployment.hpp>

#include <algorithm>
#include <sstream>

namespace vdr::experiment {

namespace fs = std::filesystem;

namespace {

fs::path models_dir(const Folders& f) {
  return f.models_dir.empty() ? fs::absolute(f.deploy_dir) / "models" : fs::absolute(f.models_dir);
}

}  // namespace

Topology load_topology(const std::string& name, const Folders& folders,
                       std::map<std::string, std::string> environment) {
  Topology t;
  t.name = name;
  const bool is_path = name.find('/') != std::string::npos ||
                       (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0);
  t.file = is_path ? fs::absolute(name) : folders.deploy_dir / "deployments" / (name + ".yaml");
  if (!fs::is_regular_file(t.file)) {
    throw OptionError("--topologies: no deployment '" + name + "' (" + t.file.string() +
                      " does not exist)");
  }
  const launcher::DeploymentSpec spec = launcher::parse_deployment_file(t.file);
  launcher::LaunchSettings settings;
  settings.bin_dir = folders.bin_dir;
  settings.deploy_dir = fs::absolute(folders.deploy_dir);
  settings.models_dir = models_dir(folders);
  settings.run_dir = fs::absolute(folders.out) / "runs" / "check";
  settings.environment = std::move(environment);
  // A marker in place of the run's link: every service must get it unchanged.
  const std::string link_marker = "custom:delay=0.123456789";
  settings.environment["VDR_LINK"] = link_marker;
  const launcher::DeploymentPlan plan = launcher::plan_deployment(spec, settings);
  const launcher::ServicePlan* glove = nullptr;
  const launcher::ServicePlan* grasp = nullptr;
  for (const auto& s : plan.services) {
    const std::string program = s.executable.filename().string();
    if (program == "vdr-glove") glove = &s;
    if (program == "vdr-grasp") grasp = &s;
  }
  const std::string where = t.file.string() + ": ";
  for (const auto& s : plan.services) {
    if (std::find(s.environment.begin(), s.environment.end(), "VDR_LINK=" + link_marker) ==
        s.environment.end()) {
      throw OptionError(where + "service " + s.name +
                        " gets its VDR_LINK from the deployment; the experiment sets the link of "
                        "each run (remove the deployment's link)");
    }
  }
  if (!glove || !grasp) throw OptionError(where + "needs a vdr-glove and a vdr-grasp");
  if (!glove->exit_ends_deployment) {
    throw OptionError(where + "service " + glove->name +
                      " must end the deployment (exit_ends_deployment: true)");
  }
  if (!grasp->segment) throw OptionError(where + "service " + grasp->name + " has no segment");
  t.recorder_segment = std::string(link::to_string(*grasp->segment));
  t.operator_loop_crosses_link = glove->segment != grasp->segment;
  for (const auto& s : plan.services) t.services.push_back({s.name, s.restart.mode});
  for (std::size_t i = 0; i + 1 < glove->argv.size(); ++i) {
    if (glove->argv[i] == "--operator") t.operator_file = glove->argv[i + 1];
  }
  const bool operator_source =
      std::find(glove->argv.begin(), glove->argv.end(), "operator") != glove->argv.end();
  if (t.operator_file.empty() || !operator_source) {
    throw OptionError(where + "service " + glove->name +
                      " is not the operator model (--source operator --operator FILE)");
  }
  t.op = glove::OperatorConfig::from_yaml_file(t.operator_file.string());
  t.task.target_force_n = t.op.target_force_n;
  t.task.commanded_displacement_m = t.op.carry.offset_m;
  return t;
}

launcher::SpawnRequest launch_request(const PlannedRun& run, const Topology& topology,
                                      const Folders& folders, double timeout_s,
                                      const std::map<std::string, std::string>& environment) {
  const fs::path run_dir = fs::absolute(folders.out) / "runs" / run.name;
  std::map<std::string, std::string> env = environment;
  env.erase("VDR_SEGMENT");
  env["VDR_LINK"] = link_string(run);
  std::ostringstream timeout;
  timeout << timeout_s;
  launcher::SpawnRequest r;
  r.executable = folders.bin_dir / "vdr-launch";
  r.argv = {r.executable.string(),
            "run",
            topology.file.string(),
            "--domain",
            std::to_string(run.domain),
            "--run-dir",
            run_dir.string(),
            "--bin-dir",
            folders.bin_dir.string(),
            "--deploy-dir",
            fs::absolute(folders.deploy_dir).string(),
            "--timeout",
            timeout.str(),
            "--quiet"};
  if (!folders.models_dir.empty()) {
    r.argv.push_back("--models-dir");
    r.argv.push_back(fs::absolute(folders.models_dir).string());
  }
  r.environment = launcher::environment_entries(env);
  r.log_path = run_dir / "launcher.log";
  return r;
}

}  // namespace vdr::experiment
