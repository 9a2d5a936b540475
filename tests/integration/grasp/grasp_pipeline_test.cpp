// The paper's section 7.2 experiment through the real services: glove
// (scripted scenario), kinematics, collision, force and grasp as separate
// processes started by vdr-launch from the demo deployment
// deploy/deployments/grasp.yaml, under the lockstep QoS, each test on a DDS
// domain of its own. The test reads every topic and checks the grasp cycle,
// the contacts, the object's pose and parent frame, and a clean shutdown.
//
// Three runs: the grasp, carry and put-down of scenario_cylinder.yaml; the
// same grasp with mu = 0.05 in force and grasp (scenario_cylinder_slip.yaml:
// the hand lifts straight up and comes away without the cylinder); and a
// release in mid-air (scenario_cylinder_drop.yaml: the cylinder falls 50 mm
// onto the table).

#include "netns.hpp"
#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/glove/scenario_source.hpp>
#include <vdr/launcher/deployment.hpp>
#include <vdr/launcher/state.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace vdr {
namespace {

using namespace std::chrono_literals;
using Eigen::Isometry3d;
using Eigen::Vector3d;

const std::string kDeploy = std::string(VDR_SOURCE_DIR) + "/deploy";
const std::string kDeployment = kDeploy + "/deployments/grasp.yaml";
const std::string kObject = "cylinder";
const std::set<std::string> kGraspTips{"index_tip", "middle_tip", "thumb_tip"};
// The cylinder's start (deploy/scenes/cylinder_on_table.yaml): standing on the
// table, centre half its 0.12 m length above the top.
const Vector3d kStart(0.0, 0.0, 0.06);
constexpr double kHalfLengthM = 0.06;
// The grasp cycle of the paper's section 6, as the segments the events enter.
const std::vector<msg::Segment> kGraspCycle{
    msg::SEGMENT_MOVE,  msg::SEGMENT_APPROACH, msg::SEGMENT_GRASP, msg::SEGMENT_TRANSLATE,
    msg::SEGMENT_PLACE, msg::SEGMENT_RELEASE,  msg::SEGMENT_MOVE};

Isometry3d pose(const msg::Pose& p) {
  const Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                             p.orientation().z());
  Isometry3d T = Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Vector3d(p.position_m().x(), p.position_m().y(), p.position_m().z());
  return T;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// YAML single-quoted scalar.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// What a run changes in the demo deployment.
struct Variant {
  std::string scenario;      // file under deploy/glove/
  std::optional<double> mu;  // friction for force (a config in the test's folder) and grasp
  int domain{0};
  // Kinematics, collision, force and grasp in one vdr-compose process (the
  // deployment service "stages"), instead of one process each.
  bool composed{false};
  // A service killed with SIGKILL mid-carry (once the cylinder has been
  // attached for kKillAfterAttachedCycles cycles); the deployment restarts it.
  std::string kill{};
  // The deployment file the run starts from.
  std::string deployment{kDeployment};
  // The hand's palm link (the grasp service's parent frame) and the tips that grasp.
  std::string palm{"palm"};
  std::set<std::string> tips{kGraspTips};
  // A service stopped with SIGSTOP mid-carry (when `kill` would be killed)
  // and continued with SIGCONT kStopFor later.
  std::string stop{};
  // The deployment's space link (docs/space_link.md), none when empty.
  std::string link{};
  // The link taken down mid-carry (when `kill` would be killed) for
  // kStopFor, by its control file (VDR_LINK_CONTROL).
  bool outage{false};
  // DDS Security (docs/security.md): vdr-pki material for the deployment's
  // services and the test's readers (identity grasp-test, an observer), and
  // `security: {dir: ...}` in the deployment.
  bool secured{false};
  // Ground (the glove) and space (the other stages) on two hosts, each run
  // by its own `vdr-launch run --host` inside its network namespace, with a
  // discovery server on the ground host; the test's readers are on ground.
  const test::TwoHostNetwork* hosts{nullptr};
  // With `hosts`: the space host runs a discovery server too (redundant servers).
  bool space_server{false};
};

std::string pki_dir(const std::string& dir) { return dir + "/pki"; }
constexpr const char* kTestIdentity = "grasp-test";

// The UDP port of the ground host's discovery server in two-host runs.
constexpr int kDiscoveryServerPort = 11811;

constexpr auto kStopFor = std::chrono::seconds(2);

constexpr std::size_t kKillAfterAttachedCycles = 40;

constexpr const char* kComposedService = "stages";

// The file that takes the variant's link down ("down") and up again.
std::string link_control_file(const std::string& dir) { return dir + "/link-control"; }

// Replaced atomically (docs/space_link.md, "Outages").
void set_link(const std::string& dir, const std::string& word) {
  const std::string path = link_control_file(dir);
  std::ofstream(path + ".tmp") << word << "\n";
  std::filesystem::rename(path + ".tmp", path);
}

// The demo deployment with the variant's scenario and friction, written to
// `path`. The glove is neither critical nor the end of the deployment: the
// test stops the launcher itself once the last stage has handled the last
// glove sample, so that no sample in flight is cut off by the shutdown.
void write_deployment(const Variant& v, const std::string& dir, const std::string& path) {
  launcher::DeploymentSpec spec = launcher::parse_deployment_file(v.deployment);
  auto replace_value = [](launcher::ServiceSpec& s, const std::string& option,
                          const std::string& value) {
    for (std::size_t i = 0; i + 1 < s.args.size(); ++i) {
      if (s.args[i].text == option) {
        s.args[i + 1].text = value;
        return;
      }
    }
    ADD_FAILURE() << "service " << s.name << " has no " << option;
  };
  std::set<std::string> names;
  for (auto& s : spec.services) {
    names.insert(s.name);
    if (s.name == "glove") {
      replace_value(s, "--scenario", "${VDR_DEPLOY}/glove/" + v.scenario);
      s.critical = false;
      s.exit_ends_deployment = false;
    }
    if (v.mu && s.name == "force") {
      const std::string config = dir + "/force_low_mu.yaml";
      std::ofstream(config) << "# The paper's force parameters with a low friction coefficient.\n"
                               "friction:\n  mu: "
                            << *v.mu << "\n";
      replace_value(s, "--config", config);
    }
    if (v.mu && s.name == "grasp") {
      std::ostringstream mu;
      mu << *v.mu;
      s.args.push_back({"--mu", ""});
      s.args.push_back({mu.str(), ""});
    }
  }
  for (const char* stage : {"glove", "kinematics", "collision", "force", "grasp"}) {
    EXPECT_EQ(names.count(stage), 1u) << v.deployment << " has no service " << stage;
  }
  if (v.composed) {
    // One service whose program hosts the four stages, each with the
    // arguments it has in the deployment: "grasp ARGS + force ARGS + ...".
    launcher::ServiceSpec stages;
    std::vector<launcher::ServiceSpec> rest;
    for (auto& s : spec.services) {
      if (s.name == "glove") {
        rest.push_back(s);
        continue;
      }
      if (stages.name.empty()) {
        stages = s;
        stages.name = kComposedService;
        stages.program.text = "vdr-compose";
        stages.args.clear();
        // The launcher's --domain would reach the last stage only; every stage
        // takes the domain from $VDR_DOMAIN, which the launcher sets.
        stages.pass_domain = false;
      } else {
        stages.args.push_back({"+", ""});
      }
      stages.args.push_back({s.name, ""});
      stages.args.insert(stages.args.end(), s.args.begin(), s.args.end());
    }
    rest.insert(rest.begin(), stages);
    spec.services = rest;
  }
  std::ofstream f(path);
  f << "name: " << spec.name << "-test\ndomain: " << v.domain << "\n";
  if (!v.link.empty()) f << "link: " << quoted(v.link) << "\n";
  if (v.outage) f << "env: {VDR_LINK_CONTROL: " << quoted(link_control_file(dir)) << "}\n";
  if (v.secured) f << "security: {dir: " << quoted(pki_dir(dir)) << "}\n";
  if (v.hosts != nullptr) {
    f << "discovery: server\nhosts:\n"
      << "  - {name: ground, address: " << test::TwoHostNetwork::kGroundAddress
      << ", segment: ground, discovery_server: {port: " << kDiscoveryServerPort << "}}\n"
      << "  - {name: space, address: " << test::TwoHostNetwork::kSpaceAddress << ", segment: space"
      << (v.space_server
              ? ", discovery_server: {port: " + std::to_string(kDiscoveryServerPort) + "}"
              : std::string())
      << "}\n";
  }
  f << "services:\n";
  for (const auto& s : spec.services) {
    f << "  - name: " << s.name << "\n    program: " << quoted(s.program.text) << "\n    args: [";
    for (std::size_t i = 0; i < s.args.size(); ++i) f << (i ? ", " : "") << quoted(s.args[i].text);
    f << "]\n    critical: " << (s.critical ? "true" : "false")
      << "\n    exit_ends_deployment: " << (s.exit_ends_deployment ? "true" : "false") << "\n";
    if (s.segment) f << "    segment: " << link::to_string(*s.segment) << "\n";
    if (v.hosts != nullptr) {
      const bool ground = s.segment && *s.segment == link::LinkSegment::kGround;
      f << "    host: " << (ground ? "ground" : "space") << "\n";
    }
    if (s.restart.mode != launcher::RestartMode::kNever) {
      f << "    restart: " << launcher::to_string(s.restart.mode) << "\n";
    }
    if (!s.pass_domain) f << "    pass_domain: false\n";
  }
}

// The highest glove sample among `samples` (a restarted stage may repeat
// some, so this, not their count, says how far a run got).
template <class T>
std::uint64_t highest_sequence(const std::vector<T>& samples) {
  std::uint64_t last = 0;
  for (const auto& s : samples) last = std::max(last, s.header().sequence_number());
  return last;
}

// Everything the test reads during a run, filled by the readers' callbacks.
struct Recording {
  std::mutex mutex;
  std::vector<msg::HandCommand> commands;
  std::map<std::uint64_t, Isometry3d> palms;  // T_world_palm by sequence number (HandState)
  std::uint64_t hand_states{0};
  // Per HandState: kinematics' publish stamp minus the glove's, the crossing
  // from ground to space (plus kinematics' own work) when they are on two segments.
  std::vector<std::int64_t> glove_to_kinematics_ns;
  std::vector<msg::ContactSet> contacts;
  std::vector<msg::ContactForces> forces;
  std::vector<msg::GraspStatus> statuses;
  std::vector<msg::GraspEvent> events;
  std::vector<msg::ObjectState> objects;  // in arrival order, the initial state first
  std::vector<std::chrono::steady_clock::time_point> status_arrivals;  // one per GraspStatus

