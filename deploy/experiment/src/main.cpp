// vdr-experiment: the space-link experiment. For every topology (deployment),
// one-way delay and repeat it runs the deployment with vdr-launch under
// VDR_LINK, records the virtual environment's truth next to the grasp
// service, and computes the run's figures; then it writes runs.csv,
// summary.csv and one SVG per figure. docs/experiments.md.

#include "recorder.hpp"

#include <vdr/dds/shutdown.hpp>
#include <vdr/experiment/chaos.hpp>
#include <vdr/experiment/metrics.hpp>
#include <vdr/experiment/sweep.hpp>
#include <vdr/experiment/topology.hpp>
#include <vdr/launcher/deployment.hpp>
#include <vdr/launcher/process.hpp>
#include <vdr/launcher/state.hpp>
#include <vdr/link/link.hpp>
#include <vdr/topics/topics.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace vdr;
using Clock = std::chrono::steady_clock;
constexpr const char* kProgram = "vdr-experiment";
constexpr int kExitBadInput = 2;

struct Options {
  std::string delays{"0,0.1,0.27,0.5,1.28,3.5"};
  std::string topologies{"ve-in-space,local"};
  int repeats{3};
  std::optional<double> jitter_s;
  double loss{0.01};
  std::string out;
  std::string bin_dir;
  std::string deploy_dir{VDR_EXPERIMENT_DEFAULT_DEPLOY_DIR};
  std::string models_dir;
  int domain_base{100};
  double timeout_s{240.0};
  int chaos{0};  // kills per run
  std::string chaos_services_text{experiment::kDefaultChaosServices};
  std::vector<std::string> chaos_services;
  std::string chaos_from_text{"attach"};
  experiment::ChaosFrom chaos_from{experiment::ChaosFrom::kAttach};
  std::string chaos_seed_text{"0"};
  std::uint64_t chaos_seed{0};
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The HandCommand latency in the space segment: the recorder's own when it
// is there, else that of the monitor beside the robot (space-monitor.json in
// the run directory).
double uplink_latency_s(experiment::Recorder& recorder, const experiment::Topology& t,
                        const fs::path& run_dir) {
  if (t.recorder_segment == "space") return recorder.median_command_latency_s();
  const fs::path json = run_dir / "space-monitor.json";
  if (!fs::exists(json)) return std::nan("");
  try {
    const auto j = nlohmann::json::parse(read_text(json));
    return j.at(topics::kHandCommand).at("e2e_latency_ms").at("p50").get<double>() * 1e-3;
  } catch (const std::exception&) {
    return std::nan("");
  }
}

experiment::Folders folders_of(const Options& o, const fs::path& bin_dir) {
  return {o.deploy_dir, o.models_dir, bin_dir, o.out};
}

// Sends SIGKILL to `service`'s current process, as the launcher's state.json
// names it, if that process is running (between an exit and its restart
// there is none). Fills `kill` when it was sent.
bool kill_service(const fs::path& run_dir, const std::string& service,
                  experiment::KillRecord& kill) {
  launcher::RunState state;
  try {
    state = launcher::read_state_file(run_dir);
  } catch (const std::exception& e) {
    kill.note = e.what();
    return false;
  }
  const auto it = std::find_if(state.services.begin(), state.services.end(),
                               [&](const launcher::ServiceState& s) { return s.name == service; });
  if (it == state.services.end()) {
    kill.note = "no service " + service + " in the launcher's state";
    return false;
  }
  if (it->status != launcher::ServiceStatus::kRunning || it->process.pid <= 0) {
    kill.note = service + " was " + std::string(launcher::to_string(it->status));
    return false;
  }
  // The same process the launcher started (pid and start time), not a
  // stranger that took over a recycled pid.
  if (!launcher::process_alive(it->process)) {
    kill.note = service + " (pid " + std::to_string(it->process.pid) + ") had exited";
    return false;
  }
  if (::kill(it->process.pid, SIGKILL) != 0) {
    kill.note = "kill(" + std::to_string(it->process.pid) + "): " + std::strerror(errno);
    return false;
  }
  kill.pid = it->process.pid;
  kill.done = true;
  kill.note.clear();
  return true;
}

// The kills of one run: each at its planned time after the window opened
// (the attach or the first fingertip contact the recorder saw), retried for
// kChaosRetryS while its service has no running process.
class ChaosDriver {
 public:
  ChaosDriver(std::vector<experiment::PlannedKill> plan, experiment::ChaosFrom from,
              fs::path run_dir)
      : plan_(std::move(plan)), from_(from), run_dir_(std::move(run_dir)) {}

