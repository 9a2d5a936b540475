// The live UDP source of vdr-glove as a process: malformed datagrams are
// rejected and counted, never published, and the service keeps running.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/glove/calibration.hpp>
#include <vdr/glove/datagram.hpp>
#include <vdr/glove/glove_model.hpp>
#include <vdr/glove/mapping.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>

namespace vdr {
namespace {

using namespace std::chrono_literals;

const std::string kCalibration = std::string(VDR_SOURCE_DIR) + "/deploy/glove/calibration.yaml";
const std::string kMapping = std::string(VDR_SOURCE_DIR) + "/deploy/glove/mapping.yaml";

class Sender {
 public:
  explicit Sender(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    addr_.sin_family = AF_INET;
    addr_.sin_port = htons(static_cast<std::uint16_t>(port));
    addr_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~Sender() { ::close(fd_); }
  void send(const std::vector<std::uint8_t>& bytes) {
    ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&addr_),
             sizeof(addr_));
  }

 private:
  int fd_;
  sockaddr_in addr_{};
};

// The joint targets the service must publish for `raw`.
std::vector<glove::JointValue> expected_joints(const glove::GloveModel& model,
                                               const std::vector<float>& raw) {
  std::vector<double> values(raw.begin(), raw.end());
  std::vector<glove::JointValue> joints;
  model.to_joints(values, joints);
  return joints;
}

// Waits for a HandCommand whose joints equal `expected`.
bool wait_for_command(dds::Reader<msg::HandCommand>& reader,
                      const std::vector<glove::JointValue>& expected) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  msg::HandCommand c;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!reader.take(c, nullptr, 100ms)) continue;
    if (c.joints().size() != expected.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      same = same && c.joints()[i].joint() == expected[i].joint &&
             std::abs(c.joints()[i].position_rad() - expected[i].position_rad) < 1e-6;
    }
    if (same) return true;
  }
  return false;
}

TEST(GloveUdp, MalformedDatagramsAreRejectedCountedAndTheServiceKeepsRunning) {
  const glove::GloveModel model(glove::Calibration::from_yaml_file(kCalibration),
                                glove::Mapping::from_yaml_file(kMapping));
  const auto& channels = model.calibration().channels();
  const std::string dir = test::make_temp_dir("vdr-glove-udp-test");
  const int port = test::free_udp_port();
  test::Process glove({VDR_GLOVE, "--source", "udp", "--udp-port", std::to_string(port),
                       "--calibration", kCalibration, "--mapping", kMapping, "--qos", "lockstep",
                       "--domain", std::to_string(VDR_TEST_DOMAIN), "--report-period", "0"},
                      dir + "/glove.log");

  dds::ParticipantConfig config;
  config.domain_id = VDR_TEST_DOMAIN;
  dds::Participant participant(config);
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand,
                                         dds::QosClass::kLockstep);
  ASSERT_TRUE(commands.wait_for_writers(1, 20s)) << glove.log();

  Sender sender(port);
  glove::Datagram d;
  std::uint32_t seq = 0;
  auto valid = [&](double fraction) {
    d.sequence = ++seq;
    d.device_timestamp_us = seq * 10'000ULL;
    d.raw.clear();
    for (const auto& ch : channels) {
      d.raw.push_back(static_cast<float>(ch.raw_min + fraction * (ch.raw_max - ch.raw_min)));
    }
    return glove::encode_datagram(d);
  };

  sender.send(valid(0.25));
  ASSERT_TRUE(wait_for_command(commands, expected_joints(model, d.raw))) << glove.log();

  // Five kinds of garbage, each a distinct rejection reason.
  sender.send({0x01, 0x02, 0x03});  // too short
  auto bad_magic = valid(0.5);
  bad_magic[0] = 'X';
  sender.send(bad_magic);  // bad magic
  glove::Datagram wrong_count = d;
  wrong_count.sequence = ++seq;
  wrong_count.raw.push_back(0.0f);
  sender.send(glove::encode_datagram(wrong_count));  // wrong channel count
  glove::Datagram nan = d;
  nan.sequence = ++seq;
  nan.raw[0] = std::numeric_limits<float>::quiet_NaN();
  sender.send(glove::encode_datagram(nan));  // not a number
  glove::Datagram out = d;
  out.sequence = ++seq;
  out.raw[0] = static_cast<float>(channels[0].raw_max + 1000.0);
  sender.send(glove::encode_datagram(out));  // out of calibrated range

  // Still running, and a good datagram after the garbage is published.
  sender.send(valid(0.75));
  ASSERT_TRUE(wait_for_command(commands, expected_joints(model, d.raw))) << glove.log();
  ASSERT_TRUE(glove.running()) << glove.log();

  glove.signal(SIGTERM);
  const auto status = glove.wait(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 0) << glove.log();
  const std::string log = glove.log();
  EXPECT_NE(log.find("rejected=5 "), std::string::npos) << log;
  for (const char* reason :
       {"too_short", "bad_magic", "wrong_channel_count", "not_a_number", "out_of_range"}) {
    EXPECT_NE(log.find(reason), std::string::npos) << reason << "\n" << log;
  }
}

}  // namespace
}  // namespace vdr