  // The highest glove sample whose GraspStatus arrived (a restarted stage
  // may repeat some, so this, not the count, says how far the run got).
  std::uint64_t last_status_sequence() {
    std::lock_guard<std::mutex> lock(mutex);
    return highest_sequence(statuses);
  }
  std::size_t attached_statuses() {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<std::size_t>(std::count_if(statuses.begin(), statuses.end(),
                                                  [](const auto& s) { return s.attached(); }));
  }
};

struct RunResult {
  RunResult() = default;
  RunResult(const RunResult&) = delete;
  RunResult& operator=(const RunResult&) = delete;
  // The test's folder (deployment, launcher and service logs) is removed when
  // the test passed and kept for a look otherwise.
  ~RunResult() {
    if (!dir.empty() && !::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }

  std::string dir;
  bool composed{false};
  std::string palm;            // Variant::palm
  std::set<std::string> tips;  // Variant::tips
  std::uint64_t published{0};  // glove samples, from the glove's summary
  std::uint64_t skipped{0};    // glove ticks skipped (late by more than a period)
  std::uint64_t ticks{0};      // the scenario's ticks at 100 Hz: duration * 100 + 1
  std::vector<msg::HandCommand> commands;
  std::map<std::uint64_t, Isometry3d> palms;
  std::uint64_t hand_states{0};
  std::vector<std::int64_t> glove_to_kinematics_ns;
  std::vector<msg::ContactSet> contacts;
  std::vector<msg::ContactForces> forces;
  std::vector<msg::GraspStatus> statuses;
  std::vector<msg::GraspEvent> events;
  std::vector<msg::ObjectState> objects;
  std::uint64_t killed_at_sequence{0};  // the last GraspStatus before the kill (Variant::kill)
  std::chrono::steady_clock::time_point killed_at;
  std::vector<std::chrono::steady_clock::time_point> status_arrivals;
  std::map<std::string, int> restarts;  // by service, from the launcher's state.json
  bool two_hosts{false};

  // The log of the process that ran `service` (composed: the stages share one;
  // two hosts: the space host's run directory is run-space).
  std::string log(const std::string& service) const {
    const std::string process = composed && service != "glove" ? kComposedService : service;
    const std::string path = dir + "/run/" + process + ".log";
    if (two_hosts && !std::filesystem::exists(path))
      return read_file(dir + "/run-space/" + process + ".log");
    return read_file(path);
  }
};

// Runs one variant end to end. Fatal failures inside are reported through
// gtest's flags; the caller checks HasFatalFailure().
void run_variant(const Variant& v, RunResult& out) {
  const auto shm_before = test::fastdds_shm_entries();
  out.dir = test::make_temp_dir("vdr-grasp-test");
  out.composed = v.composed;
  out.palm = v.palm;
  out.tips = v.tips;
  const std::string deployment = out.dir + "/grasp.yaml";
  write_deployment(v, out.dir, deployment);
  if (v.secured) {
    test::Process pki(
        {"/bin/bash", VDR_SOURCE_DIR "/deploy/security/vdr-pki", "--out", pki_dir(out.dir),
         "--deployment", deployment, "--identity", std::string(kTestIdentity) + "=observer"},
        out.dir + "/pki.log");
    const auto status = pki.wait(60s);
    ASSERT_TRUE(status.has_value() && *status == 0) << pki.log();
  }
  out.two_hosts = v.hosts != nullptr;

  // Two hosts: the test's participants live on the ground host, as clients
  // of its discovery server bound to its address, like its services.
  std::optional<test::NetnsScope> on_ground;
  std::optional<test::ScopedEnv> servers_env, interface_env;
  if (v.hosts != nullptr) {
    on_ground.emplace(v.hosts->ground_ns());
    const std::string port = ":" + std::to_string(kDiscoveryServerPort);
    std::string servers = std::string("0:ground@") + test::TwoHostNetwork::kGroundAddress + port;
    if (v.space_server)
      servers += std::string(",1:space@") + test::TwoHostNetwork::kSpaceAddress + port;
    servers_env.emplace("VDR_DISCOVERY_SERVERS", servers);
    interface_env.emplace("VDR_DDS_INTERFACE", test::TwoHostNetwork::kGroundAddress);
  }

  dds::ParticipantConfig config;
  config.domain_id = v.domain;
  config.name = "grasp-test";
  if (v.secured) config.security = dds::SecurityConfig{pki_dir(out.dir), kTestIdentity};
  dds::Participant participant(config);
  // ObjectState (keep last 1) on a participant of its own, so that its
  // callbacks run on their own receive thread, never behind the bulky
  // lockstep topics: a late callback would see only the newest state.
  dds::ParticipantConfig state_config = config;
  state_config.name = "grasp-test-state";
  dds::Participant state_participant(state_config);
  Recording rec;
  using dds::QosClass;
  using dds::SampleInfo;
  dds::Reader<msg::HandState> hand(
      participant, topics::kHandState, QosClass::kLockstep,
      [&](const msg::HandState& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        ++rec.hand_states;
        rec.glove_to_kinematics_ns.push_back(
            static_cast<std::int64_t>(s.header().stages().kinematics_ns()) -
            static_cast<std::int64_t>(s.header().stages().glove_ns()));
        for (const auto& l : s.links()) {
          if (l.link() == v.palm) {
            rec.palms[s.header().sequence_number()] = pose(l.T_world_link());
          }
        }
      });
  dds::Reader<msg::ContactSet> contacts(participant, topics::kContactSet, QosClass::kLockstep,
                                        [&](const msg::ContactSet& s, const SampleInfo&) {
                                          std::lock_guard<std::mutex> lock(rec.mutex);
                                          rec.contacts.push_back(s);
                                        });
  dds::Reader<msg::ContactForces> forces(participant, topics::kContactForces, QosClass::kLockstep,
                                         [&](const msg::ContactForces& s, const SampleInfo&) {
                                           std::lock_guard<std::mutex> lock(rec.mutex);
                                           rec.forces.push_back(s);
                                         });
  dds::Reader<msg::GraspStatus> statuses(
      participant, topics::kGraspStatus, QosClass::kLockstep,
      [&](const msg::GraspStatus& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.statuses.push_back(s);
        rec.status_arrivals.push_back(std::chrono::steady_clock::now());
      });
  dds::Reader<msg::GraspEvent> events(participant, topics::kGraspEvent, QosClass::kEvent,
                                      [&](const msg::GraspEvent& s, const SampleInfo&) {
                                        std::lock_guard<std::mutex> lock(rec.mutex);
                                        rec.events.push_back(s);
                                      });
  dds::Reader<msg::ObjectState> objects(state_participant, topics::kObjectState, QosClass::kState,
                                        [&](const msg::ObjectState& s, const SampleInfo&) {
                                          std::lock_guard<std::mutex> lock(rec.mutex);
                                          rec.objects.push_back(s);
                                        });

  // One launcher, or one per host: ground's run directory is run (the glove's
  // log is there either way), space's run-space.
  std::vector<std::string> argv{VDR_LAUNCH,       "run",       deployment,
                                "--bin-dir",      VDR_BIN_DIR, "--run-dir",
                                out.dir + "/run", "--timeout", "100"};
  std::optional<test::Process> space_launcher;
  if (v.hosts != nullptr) {
    std::vector<std::string> space_argv = argv;
    space_argv[6] = out.dir + "/run-space";
    space_argv.insert(space_argv.begin(), {"/usr/sbin/ip", "netns", "exec", v.hosts->space_ns()});
    space_argv.insert(space_argv.end(), {"--host", "space"});
    space_launcher.emplace(space_argv, out.dir + "/launcher-space.log");
    argv.insert(argv.begin(), {"/usr/sbin/ip", "netns", "exec", v.hosts->ground_ns()});
    argv.insert(argv.end(), {"--host", "ground"});
  }
  test::Process ground_launcher(argv, out.dir + "/launcher.log");
  // Both launchers as one for the checks below.
  struct Launchers {
    test::Process& ground;
    std::optional<test::Process>& space;
    bool running() { return ground.running() && (!space || space->running()); }
    std::string log() const {
      return ground.log() + (space ? "\n--- space host:\n" + space->log() : std::string());
    }
    void signal(int sig) {
      ground.signal(sig);
      if (space) space->signal(sig);
    }
    std::optional<int> wait(std::chrono::milliseconds timeout) {
      const auto status = ground.wait(timeout);
      if (!space || !status || *status != 0) return status;
      return space->wait(timeout);
    }
  } launcher{ground_launcher, space_launcher};
  // Gate: the glove waits for two HandCommand readers, kinematics and ours;
  // ours is created only once every stage's writer is up, so the whole loop
  // (including the ObjectState feedback) runs from the first glove sample.
  ASSERT_TRUE(hand.wait_for_writers(1, 20s)) << "kinematics did not come up\n" << launcher.log();
  ASSERT_TRUE(contacts.wait_for_writers(1, 20s)) << "collision did not come up\n" << launcher.log();
  ASSERT_TRUE(forces.wait_for_writers(1, 20s)) << "force did not come up\n" << launcher.log();
  ASSERT_TRUE(statuses.wait_for_writers(1, 20s)) << "grasp did not come up\n" << launcher.log();
  ASSERT_TRUE(events.wait_for_writers(1, 20s)) << launcher.log();
  ASSERT_TRUE(objects.wait_for_writers(1, 20s)) << launcher.log();
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand, QosClass::kLockstep,
                                         [&](const msg::HandCommand& s, const SampleInfo&) {
                                           std::lock_guard<std::mutex> lock(rec.mutex);
                                           rec.commands.push_back(s);
                                         });

