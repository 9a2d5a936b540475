// vdr-record and vdr-replay as real processes, checked with the reference
// readers from npm (check_recording.mjs: @mcap/core, @foxglove/omgidl-*):
//   - Values: this test publishes every topic with a distinct value in every
//     field; vdr-record records them; the file reads back with every record,
//     CRC and index, and each message decodes with its recorded schema to the
//     values published.
//   - Replay: vdr-replay of that file reaches typed Fast DDS readers with the
//     same samples, in order.
//   - Errors: unwritable path, unknown topic, a file that is not MCAP, cut
//     off, or corrupt.

#include "process.hpp"
#include "sample_values.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/dds/raw.hpp>
#include <vdr/mcap/mcap.hpp>
#include <vdr/topics/topics.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <thread>

namespace vdr {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

const std::string kTestDir = std::string(VDR_SOURCE_DIR) + "/tests/integration/mcap";
const std::string kBin = VDR_BIN_DIR;
constexpr int kSamples = 40;

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

bool wait_for_log(test::Process& p, const std::string& text, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (p.log().find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() >= deadline || !p.running()) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// Runs a program to its end; returns (exit code, log).
std::pair<int, std::string> run(const std::vector<std::string>& argv, const std::string& log) {
  test::Process p(argv, log);
  const auto status = p.wait(60s);
  return {status.value_or(-999), p.log()};
}

class McapRecord : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(fs::exists(kTestDir + "/node_modules/@mcap/core/package.json"))
        << "the Node.js packages of this test are not installed: run `npm ci --prefix "
           "tests/integration/mcap` in the source tree";
    ASSERT_TRUE(fs::exists(VDR_NODE)) << "Node.js (node) was not found when configuring";
    dir_ = test::make_temp_dir("vdr-mcap-test");
    ASSERT_NO_FATAL_FAILURE(record_values());
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }

