// vdr-robot through real processes (docs/robot.md):
// - the local topology (deploy/deployments/local.yaml: the VE on the ground, vdr-robot in space)
//   with the section 7.2 script as the glove's source, under lockstep, with no delay and with
//   the Moon link: the robot grasps, lifts, carries and puts down the cylinder by contact
//   physics, and its cylinder ends within 5 mm of where the VE's grasp service put it;
// - the same VE with and without the robot, the script played by the test itself (every tick,
//   none skipped): no VE service reads the robot's topics, and the robot changes none of the
//   VE's outputs;
// - vdr-robot alone, commanded by the test: refused commands (not finite, outside the limits,
//   stale) are acknowledged with the gate's reason, and when the commands stop the robot holds
//   and resumes with the next one.

#include "glove/conversions.hpp"
#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/dds/discovery.hpp>
#include <vdr/glove/scenario_source.hpp>
#include <vdr/launcher/deployment.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/robot.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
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
using Eigen::Vector3d;

const std::string kDeploy = std::string(VDR_SOURCE_DIR) + "/deploy";
const std::string kObject = "cylinder";
// The cylinder's start (deploy/scenes/cylinder_on_table.yaml): standing on the table.
const Vector3d kStart(0.0, 0.0, 0.06);

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

Vector3d position(const msg::Pose& p) {
  return {p.position_m().x(), p.position_m().y(), p.position_m().z()};
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

// How a test runs local.yaml.
struct LocalOptions {
  std::string link;  // the deployment's link; empty: none
  bool with_robot{true};
  // The test plays the section 7.2 script itself instead of the glove: every tick is published,
  // late or not, so that two runs have the same commands (a glove that is late by more than a
  // period skips the tick, docs/glove.md; on a loaded machine it skipped 9 of 1301).
  bool test_plays_script{false};
};

// local.yaml for a test: the glove plays the section 7.2 script (scenario_cylinder.yaml) and
// neither ends the deployment nor is critical (the test stops the launcher once the robot has
// executed the last command); the stream topics in class `qos`; the space monitor left out; the
// robot too without `with_robot`, the glove when the test plays the script.
void write_local(const std::string& path, int domain, const LocalOptions& o,
                 const std::string& qos) {
  const bool with_robot = o.with_robot;
  launcher::DeploymentSpec spec =
      launcher::parse_deployment_file(kDeploy + "/deployments/local.yaml");
  std::ofstream f(path);
  f << "name: local-test\ndomain: " << domain << "\n";
  if (!o.link.empty()) f << "link: " << quoted(o.link) << "\n";
  f << "services:\n";
  bool robot_seen = false;
  for (auto& s : spec.services) {
    if (s.name == "space-monitor" || (s.name == "glove" && o.test_plays_script)) continue;
    if (s.name == "robot") {
      robot_seen = true;
      EXPECT_EQ(s.program.text, "vdr-robot");
      ASSERT_TRUE(s.segment && *s.segment == link::LinkSegment::kSpace) << "robot not in space";
      if (!with_robot) continue;
    }
    std::vector<std::string> args;
    if (s.name == "glove") {
      // Readers: kinematics, the test's gate reader and, with it, the robot.
      args = {"--source",        "scenario",
              "--scenario",      "${VDR_DEPLOY}/glove/scenario_cylinder.yaml",
              "--rate",          "100",
              "--wait-readers",  with_robot ? "3" : "2",
              "--wait-timeout",  "60",
              "--report-period", "0"};
    } else {
      for (const auto& a : s.args) args.push_back(a.text);
    }
    bool qos_given = false;
    for (std::size_t i = 0; i + 1 < args.size(); ++i) {
      if (args[i] == "--qos") {
        args[i + 1] = qos;
        qos_given = true;
      }
    }
    if (!qos_given) args.insert(args.end(), {"--qos", qos});
    f << "  - name: " << s.name << "\n    program: " << quoted(s.program.text) << "\n    args: [";
    for (std::size_t i = 0; i < args.size(); ++i) f << (i ? ", " : "") << quoted(args[i]);
    f << "]\n    critical: false\n";
    if (s.segment) f << "    segment: " << link::to_string(*s.segment) << "\n";
  }
  EXPECT_TRUE(robot_seen) << "local.yaml has no service 'robot'";
}

struct RobotSample {
  std::uint64_t telemetry{0};
  std::uint64_t last_command{0};
  bool holding{true};
  double sim_time_s{0.0};
  Vector3d object{Vector3d::Zero()};
  Vector3d palm{Vector3d::Zero()};
  int links_on_object{0};
};

struct LocalRun {
  LocalRun() = default;
  LocalRun(const LocalRun&) = delete;
  LocalRun& operator=(const LocalRun&) = delete;
  // The test's folder (deployment, logs, robot.csv: the robot's telemetry) is removed when the
  // test passed and kept for a look otherwise.
  ~LocalRun() {
    if (!dir.empty() && !::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }

  std::string dir;
  std::vector<msg::GraspEvent> events;
  std::optional<msg::ObjectState> last_object;  // the VE's, from the grasp service
  std::vector<RobotSample> robot;
  std::vector<msg::CommandAck> acks;
  // Lockstep only: every sample.
  std::vector<msg::ContactSet> contact_sets;
  std::vector<msg::ContactForces> forces;
  std::vector<msg::GraspStatus> statuses;
  std::uint64_t published{0};  // by the glove, or by the test
  std::string robot_log;
  std::vector<dds::Endpoint> endpoints;  // discovered before the run was stopped
};

// The glove plays the script; once this reader of its commands has matched (the glove waits for
// it, with every stage up), it starts. Returns once the glove has published its last command,
// their count in `out.published`.
void wait_for_glove(dds::Participant& participant, dds::QosClass stream, test::Process& launcher,
                    LocalRun& out) {
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand, stream,
                                         [](const msg::HandCommand&, const dds::SampleInfo&) {});
  const std::regex summary("summary: published=([0-9]+)");
  std::smatch m;
  std::string glove_log;
  const auto glove_deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < glove_deadline) {
    glove_log = read_file(out.dir + "/run/glove.log");
    if (std::regex_search(glove_log, m, summary)) break;
    ASSERT_TRUE(launcher.running()) << "the deployment ended early:\n" << launcher.log();
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(std::regex_search(glove_log, m, summary)) << "no glove summary:\n" << glove_log;
  out.published = std::stoull(m[1]);
}

// The test plays the section 7.2 script as the glove would (100 Hz, each sample stamped with its
// tick's nominal time), to `readers` HandCommand readers, but publishes every tick: one that
// comes late is published at once. `published`: the commands written.
void play_script(dds::Participant& participant, dds::QosClass stream, int readers,
                 test::Process& launcher, std::uint64_t& published) {
  glove::ScenarioSource script =
      glove::ScenarioSource::from_yaml_file(kDeploy + "/glove/scenario_cylinder.yaml");
  dds::Writer<msg::HandCommand> writer(participant, topics::kHandCommand, stream);
  ASSERT_TRUE(writer.wait_for_readers(readers, 20s)) << launcher.log();
  constexpr auto kPeriod = 10ms;
  const auto ticks = static_cast<std::int64_t>(std::floor(script.duration_s() / 0.01 + 1e-9)) + 1;
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t start_ns = now_ns();
  msg::HandCommand command;
  for (std::int64_t k = 0; k < ticks; ++k) {
    std::this_thread::sleep_until(start + k * kPeriod);
    const std::optional<glove::GloveSample> sample =
        script.sample_at(static_cast<double>(k) * 0.01);
    ASSERT_TRUE(sample.has_value()) << "tick " << k;
    glove_service::to_hand_command(*sample, "robot-test-script", static_cast<std::uint64_t>(k + 1),
                                   start_ns + static_cast<std::uint64_t>(k) * 10'000'000u, now_ns(),
                                   command);
    ASSERT_TRUE(writer.write(command)) << "tick " << k;
    published = static_cast<std::uint64_t>(k + 1);
  }
  // Every command delivered before the writer goes.
  EXPECT_TRUE(writer.wait_for_acknowledgments(10s)) << launcher.log();
}

// Without a link, lockstep: every stage and the test see every sample, so that two runs can be
// compared sample for sample. Across the link the run uses the deployment's own stream class: a
// reliable, in-order command stream over a 2.56 s round trip delivers a command that follows a lost
// one only after its repair, up to 3.9 s old, and the robot's gate refuses it as stale (measured:
// 1193 of 1301 refused).
void run_local(int domain, const LocalOptions& o, LocalRun& out) {
  out.dir = test::make_temp_dir("vdr-robot-test");
  const std::string deployment = out.dir + "/local.yaml";
  const bool lockstep = o.link.empty();
  const bool with_robot = o.with_robot;
  write_local(deployment, domain, o, lockstep ? "lockstep" : "stream");
  if (::testing::Test::HasFatalFailure()) return;

  dds::ParticipantConfig config;
  config.domain_id = domain;
  config.name = "robot-test";
  dds::Participant participant(config);
  // ObjectState (keep last 1) on a participant of its own, never behind the lockstep topics.
  config.name = "robot-test-state";
  dds::Participant state_participant(config);
  // Every endpoint of the domain, with its participant's name (vdr-collision, ...).
  dds::Discovery discovery(participant, "robot-test-discovery");
  std::mutex mutex;
  using dds::QosClass;
  using dds::SampleInfo;
  dds::Reader<msg::GraspEvent> events(participant, topics::kGraspEvent, QosClass::kEvent,
                                      [&](const msg::GraspEvent& s, const SampleInfo&) {
                                        std::lock_guard<std::mutex> lock(mutex);
                                        out.events.push_back(s);
                                      });
  dds::Reader<msg::ObjectState> objects(state_participant, topics::kObjectState, QosClass::kState,
                                        [&](const msg::ObjectState& s, const SampleInfo&) {
                                          std::lock_guard<std::mutex> lock(mutex);
                                          out.last_object = s;
                                        });
  // Readers of the stream topics: lockstep, or the monitor class that matches any writer.
  const QosClass stream = lockstep ? QosClass::kLockstep : QosClass::kMonitor;
  dds::Reader<msg::RobotState> states(participant, topics::kRobotState, stream,
                                      [&](const msg::RobotState& s, const SampleInfo&) {
                                        RobotSample r;
                                        r.telemetry = s.telemetry_sequence();
                                        r.last_command = s.last_command_sequence();
                                        r.holding = s.holding();
                                        r.sim_time_s = s.sim_time_s();
                                        for (const auto& o : s.objects()) {
                                          if (o.object() == kObject)
                                            r.object = position(o.T_world_object());
                                        }
                                        for (const auto& l : s.links()) {
                                          if (l.link() == "palm")
                                            r.palm = position(l.T_world_link());
                                        }
                                        std::set<std::string> links;
                                        for (const auto& c : s.contacts()) {
                                          if (c.body() == kObject && c.normal_force_n() > 0.01)
                                            links.insert(c.link().to_string());
                                        }
                                        r.links_on_object = static_cast<int>(links.size());
                                        std::lock_guard<std::mutex> lock(mutex);
                                        out.robot.push_back(r);
                                      });
  dds::Reader<msg::CommandAck> acks(participant, topics::kCommandAck, stream,
                                    [&](const msg::CommandAck& s, const SampleInfo&) {
                                      std::lock_guard<std::mutex> lock(mutex);
                                      out.acks.push_back(s);
                                    });
  dds::Reader<msg::ContactSet> contact_sets(participant, topics::kContactSet, stream,
                                            [&](const msg::ContactSet& s, const SampleInfo&) {
                                              if (!lockstep) return;
                                              std::lock_guard<std::mutex> lock(mutex);
                                              out.contact_sets.push_back(s);
                                            });
  dds::Reader<msg::ContactForces> forces(participant, topics::kContactForces, stream,
                                         [&](const msg::ContactForces& s, const SampleInfo&) {
                                           if (!lockstep) return;
                                           std::lock_guard<std::mutex> lock(mutex);
                                           out.forces.push_back(s);
                                         });
  dds::Reader<msg::GraspStatus> statuses(participant, topics::kGraspStatus, stream,
                                         [&](const msg::GraspStatus& s, const SampleInfo&) {
                                           if (!lockstep) return;
                                           std::lock_guard<std::mutex> lock(mutex);
                                           out.statuses.push_back(s);
                                         });

  test::Process launcher({VDR_LAUNCH, "run", deployment, "--bin-dir", VDR_BIN_DIR, "--run-dir",
                          out.dir + "/run", "--timeout", "110"},
                         out.dir + "/launcher.log");
  const auto writers_within = lockstep ? 20s : 40s;
  ASSERT_TRUE(events.wait_for_writers(1, writers_within)) << "grasp did not come up\n"
                                                          << launcher.log();
  ASSERT_TRUE(objects.wait_for_writers(1, writers_within)) << launcher.log();
  if (with_robot) {
    ASSERT_TRUE(states.wait_for_writers(1, writers_within)) << "robot did not come up\n"
                                                            << launcher.log();
  }
  ASSERT_TRUE(contact_sets.wait_for_writers(1, writers_within)) << launcher.log();
  ASSERT_TRUE(forces.wait_for_writers(1, writers_within)) << launcher.log();
  ASSERT_TRUE(statuses.wait_for_writers(1, writers_within)) << launcher.log();
  if (o.test_plays_script) {
    play_script(participant, stream, with_robot ? 2 : 1, launcher, out.published);
    if (::testing::Test::HasFatalFailure()) return;
  } else {
    wait_for_glove(participant, stream, launcher, out);
    if (::testing::Test::HasFatalFailure()) return;
  }

  // The robot executes the last command a one-way delay after the glove sent it (one of the
  // last ten: across the link 1 % of the commands are lost); then it holds there (no more
  // commands) and the cylinder comes to rest.
  if (with_robot) {
    const std::uint64_t last = lockstep ? out.published : out.published - 10;
    const auto robot_deadline = std::chrono::steady_clock::now() + 30s;
    bool done = false;
    while (!done && std::chrono::steady_clock::now() < robot_deadline) {
      std::this_thread::sleep_for(100ms);
      std::lock_guard<std::mutex> lock(mutex);
      done =
          !out.robot.empty() && out.robot.back().last_command >= last && out.robot.back().holding;
    }
    EXPECT_TRUE(done) << "the robot did not execute command " << last;
    std::this_thread::sleep_for(1s);
  } else {
    std::this_thread::sleep_for(2s);
  }
  out.endpoints = discovery.endpoints();
  launcher.signal(SIGINT);
  const auto status = launcher.wait(30s);
  EXPECT_TRUE(status.has_value()) << "the launcher did not stop\n" << launcher.log();
  if (with_robot) out.robot_log = read_file(out.dir + "/run/robot.log");
  // The robot's telemetry, for a look at a failed run.
  std::ofstream csv(out.dir + "/robot.csv");
  csv << "sim_time_s,last_command,holding,palm_x,palm_y,palm_z,object_x,object_y,object_z,links\n";
  for (const auto& r : out.robot) {
    csv << r.sim_time_s << "," << r.last_command << "," << r.holding << "," << r.palm.x() << ","
        << r.palm.y() << "," << r.palm.z() << "," << r.object.x() << "," << r.object.y() << ","
        << r.object.z() << "," << r.links_on_object << "\n";
  }
}

// What the robot did with the cylinder.
void expect_robot_grasped_carried_and_placed(const LocalRun& run, bool lossless) {
  ASSERT_FALSE(run.robot.empty());
  ASSERT_TRUE(run.last_object.has_value()) << "no ObjectState from the VE";
  double top_z = -1.0;
  for (const auto& r : run.robot) top_z = std::max(top_z, r.object.z());
  // In the air the cylinder is held: never off the table without two hand links on it.
  int airborne = 0, airborne_unheld = 0;
  for (const auto& r : run.robot) {
    if (r.object.z() > kStart.z() + 0.005) {
      ++airborne;
      if (r.links_on_object < 2) ++airborne_unheld;
    }
  }
  const Vector3d robot_end = run.robot.back().object;
  const Vector3d ve_end = position(run.last_object->T_world_object());
  std::cout << "robot: " << run.robot.size() << " telemetry samples, cylinder lifted to z " << top_z
            << " m, " << airborne << " samples in the air (" << airborne_unheld
            << " not held), ends at (" << robot_end.transpose() << ") m; VE's at ("
            << ve_end.transpose() << ") m, " << (robot_end - ve_end).norm() * 1e3 << " mm apart\n";
  std::cout << "robot summary: "
            << run.robot_log.substr(std::min(run.robot_log.size(), run.robot_log.rfind("summary:")))
            << "\n";
  EXPECT_GT(top_z, kStart.z() + 0.02) << "the robot did not lift the cylinder";
  EXPECT_GT(airborne, 100) << "the cylinder was not carried in the air";
  EXPECT_LE(airborne_unheld, 2) << "the cylinder was in the air without a grasp (dropped)";
  EXPECT_GT(robot_end.x() - kStart.x(), 0.08) << "the robot did not carry the cylinder";
  EXPECT_NEAR(robot_end.z(), kStart.z(), 0.003) << "the cylinder is not back on the table";
  EXPECT_LT((robot_end - ve_end).norm(), 0.005)
      << "the robot's cylinder ended more than 5 mm from the VE's";
  EXPECT_FALSE(run.last_object->attached());
  // Every command that arrived was executed: one ack each, none refused. In lockstep every
  // command arrives; across the link (best effort, 1 % loss) nearly every one.
  ASSERT_FALSE(run.acks.empty());
  std::cout << run.acks.size() << " acks for " << run.published << " commands, "
            << run.acks.back().rejected_count() << " refused\n";
  if (lossless) {
    EXPECT_EQ(run.acks.size(), run.published);
    EXPECT_EQ(run.acks.back().command_sequence(), run.published);
  } else {
    EXPECT_GE(run.acks.size(), run.published * 95 / 100);
  }
  EXPECT_EQ(run.acks.back().rejected_count(), 0u) << run.acks.back().last_rejected_reason();
}

TEST(RobotPipeline, LocalTopologyRobotGraspsCarriesAndPlacesWhereTheVeDid) {
  LocalRun run;
  run_local(VDR_TEST_DOMAIN, LocalOptions{}, run);
  if (HasFatalFailure()) return;
  expect_robot_grasped_carried_and_placed(run, true);
}

TEST(RobotPipeline, LocalTopologyOverTheMoonLinkRobotFollowsAOneWayDelayLater) {
  LocalRun run;
  run_local(VDR_TEST_DOMAIN + 1, LocalOptions{"moon"}, run);
  if (HasFatalFailure()) return;
  expect_robot_grasped_carried_and_placed(run, false);
  // Each command was acknowledged in space after the link's one-way delay (1.28 ± 0.02 s).
  std::vector<double> age_s;
  for (const auto& a : run.acks) {
    age_s.push_back(static_cast<double>(a.acked_ns() - a.header().source_stamp_ns()) * 1e-9);
  }
  std::sort(age_s.begin(), age_s.end());
  ASSERT_FALSE(age_s.empty());
  std::cout << "command age at the robot: min " << age_s.front() << " s, median "
            << age_s[age_s.size() / 2] << " s\n";
  EXPECT_GT(age_s.front(), 1.2) << "a command reached the robot before the Moon link's delay";
}

// The program of a participant: its name up to the ':' (a service's is "vdr-force:<source id>").
std::string program_of(const dds::Endpoint& e) {
  return e.participant_name.substr(0, e.participant_name.find(':'));
}

// The endpoints of `run` on `topic` of `kind`, by program.
std::multiset<std::string> programs_on(const LocalRun& run, const std::string& topic,
                                       dds::EndpointKind kind) {
  std::multiset<std::string> out;
  for (const auto& e : run.endpoints) {
    if (e.topic == topic && e.kind == kind) out.insert(program_of(e));
  }
  return out;
}

TEST(RobotPipeline, NoVeServiceReadsRobotTelemetryAndTheRobotChangesNoVeOutput) {
  LocalRun with, without;
  LocalOptions o;
  o.test_plays_script = true;
  run_local(VDR_TEST_DOMAIN + 2, o, with);
  if (HasFatalFailure()) return;
  o.with_robot = false;
  run_local(VDR_TEST_DOMAIN + 2, o, without);
  if (HasFatalFailure()) return;
  ASSERT_FALSE(with.robot.empty()) << "the robot published no telemetry in the first run";
  ASSERT_FALSE(without.events.empty());

  // Discovery, while the robot ran: the robot writes its two topics and nothing else; their only
  // readers are the test's; every VE service was there, reading its own inputs.
  using dds::EndpointKind;
  std::set<std::string> robot_writes;
  for (const auto& e : with.endpoints) {
    if (program_of(e) == "vdr-robot" && e.kind == EndpointKind::kWriter)
      robot_writes.insert(e.topic);
  }
  EXPECT_EQ(robot_writes, (std::set<std::string>{topics::kRobotState, topics::kCommandAck}));
  for (const char* topic : {topics::kRobotState, topics::kCommandAck}) {
    EXPECT_EQ(programs_on(with, topic, EndpointKind::kReader),
              std::multiset<std::string>{"robot-test"})
        << topic;
  }
  for (const auto& [service, input] :
       std::vector<std::pair<std::string, std::string>>{{"vdr-kinematics", topics::kHandCommand},
                                                        {"vdr-collision", topics::kHandState},
                                                        {"vdr-force", topics::kContactSet},
                                                        {"vdr-grasp", topics::kContactForces}}) {
    EXPECT_EQ(programs_on(with, input, EndpointKind::kReader).count(service), 1u)
        << service << " not seen reading " << input;
  }

  // The same commands in both runs, so the same outputs, sample for sample.
  EXPECT_EQ(with.published, without.published);
  ASSERT_EQ(with.contact_sets.size(), with.published);
  ASSERT_EQ(without.contact_sets.size(), without.published);
  ASSERT_EQ(with.forces.size(), with.published);
  ASSERT_EQ(without.forces.size(), without.published);
  ASSERT_EQ(with.statuses.size(), without.statuses.size());
  // The collision stage's contacts: bit for bit.
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < with.contact_sets.size(); ++i) {
    const auto& a = with.contact_sets[i].contacts();
    const auto& b = without.contact_sets[i].contacts();
    ASSERT_EQ(with.contact_sets[i].header().sequence_number(),
              without.contact_sets[i].header().sequence_number());
    ASSERT_EQ(a.size(), b.size()) << "ContactSet " << i;
    for (std::size_t c = 0; c < a.size(); ++c) {
      EXPECT_EQ(a[c].link(), b[c].link()) << "ContactSet " << i;
      EXPECT_EQ(a[c].object(), b[c].object()) << "ContactSet " << i;
      EXPECT_EQ(a[c].depth_m(), b[c].depth_m()) << "ContactSet " << i;
      EXPECT_EQ(position(a[c].T_world_object()), position(b[c].T_world_object()))
          << "ContactSet " << i;
    }
    contacts += a.size();
  }
  // The force stage's: the same contacts, the same forces but for the force stage's own
  // rounding. It takes the source stamp as a double of seconds since 1970 (2.4e-7 s resolution)
  // and differentiates the deformation over the steps between them: the rounding differs with
  // the runs' start times (two runs without the robot differ by up to 3e-4 N in the same way).
  double force_difference_n = 0.0;
  for (std::size_t i = 0; i < with.forces.size(); ++i) {
    const auto& a = with.forces[i];
    const auto& b = without.forces[i];
    ASSERT_EQ(a.header().sequence_number(), b.header().sequence_number()) << "sample " << i;
    ASSERT_EQ(a.forces().size(), b.forces().size()) << "sample " << i;
    for (std::size_t c = 0; c < a.forces().size(); ++c) {
      EXPECT_EQ(a.forces()[c].link(), b.forces()[c].link()) << "sample " << i;
      EXPECT_EQ(a.forces()[c].x_m(), b.forces()[c].x_m()) << "sample " << i;
      force_difference_n = std::max(force_difference_n, std::abs(a.forces()[c].normal_force_n() -
                                                                 b.forces()[c].normal_force_n()));
    }
  }
  EXPECT_LT(force_difference_n, 0.01);
  // The grasp service's decisions: every cycle's.
  std::size_t attached = 0;
  for (std::size_t i = 0; i < with.statuses.size(); ++i) {
    const auto& a = with.statuses[i];
    const auto& b = without.statuses[i];
    ASSERT_EQ(a.header().sequence_number(), b.header().sequence_number()) << "sample " << i;
    EXPECT_EQ(a.attached(), b.attached()) << "sample " << i;
    EXPECT_EQ(a.stable(), b.stable()) << "sample " << i;
    EXPECT_EQ(a.force_closure(), b.force_closure()) << "sample " << i;
    attached += a.attached() ? 1 : 0;
  }
  ASSERT_EQ(with.events.size(), without.events.size());
  for (std::size_t i = 0; i < with.events.size(); ++i) {
    const auto& a = with.events[i];
    const auto& b = without.events[i];
    EXPECT_EQ(a.event_number(), b.event_number()) << "event " << i;
    EXPECT_EQ(a.kind(), b.kind()) << "event " << i;
    EXPECT_EQ(a.from_segment(), b.from_segment()) << "event " << i;
    EXPECT_EQ(a.to_segment(), b.to_segment()) << "event " << i;
    EXPECT_EQ(a.header().sequence_number(), b.header().sequence_number()) << "event " << i;
    EXPECT_EQ(a.reason(), b.reason()) << "event " << i;
  }
  ASSERT_TRUE(with.last_object && without.last_object);
  const Vector3d a = position(with.last_object->T_world_object());
  const Vector3d b = position(without.last_object->T_world_object());
  std::cout << with.published << " commands; " << contacts << " contacts alike, forces within "
            << force_difference_n << " N, " << attached << " attached GraspStatus samples alike; "
            << with.events.size() << " events each; the VE's cylinder with the robot ("
            << a.transpose() << ") m, without (" << b.transpose() << ") m\n";
  // Not vacuous: the grasp happened in both.
  EXPECT_GT(contacts, 1000u);
  EXPECT_GT(attached, 300u);
  EXPECT_GT(a.x(), 0.09);
  EXPECT_LT((a - b).norm(), 1e-9);
  EXPECT_EQ(with.last_object->header().sequence_number(),
            without.last_object->header().sequence_number());
}