  // The glove's summary line says how many samples it published.
  const std::regex summary("summary: published=([0-9]+) skipped_ticks=([0-9]+)");
  const auto glove_deadline = std::chrono::steady_clock::now() + 40s;
  std::smatch m;
  std::string glove_log;
  while (std::chrono::steady_clock::now() < glove_deadline) {
    glove_log = read_file(out.dir + "/run/glove.log");
    if (std::regex_search(glove_log, m, summary)) break;
    ASSERT_TRUE(launcher.running()) << "the deployment ended early:\n" << launcher.log();
    // The variant's fault, once the cylinder has been held for a while.
    const std::string& victim_name = v.kill.empty() ? v.stop : v.kill;
    if ((v.outage || !victim_name.empty()) && out.killed_at_sequence == 0 &&
        rec.attached_statuses() >= kKillAfterAttachedCycles) {
      out.killed_at_sequence = rec.last_status_sequence();
      out.killed_at = std::chrono::steady_clock::now();
      if (v.outage) {
        set_link(out.dir, "down");
        std::cout << "link down after GraspStatus " << out.killed_at_sequence << "\n";
        std::this_thread::sleep_for(kStopFor);
        set_link(out.dir, "up");
        std::cout << "link up at GraspStatus " << rec.last_status_sequence() << "\n";
      } else {
        const launcher::RunState state = launcher::read_state_file(out.dir + "/run");
        const auto victim = std::find_if(state.services.begin(), state.services.end(),
                                         [&](const auto& s) { return s.name == victim_name; });
        ASSERT_NE(victim, state.services.end()) << "no service " << victim_name;
        ASSERT_GT(victim->process.pid, 0);
        const int sig = v.kill.empty() ? SIGSTOP : SIGKILL;
        ASSERT_EQ(::kill(victim->process.pid, sig), 0) << victim_name;
        std::cout << (sig == SIGSTOP ? "stopped " : "killed ") << victim_name << " (pid "
                  << victim->process.pid << ") after GraspStatus " << out.killed_at_sequence
                  << "\n";
        if (sig == SIGSTOP) {
          std::this_thread::sleep_for(kStopFor);
          ASSERT_EQ(::kill(victim->process.pid, SIGCONT), 0) << victim_name;
        }
      }
    }
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(std::regex_search(glove_log, m, summary)) << "no glove summary:\n" << glove_log;
  out.published = std::stoull(m[1]);
  out.skipped = std::stoull(m[2]);
  const double duration_s =
      glove::ScenarioSource::from_yaml_file(kDeploy + "/glove/" + v.scenario).duration_s();
  out.ticks = static_cast<std::uint64_t>(std::floor(duration_s * 100.0 + 1e-6)) + 1;
  // Then every stage handles every sample; the last one's GraspStatus ends the run.
  const auto stages_deadline = std::chrono::steady_clock::now() + 20s;
  while (rec.last_status_sequence() < out.published &&
         std::chrono::steady_clock::now() < stages_deadline) {
    std::this_thread::sleep_for(50ms);
  }
  for (const auto& s : launcher::read_state_file(out.dir + "/run").services) {
    out.restarts[s.name] = s.restarts;
  }
  if (v.hosts != nullptr) {
    for (const auto& s : launcher::read_state_file(out.dir + "/run-space").services) {
      out.restarts[s.name] = s.restarts;
    }
  }
  launcher.signal(SIGTERM);
  const auto status = launcher.wait(20s);
  ASSERT_TRUE(status.has_value()) << "launcher did not stop:\n" << launcher.log();
  EXPECT_EQ(*status, 0) << launcher.log();
  {
    std::lock_guard<std::mutex> lock(rec.mutex);
    out.commands = rec.commands;
    out.palms = rec.palms;
    out.hand_states = rec.hand_states;
    out.glove_to_kinematics_ns = rec.glove_to_kinematics_ns;
    out.contacts = rec.contacts;
    out.forces = rec.forces;
    out.statuses = rec.statuses;
    out.status_arrivals = rec.status_arrivals;
    out.events = rec.events;
    out.objects = rec.objects;
  }
  // Every service ended cleanly (its summary line) and left nothing in /dev/shm.
  std::vector<std::string> services{"glove", "kinematics", "collision", "force", "grasp"};
  if (out.restarts.count("grasp-standby")) services.push_back("grasp-standby");
  for (const std::string& s : services) {
    if (s == v.kill && out.restarts[s] == 0) continue;  // killed for good: no summary
    const std::string program = s == "grasp-standby" ? "grasp" : s;
    EXPECT_NE(out.log(s).find("[vdr-" + program + "] summary:"), std::string::npos) << s << ":\n"
                                                                                    << out.log(s);
  }
  EXPECT_EQ(test::fastdds_shm_entries(), shm_before);
}

// --- Checks shared by the runs --------------------------------------------

// Every stage handled every glove sample once, in order.
template <class T>
void expect_complete(const std::vector<T>& samples, std::uint64_t published, const char* topic) {
  ASSERT_EQ(samples.size(), published) << topic;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    ASSERT_EQ(samples[i].header().sequence_number(), i + 1) << topic << ": gap or reorder at " << i;
  }
}

void expect_every_stage_complete(const RunResult& r) {
  // Every tick of the scenario at 100 Hz was published, or skipped by a
  // late glove (then the source time jumps, the sequence does not).
  ASSERT_EQ(r.published + r.skipped, r.ticks);
  ASSERT_GT(r.published, r.ticks / 2);
  if (r.skipped > 0) std::cout << "glove skipped " << r.skipped << " ticks\n";
  expect_complete(r.commands, r.published, "HandCommand");
  EXPECT_EQ(r.hand_states, r.published);
  EXPECT_EQ(r.palms.size(), r.published);
  expect_complete(r.contacts, r.published, "ContactSet");
  expect_complete(r.forces, r.published, "ContactForces");
  expect_complete(r.statuses, r.published, "GraspStatus");
}

// The grasp service's segment sequence (events other than object_resting).
std::vector<msg::Segment> segments(const RunResult& r) {
  std::vector<msg::Segment> out;
  for (const auto& e : r.events) {
    if (e.kind() != msg::EVENT_OBJECT_RESTING) out.push_back(e.to_segment());
  }
  return out;
}

std::vector<const msg::GraspEvent*> events_of(const RunResult& r, msg::GraspEventKind kind) {
  std::vector<const msg::GraspEvent*> out;
  for (const auto& e : r.events) {
    if (e.kind() == kind) out.push_back(&e);
  }
  return out;
}

const char* segment_name(msg::Segment s) {
  static const char* names[] = {"idle",      "move",  "approach", "grasp",
                                "translate", "place", "release"};
  const int i = static_cast<int>(s);
  return i >= 0 && i < 7 ? names[i] : "?";
}

std::string describe(const std::vector<msg::Segment>& s) {
  std::string out;
  for (auto x : s) out += std::string(out.empty() ? "" : ", ") + segment_name(x);
  return out;
}

// The hand links touching the cylinder in one ContactSet.
std::set<std::string> hand_links_on_object(const msg::ContactSet& s) {
  std::set<std::string> out;
  for (const auto& c : s.contacts()) {
    if (c.object() == kObject) out.insert(c.link().to_string());
  }
  return out;
}

// ObjectStates of the cycles (the grasp service's initial state, sequence 0,
// left out), by sequence number.
std::map<std::uint64_t, const msg::ObjectState*> object_cycles(const RunResult& r) {
  std::map<std::uint64_t, const msg::ObjectState*> out;
  for (const auto& o : r.objects) {
    if (o.header().sequence_number() > 0) out[o.header().sequence_number()] = &o;
  }
  return out;
}

// GraspEvents are numbered 1, 2, 3, ... over the whole run, whoever published them.
void expect_events_numbered_without_gap_or_repeat(const RunResult& r) {
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    EXPECT_EQ(r.events[i].event_number(), i + 1)
        << "event " << i << " (" << r.events[i].reason() << ")";
  }
}