  // Publishes kSamples of every topic while vdr-record records them.
  static void record_values() {
    file_ = dir_ + "/values.mcap";
    test::Process recorder({kBin + "/vdr-record", "--out", file_, "--domain",
                            std::to_string(VDR_TEST_DOMAIN), "--qos", "lockstep"},
                           dir_ + "/record.log");
    ASSERT_TRUE(wait_for_log(recorder, "recording 9 topics", 20s)) << recorder.log();

    dds::ParticipantConfig config;
    config.domain_id = VDR_TEST_DOMAIN;
    config.name = "mcap-test-publisher";
    dds::Participant participant(config);
    const auto L = dds::QosClass::kLockstep;
    dds::Writer<msg::HandCommand> commands(participant, topics::kHandCommand, L);
    dds::Writer<msg::HandState> states(participant, topics::kHandState, L);
    dds::Writer<msg::ContactSet> contacts(participant, topics::kContactSet, L);
    dds::Writer<msg::ContactForces> forces(participant, topics::kContactForces, L);
    dds::Writer<msg::GraspStatus> statuses(participant, topics::kGraspStatus, L);
    dds::Writer<msg::GraspEvent> events(participant, topics::kGraspEvent, dds::QosClass::kEvent);
    dds::Writer<msg::ObjectState> objects(participant, topics::kObjectState, dds::QosClass::kState);
    dds::Writer<msg::RobotState> robot_states(participant, topics::kRobotState, L);
    dds::Writer<msg::CommandAck> acks(participant, topics::kCommandAck, L);
    ASSERT_TRUE(commands.wait_for_readers(1, 20s) && states.wait_for_readers(1, 20s) &&
                contacts.wait_for_readers(1, 20s) && forces.wait_for_readers(1, 20s) &&
                statuses.wait_for_readers(1, 20s) && events.wait_for_readers(1, 20s) &&
                objects.wait_for_readers(1, 20s) && robot_states.wait_for_readers(1, 20s) &&
                acks.wait_for_readers(1, 20s))
        << "vdr-record did not match every topic\n"
        << recorder.log();

    test::ValueGen gen(1);
    auto publish = [&](auto& writer, auto sample) {
      test::fill(sample, gen);
      ASSERT_TRUE(writer.write(sample))
          << writer.topic() << " #" << expected_[writer.topic()].size();
      expected_[writer.topic()].push_back(json(msg_json::to_json(sample, test::kMcapJson)));
      published_[writer.topic()].push_back(dds::encode(sample));
    };
    for (int i = 0; i < kSamples; ++i) {
      publish(commands, msg::HandCommand{});
      publish(states, msg::HandState{});
      publish(contacts, msg::ContactSet{});
      publish(forces, msg::ContactForces{});
      publish(statuses, msg::GraspStatus{});
      publish(events, msg::GraspEvent{});
      publish(objects, msg::ObjectState{});
      publish(robot_states, msg::RobotState{});
      publish(acks, msg::CommandAck{});
      // State is keep-last-1: each update must reach the recorder before
      // the next replaces it.
      ASSERT_TRUE(objects.wait_for_acknowledgments(5s));
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(commands.wait_for_acknowledgments(10s) && states.wait_for_acknowledgments(10s) &&
                contacts.wait_for_acknowledgments(10s) && forces.wait_for_acknowledgments(10s) &&
                statuses.wait_for_acknowledgments(10s) && events.wait_for_acknowledgments(10s) &&
                robot_states.wait_for_acknowledgments(10s) && acks.wait_for_acknowledgments(10s));
    recorder.signal(SIGINT);
    const auto status = recorder.wait(30s);
    std::cout << recorder.log();
    ASSERT_EQ(status, std::optional<int>(0)) << recorder.log();
    std::ofstream(dir_ + "/expected.json") << json(expected_).dump();
  }

  static std::string dir_;
  static std::string file_;
  static std::map<std::string, std::vector<json>> expected_;
  static std::map<std::string, std::vector<std::vector<std::uint8_t>>> published_;
};
std::string McapRecord::dir_;
std::string McapRecord::file_;
std::map<std::string, std::vector<json>> McapRecord::expected_;
std::map<std::string, std::vector<std::vector<std::uint8_t>>> McapRecord::published_;

TEST_F(McapRecord, ReferenceReadersReadEveryRecordAndDecodeThePublishedValues) {
  const std::string report_path = dir_ + "/report.json";
  const auto [code, log] =
      run({VDR_NODE, kTestDir + "/check_recording.mjs", "--file", file_, "--expected",
           dir_ + "/expected.json", "--subsequence", topics::kObjectState, "--out", report_path},
          dir_ + "/check.log");
  ASSERT_EQ(code, 0) << log;
  const json report = json::parse(read_text(report_path));
  std::cout << "file " << report["file_bytes"] << " bytes, " << report["messages"] << " messages, "
            << report["chunks"] << " chunks, chunk bytes " << report["uncompressed_chunk_bytes"]
            << " -> " << report["compressed_chunk_bytes"] << "\n";
  std::cout << "ObjectState recorded: " << report["topics"][topics::kObjectState]["messages"]
            << " of " << kSamples << "\n";
  ASSERT_EQ(report["topics"].size(), topics::kAll.size());
  for (const auto& [topic, values] : expected_) {
    const json& t = report["topics"][topic];
    if (topic == topics::kObjectState) {
      EXPECT_GE(t["messages"].get<int>(), 1) << topic;
      EXPECT_LE(t["messages"].get<int>(), kSamples) << topic;
    } else {
      EXPECT_EQ(t["messages"], kSamples) << topic;
    }
    EXPECT_TRUE(t["compared"].get<bool>()) << topic;
    EXPECT_FALSE(t["metadata"]["qos_class"].get<std::string>().empty()) << topic;
    EXPECT_FALSE(t["metadata"]["reliability"].get<std::string>().empty()) << topic;
    EXPECT_FALSE(t["metadata"]["durability"].get<std::string>().empty()) << topic;
  }
  EXPECT_EQ(report["topics"]["vdr/HandState"]["metadata"]["qos_class"], "lockstep");
  EXPECT_EQ(report["topics"]["vdr/GraspEvent"]["metadata"]["qos_class"], "event");
  EXPECT_EQ(report["topics"]["vdr/ObjectState"]["metadata"]["durability"], "transient_local");
}

// The payload decoded with the generated type and encoded again: the bytes
// of the sample, whatever the writer left in its alignment gaps.
template <class T>
std::vector<std::uint8_t> reencode(const std::uint8_t* data, std::size_t size) {
  T sample;
  if (!dds::decode(data, size, sample)) return {};
  return dds::encode(sample);
}

TEST_F(McapRecord, PayloadsAreTheSerializedSamplesWithTheirTimes) {
  using Reencode = std::vector<std::uint8_t> (*)(const std::uint8_t*, std::size_t);
  const std::map<std::string, Reencode> codecs{
      {topics::kHandCommand, &reencode<msg::HandCommand>},
      {topics::kHandState, &reencode<msg::HandState>},
      {topics::kContactSet, &reencode<msg::ContactSet>},
      {topics::kContactForces, &reencode<msg::ContactForces>},
      {topics::kGraspStatus, &reencode<msg::GraspStatus>},
      {topics::kGraspEvent, &reencode<msg::GraspEvent>},
      {topics::kObjectState, &reencode<msg::ObjectState>},
      {topics::kRobotState, &reencode<msg::RobotState>},
      {topics::kCommandAck, &reencode<msg::CommandAck>}};
  mcap::Reader reader(file_);
  std::map<std::string, std::size_t> count, next;  // messages read; index of the next published
  reader.messages([&](const mcap::MessageView& m) {
    const std::string& topic = reader.channels().at(m.channel_id).topic;
    const auto& sent = published_[topic];
    ++count[topic];
    // Encapsulation: CDR little endian, as Foxglove's cdr encoding expects.
    EXPECT_GE(m.size, 4U);
    if (m.size < 4) return true;
    EXPECT_EQ(m.data[0], 0x00);
    EXPECT_EQ(m.data[1], 0x01);
    const auto value = codecs.at(topic)(m.data, m.size);
    std::size_t& i = next[topic];
    // ObjectState is keep-last-1 at the recorder's reader: an update that a
    // newer one replaced before it was taken is skipped, never reordered.
    if (topic == topics::kObjectState) {
      while (i < sent.size() && sent[i] != value) ++i;
    }
    EXPECT_LT(i, sent.size()) << topic << ": a message equal to no published sample";
    if (i >= sent.size()) return true;
    // As on the wire: Fast DDS pads a payload to a multiple of 4 octets.
    EXPECT_EQ(m.size, (sent[i].size() + 3) / 4 * 4) << topic << " #" << i;
    EXPECT_EQ(value, sent[i]) << topic << " #" << i;
    EXPECT_EQ(m.sequence, count[topic]) << topic;
    // Both stamps come from this host's system clock: the writer's source
    // time, then the recorder's reception.
    EXPECT_GT(m.publish_time_ns, 1'600'000'000'000'000'000ULL) << topic;
    EXPECT_LE(m.publish_time_ns, m.log_time_ns) << topic;
    ++i;
    return true;
  });
  for (const auto& [topic, samples] : published_) {
    EXPECT_EQ(next[topic], samples.size()) << topic << ": the last samples are missing";
  }
}

TEST_F(McapRecord, ReplayReachesTypedReadersWithTheSameSamples) {
  const int domain = VDR_TEST_DOMAIN + 1;
  dds::ParticipantConfig config;
  config.domain_id = domain;
  config.name = "mcap-test-replay-reader";
  dds::Participant participant(config);
  std::mutex mutex;
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> got;
  auto keep = [&](const std::string& topic) {
    return [&, topic](const auto& sample, const dds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex);
      got[topic].push_back(dds::encode(sample));
    };
  };
  const auto L = dds::QosClass::kLockstep;
  dds::Reader<msg::HandCommand> r1(participant, topics::kHandCommand, L,
                                   keep(topics::kHandCommand));
  dds::Reader<msg::HandState> r2(participant, topics::kHandState, L, keep(topics::kHandState));
  dds::Reader<msg::ContactSet> r3(participant, topics::kContactSet, L, keep(topics::kContactSet));
  dds::Reader<msg::ContactForces> r4(participant, topics::kContactForces, L,
                                     keep(topics::kContactForces));
  dds::Reader<msg::GraspStatus> r5(participant, topics::kGraspStatus, L,
                                   keep(topics::kGraspStatus));
  dds::Reader<msg::GraspEvent> r6(participant, topics::kGraspEvent, dds::QosClass::kEvent,
                                  keep(topics::kGraspEvent));
  dds::Reader<msg::ObjectState> r7(participant, topics::kObjectState, dds::QosClass::kState,
                                   keep(topics::kObjectState));
  dds::Reader<msg::RobotState> r8(participant, topics::kRobotState, L, keep(topics::kRobotState));
  dds::Reader<msg::CommandAck> r9(participant, topics::kCommandAck, L, keep(topics::kCommandAck));