// vdr-robot alone on `domain`, commanded by the test.
class RobotGate : public ::testing::Test {
 protected:
  void start(int domain) {
    dir_ = test::make_temp_dir("vdr-robot-gate");
    config_.domain_id = domain;
    config_.name = "robot-gate-test";
    participant_.emplace(config_);
    acks_.emplace(*participant_, topics::kCommandAck, dds::QosClass::kLockstep,
                  [this](const msg::CommandAck& a, const dds::SampleInfo&) {
                    std::lock_guard<std::mutex> lock(mutex_);
                    ack_log_.push_back(a);
                  });
    states_.emplace(*participant_, topics::kRobotState, dds::QosClass::kLockstep,
                    [this](const msg::RobotState& s, const dds::SampleInfo&) {
                      std::lock_guard<std::mutex> lock(mutex_);
                      for (const auto& l : s.links()) {
                        if (l.link() == "palm") {
                          palm_log_.push_back({s.holding(), position(l.T_world_link())});
                        }
                      }
                    });
    robot_.emplace(
        std::vector<std::string>{VDR_BIN_DIR "/vdr-robot", "--scene",
                                 kDeploy + "/scenes/cylinder_on_table.yaml", "--config",
                                 kDeploy + "/config/robot.yaml", "--qos", "lockstep", "--domain",
                                 std::to_string(domain), "--report-period", "0"},
        dir_ + "/robot.log");
    writer_.emplace(*participant_, topics::kHandCommand, dds::QosClass::kLockstep);
    ASSERT_TRUE(writer_->wait_for_readers(1, 20s)) << robot_->log();
    ASSERT_TRUE(acks_->wait_for_writers(1, 20s)) << robot_->log();
    ASSERT_TRUE(states_->wait_for_writers(1, 20s)) << robot_->log();
  }