void print_event_log(const RunResult& r) {
  for (const auto& e : r.events) {
    std::cout << "  #" << e.event_number() << " seq " << e.header().sequence_number() << ": "
              << segment_name(e.from_segment()) << " -> " << segment_name(e.to_segment()) << ": "
              << e.reason() << "\n";
  }
}

// The object's world position never jumps: between consecutive cycles in
// [from_seq, to_seq) it moves no faster than the palm ever does, 0.08 m/s
// (the scenarios' fastest motion is the 35 mm lift in 1 s, 0.066 m/s at its
// peak), over the source time between the two glove samples (a late glove
// skips ticks: consecutive samples can be 20 ms apart).
void expect_continuous(const RunResult& r, std::uint64_t from_seq, std::uint64_t to_seq) {
  constexpr double kMaxSpeedMps = 0.08;
  const auto cycles = object_cycles(r);
  ASSERT_FALSE(cycles.empty());
  const msg::ObjectState* previous = nullptr;
  for (const auto& [seq, o] : cycles) {
    if (seq < from_seq || seq >= to_seq) continue;
    if (previous) {
      const double step =
          (pose(o->T_world_object()).translation() - pose(previous->T_world_object()).translation())
              .norm();
      const double dt_s = static_cast<double>(o->header().source_stamp_ns() -
                                              previous->header().source_stamp_ns()) *
                          1e-9;
      EXPECT_LE(step, kMaxSpeedMps * dt_s + 1e-9) << "object jumps at sequence " << seq;
    }
    previous = o;
  }
}

// The glove samples [first, last] of the first run of segment `s` at or
// after sequence `from` in the operator's commands.
std::pair<std::uint64_t, std::uint64_t> command_segment(const RunResult& r, msg::Segment s,
                                                        std::uint64_t from = 0) {
  std::uint64_t first = 0, last = 0;
  for (const auto& c : r.commands) {
    const auto seq = c.header().sequence_number();
    if (seq < from) continue;
    if (c.segment() == s) {
      if (first == 0) first = seq;
      last = seq;
    } else if (first != 0) {
      break;
    }
  }
  return {first, last};
}

// Across the transition at `seq` (attach or detach) inside [first, last],
// glove samples over which the palm stands still: every ObjectState there
// has the same world pose, its parent is `before` before seq and `after`
// from it on, and both sides are seen (ObjectState is keep last 1: single
// samples may be missed, not a whole stretch).
void expect_still_across(const RunResult& r, std::uint64_t seq, std::uint64_t first,
                         std::uint64_t last, const std::string& before, const std::string& after) {
  ASSERT_LE(first, seq);
  ASSERT_LE(seq, last);
  const auto cycles = object_cycles(r);
  std::optional<Vector3d> reference;
  int seen_before = 0, seen_after = 0;
  for (auto it = cycles.lower_bound(first); it != cycles.end() && it->first <= last; ++it) {
    const Vector3d p = pose(it->second->T_world_object()).translation();
    if (!reference) reference = p;
    EXPECT_LT((p - *reference).norm(), 1e-9) << "the object moves at " << it->first;
    EXPECT_EQ(it->second->parent_frame(), it->first < seq ? before : after) << it->first;
    ++(it->first < seq ? seen_before : seen_after);
  }
  EXPECT_GT(seen_before, 0) << "no ObjectState in [" << first << ", " << seq << ")";
  EXPECT_GT(seen_after, 0) << "no ObjectState in [" << seq << ", " << last << "]";
}