namespace vdr {
namespace {

// --hand: the description's mapping is the default, and a mapping for another
// hand stops the glove at start, naming the joint and both files, instead of
// publishing commands vdr-kinematics refuses one by one.
TEST(GloveHand, TheHandsMappingIsTheDefaultAndAMappingForAnotherHandStopsAtStart) {
  const std::string dir = test::make_temp_dir("vdr-glove-hand-test");
  const std::string hand = std::string(VDR_SOURCE_DIR) + "/deploy/models/vdr_hand.urdf";
  const int port = test::free_udp_port();
  {
    test::Process glove({VDR_GLOVE, "--source", "udp", "--udp-port", std::to_string(port),
                         "--calibration", kCalibration, "--hand", hand, "--duration", "0.2",
                         "--domain", std::to_string(VDR_TEST_DOMAIN), "--report-period", "0"},
                        dir + "/own.log");
    ASSERT_EQ(glove.wait(20s), 0) << glove.log();
    EXPECT_NE(glove.log().find("mapping " + kMapping + " (glove_mapping of "), std::string::npos)
        << glove.log();
  }
  // A gripper with one joint: the example glove's mapping is for another hand.
  const std::string gripper = dir + "/gripper.urdf";
  std::ofstream(gripper) << R"(<robot name="gripper"><link name="base"/>
    <joint name="close" type="revolute"><parent link="base"/><child link="jaw"/><axis xyz="0 0 1"/>
      <limit lower="0" upper="1" effort="1" velocity="1"/></joint><link name="jaw"/></robot>)";
  {
    test::Process glove({VDR_GLOVE, "--source", "udp", "--udp-port", std::to_string(port),
                         "--calibration", kCalibration, "--mapping", kMapping, "--hand", gripper,
                         "--domain", std::to_string(VDR_TEST_DOMAIN)},
                        dir + "/other.log");
    ASSERT_EQ(glove.wait(20s), 1) << glove.log();
    EXPECT_NE(
        glove.log().find(kMapping + ": joint 'thumb_cmc_abduction' is not a joint of " + gripper),
        std::string::npos)
        << glove.log();
  }
  {
    // No description beside the gripper and no --mapping: nothing to map with.
    test::Process glove({VDR_GLOVE, "--source", "udp", "--calibration", kCalibration, "--hand",
                         gripper, "--domain", std::to_string(VDR_TEST_DOMAIN)},
                        dir + "/none.log");
    ASSERT_EQ(glove.wait(20s), 1) << glove.log();
    EXPECT_NE(glove.log().find("--source udp needs --mapping FILE: the hand " + gripper +
                               " has no description"),
              std::string::npos)
        << glove.log();
  }
}

}  // namespace
}  // namespace vdr