  void TearDown() override {
    if (robot_) {
      robot_->signal(SIGINT);
      const auto status = robot_->wait(20s);
      EXPECT_EQ(status, std::optional<int>(0)) << robot_->log();
      std::cout << robot_->log();
    }
  }

  // A command at the robot's home pose (deploy/config/robot.yaml) moved by `dx` m along x,
  // with index_mcp at `index_mcp` rad, stamped `age_s` before now.
  msg::HandCommand command(std::uint64_t sequence, double dx, double index_mcp,
                           double age_s = 0.0) const {
    msg::HandCommand c;
    c.source_id("robot-gate-test");
    c.header().sequence_number(sequence);
    c.header().source_stamp_ns(now_ns() - static_cast<std::uint64_t>(age_s * 1e9));
    c.T_world_wrist().position_m().x(dx);
    c.T_world_wrist().position_m().z(0.5);
    c.T_world_wrist().orientation().w(1.0);
    c.joints().resize(1);
    c.joints()[0].joint("index_mcp");
    c.joints()[0].position_rad(index_mcp);
    return c;
  }

  // Waits until `n` acks have arrived; a copy of them.
  std::vector<msg::CommandAck> acks_after(std::size_t n) {
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (ack_log_.size() >= n) return ack_log_;
      }
      std::this_thread::sleep_for(10ms);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    return ack_log_;
  }

  std::string dir_;
  dds::ParticipantConfig config_;
  std::optional<dds::Participant> participant_;
  std::optional<dds::Reader<msg::CommandAck>> acks_;
  std::optional<dds::Reader<msg::RobotState>> states_;
  std::optional<dds::Writer<msg::HandCommand>> writer_;
  std::optional<test::Process> robot_;
  std::mutex mutex_;
  std::vector<msg::CommandAck> ack_log_;
  std::vector<std::pair<bool, Vector3d>> palm_log_;  // holding, palm position
};