  const auto [code, log] =
      run({kBin + "/vdr-replay", file_, "--domain", std::to_string(domain), "--qos", "lockstep",
           "--rate", "2", "--wait-readers", "1", "--wait-timeout", "20"},
          dir_ + "/replay.log");
  std::cout << log;
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("summary: 360 messages"), std::string::npos) << log;
  std::this_thread::sleep_for(500ms);
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [topic, samples] : published_) {
    if (topic == topics::kObjectState) {
      // Keep-last-1 per instance: the reader may see fewer updates than were
      // replayed, but the last one, and in order.
      ASSERT_FALSE(got[topic].empty());
      EXPECT_EQ(got[topic].back(), samples.back());
      continue;
    }
    EXPECT_EQ(got[topic], samples) << topic;
  }
}

TEST_F(McapRecord, ReplayPublishesOnlyTheChosenTopics) {
  const auto [code, log] =
      run({kBin + "/vdr-replay", file_, "--list", "--topics", "HandState"}, dir_ + "/list.log");
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("vdr/HandState (vdr::msg::HandState): 40 messages\n"), std::string::npos)
      << log;
  EXPECT_NE(log.find("vdr/GraspEvent (vdr::msg::GraspEvent): 40 messages (not published)"),
            std::string::npos)
      << log;
}