// While attached, the object is rigidly fixed to the palm: T_parent_object
// is frozen and T_world_object = T_world_palm T_parent_object with the palm
// of the same glove sample.
void expect_rigidly_held(const RunResult& r, std::uint64_t from_seq, std::uint64_t to_seq) {
  const auto cycles = object_cycles(r);
  std::optional<Isometry3d> frozen;
  int checked = 0;
  for (const auto& [seq, o] : cycles) {
    if (seq < from_seq || seq >= to_seq) continue;
    EXPECT_TRUE(o->attached()) << seq;
    EXPECT_EQ(o->parent_frame(), r.palm) << seq;
    const Isometry3d T_palm_object = pose(o->T_parent_object());
    if (!frozen) frozen = T_palm_object;
    EXPECT_TRUE(T_palm_object.isApprox(*frozen, 1e-9)) << "T_parent_object changes at " << seq;
    const auto palm = r.palms.find(seq);
    ASSERT_NE(palm, r.palms.end()) << seq;
    EXPECT_LT(
        (pose(o->T_world_object()).translation() - (palm->second * T_palm_object).translation())
            .norm(),
        1e-9)
        << "object not on the palm at " << seq;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// While the object is attached, collision tests it where the palm of the
// same glove sample holds it: each contact's T_world_object is T_world_palm
// (HandState of that sample) times the frozen T_palm_object. (The world pose
// in ObjectState belongs to an earlier sample: collision places an attached
// object from its parent frame.)
void expect_collision_uses_the_held_pose(const RunResult& r, std::uint64_t from_seq,
                                         std::uint64_t to_seq) {
  std::optional<Isometry3d> T_palm_object;
  for (const auto& o : r.objects) {
    if (o.attached()) T_palm_object = pose(o.T_parent_object());
  }
  ASSERT_TRUE(T_palm_object.has_value()) << "no attached ObjectState";
  int checked = 0;
  for (const auto& s : r.contacts) {
    const auto seq = s.header().sequence_number();
    if (seq < from_seq || seq >= to_seq) continue;
    const auto palm = r.palms.find(seq);
    ASSERT_NE(palm, r.palms.end()) << seq;
    const Vector3d held = (palm->second * *T_palm_object).translation();
    for (const auto& c : s.contacts()) {
      if (c.object() != kObject) continue;
      EXPECT_LT((pose(c.T_world_object()).translation() - held).norm(), 1e-9)
          << "collision tested the cylinder away from the palm at sequence " << seq;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
}

// --- The runs --------------------------------------------------------------

// The grasp, carry and put-down of scenario_cylinder.yaml, exactly.
void expect_grasp_carry_and_put_down(const RunResult& r);

TEST(GraspPipeline, CylinderIsGraspedCarriedAndPutDownWithThreeFingertips) {
  RunResult r;
  run_variant({"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN}, r);
  expect_grasp_carry_and_put_down(r);
}

// The same run with the four stages in one vdr-compose process: the same
// topics, the same outcome, every sample, through intraprocess delivery.
TEST(GraspPipeline, ComposedStagesGraspCarryAndPutDownTheSame) {
  RunResult r;
  run_variant({"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_COMPOSED, true}, r);
  expect_grasp_carry_and_put_down(r);
}

// The same run under DDS Security (every participant authenticated, the
// command and state topics encrypted, the rest signed): the same outcome,
// checked by the same assertions.
TEST(GraspSecurity, SecuredRunGraspsCarriesAndPutsDownTheSame) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_SECURED};
  v.secured = true;
  run_variant(v, r);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  EXPECT_NE(read_file(r.dir + "/launcher.log").find("secured by " + pki_dir(r.dir)),
            std::string::npos)
      << read_file(r.dir + "/launcher.log");
  expect_grasp_carry_and_put_down(r);
}

void expect_grasp_carry_and_put_down(const RunResult& r) {
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_NO_FATAL_FAILURE(expect_every_stage_complete(r));
  std::cout << "events:\n";
  print_event_log(r);
  expect_events_numbered_without_gap_or_repeat(r);

  // The grasp cycle of the paper's section 6, exactly.
  EXPECT_EQ(segments(r), kGraspCycle) << describe(segments(r));
  const auto attached = events_of(r, msg::EVENT_ATTACHED);
  const auto detached = events_of(r, msg::EVENT_DETACHED);
  ASSERT_EQ(attached.size(), 1u);
  ASSERT_EQ(detached.size(), 1u);
  EXPECT_EQ(attached[0]->from_segment(), msg::SEGMENT_GRASP);
  EXPECT_EQ(detached[0]->from_segment(), msg::SEGMENT_PLACE);
  const std::uint64_t seq_attach = attached[0]->header().sequence_number();
  const std::uint64_t seq_detach = detached[0]->header().sequence_number();
  ASSERT_LT(seq_attach, seq_detach);

  // While grasped (attached and stable): contacts on exactly the three
  // fingertips, every cycle; while attached, never on any other link (the
  // hand opening before the detach loses them one by one).
  int grasped_cycles = 0;
  for (const auto& g : r.statuses) {
    const auto seq = g.header().sequence_number();
    const auto& s = r.contacts.at(seq - 1);
    const auto links = hand_links_on_object(s);
    if (seq >= seq_attach && seq < seq_detach) {
      EXPECT_TRUE(g.attached()) << seq;
      EXPECT_EQ(g.parent_frame(), r.palm) << seq;
      EXPECT_TRUE(std::includes(r.tips.begin(), r.tips.end(), links.begin(), links.end()))
          << "sequence " << seq;
    }
    if (g.attached() && g.stable()) {
      ++grasped_cycles;
      EXPECT_EQ(links, r.tips) << "sequence " << seq;
    }
    for (const auto& c : s.contacts()) {
      EXPECT_TRUE(c.object() == kObject || (c.link() == kObject && c.object() == "table"))
          << c.link() << " touches " << c.object() << " at " << seq;
    }
  }
  EXPECT_GT(grasped_cycles, 400);
  expect_collision_uses_the_held_pose(r, seq_attach, seq_detach);
  // The forces and margins of the stable grasp: at the attach (the index and
  // middle tips still closing: f includes b xdot) and held still, in the last
  // glove sample before the lift.
  std::uint64_t seq_lift = 0;
  for (const auto& c : r.commands) {
    if (c.segment() == msg::SEGMENT_TRANSLATE) {
      seq_lift = c.header().sequence_number();
      break;
    }
  }
  ASSERT_GT(seq_lift, seq_attach) << "attached before the lift";
  for (const std::uint64_t seq : {seq_attach, seq_lift - 1}) {
    const auto& f = r.forces.at(seq - 1);
    const auto& g = r.statuses.at(seq - 1);
    std::cout << std::fixed << std::setprecision(4)
              << (seq == seq_attach ? "at the attach" : "held still before the lift")
              << " (sequence " << seq << "):\n";
    for (const auto& c : f.forces()) {
      std::cout << "  " << c.link() << ": x " << c.x_m() * 1e3 << " mm, xdot " << c.xdot_mps() * 1e3
                << " mm/s, f " << c.normal_force_n() << " N, theta " << c.theta_rad() * 180 / M_PI
                << " deg, F " << c.total_force_n() << " N, tan " << std::tan(c.theta_rad())
                << " <= mu " << c.mu() << "\n";
    }
    std::cout << "  margins: (a) " << g.coplanar_axis().margin() << ", (b) "
              << g.force_balance().margin() << " N, (c) " << g.friction_cone().margin()
              << "; force closure " << g.force_closure() << ", epsilon " << g.epsilon_quality()
              << ", contacts " << g.contact_count() << ", stable " << g.stable() << "\n";
    EXPECT_TRUE(g.stable()) << seq;
    EXPECT_EQ(g.contact_count(), 3u) << seq;
  }

  // The object's pose: continuous across attach and detach, rigidly on the
  // palm in between, and finally standing on the table 10 cm along +x.
  expect_continuous(r, 0, std::numeric_limits<std::uint64_t>::max());
  expect_rigidly_held(r, seq_attach, seq_detach);
  const auto cycles = object_cycles(r);
  // The palm stands still from the end of the approach to the lift, and
  // while the hand opens.
  const auto grasping = command_segment(r, msg::SEGMENT_GRASP);
  const auto releasing = command_segment(r, msg::SEGMENT_RELEASE);
  expect_still_across(r, seq_attach, grasping.first, grasping.second, "world", r.palm);
  expect_still_across(r, seq_detach, releasing.first, releasing.second, r.palm, "world");
  double highest_bottom_m = 0.0;
  for (const auto& [seq, o] : cycles) {
    highest_bottom_m =
        std::max(highest_bottom_m, pose(o->T_world_object()).translation().z() - kHalfLengthM);
  }
  EXPECT_GT(highest_bottom_m, 0.03) << "lifted 35 mm";
  const msg::ObjectState& last = *cycles.rbegin()->second;
  const Vector3d final_position = pose(last.T_world_object()).translation();
  EXPECT_EQ(last.parent_frame(), "world");
  EXPECT_FALSE(last.attached());
  EXPECT_TRUE(last.resting());
  std::cout << "put down at (" << final_position.transpose() << ") m, "
            << (final_position - (kStart + Vector3d(0.10, 0.0, 0.0))).norm() * 1e3
            << " mm from 10 cm along +x of the start\n";
  EXPECT_LT((final_position - (kStart + Vector3d(0.10, 0.0, 0.0))).norm(), 2e-3)
      << final_position.transpose();
  EXPECT_NEAR(final_position.z() - kHalfLengthM, 0.0, 2e-3) << "bottom on the table";
}

// The same grasp, carry and put-down with the four-finger hand
// (deploy/deployments/grasp-four-finger.yaml): a ROS-style description package
// with package:// meshes, open collision meshes, palm base_link, and tips
// called *_tip_link; the cylinder put down within 2 mm of where it was carried.
TEST(GraspPipeline, FourFingerHandGraspsCarriesAndPutsDownTheCylinder) {
  RunResult r;
  Variant v{"scenario_cylinder_four_finger.yaml", std::nullopt, VDR_TEST_DOMAIN_FOUR_FINGER};
  v.deployment = kDeploy + "/deployments/grasp-four-finger.yaml";
  v.palm = "base_link";
  v.tips = {"index_tip_link", "middle_tip_link", "thumb_tip_link"};
  run_variant(v, r);
  expect_grasp_carry_and_put_down(r);
}

TEST(GraspPipeline, LowFrictionNeverHoldsAndTheCylinderStaysOnTheTable) {
  RunResult r;
  constexpr double kMu = 0.05;
  run_variant({"scenario_cylinder_slip.yaml", kMu, VDR_TEST_DOMAIN + 1}, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_NO_FATAL_FAILURE(expect_every_stage_complete(r));
  std::cout << "events:\n";
  print_event_log(r);

  // The hand did close on the cylinder with the three tips, at mu 0.05...
  const auto seq = segments(r);
  ASSERT_GE(seq.size(), 3u) << describe(seq);
  EXPECT_EQ(
      std::vector<msg::Segment>(seq.begin(), seq.begin() + 3),
      (std::vector<msg::Segment>{msg::SEGMENT_MOVE, msg::SEGMENT_APPROACH, msg::SEGMENT_GRASP}))
      << describe(seq);
  bool three_tips = false;
  for (const auto& s : r.contacts) three_tips = three_tips || hand_links_on_object(s) == kGraspTips;
  EXPECT_TRUE(three_tips);
  for (const auto& f : r.forces) {
    for (const auto& c : f.forces()) EXPECT_DOUBLE_EQ(c.mu(), kMu) << c.link();
  }
  // ...but the grasp never became stable and nothing was attached.
  EXPECT_TRUE(events_of(r, msg::EVENT_ATTACHED).empty());
  EXPECT_TRUE(events_of(r, msg::EVENT_DETACHED).empty());
  EXPECT_EQ(std::count(seq.begin(), seq.end(), msg::SEGMENT_TRANSLATE), 0) << describe(seq);
  for (const auto& g : r.statuses) {
    EXPECT_FALSE(g.stable()) << g.header().sequence_number();
    EXPECT_FALSE(g.attached()) << g.header().sequence_number();
  }
  // The cylinder was never lifted: it stood where it was all along.
  const auto cycles = object_cycles(r);
  // ObjectState is a state (keep last 1): a reader may miss a value that is
  // replaced before it arrives, but never the last one.
  ASSERT_FALSE(cycles.empty());
  EXPECT_EQ(cycles.rbegin()->first, r.published);
  EXPECT_GT(cycles.size(), r.published / 2);
  for (const auto& [s, o] : cycles) {
    const Vector3d p = pose(o->T_world_object()).translation();
    EXPECT_NEAR(p.z(), kStart.z(), 1e-3) << s;
    EXPECT_LT((p - kStart).norm(), 1e-3) << s;
    EXPECT_EQ(o->parent_frame(), "world") << s;
    EXPECT_TRUE(o->resting()) << s;
  }
}

TEST(GraspPipeline, ReleaseInMidAirDropsTheCylinderOntoTheTable) {
  RunResult r;
  run_variant({"scenario_cylinder_drop.yaml", std::nullopt, VDR_TEST_DOMAIN + 2}, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_NO_FATAL_FAILURE(expect_every_stage_complete(r));
  std::cout << "events:\n";
  print_event_log(r);

  EXPECT_EQ(segments(r), (std::vector<msg::Segment>{msg::SEGMENT_MOVE, msg::SEGMENT_APPROACH,
                                                    msg::SEGMENT_GRASP, msg::SEGMENT_TRANSLATE,
                                                    msg::SEGMENT_RELEASE, msg::SEGMENT_MOVE}))
      << describe(segments(r));
  const auto attached = events_of(r, msg::EVENT_ATTACHED);
  const auto detached = events_of(r, msg::EVENT_DETACHED);
  const auto resting = events_of(r, msg::EVENT_OBJECT_RESTING);
  ASSERT_EQ(attached.size(), 1u);
  ASSERT_EQ(detached.size(), 1u);
  ASSERT_EQ(resting.size(), 1u);
  EXPECT_EQ(detached[0]->from_segment(), msg::SEGMENT_TRANSLATE);
  const std::uint64_t seq_attach = attached[0]->header().sequence_number();
  const std::uint64_t seq_detach = detached[0]->header().sequence_number();
  const std::uint64_t seq_rest = resting[0]->header().sequence_number();
  ASSERT_LT(seq_attach, seq_detach);
  ASSERT_LT(seq_detach, seq_rest) << "it falls before it rests";

  // Continuous while held; still while the hand opens (the palm stands
  // still), then from the detach a fall from rest, z(t) = z_d - g (t - t_d)^2
  // / 2 on the source time of each cycle, until it stands on the table.
  expect_continuous(r, 0, seq_detach + 1);
  expect_continuous(r, seq_rest, std::numeric_limits<std::uint64_t>::max());
  expect_rigidly_held(r, seq_attach, seq_detach);
  expect_collision_uses_the_held_pose(r, seq_attach, seq_detach);
  // The palm stands still while the hand opens: the object does not move
  // until the detach.
  const auto releasing = command_segment(r, msg::SEGMENT_RELEASE);
  ASSERT_LT(releasing.first, seq_detach);
  const auto cycles = object_cycles(r);
  std::optional<Vector3d> held;
  for (auto it = cycles.lower_bound(releasing.first); it->first < seq_detach; ++it) {
    const Vector3d p = pose(it->second->T_world_object()).translation();
    if (!held) held = p;
    EXPECT_LT((p - *held).norm(), 1e-9) << "the object moves at " << it->first;
    EXPECT_EQ(it->second->parent_frame(), "palm") << it->first;
  }
  ASSERT_TRUE(held.has_value()) << "no ObjectState while the hand opens";
  const Vector3d p_detach = *held;
  EXPECT_NEAR(p_detach.z() - kHalfLengthM, 0.05, 2e-3) << "released 50 mm above the table";
  constexpr double kGravity = 9.81;  // deploy/config/grasp.yaml fall.gravity_mps2
  const double t_detach_s = static_cast<double>(detached[0]->header().source_stamp_ns()) * 1e-9;
  int falling = 0;
  for (const auto& [seq, o] : cycles) {
    if (seq < seq_detach || seq >= seq_rest) continue;
    EXPECT_EQ(o->parent_frame(), "world") << seq;
    EXPECT_FALSE(o->attached()) << seq;
    EXPECT_FALSE(o->resting()) << seq;
    const double dt = static_cast<double>(o->header().source_stamp_ns()) * 1e-9 - t_detach_s;
    const Vector3d p = pose(o->T_world_object()).translation();
    EXPECT_NEAR(p.z(), p_detach.z() - 0.5 * kGravity * dt * dt, 1e-6) << seq;
    EXPECT_LT((p - p_detach).head<2>().norm(), 1e-9) << "falls straight down, " << seq;
    ++falling;
  }
  EXPECT_GE(falling, 3) << "a 50 mm fall takes 0.1 s: ten cycles";
  const msg::ObjectState& last = *cycles.rbegin()->second;
  const Vector3d final_position = pose(last.T_world_object()).translation();
  EXPECT_TRUE(last.resting());
  EXPECT_EQ(last.parent_frame(), "world");
  EXPECT_NEAR(final_position.z(), kStart.z(), 1e-3) << "standing on the table";
  EXPECT_LT((final_position - (kStart + Vector3d(0.05, 0.0, 0.0))).norm(), 2e-3)
      << final_position.transpose();
}

// --- Faults: a stage killed mid-carry --------------------------------------

// The run of scenario_cylinder.yaml with `killed` sent SIGKILL while the
// cylinder is carried: the launcher restarts it (restart: on-failure in
// grasp.yaml) and the run ends exactly as an uninterrupted one. A restarted
// vdr-grasp resumes from its checkpoint; a restarted stage before it starts
// from the samples its upstream still holds (lockstep: transient local).
void expect_run_unchanged_by_the_kill(const RunResult& r);

void expect_survives_kill(const RunResult& r, const std::string& killed) {
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_GT(r.killed_at_sequence, 0u) << "the carry never began, nothing was killed";
  EXPECT_EQ(r.restarts.at(killed), 1) << killed << " was not restarted exactly once";
  for (const auto& [name, n] : r.restarts) {
    if (name != killed) {
      EXPECT_EQ(n, 0) << name;
    }
  }
  if (killed == "grasp") {
    EXPECT_NE(r.log("grasp").find("resumed from"), std::string::npos) << r.log("grasp");
  }
  expect_run_unchanged_by_the_kill(r);
}

// The pipeline resumed and the run ended as an uninterrupted one.
void expect_run_unchanged_by_the_kill(const RunResult& r) {
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  std::cout << "events:\n";
  print_event_log(r);
  // The pipeline resumed: the last glove sample went all the way through.
  EXPECT_EQ(highest_sequence(r.statuses), r.published);

  // The same grasp cycle, every event once, numbered without a gap.
  expect_events_numbered_without_gap_or_repeat(r);
  EXPECT_EQ(segments(r), kGraspCycle) << describe(segments(r));
  const auto attached = events_of(r, msg::EVENT_ATTACHED);
  const auto detached = events_of(r, msg::EVENT_DETACHED);
  ASSERT_EQ(attached.size(), 1u);
  ASSERT_EQ(detached.size(), 1u);
  EXPECT_EQ(events_of(r, msg::EVENT_OBJECT_RESTING).size(), 1u);
  const std::uint64_t seq_attach = attached[0]->header().sequence_number();
  const std::uint64_t seq_detach = detached[0]->header().sequence_number();
  ASSERT_LT(seq_attach, r.killed_at_sequence);
  ASSERT_LT(r.killed_at_sequence, seq_detach) << "killed after the carry";

  // On the palm through the kill and the restart: every ObjectState of the
  // carry attached, rigidly where the palm holds it; no jump anywhere.
  expect_rigidly_held(r, seq_attach, seq_detach);
  for (const auto& o : r.objects) {
    const auto seq = o.header().sequence_number();
    if (seq >= seq_attach && seq < seq_detach) {
      EXPECT_TRUE(o.attached()) << "detached at " << seq;
      EXPECT_EQ(o.parent_frame(), "palm") << seq;
    }
  }
  expect_continuous(r, 0, std::numeric_limits<std::uint64_t>::max());

  // Put down where the uninterrupted run puts it, within 2 mm.
  const auto cycles = object_cycles(r);
  ASSERT_FALSE(cycles.empty());
  const msg::ObjectState& last = *cycles.rbegin()->second;
  const Vector3d final_position = pose(last.T_world_object()).translation();
  EXPECT_EQ(last.parent_frame(), "world");
  EXPECT_TRUE(last.resting());
  EXPECT_LT((final_position - (kStart + Vector3d(0.10, 0.0, 0.0))).norm(), 2e-3)
      << final_position.transpose();
}

TEST(GraspFaults, GraspKilledMidCarryResumesWithTheCylinderOnThePalm) {
  RunResult r;
  run_variant({"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS, false, "grasp"}, r);
  expect_survives_kill(r, "grasp");
}

TEST(GraspFaults, ForceKilledMidCarryTheGraspHoldsAndTheRunEndsTheSame) {
  RunResult r;
  run_variant({"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 1, false, "force"},
              r);
  expect_survives_kill(r, "force");
}

TEST(GraspFaults, CollisionKilledMidCarryTheGraspHoldsAndTheRunEndsTheSame) {
  RunResult r;
  run_variant(
      {"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 2, false, "collision"}, r);
  expect_survives_kill(r, "collision");
}

TEST(GraspFaults, KinematicsKilledMidCarryTheGraspHoldsAndTheRunEndsTheSame) {
  RunResult r;
  run_variant(
      {"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 3, false, "kinematics"}, r);
  expect_survives_kill(r, "kinematics");
}

// The glove itself killed mid-carry: restarted, it resumes the scenario on
// the same timeline (the ticks missed while it was down are skipped) and the
// sample numbers go on.
TEST(GraspFaults, GloveKilledMidCarryResumesTheScenario) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 7, false, "glove"};
  run_variant(v, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_NE(r.log("glove").find("resumed from"), std::string::npos) << r.log("glove");
  // No HandCommand number twice: the restarted glove went on from the last one.
  std::set<std::uint64_t> numbers;
  for (const auto& c : r.commands) {
    EXPECT_TRUE(numbers.insert(c.header().sequence_number()).second)
        << "HandCommand " << c.header().sequence_number() << " twice";
  }
  expect_survives_kill(r, "glove");
}

// --- Faults: the primary grasp service killed with a standby beside it ----

// deploy/deployments/grasp-ha.yaml: the primary vdr-grasp is killed mid-carry
// and not restarted; the standby takes over ObjectState (ownership), GraspEvent
// and GraspStatus, and the run ends as an uninterrupted one.
TEST(GraspFaults, StandbyTakesOverWhenThePrimaryIsKilledMidCarry) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 4, false, "grasp"};
  v.deployment = kDeploy + "/deployments/grasp-ha.yaml";
  run_variant(v, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_GT(r.killed_at_sequence, 0u);
  EXPECT_EQ(r.restarts.at("grasp"), 0);
  EXPECT_EQ(r.restarts.at("grasp-standby"), 0);
  const std::string standby_log = r.log("grasp-standby");
  EXPECT_NE(standby_log.find("taking over as the primary (the primary's GraspEvent writer lost its "
                             "liveliness)"),
            std::string::npos)
      << standby_log;
  EXPECT_NE(standby_log.find("role=primary"), std::string::npos) << standby_log;
  // The primary's ObjectState outranked the standby's by design: no warning.
  EXPECT_EQ(standby_log.find("outranks this service's"), std::string::npos) << standby_log;
  EXPECT_NE(standby_log.find("overridden=0"), std::string::npos) << standby_log;
  // How long the pipeline's output stopped: from the kill to the first
  // GraspStatus after it (the standby's, once it took over).
  for (std::size_t i = 0; i < r.statuses.size(); ++i) {
    if (r.status_arrivals[i] > r.killed_at &&
        r.statuses[i].header().sequence_number() > r.killed_at_sequence) {
      std::cout << "first GraspStatus after the kill: sequence "
                << r.statuses[i].header().sequence_number() << ", "
                << std::chrono::duration<double>(r.status_arrivals[i] - r.killed_at).count()
                << " s after it\n";
      break;
    }
  }
  // Events 1..n once each, the cylinder on the palm throughout the carry, the same put-down.
  expect_run_unchanged_by_the_kill(r);
}

// --- Faults: a stage stopped for 2 s mid-carry -----------------------------

// SIGSTOP, 2 s, SIGCONT: the stage catches up on what its upstream kept
// (lockstep) and the run ends as an uninterrupted one, nothing restarted.
void expect_survives_stop(const RunResult& r) {
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_GT(r.killed_at_sequence, 0u) << "the carry never began, nothing was stopped";
  for (const auto& [name, n] : r.restarts) EXPECT_EQ(n, 0) << name;
  expect_run_unchanged_by_the_kill(r);
}

TEST(GraspFaults, GraspStoppedForTwoSecondsMidCarryCatchesUp) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 5};
  v.stop = "grasp";
  run_variant(v, r);
  expect_survives_stop(r);
}

TEST(GraspFaults, CollisionStoppedForTwoSecondsMidCarryCatchesUp) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 6};
  v.stop = "collision";
  run_variant(v, r);
  expect_survives_stop(r);
}

// --- Faults: the space link down for 2 s mid-carry -------------------------

// The glove on the ground, the virtual environment in space, the Moon link
// (1.28 s each way) down for 2 s during the carry: the commands sent meanwhile
// are repaired once it is back, every stage handles every one of them, and
// the run ends as an uninterrupted one.
TEST(GraspFaults, MoonLinkDownForTwoSecondsMidCarryCatchesUp) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_FAULTS + 8};
  v.link = "moon";
  v.outage = true;
  run_variant(v, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_NE(r.log("kinematics").find("space link down"), std::string::npos) << r.log("kinematics");
  EXPECT_NE(r.log("kinematics").find("space link up again"), std::string::npos);
  expect_survives_stop(r);
  // Every command reached kinematics once, in order, across the outage.
  expect_every_stage_complete(r);
}

// --- Two hosts: ground and space in network namespaces ----------------------

// Ground (the glove and the test's readers) and space (the other stages) as two
// hosts: network namespaces joined only by a veth pair, multicast off, each
// host's share started by its own `vdr-launch run --host`, discovery through
// the ground host's discovery server. The namespaces, the veths and every
// process in them go in TearDown, also when the test fails.
class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) {
      GTEST_SKIP() << "two-host test skipped: creating network namespaces (ip netns) needs root";
    }
    const std::string error = network_.create();
    if (!error.empty()) {
      GTEST_SKIP() << "two-host test skipped: cannot create network namespaces: " << error;
    }
    // Discovery can only have gone through the server: neither host can multicast.
    ASSERT_EQ(network_.multicast_problem(), "");
  }
  void TearDown() override {
    network_.destroy();
    EXPECT_FALSE(network_.exists()) << "network namespaces left behind";
  }

  // The ground host's discovery server served both hosts' participants.
  static void expect_server_served_both_hosts(const RunResult& r) {
    const std::string log = read_file(r.dir + "/run/discovery-server.log");
    const std::string ever = test::summary_value(log, "ever");
    ASSERT_FALSE(ever.empty()) << log;
    // Ground: glove and the test's two participants; space: four stages.
    EXPECT_GE(std::stoi(ever), 7) << log;
    EXPECT_NE(read_file(r.dir + "/run-space/kinematics.log").find("domain"), std::string::npos);
  }

  test::TwoHostNetwork network_{std::to_string(::getpid())};
};

// The paper's section 7.2 run across the two hosts: the same outcome as on one host.
TEST_F(TwoHosts, GraspCarryAndPutDownAcrossGroundAndSpaceHosts) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_TWO_HOSTS};
  v.hosts = &network_;
  run_variant(v, r);
  expect_grasp_carry_and_put_down(r);
  expect_server_served_both_hosts(r);
}

// The same across the Moon link's delay, with a discovery server on each host
// (redundant servers; with the ground one only, discovery across the link left
// the glove's first samples and a later stretch waiting seconds for kinematics,
// docs/deployment.md): the link applies between the hosts' segments as on one host. Glove (ground)
// to kinematics (space) takes the link's delay: the median of kinematics' stamp minus the glove's
// is 1.28 s within 5 ms. Without jitter and loss: the link never reorders, so with
// +-20 ms jitter at 100 Hz a datagram often waits for its predecessor (the
// median rises by about 18 ms), and a lost lockstep sample holds back every
// later one until repaired (docs/deployment.md has both figures).
// $VDR_TWO_HOSTS_LINK replaces the link, to measure those (the test then fails).
TEST_F(TwoHosts, MoonLinkBetweenHostsDelaysTheCrossingByItsConfiguredDelay) {
  RunResult r;
  Variant v{"scenario_cylinder.yaml", std::nullopt, VDR_TEST_DOMAIN_TWO_HOSTS_MOON};
  v.hosts = &network_;
  v.space_server = true;
  const char* link_env = std::getenv("VDR_TWO_HOSTS_LINK");
  v.link = link_env != nullptr ? link_env : "moon:jitter=0,loss=0";
  run_variant(v, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  expect_every_stage_complete(r);
  EXPECT_EQ(segments(r), kGraspCycle) << describe(segments(r));
  std::vector<std::int64_t> crossing = r.glove_to_kinematics_ns;
  ASSERT_EQ(crossing.size(), r.published);
  {
    // In arrival order, for a look when the median is off (the folder stays on failure).
    std::ofstream csv(r.dir + "/crossing.csv");
    csv << "arrival,glove_to_kinematics_s\n";
    for (std::size_t i = 0; i < crossing.size(); ++i)
      csv << i << "," << static_cast<double>(crossing[i]) * 1e-9 << "\n";
  }
  std::sort(crossing.begin(), crossing.end());
  const double median_s = static_cast<double>(crossing[crossing.size() / 2]) * 1e-9;
  std::cout << "link " << v.link << ": glove -> kinematics across the hosts: median " << median_s
            << " s, min " << static_cast<double>(crossing.front()) * 1e-9 << " s, max "
            << static_cast<double>(crossing.back()) * 1e-9 << " s over " << crossing.size()
            << " samples\n";
  EXPECT_NEAR(median_s, 1.28, 0.005);
  expect_server_served_both_hosts(r);
}

}  // namespace
}  // namespace vdr