  std::optional<Clock::time_point> opened(const experiment::Recorder& recorder) const {
    return from_ == experiment::ChaosFrom::kAttach ? recorder.first_attach_at()
                                                   : recorder.first_contact_at();
  }

  // Does what is due; returns when it next needs to run.
  Clock::time_point step(const experiment::Recorder& recorder) {
    using namespace std::chrono_literals;
    if (next_ >= plan_.size()) return Clock::time_point::max();
    const auto opened = this->opened(recorder);
    if (!opened) return Clock::now() + 20ms;
    while (next_ < plan_.size()) {
      const experiment::PlannedKill& k = plan_[next_];
      const auto due = *opened + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(k.at_s));
      const auto now = Clock::now();
      if (now < due) return due;
      experiment::KillRecord record;
      record.planned_s = k.at_s;
      record.service = k.service;
      record.at_s = std::chrono::duration<double>(now - *opened).count();
      const bool sent = kill_service(run_dir_, k.service, record);
      if (!sent && record.at_s < k.at_s + experiment::kChaosRetryS) return now + 50ms;
      if (!sent) {
        std::ostringstream waited;
        waited << " for " << experiment::kChaosRetryS << " s";
        record.note += waited.str();
      }
      kills_.push_back(record);
      ++next_;
    }
    return Clock::time_point::max();
  }

  // The kills, with those never due marked as not done (`why`).
  std::vector<experiment::KillRecord> finish(const std::string& why) {
    for (; next_ < plan_.size(); ++next_) {
      experiment::KillRecord record;
      record.planned_s = plan_[next_].at_s;
      record.service = plan_[next_].service;
      record.at_s = std::nan("");  // never tried
      record.note = why;
      kills_.push_back(record);
    }
    return kills_;
  }

 private:
  std::vector<experiment::PlannedKill> plan_;
  experiment::ChaosFrom from_;
  fs::path run_dir_;
  std::size_t next_{0};
  std::vector<experiment::KillRecord> kills_;
};

