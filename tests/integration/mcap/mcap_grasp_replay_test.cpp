// The paper's section 7.2 scenario recorded and replayed. Live: the demo
// deployment deploy/deployments/grasp.yaml (lockstep) runs on one domain
// while vdr-record records every topic. Replay: on a fresh domain, a fresh
// collision, force and grasp (the same programs and arguments) are driven by
// vdr-replay of the recording's HandState alone. The grasp service must
// then emit the same GraspEvents — kinds, segments, glove sequence numbers,
// object — as in the live run, which the recording holds.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/dds/raw.hpp>
#include <vdr/launcher/deployment.hpp>
#include <vdr/mcap/mcap.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/grasp.h>

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace vdr {
namespace {

using namespace std::chrono_literals;

const std::string kBin = VDR_BIN_DIR;
const std::string kDeployment = std::string(VDR_SOURCE_DIR) + "/deploy/deployments/grasp.yaml";

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// grasp.yaml with only the services in `keep`; the glove, if kept, neither
// critical nor ending the deployment: the test stops the launcher once the
// last stage has handled the last glove sample, so no sample in flight is
// cut off.
void write_deployment(const std::set<std::string>& keep, int domain, const std::string& path) {
  const launcher::DeploymentSpec spec = launcher::parse_deployment_file(kDeployment);
  std::ofstream f(path);
  f << "name: " << spec.name << "-mcap\ndomain: " << domain << "\nservices:\n";
  for (const auto& s : spec.services) {
    if (keep.count(s.name) == 0) continue;
    const bool glove = s.name == "glove";
    f << "  - name: " << s.name << "\n    program: " << quoted(s.program.text) << "\n    args: [";
    for (std::size_t i = 0; i < s.args.size(); ++i) f << (i ? ", " : "") << quoted(s.args[i].text);
    f << "]\n    critical: " << (glove ? "false" : "true") << "\n    exit_ends_deployment: false\n";
    if (s.segment) f << "    segment: " << link::to_string(*s.segment) << "\n";
  }
}

struct Event {
  int kind, from, to;
  std::uint64_t sequence;
  std::string object;
  bool operator==(const Event& o) const {
    return kind == o.kind && from == o.from && to == o.to && sequence == o.sequence &&
           object == o.object;
  }
};
std::ostream& operator<<(std::ostream& os, const Event& e) {
  return os << "{kind " << e.kind << ", " << e.from << "->" << e.to << ", seq " << e.sequence
            << ", " << e.object << "}";
}
Event event_of(const msg::GraspEvent& e) {
  return {static_cast<int>(e.kind()), static_cast<int>(e.from_segment()),
          static_cast<int>(e.to_segment()), e.header().sequence_number(), e.object().to_string()};
}

// The pipeline's output on one domain, counted by the test's own readers.
struct Watch {
  explicit Watch(int domain)
      : participant(make_config(domain)),
        statuses(participant, topics::kGraspStatus, dds::QosClass::kLockstep,
                 [this](const msg::GraspStatus&, const dds::SampleInfo&) { ++status_count; }),
        events(participant, topics::kGraspEvent, dds::QosClass::kEvent,
               [this](const msg::GraspEvent& e, const dds::SampleInfo&) {
                 std::lock_guard<std::mutex> lock(mutex);
                 received.push_back(event_of(e));
               }),
        contacts(participant, topics::kContactSet, dds::QosClass::kLockstep),
        forces(participant, topics::kContactForces, dds::QosClass::kLockstep) {}
  static dds::ParticipantConfig make_config(int domain) {
    dds::ParticipantConfig c;
    c.domain_id = domain;
    c.name = "mcap-grasp-test";
    return c;
  }
  bool stages_up(std::chrono::seconds timeout) {
    return contacts.wait_for_writers(1, timeout) && forces.wait_for_writers(1, timeout) &&
           statuses.wait_for_writers(1, timeout) && events.wait_for_writers(1, timeout);
  }
  bool wait_statuses(std::uint64_t n, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (status_count.load() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(50ms);
    }
    return true;
  }

  dds::Participant participant;
  std::atomic<std::uint64_t> status_count{0};
  std::mutex mutex;
  std::vector<Event> received;
  dds::Reader<msg::GraspStatus> statuses;
  dds::Reader<msg::GraspEvent> events;
  // Only to see the stages' writers come up.
  dds::Reader<msg::ContactSet> contacts;
  dds::Reader<msg::ContactForces> forces;
};

TEST(McapGraspReplay, ReplayedHandStatesGiveTheLiveRunsGraspEvents) {
  const std::string dir = test::make_temp_dir("vdr-mcap-grasp-test");
  SCOPED_TRACE("files in " + dir);
  const std::string recording = dir + "/live.mcap";
  const int live_domain = VDR_TEST_DOMAIN, replay_domain = VDR_TEST_DOMAIN + 1;

  // ---- live run, recorded
  std::uint64_t published = 0;
  {
    write_deployment({"glove", "kinematics", "collision", "force", "grasp"}, live_domain,
                     dir + "/live.yaml");
    Watch watch(live_domain);
    test::Process launcher({VDR_LAUNCH, "run", dir + "/live.yaml", "--bin-dir", kBin, "--run-dir",
                            dir + "/live", "--timeout", "100"},
                           dir + "/live-launcher.log");
    // Gate: the glove waits for a second HandCommand reader, the recorder,
    // started once every stage's writer is up.
    ASSERT_TRUE(watch.stages_up(30s)) << launcher.log();
    test::Process recorder({kBin + "/vdr-record", "--out", recording, "--domain",
                            std::to_string(live_domain), "--qos", "lockstep"},
                           dir + "/record.log");
    const std::regex summary("summary: published=([0-9]+)");
    std::smatch m;
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    std::string glove_log;
    while (!std::regex_search(glove_log = read_text(dir + "/live/glove.log"), m, summary)) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no glove summary\n" << glove_log;
      ASSERT_TRUE(launcher.running()) << launcher.log();
      std::this_thread::sleep_for(100ms);
    }
    published = std::stoull(m[1]);
    ASSERT_TRUE(watch.wait_statuses(published, 30s))
        << watch.status_count << " of " << published << " GraspStatus";
    // The recorder has what our reader has once it acknowledged: give it the
    // same time, then stop it before the pipeline.
    std::this_thread::sleep_for(1s);
    recorder.signal(SIGINT);
    ASSERT_EQ(recorder.wait(30s), std::optional<int>(0)) << recorder.log();
    std::cout << recorder.log();
    launcher.signal(SIGTERM);
    ASSERT_EQ(launcher.wait(30s), std::optional<int>(0)) << launcher.log();
  }

  // The live run's events and HandStates, from the recording.
  std::vector<Event> live;
  std::uint64_t hand_states = 0, live_statuses = 0;
  {
    mcap::Reader reader(recording);
    reader.messages([&](const mcap::MessageView& m) {
      const std::string& topic = reader.channels().at(m.channel_id).topic;
      if (topic == topics::kHandState) ++hand_states;
      if (topic == topics::kGraspStatus) ++live_statuses;
      if (topic == topics::kGraspEvent) {
        msg::GraspEvent e;
        EXPECT_TRUE(dds::decode(m.data, m.size, e));
        live.push_back(event_of(e));
      }
      return true;
    });
  }
  ASSERT_EQ(hand_states, published);
  ASSERT_EQ(live_statuses, published);
  ASSERT_GE(live.size(), 6U) << "the scenario's segments and the attach/detach";

  // ---- replay of HandState into a fresh collision, force and grasp
  std::vector<Event> replayed;
  {
    write_deployment({"collision", "force", "grasp"}, replay_domain, dir + "/replay.yaml");
    Watch watch(replay_domain);
    test::Process launcher({VDR_LAUNCH, "run", dir + "/replay.yaml", "--bin-dir", kBin, "--run-dir",
                            dir + "/replay", "--timeout", "100"},
                           dir + "/replay-launcher.log");
    ASSERT_TRUE(watch.stages_up(30s)) << launcher.log();
    test::Process replay(
        {kBin + "/vdr-replay", recording, "--domain", std::to_string(replay_domain), "--topics",
         "vdr/HandState", "--qos", "lockstep", "--wait-readers", "2", "--wait-timeout", "30"},
        dir + "/replay.log");
    ASSERT_EQ(replay.wait(90s), std::optional<int>(0)) << replay.log();
    std::cout << replay.log();
    EXPECT_NE(replay.log().find("vdr/HandState (lockstep): " + std::to_string(published) + " of " +
                                std::to_string(published) + " published"),
              std::string::npos)
        << replay.log();
    ASSERT_TRUE(watch.wait_statuses(published, 30s))
        << watch.status_count << " of " << published << " GraspStatus";
    std::this_thread::sleep_for(500ms);
    launcher.signal(SIGTERM);
    ASSERT_EQ(launcher.wait(30s), std::optional<int>(0)) << launcher.log();
    std::lock_guard<std::mutex> lock(watch.mutex);
    replayed = watch.received;
  }

  std::cout << "live events:";
  for (const auto& e : live) std::cout << " " << e;
  std::cout << "\nreplayed events:";
  for (const auto& e : replayed) std::cout << " " << e;
  std::cout << "\n";
  EXPECT_EQ(replayed, live);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdr
