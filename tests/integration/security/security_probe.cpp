// security-probe: one participant for the DDS Security tests, with whatever
// identity its environment gives it ($VDR_SECURITY_DIR and
// $VDR_SECURITY_IDENTITY; none: an unauthenticated participant).
//   --read                  subscribes to every topic for --duration seconds
//   --write TOPIC           HandCommand or ObjectState: creates a writer and
//                           writes at 50 Hz for --write-for seconds
// It prints one line per outcome on stdout, for the test to read:
//   "started"                       the participant exists
//   "writer refused: <message>"     the middleware refused the writer
//   "reader refused: <message>"     ... or a reader (the topics before it are read)
//   "wrote <n> matched <readers>"   samples written, and readers of other
//                                   participants matched at the end
//   "received <topic> <n>"          per topic read
// Exit codes: 0 done (a refused writer included), 1 could not start, 2 bad options.

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>
#include <vdr_idl/robot.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

namespace vdr {
namespace {

using dds::QosClass;

// The joints a probe commands: names of deploy/models/vdr_hand.urdf, so that
// vdr-kinematics accepts the command when the probe may publish.
constexpr const char* kJoints[] = {"thumb_cmc_abduction", "index_mcp", "middle_mcp"};

struct Counts {
  std::vector<std::pair<std::string, std::unique_ptr<std::atomic<std::uint64_t>>>> by_topic;
  std::atomic<std::uint64_t>& add(const std::string& topic) {
    by_topic.emplace_back(topic, std::make_unique<std::atomic<std::uint64_t>>(0));
    return *by_topic.back().second;
  }
};

// Counts the samples of others: what the probe itself writes reaches its own
// readers (intraprocess), whatever the security.
template <class T>
std::unique_ptr<dds::Reader<T>> count_reader(dds::Participant& p, const char* topic, Counts& c,
                                             const std::string& own_source_id,
                                             QosClass qos = QosClass::kMonitor) {
  auto& n = c.add(topic);
  return std::make_unique<dds::Reader<T>>(p, topic, qos,
                                          [&n, own_source_id](const T& s, const dds::SampleInfo&) {
                                            if (s.source_id().to_string() != own_source_id) ++n;
                                          });
}

int run(int argc, char** argv) {
  CLI::App app{"One participant of the DDS Security tests (tests/integration/security).",
               "security-probe"};
  int domain = 0;
  bool read = false;
  std::string write;
  double write_for_s = 3.0;
  double duration_s = 3.0;
  std::uint64_t first_sequence = 1;
  std::string source_id = "probe";
  app.add_option("--domain", domain, "DDS domain")->required()->check(CLI::Range(0, 232));
  app.add_flag("--read", read, "Subscribe to every topic and count the samples");
  app.add_option("--write", write, "Topic to write: HandCommand or ObjectState")
      ->check(CLI::IsMember({"HandCommand", "ObjectState"}));
  app.add_option("--write-for", write_for_s, "Seconds of writing (50 Hz)")
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", duration_s, "Seconds the probe lives (at least --write-for)")
      ->check(CLI::PositiveNumber);
  app.add_option("--first-sequence", first_sequence, "Sequence number of the first sample");
  app.add_option("--source-id", source_id, "source_id of the samples");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  dds::ParticipantConfig config;
  config.domain_id = domain;
  config.name = "security-probe";
  std::unique_ptr<dds::Participant> participant;
  try {
    participant = std::make_unique<dds::Participant>(config);
  } catch (const dds::DdsError& e) {
    std::cerr << "security-probe: error: " << e.what() << "\n";
    return 1;
  }
  std::cout << "started" << std::endl;

  Counts counts;
  std::vector<std::shared_ptr<void>> readers;
  if (read) try {
      auto& p = *participant;
      readers.push_back(count_reader<msg::HandCommand>(p, topics::kHandCommand, counts, source_id));
      readers.push_back(count_reader<msg::HandState>(p, topics::kHandState, counts, source_id));
      readers.push_back(count_reader<msg::ContactSet>(p, topics::kContactSet, counts, source_id));
      readers.push_back(
          count_reader<msg::ContactForces>(p, topics::kContactForces, counts, source_id));
      readers.push_back(count_reader<msg::GraspStatus>(p, topics::kGraspStatus, counts, source_id));
      readers.push_back(count_reader<msg::GraspEvent>(p, topics::kGraspEvent, counts, source_id));
      // Exclusive ownership: only a state reader matches ObjectState's writers.
      readers.push_back(count_reader<msg::ObjectState>(p, topics::kObjectState, counts, source_id,
                                                       QosClass::kState));
      readers.push_back(count_reader<msg::RobotState>(p, topics::kRobotState, counts, source_id));
      readers.push_back(count_reader<msg::CommandAck>(p, topics::kCommandAck, counts, source_id));
    } catch (const dds::DdsError& e) {
      std::cout << "reader refused: " << e.what() << std::endl;
    }

  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::milliseconds(20);
  if (!write.empty()) {
    try {
      std::uint64_t written = 0;
      int matched = 0;
      const auto samples = static_cast<std::uint64_t>(write_for_s * 50.0);
      if (write == "HandCommand") {
        dds::Writer<msg::HandCommand> w(*participant, topics::kHandCommand, QosClass::kStream);
        msg::HandCommand c;
        c.source_id(source_id);
        c.T_world_wrist().orientation().w(1.0);
        c.closure(-1.0);
        for (const char* joint : kJoints) {
          msg::JointTarget t;
          t.joint(joint);
          t.position_rad(0.1);
          c.joints().push_back(t);
        }
        for (std::uint64_t i = 0; i < samples; ++i) {
          c.header().sequence_number(first_sequence + i);
          c.header().source_stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::system_clock::now().time_since_epoch())
                                         .count());
          if (w.write(c)) ++written;
          std::this_thread::sleep_until(start + period * static_cast<int>(i + 1));
        }
        matched = w.stats().matched_readers - (read ? 1 : 0);
      } else {
        dds::Writer<msg::ObjectState> w(*participant, topics::kObjectState, QosClass::kState);
        msg::ObjectState s;
        s.object_id("cylinder");
        s.source_id(source_id);
        s.parent_frame("world");
        s.T_world_object().position_m().x(1.0);
        s.T_world_object().orientation().w(1.0);
        s.T_parent_object(s.T_world_object());
        for (std::uint64_t i = 0; i < samples; ++i) {
          s.header().sequence_number(first_sequence + i);
          if (w.write(s)) ++written;
          std::this_thread::sleep_until(start + period * static_cast<int>(i + 1));
        }
        matched = w.stats().matched_readers - (read ? 1 : 0);
      }
      std::cout << "wrote " << written << " matched " << matched << std::endl;
    } catch (const dds::DdsError& e) {
      std::cout << "writer refused: " << e.what() << std::endl;
    }
  }
  std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::duration<double>(duration_s)));
  for (const auto& [topic, n] : counts.by_topic) {
    std::cout << "received " << topic << " " << n->load() << std::endl;
  }
  readers.clear();
  return 0;
}

}  // namespace
}  // namespace vdr

int main(int argc, char** argv) { return vdr::run(argc, argv); }