experiment::RunResult run_one(const experiment::PlannedRun& run, const experiment::Topology& t,
                              const Options& o, const fs::path& bin_dir) {
  experiment::RunResult result;
  result.run = run;
  result.operator_outcome = "unknown";
  result.stop_closure = result.feedback_delay_s = result.uplink_latency_s = result.time_to_lift_s =
      std::nan("");
  const fs::path run_dir = fs::absolute(o.out) / "runs" / run.name;
  fs::create_directories(run_dir);
  const std::string link = experiment::link_string(run);

  experiment::RecorderConfig rc;
  rc.domain = run.domain;
  rc.segment = t.recorder_segment;
  rc.link = link::parse_link_config(link);
  rc.object = t.op.object;
  rc.fingertip_links = t.op.fingertip_links;
  experiment::Recorder recorder(rc);

  std::optional<ChaosDriver> chaos;
  if (o.chaos > 0) {
    result.planned_kills = o.chaos;
    result.chaos_seed = experiment::chaos_seed(o.chaos_seed, run.index);
    const double window_s =
        experiment::chaos_window_s(t.op, t.operator_loop_crosses_link ? 2.0 * run.delay_s : 0.0);
    chaos.emplace(experiment::plan_kills(o.chaos, o.chaos_services, window_s,
                                         experiment::kChaosMinGapS, result.chaos_seed),
                  o.chaos_from, run_dir);
  }

  const auto started = Clock::now();
  launcher::ChildProcess launcher(experiment::launch_request(
      run, t, folders_of(o, bin_dir), o.timeout_s, launcher::current_environment()));
  // vdr-launch's exit status once it has ended by `deadline`.
  const auto wait_until = [&](Clock::time_point deadline) -> std::optional<int> {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const auto status = launcher.wait_for(std::max(left, std::chrono::milliseconds(0)));
    if (!status) return std::nullopt;
    return launcher::exit_code(*status);
  };
  // The launcher's --timeout ends the deployment; this deadline is the
  // backstop should the launcher itself hang.
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(o.timeout_s + 30.0));
  const auto missing = recorder.wait_for_writers(
      deadline, [&] { return launcher.running() && !dds::shutdown_requested(); });
  if (missing.empty()) {
    recorder.open_command_gate();
  } else if (launcher.running()) {
    std::string m;
    for (const auto& topic : missing) m += (m.empty() ? "" : ", ") + topic;
    result.note = "no writer of " + m;
  }
  std::optional<int> status;
  while (!status && Clock::now() < deadline) {
    auto wake = std::min(deadline, Clock::now() + std::chrono::milliseconds(200));
    if (chaos && missing.empty()) wake = std::min(wake, chaos->step(recorder));
    status = wait_until(wake);
    if (!status && dds::shutdown_requested()) {
      launcher.signal(SIGTERM);
      status = wait_until(Clock::now() + std::chrono::seconds(20));
      break;
    }
  }
  if (!status) {
    launcher.signal(SIGTERM);
    status = wait_until(Clock::now() + std::chrono::seconds(20));
    result.note += std::string(result.note.empty() ? "" : "; ") + "vdr-launch did not end";
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  result.launcher_exit = status.value_or(-1);
  result.ended = status && *status == 0;
  result.timed_out = status && *status == 5;
  if (status && *status != 0 && !result.timed_out) {
    result.note += std::string(result.note.empty() ? "" : "; ") + "vdr-launch exited with " +
                   std::to_string(*status) + " (see " + (run_dir / "launcher.log").string() + ")";
  }

  if (chaos) {
    result.kills =
        chaos->finish(chaos->opened(recorder) ? "the run ended before it was due"
                                              : std::string("no ") +
                                                    (o.chaos_from == experiment::ChaosFrom::kAttach
                                                         ? "attach"
                                                         : "fingertip contact") +
                                                    " seen: the chaos window never opened");
    experiment::write_kills_csv(run_dir / "kills.csv", result.kills);
  }
  // The restarts the launcher performed, whatever caused them.
  try {
    const launcher::RunState state = launcher::read_state_file(run_dir);
    result.restarts = 0;
    for (const auto& s : state.services) {
      result.restarts += s.restarts;
      if (s.restarts > 0) {
        result.restarts_by_service += (result.restarts_by_service.empty() ? "" : ";") + s.name +
                                      "=" + std::to_string(s.restarts);
      }
    }
  } catch (const std::exception& e) {
    result.note += std::string(result.note.empty() ? "" : "; ") + e.what();
  }

  const experiment::RunRecording recording = recorder.recording();
  result.force_samples = recording.forces.size();
  result.contact_samples = recording.contacts.size();
  result.metrics = experiment::compute_metrics(recording, t.task);
  experiment::write_trace_csv(run_dir / "trace.csv", recording);
  if (const auto g = experiment::parse_glove_summary(read_text(run_dir / "glove.log"))) {
    result.operator_outcome = g->outcome;
    result.stop_closure = g->stop_closure;
    result.feedback_delay_s = g->feedback_delay_s;
    if (result.metrics.first_contact_stamp_ns) {
      result.time_to_lift_s =
          g->lift_s -
          static_cast<double>(*result.metrics.first_contact_stamp_ns - g->start_stamp_ns) * 1e-9;
    }
  }
  result.uplink_latency_s = uplink_latency_s(recorder, t, run_dir);
  return result;
}