TEST_F(RobotGate, RefusedCommandsAreAcknowledgedWithTheirReason) {
  start(VDR_TEST_DOMAIN_GATE);
  if (HasFatalFailure()) return;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(writer_->write(command(1, 0.0, 0.1)));
  ASSERT_TRUE(writer_->write(command(2, 0.0, nan)));
  ASSERT_TRUE(writer_->write(command(3, 0.0, 9.0)));      // index_mcp's limits are [0, 1.57]
  ASSERT_TRUE(writer_->write(command(4, 0.0, 0.2, 10)));  // 10 s old, lifespan 2 s
  ASSERT_TRUE(writer_->write(command(1, 0.0, 0.2)));      // not newer than the accepted 1
  ASSERT_TRUE(writer_->write(command(5, 0.0, 0.2)));
  const std::vector<msg::CommandAck> acks = acks_after(6);
  ASSERT_EQ(acks.size(), 6u) << robot_->log();
  for (const auto& a : acks) {
    std::cout << "ack " << a.command_sequence() << ": " << static_cast<int>(a.status()) << " '"
              << a.reason().to_string() << "'\n";
  }
  EXPECT_EQ(acks[0].status(), msg::COMMAND_ACCEPTED);  // the robot was holding at home
  EXPECT_EQ(acks[0].reason().to_string(), "");
  EXPECT_EQ(acks[1].status(), msg::COMMAND_REJECTED);
  EXPECT_EQ(acks[1].reason().to_string(), "joint 'index_mcp': target is not finite");
  EXPECT_EQ(acks[2].status(), msg::COMMAND_REJECTED);
  EXPECT_NE(acks[2].reason().to_string().find("joint 'index_mcp': target 9 outside its limits"),
            std::string::npos)
      << acks[2].reason();
  EXPECT_EQ(acks[3].status(), msg::COMMAND_REJECTED);
  EXPECT_NE(acks[3].reason().to_string().find("older than its lifespan"), std::string::npos)
      << acks[3].reason();
  EXPECT_EQ(acks[4].status(), msg::COMMAND_REJECTED);
  EXPECT_EQ(acks[4].reason().to_string(), "sequence 1 is not newer than 1");
  EXPECT_NE(acks[5].status(), msg::COMMAND_REJECTED);
  EXPECT_EQ(acks[5].command_sequence(), 5u);
  // Every ack carries the counts, so a lost one loses no refusal.
  EXPECT_EQ(acks[5].accepted_count(), 2u);
  EXPECT_EQ(acks[5].rejected_count(), 4u);
  EXPECT_EQ(acks[5].last_rejected_sequence(), 1u);
  EXPECT_EQ(acks[5].last_rejected_reason().to_string(), "sequence 1 is not newer than 1");
}

