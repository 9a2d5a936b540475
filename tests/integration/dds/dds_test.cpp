// The DDS layer in one process: profiles, QoS classes, typed round trips and
// the errors a user sees for bad profiles and domains.

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace vdr::dds {
namespace {

using namespace std::chrono_literals;

ParticipantConfig config(const std::string& name) {
  ParticipantConfig c;
  c.domain_id = VDR_TEST_DOMAIN;
  c.name = name;
  return c;
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

msg::HandCommand command(std::uint64_t seq) {
  msg::HandCommand c;
  c.source_id("test");
  c.header().sequence_number(seq);
  c.closure(0.5);
  msg::JointTarget j;
  j.joint("index_mcp");
  j.position_rad(0.001 * static_cast<double>(seq));
  c.joints().push_back(j);
  return c;
}

TEST(Dds, LockstepDeliversEverySampleInOrder) {
  Participant participant(config("lockstep"));
  Writer<msg::HandCommand> writer(participant, "test/lockstep", QosClass::kLockstep);
  Reader<msg::HandCommand> reader(participant, "test/lockstep", QosClass::kLockstep);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  constexpr std::uint64_t kCount = 500;
  for (std::uint64_t i = 1; i <= kCount; ++i) ASSERT_TRUE(writer.write(command(i)));
  msg::HandCommand got;
  SampleInfo info;
  for (std::uint64_t i = 1; i <= kCount; ++i) {
    ASSERT_TRUE(reader.take(got, &info, 5s)) << "sample " << i << " missing";
    EXPECT_EQ(got.header().sequence_number(), i);
    EXPECT_DOUBLE_EQ(got.joints().at(0).position_rad(), 0.001 * static_cast<double>(i));
    EXPECT_EQ(got.joints().at(0).joint(), std::string("index_mcp"));
    EXPECT_GT(info.source_stamp_ns, 0);
  }
  EXPECT_FALSE(reader.take(got, nullptr, 50ms));
  EXPECT_EQ(reader.stats().received, kCount);
}

TEST(Dds, CallbackReaderSeesSamples) {
  Participant participant(config("callback"));
  std::atomic<int> seen{0};
  Reader<msg::HandCommand> reader(participant, "test/callback", QosClass::kLockstep,
                                  [&](const msg::HandCommand& c, const SampleInfo&) {
                                    if (c.closure() == 0.5) ++seen;
                                  });
  Writer<msg::HandCommand> writer(participant, "test/callback", QosClass::kLockstep);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  for (int i = 1; i <= 20; ++i) writer.write(command(static_cast<std::uint64_t>(i)));
  for (int i = 0; i < 500 && seen < 20; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(seen.load(), 20);
}

TEST(Dds, StateIsKeptForLateJoiners) {
  Participant participant(config("state"));
  Writer<msg::ObjectState> writer(participant, topics::kObjectState, QosClass::kState);
  msg::ObjectState s;
  s.object_id("cylinder");
  s.parent_frame("world");
  s.header().sequence_number(1);
  ASSERT_TRUE(writer.write(s));
  s.parent_frame("palm");
  s.header().sequence_number(2);
  ASSERT_TRUE(writer.write(s));
  // Joins after both writes: gets the newest state only (keep last 1).
  Reader<msg::ObjectState> late(participant, topics::kObjectState, QosClass::kState);
  msg::ObjectState got;
  ASSERT_TRUE(late.take(got, nullptr, 5s));
  EXPECT_EQ(got.parent_frame(), std::string("palm"));
  EXPECT_EQ(got.header().sequence_number(), 2u);
  EXPECT_FALSE(late.take(got, nullptr, 100ms));
}

TEST(Dds, MonitorReaderMatchesEveryWriterClass) {
  // Tools subscribe with the monitor class and must see every pipeline. (The
  // state class is exclusive-ownership, which readers must request too: tools
  // read ObjectState with the state class.)
  Participant participant(config("mixed"));
  Reader<msg::HandCommand> reader(participant, "test/mixed", QosClass::kMonitor);
  for (auto q : {QosClass::kStream, QosClass::kLockstep, QosClass::kEvent}) {
    Writer<msg::HandCommand> writer(participant, "test/mixed", q);
    EXPECT_TRUE(writer.wait_for_readers(1, 5s)) << to_string(q);
  }
}

TEST(Dds, TopicTypeClashIsAnError) {
  Participant participant(config("clash"));
  Writer<msg::HandCommand> writer(participant, "test/clash", QosClass::kStream);
  try {
    Writer<msg::ObjectState> other(participant, "test/clash", QosClass::kState);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("test/clash"), std::string::npos) << e.what();
  }
}

TEST(Dds, MalformedProfileFileIsNamed) {
  const auto path = write_file("vdr_bad_profiles.xml", "<dds><profiles><participant>\n");
  auto c = config("bad");
  c.profiles_file = path;
  try {
    Participant p(c);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("not a valid Fast DDS XML"), std::string::npos) << what;
  }
}

TEST(Dds, MissingProfileFileIsNamed) {
  auto c = config("missing");
  c.profiles_file = "/nonexistent/vdr_profiles.xml";
  try {
    Participant p(c);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/vdr_profiles.xml': no such file"),
              std::string::npos)
        << e.what();
  }
}

TEST(Dds, MissingParticipantProfileIsNamed) {
  auto c = config("noprofile");
  c.participant_profile = "no.such.profile";
  try {
    Participant p(c);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("'no.such.profile' not found"), std::string::npos)
        << e.what();
  }
}

TEST(Dds, DomainIdIsValidated) {
  EXPECT_EQ(resolve_domain_id(7), 7);
  EXPECT_THROW(resolve_domain_id(233), DdsError);
  EXPECT_THROW(resolve_domain_id(-1), DdsError);
  setenv("VDR_DOMAIN", "12", 1);
  EXPECT_EQ(resolve_domain_id(std::nullopt), 12);
  setenv("VDR_DOMAIN", "twelve", 1);
  try {
    resolve_domain_id(std::nullopt);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("VDR_DOMAIN='twelve'"), std::string::npos);
  }
  unsetenv("VDR_DOMAIN");
  EXPECT_EQ(resolve_domain_id(std::nullopt), 0);
}

TEST(Dds, QosClassNamesRoundTrip) {
  for (auto q : {QosClass::kStream, QosClass::kState, QosClass::kEvent, QosClass::kLockstep,
                 QosClass::kMonitor}) {
    EXPECT_EQ(qos_class_from_string(to_string(q)), q);
  }
  EXPECT_FALSE(qos_class_from_string("fast"));
}

}  // namespace
}  // namespace vdr::dds