// summary.csv and the plots, from every run so far (runs.csv has its rows already).
void write_outputs(const fs::path& out, const std::vector<experiment::RunResult>& results) {
  const auto rows = experiment::summarize(results);
  experiment::write_summary_csv(out / "summary.csv", rows);
  experiment::write_plots(out, rows);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The space-link experiment: runs each topology (deployment) at each one-way delay with "
      "vdr-launch and VDR_LINK, records the virtual environment next to the grasp service and "
      "writes runs.csv, summary.csv and SVG plots (docs/experiments.md).",
      kProgram};
  Options o;
  double jitter_s = -1.0;
  app.add_option("--delays", o.delays, "One-way delays, s, comma-separated")->capture_default_str();
  app.add_option("--topologies", o.topologies,
                 "Deployments: names in <deploy-dir>/deployments/ or .yaml paths")
      ->capture_default_str();
  app.add_option("--repeats", o.repeats, "Runs per topology and delay")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--jitter", jitter_s,
                 "Jitter half-width, s (default: 5 % of each delay, at most 0.02 s; never more "
                 "than the delay)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--loss", o.loss, "Loss probability per datagram")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_option("--out", o.out, "Output folder: runs.csv, summary.csv, *.svg, runs/<run>/ logs")
      ->required();
  app.add_option("--bin-dir", o.bin_dir,
                 "Where vdr-launch and the services are (default: beside vdr-experiment)");
  app.add_option("--deploy-dir", o.deploy_dir, "The deploy folder (${VDR_DEPLOY})")
      ->capture_default_str();
  app.add_option("--models-dir", o.models_dir, "Models (${VDR_MODELS}; default <deploy>/models)");
  app.add_option("--domain-base", o.domain_base, "DDS domains used: this .. this + 9, in turn")
      ->check(CLI::Range(0, launcher::kMaxDomainId - 9))
      ->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "Hard limit of one run, s")
      ->check(CLI::Range(10.0, 3600.0))
      ->capture_default_str();
  app.add_option("--chaos", o.chaos,
                 "Chaos: SIGKILLs per run, each to a random service of --chaos-services at a "
                 "random time of the window --chaos-from opens (it ends by the end of the "
                 "carry); the launcher restarts the service (0: none)")
      ->check(CLI::Range(0, experiment::kMaxChaosKills))
      ->capture_default_str();
  auto* chaos_services_option =
      app.add_option("--chaos-services", o.chaos_services_text,
                     "Services --chaos may kill, comma-separated; each needs a restart policy "
                     "in every topology (the glove is left out: the operator model cannot "
                     "resume)")
          ->capture_default_str();
  auto* chaos_from_option =
      app.add_option("--chaos-from", o.chaos_from_text,
                     "Where the chaos window opens: attach (the grasp service's first attach: "
                     "the window is the carry, until the object is put down) or contact (the "
                     "first fingertip contact: the closing, the attach and the lift)")
          ->check(CLI::IsMember({"attach", "contact"}))
          ->capture_default_str();
  auto* chaos_seed_option =
      app.add_option("--chaos-seed", o.chaos_seed_text,
                     "Seed of the kill schedules: run i uses this + i, so that a sweep is "
                     "reproducible")
          ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  if (jitter_s >= 0.0) o.jitter_s = jitter_s;

  dds::install_shutdown_handlers();
  std::vector<experiment::PlannedRun> runs;
  std::map<std::string, experiment::Topology> topologies;
  fs::path bin_dir;
  try {
    const auto delays = experiment::parse_delays(o.delays, "--delays");
    const auto names = experiment::parse_names(o.topologies, "--topologies");
    o.chaos_services = experiment::parse_names(o.chaos_services_text, "--chaos-services");
    o.chaos_seed = experiment::parse_seed(o.chaos_seed_text, "--chaos-seed");
    o.chaos_from = *experiment::chaos_from_string(o.chaos_from_text);
    if (o.chaos == 0) {
      for (const auto* option : {chaos_services_option, chaos_from_option, chaos_seed_option}) {
        if (option->count() > 0) {
          throw experiment::OptionError(option->get_name() +
                                        ": applies only with --chaos N (N > 0)");
        }
      }
    }
    bin_dir =
        o.bin_dir.empty() ? launcher::self_executable().parent_path() : fs::absolute(o.bin_dir);
    if (access((bin_dir / "vdr-launch").c_str(), X_OK) != 0) {
      throw experiment::OptionError("--bin-dir: no executable vdr-launch in " + bin_dir.string());
    }
    for (const auto& n : names) {
      const auto& t = topologies
                          .emplace(n, experiment::load_topology(n, folders_of(o, bin_dir),
                                                                launcher::current_environment()))
                          .first->second;
      if (o.chaos > 0) experiment::check_chaos_services(t, o.chaos_services);
    }
    runs = experiment::plan_runs(names, delays, o.repeats, o.jitter_s, o.loss, o.domain_base);
    for (const auto& r : runs) link::parse_link_config(experiment::link_string(r));
    fs::create_directories(o.out);
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitBadInput;
  }

  std::cout << kProgram << ": " << runs.size() << " runs (" << topologies.size() << " topologies x "
            << runs.size() / topologies.size() / o.repeats << " delays x " << o.repeats
            << " repeats), results in " << fs::absolute(o.out).string() << std::endl;
  if (o.chaos > 0) {
    std::cout << kProgram << ": chaos: " << o.chaos << " SIGKILL" << (o.chaos == 1 ? "" : "s")
              << " per run among " << o.chaos_services_text << ", from the "
              << (o.chaos_from == experiment::ChaosFrom::kAttach ? "attach" : "first contact")
              << ", seeds " << o.chaos_seed << " + run index" << std::endl;
  }
  std::unique_ptr<experiment::RunsCsvWriter> runs_csv;
  try {
    runs_csv = std::make_unique<experiment::RunsCsvWriter>(fs::path(o.out) / "runs.csv");
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  }
  std::vector<experiment::RunResult> results;
  bool all_ended = true;
  for (const auto& run : runs) {
    if (dds::shutdown_requested()) break;
    experiment::RunResult r;
    try {
      r = run_one(run, topologies.at(run.topology), o, bin_dir);
    } catch (const std::exception& e) {
      r.run = run;
      r.operator_outcome = "unknown";
      r.stop_closure = r.feedback_delay_s = r.uplink_latency_s = r.time_to_lift_s = std::nan("");
      r.note = e.what();
      r.metrics = experiment::compute_metrics({}, topologies.at(run.topology).task);
    }
    all_ended = all_ended && r.ended;
    results.push_back(r);
    std::cout << experiment::progress_line(r, static_cast<int>(runs.size())) << std::endl;
    try {
      runs_csv->append(r);
      write_outputs(o.out, results);
    } catch (const std::exception& e) {
      std::cerr << kProgram << ": " << e.what() << "\n";
      return 1;
    }
  }
  if (dds::shutdown_requested()) {
    std::cout << kProgram << ": interrupted after " << results.size() << " of " << runs.size()
              << " runs" << std::endl;
    return 130;
  }
  std::cout << kProgram << ": wrote " << (fs::path(o.out) / "runs.csv").string() << ", "
            << (fs::path(o.out) / "summary.csv").string() << " and the plots" << std::endl;
  return all_ended ? 0 : 1;
}
