// Cross-vendor interop with Eclipse Cyclone DDS 0.10 (Debian), whose C types
// come from our own idl/*.idl through Cyclone's idlc. cyclone-probe is the
// Cyclone side (its C API only); the services are the real binaries.
//
// - The section 7.2 grasp (deploy/deployments/grasp.yaml, lockstep QoS, run
//   by vdr-launch): a Cyclone reader receives every HandState, GraspStatus and
//   GraspEvent, equal field by field (doubles bit for bit) to what a Fast DDS
//   reader of the same run receives, and the run has the scenario's outcome.
// - A Cyclone HandCommand writer drives vdr-kinematics: a HandState comes
//   back for every command, with the commanded joints; under the stream class
//   too, where the Cyclone writer must offer our 20 ms deadline.
// - Shutdown: with a Cyclone reader that stops acknowledging (SIGSTOP) on
//   every reliable topic of the run, vdr-launch still stops the deployment
//   within its grace period and every service exits 0.
// Each test case on a DDS domain of its own: VDR_TEST_DOMAIN + 0..5.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/launcher/deployment.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#define VDR_INTEROP_FASTDDS_TYPES
#include "interop_format.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;
using dds::QosClass;
using dds::SampleInfo;

const std::string kDeploy = std::string(VDR_SOURCE_DIR) + "/deploy";

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The lines of `path` that start with `prefix` + ' '.
std::vector<std::string> lines_of(const std::string& path, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix + " ", 0) == 0) out.push_back(line);
  }
  return out;
}

// "key=value" of a canonical line.
std::string value_of(const std::string& line, const std::string& key) {
  const auto at = line.find(" " + key + "=");
  if (at == std::string::npos) return "";
  const auto begin = at + key.size() + 2;
  return line.substr(begin, line.find(' ', begin) - begin);
}