TEST_F(McapRecord, ClearErrors) {
  {
    const auto [code, log] = run({kBin + "/vdr-record", "--out", "/nonexistent-dir/x.mcap",
                                  "--domain", std::to_string(VDR_TEST_DOMAIN + 2)},
                                 dir_ + "/e1.log");
    EXPECT_EQ(code, 1);
    EXPECT_NE(log.find("cannot create '/nonexistent-dir/x.mcap': No such file or directory"),
              std::string::npos)
        << log;
  }
  {
    const auto [code, log] =
        run({kBin + "/vdr-record", "--out", dir_ + "/x.mcap", "--topics", "vdr/HandState,vdr/Nope"},
            dir_ + "/e2.log");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("unknown topic 'vdr/Nope' (known: vdr/HandCommand"), std::string::npos)
        << log;
  }
  {
    const auto [code, log] =
        run({kBin + "/vdr-replay", file_, "--topics", "vdr/Nope"}, dir_ + "/e3.log");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("'vdr/Nope' is not in"), std::string::npos) << log;
  }
  std::ifstream in(file_, std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                std::istreambuf_iterator<char>()};
  auto replay_of = [&](const std::string& name, const std::vector<char>& content) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary)
        .write(content.data(), static_cast<std::streamsize>(content.size()));
    return run({kBin + "/vdr-replay", path, "--domain", std::to_string(VDR_TEST_DOMAIN + 2)},
               dir_ + "/" + name + ".log");
  };
  {
    const std::string yaml =
        read_text(std::string(VDR_SOURCE_DIR) + "/deploy/deployments/grasp.yaml");
    const auto [code, log] = replay_of("not.mcap", {yaml.begin(), yaml.end()});
    EXPECT_EQ(code, 1);
    EXPECT_NE(log.find("is not an MCAP file"), std::string::npos) << log;
  }
  {
    const auto [code, log] =
        replay_of("cut.mcap", {bytes.begin(), bytes.begin() + bytes.size() * 2 / 3});
    EXPECT_EQ(code, 1);
    EXPECT_NE(log.find("is truncated"), std::string::npos) << log;
  }
  {
    // A byte of the first chunk's compressed records.
    auto bad = bytes;
    bad[bytes.size() / 4] ^= 0x10;
    const auto [code, log] = replay_of("crc.mcap", bad);
    EXPECT_EQ(code, 1);
    EXPECT_TRUE(log.find("bad Chunk CRC") != std::string::npos ||
                log.find("does not decompress") != std::string::npos ||
                log.find("bad data section CRC") != std::string::npos)
        << log;
    EXPECT_EQ(log.find("publishing"), std::string::npos) << "published from a corrupt file\n"
                                                         << log;
  }
}

}  // namespace
}  // namespace vdr
