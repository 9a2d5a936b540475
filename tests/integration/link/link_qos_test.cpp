// The system's QoS across the space link (deploy/qos/vdr_profiles.xml,
// docs/qos.md "Crossing the space link"): the tier a link selects, no lost
// ObjectState update or GraspEvent over the Moon link with 10 % loss, and
// stale commands dropped by lifespan. A ground and a space participant in one
// process, one DDS domain per test (VDR_TEST_DOMAIN + 0..2); between segments the link's
// GUID prefix mark keeps intraprocess delivery out, so every datagram crosses
// the link transport.

#include "link_test_util.hpp"

#include <vdr/topics/topics.hpp>

#include <vdr_idl/grasp.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

namespace vdr::dds {
namespace {

using namespace std::chrono_literals;

constexpr int kTierDomain = VDR_TEST_DOMAIN;
constexpr int kMoonLossDomain = VDR_TEST_DOMAIN + 1;
constexpr int kLifespanDomain = VDR_TEST_DOMAIN + 2;

// The system's own profiles (deploy/qos/vdr_profiles.xml).
ParticipantConfig config(const std::string& name, int domain, const std::string& segment,
                         const std::string& link) {
  return link_test::participant_config(name, domain, segment, link, default_profiles_file(),
                                       "vdr.participant");
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(LinkQos, TierFollowsTheLinksLatestArrival) {
  struct Case {
    std::string link;
    std::string tier;
  };
  const std::vector<Case> cases{{"geo", "geo"},
                                {"iss", "iss"},
                                {"moon", "moon"},
                                {"etsvii", "etsvii"},
                                {"custom:delay=0.1", "geo"},
                                {"custom:delay=0.5,jitter=0.05", "iss"},
                                {"custom:delay=0.55,jitter=0.06", "moon"},
                                {"custom:delay=1.28", "moon"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.link);
    Participant space(config("space", kTierDomain, "space", c.link));
    EXPECT_EQ(space.qos_tier(), c.tier);
    Reader<msg::HandCommand> commands(space, topics::kHandCommand, QosClass::kStream);
    Reader<msg::HandState> states(space, topics::kHandState, QosClass::kStream);
    Writer<msg::ObjectState> object(space, topics::kObjectState, QosClass::kState);
    Writer<msg::GraspEvent> events(space, topics::kGraspEvent, QosClass::kEvent);
    EXPECT_EQ(commands.profile(), "HandCommand.stream." + c.tier + ".reader");
    EXPECT_EQ(states.profile(), "stream." + c.tier + ".reader");
    EXPECT_EQ(object.profile(), "state." + c.tier + ".writer");
    EXPECT_EQ(events.profile(), "event.writer");  // keep all already covers any round trip
  }
  // No link: the base profiles, whatever the segment.
  Participant plain(config("plain", kTierDomain, "ground", "none"));
  EXPECT_EQ(plain.qos_tier(), "");
  Reader<msg::HandCommand> commands(plain, topics::kHandCommand, QosClass::kStream);
  EXPECT_EQ(commands.profile(), "stream.reader");

  try {
    Participant too_far(config("far", kTierDomain, "space", "custom:delay=5"));
    ADD_FAILURE() << "a 5 s link was accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("beyond the slowest QoS tier (etsvii"), std::string::npos)
        << e.what();
  }
}

// Sequence numbers received per topic, in arrival order.
class SequenceLog {
 public:
  void add(std::uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    seqs_.push_back(seq);
  }
  std::vector<std::uint64_t> get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return seqs_;
  }
  bool wait_for(std::size_t count, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (get().size() < count) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(10ms);
    }
    return true;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> seqs_;
};

// Writes `count` ObjectState updates at 100 Hz, as the grasp service does, and
// a GraspEvent every `event_every` of them.
void write_object_updates(Writer<msg::ObjectState>& object, Writer<msg::GraspEvent>* events,
                          std::uint64_t count, std::uint64_t event_every) {
  msg::ObjectState s;
  s.object_id("cylinder");
  s.source_id("grasp");
  s.parent_frame("world");
  s.T_world_object().orientation().w(1.0);
  msg::GraspEvent e;
  e.source_id("grasp");
  e.object("cylinder");
  std::uint64_t event_seq = 0;
  auto next = std::chrono::steady_clock::now();
  for (std::uint64_t seq = 1; seq <= count; ++seq) {
    s.header().sequence_number(seq);
    s.T_world_object().position_m().z(1e-3 * static_cast<double>(seq));
    object.write(s);
    if (events != nullptr && seq % event_every == 0) {
      e.header().sequence_number(++event_seq);
      events->write(e);
    }
    next += 10ms;
    std::this_thread::sleep_until(next);
  }
}

void expect_one_to(const std::vector<std::uint64_t>& seqs, std::uint64_t count,
                   const std::string& what) {
  ASSERT_EQ(seqs.size(), count) << what << ": " << seqs.size() << " of " << count << " arrived";
  for (std::uint64_t i = 0; i < count; ++i) {
    ASSERT_EQ(seqs[i], i + 1) << what << ": update " << i + 1 << " missing or out of order";
  }
}

TEST(LinkQos, MoonLinkWithLossLosesNoObjectStateUpdateOrGraspEvent) {
  const std::string link = "moon:loss=0.1,seed=23";
  Participant space(config("space", kMoonLossDomain, "space", link));
  Participant ground(config("ground", kMoonLossDomain, "ground", link));
  Writer<msg::ObjectState> object(space, topics::kObjectState, QosClass::kState);
  Writer<msg::GraspEvent> events(space, topics::kGraspEvent, QosClass::kEvent);
  SequenceLog objects_seen, events_seen;
  Reader<msg::ObjectState> object_reader(ground, topics::kObjectState, QosClass::kState,
                                         [&](const msg::ObjectState& s, const SampleInfo&) {
                                           objects_seen.add(s.header().sequence_number());
                                         });
  Reader<msg::GraspEvent> event_reader(ground, topics::kGraspEvent, QosClass::kEvent,
                                       [&](const msg::GraspEvent& e, const SampleInfo&) {
                                         events_seen.add(e.header().sequence_number());
                                       });
  ASSERT_EQ(object.profile(), "state.moon.writer");
  ASSERT_EQ(object_reader.profile(), "state.moon.reader");
  ASSERT_TRUE(object.wait_for_readers(1, 30s));
  ASSERT_TRUE(events.wait_for_readers(1, 30s));
  ASSERT_TRUE(object_reader.wait_for_writers(1, 30s));
  ASSERT_TRUE(event_reader.wait_for_writers(1, 30s));

  // Control, with the same link: the base state profile (keep last 1) on a
  // topic of its own, from a file that holds a copy of state.writer/.reader
  // under "ObjectStateBase.state.moon.*". It must lose updates, or this test
  // could not tell the tier's history from luck.
  const std::string xml = read_file(default_profiles_file());
  std::string control_profiles;
  for (const std::string role : {"writer", "reader"}) {
    const std::string open = "<data_" + role + " profile_name=\"state." + role + "\">";
    const auto begin = xml.find(open);
    const std::string close = "</data_" + role + ">";
    const auto end = xml.find(close, begin);
    ASSERT_NE(begin, std::string::npos) << "no state." << role << " profile";
    std::string block = xml.substr(begin, end + close.size() - begin);
    block.replace(0, open.size(),
                  "<data_" + role + " profile_name=\"ObjectStateBase.state.moon." + role + "\">");
    control_profiles += block + "\n";
  }
  const std::string control_file =
      "/tmp/vdr-link-qos-control-" + std::to_string(::getpid()) + ".xml";
  std::ofstream(control_file) << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
                                 "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/"
                                 "fastRTPS_Profiles\"><profiles>\n"
                              << control_profiles << "</profiles></dds>\n";
  auto control_config = config("space-control", kMoonLossDomain, "space", link);
  control_config.profiles_file = control_file;
  Participant space_control(control_config);
  Writer<msg::ObjectState> control(space_control, "vdr/ObjectStateBase", QosClass::kState);
  SequenceLog control_seen;
  Reader<msg::ObjectState> control_reader(ground, "vdr/ObjectStateBase", QosClass::kState,
                                          [&](const msg::ObjectState& s, const SampleInfo&) {
                                            control_seen.add(s.header().sequence_number());
                                          });
  std::remove(control_file.c_str());
  ASSERT_EQ(control.profile(), "ObjectStateBase.state.moon.writer");
  ASSERT_TRUE(control.wait_for_readers(1, 30s));
  ASSERT_TRUE(control_reader.wait_for_writers(1, 30s));

  constexpr std::uint64_t kUpdates = 300;  // 3 s at 100 Hz
  constexpr std::uint64_t kEventEvery = 25;
  std::thread control_thread([&] { write_object_updates(control, nullptr, kUpdates, 1); });
  write_object_updates(object, &events, kUpdates, kEventEvery);
  control_thread.join();
  EXPECT_TRUE(objects_seen.wait_for(kUpdates, 30s));
  EXPECT_TRUE(events_seen.wait_for(kUpdates / kEventEvery, 30s));
  EXPECT_TRUE(object.wait_for_acknowledgments(20s));
  std::this_thread::sleep_for(3s);  // the control's repairs, if any were possible

  expect_one_to(objects_seen.get(), kUpdates, "ObjectState (state.moon)");
  expect_one_to(events_seen.get(), kUpdates / kEventEvery, "GraspEvent (event)");
  const auto control_got = control_seen.get().size();
  EXPECT_LT(control_got, kUpdates) << "the keep-last-1 control lost nothing";
  std::printf(
      "[ measured ] moon + 10 %% loss: ObjectState %zu of %llu with the moon tier, %zu of %llu "
      "with keep last 1; GraspEvent %zu of %llu\n",
      objects_seen.get().size(), static_cast<unsigned long long>(kUpdates), control_got,
      static_cast<unsigned long long>(kUpdates), events_seen.get().size(),
      static_cast<unsigned long long>(kUpdates / kEventEvery));
}

TEST(LinkQos, StaleCommandsAreDroppedByLifespanNotActedOnLate) {
  // The Moon link with a bandwidth cap below the command stream's rate: the
  // transmitter queue grows, so later commands arrive later and later. The
  // command reader of the moon tier (lifespan 1.55 s) must drop every command
  // older than that on arrival; a monitor reader of the same participant (no
  // lifespan) shows that such stale commands did arrive.
  const std::string link = "moon:bw=1.6e5,queue=1.5,loss=0,seed=5";
  Participant ground(config("ground", kLifespanDomain, "ground", link));
  Participant space(config("space", kLifespanDomain, "space", link));
  Writer<msg::HandCommand> writer(ground, topics::kHandCommand, QosClass::kStream);
  link_test::LoggingReader dut(space, topics::kHandCommand, QosClass::kStream);
  link_test::LoggingReader all(space, topics::kHandCommand, QosClass::kMonitor);
  ASSERT_EQ(dut.reader.profile(), "HandCommand.stream.moon.reader");
  ASSERT_TRUE(writer.wait_for_readers(2, 30s));
  ASSERT_TRUE(dut.reader.wait_for_writers(1, 30s));
  ASSERT_TRUE(all.reader.wait_for_writers(1, 30s));
  std::this_thread::sleep_for(2s);  // discovery traffic shares the capped transmitter

  constexpr std::uint64_t kCount = 200;  // 2 s at 100 Hz
  link_test::write_periodic(writer, kCount, 10ms);
  std::this_thread::sleep_for(5s);  // delay + the longest queue + margin

  constexpr double kLifespan_s = 1.55;
  constexpr double kCallbackAllowance_s = 0.03;  // arrival check to the callback's stamp
  // Clearly stale and clearly fresh arrivals, as the monitor reader saw them;
  // the few within the allowance of the lifespan can go either way.
  std::size_t stale_arrived = 0, fresh_arrived = 0;
  for (const double latency : all.log->latencies()) {
    if (latency > kLifespan_s + kCallbackAllowance_s) ++stale_arrived;
    if (latency < kLifespan_s - kCallbackAllowance_s) ++fresh_arrived;
  }
  const auto acted_on = dut.log->latencies();
  double oldest = 0.0;
  for (const double latency : acted_on) oldest = std::max(oldest, latency);
  EXPECT_GT(stale_arrived, 10u) << "the link delivered no stale commands: the test shows nothing";
  EXPECT_GT(acted_on.size(), 10u) << "no command was fresh enough to act on";
  EXPECT_LE(oldest, kLifespan_s + kCallbackAllowance_s)
      << "a command " << oldest << " s old was delivered to the command reader";
  EXPECT_LE(acted_on.size() + stale_arrived, all.log->latencies().size());
  EXPECT_GE(acted_on.size(), fresh_arrived) << "fresh commands were dropped too";
  std::printf(
      "[ measured ] moon + 160 kbit/s: %zu of %llu commands arrived, %zu of them older than "
      "%.2f s; the command reader acted on %zu, the oldest %.3f s old\n",
      all.log->latencies().size(), static_cast<unsigned long long>(kCount), stale_arrived,
      kLifespan_s, acted_on.size(), oldest);
}

}  // namespace
}  // namespace vdr::dds