TEST_F(RobotGate, CommandLossHoldsThePoseAndTheNextCommandResumes) {
  start(VDR_TEST_DOMAIN_GATE + 1);
  if (HasFatalFailure()) return;
  // The wrist target moves +x at 0.05 m/s, commanded at 100 Hz, for 1 s; then nothing for 0.6 s
  // (the deadline is 0.1 s); then the motion goes on from where the commands stopped.
  std::uint64_t seq = 0;
  const auto stream = [&](int n, double from_x) {
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(writer_->write(command(++seq, from_x + 0.0005 * i, 0.1)));
      std::this_thread::sleep_for(10ms);
    }
  };
  stream(100, 0.0);
  const double stopped_at_x = 0.0005 * 99;
  std::this_thread::sleep_for(600ms);
  stream(100, stopped_at_x + 0.0005);
  std::this_thread::sleep_for(500ms);
  const std::vector<msg::CommandAck> acks = acks_after(200);
  ASSERT_EQ(acks.size(), 200u);
  std::vector<std::pair<bool, Vector3d>> palm;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    palm = palm_log_;
  }
  // The first command starts the motion, the one after the gap resumes it; the others
  // replace a goal in motion.
  EXPECT_EQ(acks[0].status(), msg::COMMAND_ACCEPTED);
  EXPECT_EQ(acks[100].status(), msg::COMMAND_ACCEPTED) << "the gap did not make the robot hold";
  int executing = 0;
  for (const auto& a : acks) executing += a.status() == msg::COMMAND_EXECUTING ? 1 : 0;
  EXPECT_GE(executing, 190);
  EXPECT_EQ(acks.back().rejected_count(), 0u) << acks.back().last_rejected_reason();
  // While holding, the palm stays where it was when the hold began. The hold of the gap is the
  // longest after the motion began (a test thread late by more than the deadline would add a
  // short one).
  std::size_t first_hold = 0, resume = 0;
  bool following = false;
  for (std::size_t i = 0, begin = 0; i < palm.size(); ++i) {
    if (!palm[i].first) {
      if (following && begin != 0 && i - begin > resume - first_hold) {
        first_hold = begin;
        resume = i;
      }
      following = true;
      begin = 0;
    } else if (following && begin == 0) {
      begin = i;
    }
  }
  ASSERT_GT(first_hold, 0u) << "the robot never held after following";
  ASSERT_GT(resume, first_hold) << "the robot did not resume";
  const std::size_t hold_samples = resume - first_hold;
  std::cout << "held for " << hold_samples << " telemetry samples, palm x "
            << palm[first_hold].second.x() << " -> " << palm[resume - 1].second.x()
            << " m, at the end " << palm.back().second.x() << " m\n";
  EXPECT_GE(hold_samples, 20u);  // 0.6 s gap, 0.1 s deadline, 100 Hz telemetry
  EXPECT_NEAR(palm[resume - 1].second.x(), palm[first_hold].second.x(), 0.002)
      << "the palm moved while holding";
  EXPECT_GT(palm.back().second.x(), palm[resume - 1].second.x() + 0.03)
      << "the motion did not resume";
  EXPECT_NEAR(palm.back().second.x(), stopped_at_x + 0.0005 * 100, 0.005);
  EXPECT_NE(robot_->log().find("holding (hold 2)"), std::string::npos) << robot_->log();
}

}  // namespace
}  // namespace vdr