// Waits until the probe's log shows `topic` matched (a remote endpoint).
bool wait_matched(const test::Process& probe, const std::string& topic,
                  std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    for (const auto& l : lines_of(probe.log_path(), "matched")) {
      if (l.rfind("matched " + topic + " ", 0) == 0 && l != "matched " + topic + " 0") return true;
    }
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

std::string yaml_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// deploy/deployments/grasp.yaml on `domain`, the glove's exit not ending the
// deployment: the test stops it once every stage handled every sample.
void write_grasp_deployment(int domain, const std::string& path) {
  launcher::DeploymentSpec spec =
      launcher::parse_deployment_file(kDeploy + "/deployments/grasp.yaml");
  std::ofstream f(path);
  f << "name: " << spec.name << "-cyclone\ndomain: " << domain << "\nservices:\n";
  for (auto& s : spec.services) {
    if (s.name == "glove") {
      s.critical = false;
      s.exit_ends_deployment = false;
    }
    f << "  - name: " << s.name << "\n    program: " << yaml_quoted(s.program.text)
      << "\n    args: [";
    for (std::size_t i = 0; i < s.args.size(); ++i)
      f << (i ? ", " : "") << yaml_quoted(s.args[i].text);
    f << "]\n    critical: " << (s.critical ? "true" : "false")
      << "\n    exit_ends_deployment: " << (s.exit_ends_deployment ? "true" : "false") << "\n";
    if (s.segment) f << "    segment: " << link::to_string(*s.segment) << "\n";
  }
}

struct FastDdsLines {
  std::mutex mutex;
  std::vector<std::string> hand, status, event;
  std::size_t statuses() {
    std::lock_guard<std::mutex> lock(mutex);
    return status.size();
  }
};

// One run of the section 7.2 grasp with a Cyclone reader next to ours. With
// `stall_probe`, the Cyclone reader is stopped (SIGSTOP) once it has received
// a few samples, so it never acknowledges the rest.
struct GraspRun {
  std::string dir;
  std::uint64_t published{0};
  std::vector<std::string> fast_hand, fast_status, fast_event;
  std::vector<std::string> cyc_hand, cyc_status, cyc_event;
  std::optional<int> launcher_status;
  std::string launcher_log;
  std::map<std::string, std::string> service_logs;
};

void run_grasp(int domain, bool stall_probe, GraspRun& out) {
  out.dir = test::make_temp_dir("vdr-cyclone-test");
  const std::string deployment = out.dir + "/grasp.yaml";
  write_grasp_deployment(domain, deployment);

  // A stalled reader must stay matched until the services stop: Cyclone's
  // participant lease (default 10 s) would otherwise end it during the run.
  if (stall_probe) {
    setenv("CYCLONEDDS_URI",
           "<CycloneDDS><Domain><Discovery><LeaseDuration>120 s</LeaseDuration></Discovery>"
           "</Domain></CycloneDDS>",
           1);
  }
  test::Process probe({VDR_CYCLONE_PROBE, "--domain", std::to_string(domain), "--qos", "lockstep",
                       "--out-dir", out.dir, "read"},
                      out.dir + "/probe.log");
  unsetenv("CYCLONEDDS_URI");
  dds::ParticipantConfig config;
  config.domain_id = domain;
  config.name = "cyclone-test";
  dds::Participant participant(config);
  FastDdsLines fast;
  dds::Reader<msg::HandState> hand(participant, topics::kHandState, QosClass::kLockstep,
                                   [&](const msg::HandState& s, const SampleInfo&) {
                                     std::lock_guard<std::mutex> lock(fast.mutex);
                                     fast.hand.push_back(interop::format(s));
                                   });
  dds::Reader<msg::GraspStatus> status(participant, topics::kGraspStatus, QosClass::kLockstep,
                                       [&](const msg::GraspStatus& s, const SampleInfo&) {
                                         std::lock_guard<std::mutex> lock(fast.mutex);
                                         fast.status.push_back(interop::format(s));
                                       });
  dds::Reader<msg::GraspEvent> event(participant, topics::kGraspEvent, QosClass::kEvent,
                                     [&](const msg::GraspEvent& s, const SampleInfo&) {
                                       std::lock_guard<std::mutex> lock(fast.mutex);
                                       fast.event.push_back(interop::format(s));
                                     });
  test::Process launcher({VDR_LAUNCH, "run", deployment, "--bin-dir", VDR_BIN_DIR, "--run-dir",
                          out.dir + "/run", "--timeout", "100"},
                         out.dir + "/launcher.log");
  ASSERT_TRUE(hand.wait_for_writers(1, 30s)) << launcher.log();
  ASSERT_TRUE(status.wait_for_writers(1, 30s)) << launcher.log();
  ASSERT_TRUE(event.wait_for_writers(1, 30s)) << launcher.log();
  // Cyclone must have matched the writers too (both ways: it only reports a
  // match for an announcement it accepted) before the glove starts.
  for (const char* t :
       {topics::kHandState, topics::kGraspStatus, topics::kGraspEvent, topics::kObjectState}) {
    ASSERT_TRUE(wait_matched(probe, t, 30s)) << t << " never matched in Cyclone:\n" << probe.log();
  }
  // The glove's second HandCommand reader: it starts publishing now.
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand, QosClass::kLockstep);

  if (stall_probe) {
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (lines_of(out.dir + "/HandState.txt", "HandState").size() < 5 &&
           std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_GE(lines_of(out.dir + "/HandState.txt", "HandState").size(), 5u) << probe.log();
    probe.signal(SIGSTOP);
  }

  const std::regex summary("summary: published=([0-9]+)");
  const auto glove_deadline = std::chrono::steady_clock::now() + 60s;
  std::smatch m;
  std::string glove_log;
  while (std::chrono::steady_clock::now() < glove_deadline) {
    glove_log = read_file(out.dir + "/run/glove.log");
    if (std::regex_search(glove_log, m, summary)) break;
    ASSERT_TRUE(launcher.running()) << "the deployment ended early:\n" << launcher.log();
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(std::regex_search(glove_log, m, summary)) << "no glove summary:\n" << glove_log;
  out.published = std::stoull(m[1]);
  // Every stage handles every sample; the last GraspStatus, on both sides, ends the run.
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end &&
         (fast.statuses() < out.published ||
          (!stall_probe &&
           lines_of(out.dir + "/GraspStatus.txt", "GraspStatus").size() < out.published))) {
    std::this_thread::sleep_for(50ms);
  }
  if (!stall_probe) {
    probe.signal(SIGTERM);
    EXPECT_EQ(probe.wait(10s), 0) << probe.log();
  }
  launcher.signal(SIGTERM);
  out.launcher_status = launcher.wait(30s);
  out.launcher_log = launcher.log();
  if (stall_probe) {
    probe.signal(SIGKILL);
    probe.signal(SIGCONT);
    probe.wait(10s);
  }
  for (const std::string s : {"glove", "kinematics", "collision", "force", "grasp"}) {
    out.service_logs[s] = read_file(out.dir + "/run/" + s + ".log");
  }
  {
    std::lock_guard<std::mutex> lock(fast.mutex);
    out.fast_hand = fast.hand;
    out.fast_status = fast.status;
    out.fast_event = fast.event;
  }
  out.cyc_hand = lines_of(out.dir + "/HandState.txt", "HandState");
  out.cyc_status = lines_of(out.dir + "/GraspStatus.txt", "GraspStatus");
  out.cyc_event = lines_of(out.dir + "/GraspEvent.txt", "GraspEvent");
}

void remove_if_passed(const std::string& dir) {
  if (!dir.empty() && !::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

// Sequence numbers 1..n in order.
void expect_sequence(const std::vector<std::string>& lines, std::uint64_t n, const char* topic) {
  ASSERT_EQ(lines.size(), n) << topic;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_EQ(value_of(lines[i], "seq"), std::to_string(i + 1)) << topic << " at " << i;
  }
}

TEST(CycloneInterop, CycloneReaderReceivesTheGraspScenarioEqualToFastDds) {
  GraspRun r;
  run_grasp(VDR_TEST_DOMAIN, false, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_TRUE(r.launcher_status.has_value()) << r.launcher_log;
  EXPECT_EQ(*r.launcher_status, 0) << r.launcher_log;
  ASSERT_GT(r.published, 100u);
  std::cout << "published " << r.published << "; Cyclone received " << r.cyc_hand.size()
            << " HandState, " << r.cyc_status.size() << " GraspStatus, " << r.cyc_event.size()
            << " GraspEvent\n";

  // Every sample, in order, on both sides.
  expect_sequence(r.cyc_hand, r.published, "HandState (Cyclone)");
  expect_sequence(r.cyc_status, r.published, "GraspStatus (Cyclone)");
  expect_sequence(r.fast_hand, r.published, "HandState (Fast DDS)");
  expect_sequence(r.fast_status, r.published, "GraspStatus (Fast DDS)");
  // Equal values: every field, link poses and margins bit for bit.
  for (std::size_t i = 0; i < r.published && i < r.cyc_hand.size() && i < r.fast_hand.size(); ++i) {
    ASSERT_EQ(r.cyc_hand[i], r.fast_hand[i]) << "HandState " << i + 1;
  }
  for (std::size_t i = 0; i < r.published && i < r.cyc_status.size() && i < r.fast_status.size();
       ++i) {
    ASSERT_EQ(r.cyc_status[i], r.fast_status[i]) << "GraspStatus " << i + 1;
  }
  EXPECT_EQ(r.cyc_event, r.fast_event);
  // The HandStates carry the hand's links (not empty sequences decoded as such).
  EXPECT_NE(r.cyc_hand.back().find("palm:"), std::string::npos) << r.cyc_hand.back();
  EXPECT_NE(r.cyc_hand.back().find("index_tip:"), std::string::npos) << r.cyc_hand.back();

  // The scenario's outcome, as Cyclone saw it (tests/integration/grasp): the
  // grasp cycle move, approach, grasp, translate, place, release, move, with
  // one attach (from grasp) and one detach (from place).
  const std::string kinds[] = {"changed", "attached", "detached", "resting"};
  std::vector<std::string> segments, attach;
  for (const auto& e : r.cyc_event) {
    std::cout << "  " << e << "\n";
    const int kind = std::stoi(value_of(e, "kind"));
    if (kind != 3) segments.push_back(value_of(e, "to"));
    if (kind == 1 || kind == 2) attach.push_back(kinds[kind] + " from " + value_of(e, "from"));
  }
  EXPECT_EQ(segments, (std::vector<std::string>{"1", "2", "3", "4", "5", "6", "1"}));
  EXPECT_EQ(attach, (std::vector<std::string>{"attached from 3", "detached from 5"}));
  // Attached in GraspStatus exactly between those events, as the grasp service wrote it.
  std::size_t attached_cycles = 0;
  for (const auto& s : r.cyc_status) attached_cycles += value_of(s, "attached") == "1";
  EXPECT_GT(attached_cycles, 0u);
  for (const auto& [name, log] : r.service_logs) {
    EXPECT_NE(log.find("summary:"), std::string::npos) << name << ":\n" << log;
  }
  remove_if_passed(r.dir);
}

// A reader that stops acknowledging must not make a service overrun the
// launcher's grace period at exit: each service's total wait is bounded by
// its exit budget (dds::exit_ack_budget(), 2.5 s by default), so all exit 0.
TEST(CycloneInterop, StalledForeignReaderDoesNotDelayShutdownPastTheGrace) {
  GraspRun r;
  run_grasp(VDR_TEST_DOMAIN + 2, true, r);
  SCOPED_TRACE("logs in " + r.dir);
  ASSERT_FALSE(HasFatalFailure());
  // Lockstep is flow-controlled by its slowest reader: once the stalled
  // reader's unacknowledged samples fill a writer's history (1000 per
  // instance, docs/qos.md "History bounds and memory"), that writer blocks, so
  // the pipeline delivers at least that many and may stop there.
  EXPECT_GE(r.fast_status.size(), std::min<std::uint64_t>(r.published, 990));
  // The stalled reader really missed samples (else the writers had nothing to wait for).
  EXPECT_LT(r.cyc_status.size(), r.published);
  std::cout << "published " << r.published << "; the stalled Cyclone reader took "
            << r.cyc_hand.size() << " HandState, " << r.cyc_status.size() << " GraspStatus\n";
  ASSERT_TRUE(r.launcher_status.has_value()) << r.launcher_log;
  EXPECT_EQ(*r.launcher_status, 0) << r.launcher_log;
  EXPECT_EQ(r.launcher_log.find("sending SIGKILL"), std::string::npos) << r.launcher_log;
  EXPECT_EQ(r.launcher_log.find("killed by signal"), std::string::npos) << r.launcher_log;
  for (const auto& [name, log] : r.service_logs) {
    EXPECT_NE(log.find("summary:"), std::string::npos) << name << ":\n" << log;
  }
  remove_if_passed(r.dir);
}

// Commands written by Cyclone; joints ramp to these (within the URDF's limits).
const std::vector<std::pair<std::string, double>> kJoints{
    {"index_mcp", 1.2}, {"middle_pip", 1.5}, {"thumb_cmc_abduction", 0.9}};

// kinematics under `qos_class`; the Cyclone writer offers that class. Best
// effort (stream) may lose a sample: then only the answers that came back are
// checked, and at least one must.
void drive_kinematics(int domain, const std::string& qos_class, int count) {
  const bool every = qos_class != "stream";
  const std::string dir = test::make_temp_dir("vdr-cyclone-kin");
  test::Process kinematics(
      {std::string(VDR_BIN_DIR) + "/vdr-kinematics", "--domain", std::to_string(domain), "--model",
       std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf", "--qos", qos_class, "--report-period", "0"},
      dir + "/kinematics.log");
  std::vector<std::string> argv{VDR_CYCLONE_PROBE,
                                "--domain",
                                std::to_string(domain),
                                "--qos",
                                qos_class,
                                "command",
                                "--count",
                                std::to_string(count),
                                "--timeout",
                                every ? "40" : "15"};  // best effort: a lost answer never comes
  for (const auto& [name, value] : kJoints) {
    std::ostringstream arg;
    arg.precision(17);
    arg << name << "=" << value;
    argv.push_back("--joint");
    argv.push_back(arg.str());
  }
  test::Process probe(argv, dir + "/probe.log");
  const auto status = probe.wait(60s);
  ASSERT_TRUE(status.has_value()) << probe.log();
  if (every) {
    EXPECT_EQ(*status, 0) << probe.log() << kinematics.log();
  }
  ASSERT_NE(probe.log().find("matched vdr/HandCommand 1"), std::string::npos) << probe.log();

  const auto commands = lines_of(probe.log_path(), "HandCommand");
  ASSERT_EQ(commands.size(), static_cast<std::size_t>(count)) << probe.log();
  std::map<std::string, std::string> states;  // by sequence number
  for (const auto& s : lines_of(probe.log_path(), "HandState")) {
    EXPECT_TRUE(states.emplace(value_of(s, "seq"), s).second) << "twice: " << s;
  }
  std::size_t answered = 0;
  for (const auto& c : commands) {
    const auto it = states.find(value_of(c, "seq"));
    if (it == states.end()) {
      if (every) ADD_FAILURE() << "no HandState for " << c;
      continue;
    }
    ++answered;
    // The command's header travels on: its source stamp and glove stage stamp.
    EXPECT_EQ(value_of(it->second, "stamp"), value_of(c, "stamp")) << it->second;
    EXPECT_EQ(value_of(it->second, "stages").substr(0, value_of(c, "stages").find(',')),
              value_of(c, "stages").substr(0, value_of(c, "stages").find(',')))
        << it->second;
    // Every commanded joint, at the commanded value exactly, not clamped.
    std::istringstream targets(value_of(c, "joints"));
    for (std::string t; std::getline(targets, t, ';');) {
      const std::string joint = t.substr(0, t.find(':'));
      const std::string value = t.substr(t.find(':') + 1);
      const std::string joints = ";" + value_of(it->second, "joints") + ";";
      EXPECT_NE(joints.find(";" + joint + ":" + value + ":0;"), std::string::npos)
          << joint << " commanded " << value << ", got " << it->second;
    }
  }
  std::cout << qos_class << ": " << count << " Cyclone HandCommands, " << answered
            << " HandStates back\n";
  EXPECT_GT(answered, 0u);
  kinematics.signal(SIGTERM);
  EXPECT_EQ(kinematics.wait(10s), 0) << kinematics.log();
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CycloneInterop, CycloneCommandsDriveKinematicsLockstep) {
  drive_kinematics(VDR_TEST_DOMAIN + 1, "lockstep", 300);
}

// Stream class: our HandCommand reader requests a 20 ms deadline, which the
// Cyclone writer offers (a foreign writer must offer one <= 20 ms).
TEST(CycloneInterop, CycloneCommandsDriveKinematicsStream) {
  drive_kinematics(VDR_TEST_DOMAIN + 3, "stream", 300);
}

// The control: a Cyclone stream writer offering no deadline is refused by
// kinematics' reader (requested 20 ms, offered infinite), so nothing matches.
TEST(CycloneInterop, StreamWriterWithoutDeadlineDoesNotMatch) {
  const int domain = VDR_TEST_DOMAIN + 4;
  const std::string dir = test::make_temp_dir("vdr-cyclone-nodeadline");
  test::Process kinematics(
      {std::string(VDR_BIN_DIR) + "/vdr-kinematics", "--domain", std::to_string(domain), "--model",
       std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf", "--qos", "stream", "--report-period", "0"},
      dir + "/kinematics.log");
  test::Process probe(
      {VDR_CYCLONE_PROBE, "--domain", std::to_string(domain), "--qos", "stream", "command",
       "--count", "10", "--joint", "index_mcp=1", "--timeout", "10", "--no-deadline"},
      dir + "/probe.log");
  const auto status = probe.wait(30s);
  ASSERT_TRUE(status.has_value()) << probe.log();
  EXPECT_EQ(*status, 1) << probe.log();
  // HandState (kinematics' writer, no deadline requested by Cyclone's reader) did match:
  // the refusal is the deadline's alone.
  EXPECT_NE(probe.log().find("matched vdr/HandState 1"), std::string::npos) << probe.log();
  EXPECT_EQ(probe.log().find("matched vdr/HandCommand"), std::string::npos) << probe.log();
  kinematics.signal(SIGTERM);
  EXPECT_EQ(kinematics.wait(10s), 0) << kinematics.log();
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// What the glove's --wait-readers counts (docs/glove.md): every reader Fast
// DDS matched, including a foreign one that refused our writer. A Cyclone
// reader requesting DESTINATION_ORDER BY_SOURCE_TIMESTAMP (which Fast DDS
// 2.9.1 neither offers nor checks) is one: Cyclone reports the incompatible
// policy and receives nothing, yet the glove counts it. Next to it, a
// Cyclone reader with the lockstep class receives every command.
TEST(CycloneInterop, GloveWaitReadersCountsOneSidedMatches) {
  const int domain = VDR_TEST_DOMAIN + 5;
  const std::string dir = test::make_temp_dir("vdr-cyclone-wait");
  test::Process refusing({VDR_CYCLONE_PROBE, "--domain", std::to_string(domain), "--qos",
                          "lockstep", "read-commands", "--by-source-timestamp"},
                         dir + "/refusing.log");
  test::Process receiving(
      {VDR_CYCLONE_PROBE, "--domain", std::to_string(domain), "--qos", "lockstep", "read-commands"},
      dir + "/receiving.log");
  test::Process glove(
      {std::string(VDR_BIN_DIR) + "/vdr-glove", "--domain", std::to_string(domain), "--source",
       "scenario", "--scenario", kDeploy + "/glove/scenario_cylinder.yaml", "--qos", "lockstep",
       "--wait-readers", "2", "--wait-timeout", "30", "--duration", "2", "--report-period", "0",
       "--linger", "1"},
      dir + "/glove.log");
  const auto status = glove.wait(60s);
  ASSERT_TRUE(status.has_value()) << glove.log();
  EXPECT_EQ(*status, 0) << glove.log();
  std::smatch m;
  const std::string glove_log = glove.log();
  ASSERT_TRUE(std::regex_search(glove_log, m, std::regex("summary: published=([0-9]+)")))
      << glove_log;
  const std::size_t published = std::stoul(m[1]);
  ASSERT_GT(published, 0u);
  // The receiving reader gets every command (transient local: also those
  // written before it matched); the refusing one never matched in Cyclone.
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (lines_of(receiving.log_path(), "HandCommand").size() < published &&
         std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(50ms);
  }
  receiving.signal(SIGTERM);
  refusing.signal(SIGTERM);
  EXPECT_EQ(receiving.wait(10s), 0);
  EXPECT_EQ(refusing.wait(10s), 0);
  expect_sequence(lines_of(receiving.log_path(), "HandCommand"), published, "HandCommand");
  const std::string refused = refusing.log();
  EXPECT_NE(refused.find("incompatible vdr/HandCommand policy=DESTINATION_ORDER"),
            std::string::npos)
      << refused;
  EXPECT_EQ(refused.find("matched vdr/HandCommand 1"), std::string::npos) << refused;
  EXPECT_TRUE(lines_of(refusing.log_path(), "HandCommand").empty()) << refused;
  std::cout << "glove published " << published
            << " after counting 2 readers; the receiving one got "
            << lines_of(receiving.log_path(), "HandCommand").size() << ", the refusing one 0\n";
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdr
