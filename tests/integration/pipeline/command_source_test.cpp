// One commanding source, with real processes: vdr-glove (scripted) and
// vdr-kinematics, and a rogue HandCommand writer in this test's participant
// that claims to be the glove (source_id "glove"), sends no joints, puts the
// wrist 5 m away and numbers every other sample 1. It used to be interleaved
// with the glove's commands and drop the cylinder. Kinematics' HandStates must
// follow the glove only, every glove command in order; once the glove has
// ended and been silent for --source-timeout, the other writer is followed.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/hand.h>

#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;

const std::string kBin = VDR_BIN_DIR;
const std::string kModel = std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf";
const std::string kScenario = std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml";
// The rogue's source stamp: 1 s after the epoch, which no glove sample has.
constexpr std::uint64_t kRogueStampNs = 1'000'000'000ULL;
constexpr double kRogueWristM = 5.0;

msg::HandCommand rogue_command(std::uint64_t sequence) {
  msg::HandCommand c;
  c.source_id("glove");
  c.header().sequence_number(sequence);
  c.header().source_stamp_ns(kRogueStampNs);
  c.T_world_wrist().position_m().x(kRogueWristM);
  c.T_world_wrist().position_m().y(kRogueWristM);
  c.T_world_wrist().position_m().z(kRogueWristM);
  c.T_world_wrist().orientation().w(1.0);
  return c;
}

TEST(CommandSource, KinematicsFollowsTheGloveOnlyWhileItIsAlive) {
  const std::string dir = test::make_temp_dir("vdr-command-source-test");
  const std::string domain = std::to_string(VDR_TEST_DOMAIN);

  dds::ParticipantConfig config;
  config.domain_id = VDR_TEST_DOMAIN;
  config.name = "command-source-test";
  dds::Participant participant(config);
  std::mutex mutex;
  std::vector<msg::HandState> states;  // guarded by mutex
  dds::Reader<msg::HandState> state_reader(participant, topics::kHandState,
                                           dds::QosClass::kLockstep,
                                           [&](const msg::HandState& s, const dds::SampleInfo&) {
                                             std::lock_guard<std::mutex> lock(mutex);
                                             states.push_back(s);
                                           });
  const auto state_count = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return states.size();
  };
  dds::Writer<msg::HandCommand> rogue(participant, topics::kHandCommand, dds::QosClass::kLockstep);

  test::Process kinematics({kBin + "/vdr-kinematics", "--model", kModel, "--qos", "lockstep",
                            "--domain", domain, "--source-timeout", "2"},
                           dir + "/kinematics.log");
  ASSERT_TRUE(state_reader.wait_for_writers(1, 20s)) << kinematics.log();
  ASSERT_TRUE(rogue.wait_for_readers(1, 20s)) << kinematics.log();
  test::Process glove({kBin + "/vdr-glove", "--source", "scenario", "--scenario", kScenario,
                       "--qos", "lockstep", "--domain", domain, "--rate", "100", "--duration", "3",
                       "--wait-readers", "1", "--wait-timeout", "20"},
                      dir + "/glove.log");

  // The glove is followed from its first command on; then the rogue joins.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (state_count() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(state_count(), 0U) << glove.log() << kinematics.log();
  std::uint64_t rogue_written = 0;
  for (std::uint64_t i = 0; glove.running() && std::chrono::steady_clock::now() < deadline; ++i) {
    rogue.write(rogue_command(i % 2 == 0 ? 1 : 1000 + i));
    ++rogue_written;
    std::this_thread::sleep_for(5ms);
  }
  const auto glove_status = glove.wait(20s);
  ASSERT_TRUE(glove_status.has_value()) << glove.log();
  ASSERT_EQ(*glove_status, 0) << glove.log();
  const std::size_t during_glove = state_count();
  ASSERT_GT(rogue_written, 100U) << "the rogue wrote too little while the glove ran";

  // The glove is gone: after 2 s of its silence the rogue is followed.
  for (std::uint64_t i = 1; i <= 500; ++i) {
    rogue.write(rogue_command(i));
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(500ms);
  kinematics.signal(SIGINT);
  const auto kinematics_status = kinematics.wait(20s);
  ASSERT_TRUE(kinematics_status.has_value()) << kinematics.log();
  EXPECT_EQ(*kinematics_status, 0) << kinematics.log();

  const std::string glove_log = glove.log();
  const std::string published = test::summary_value(glove_log, "published");
  ASSERT_FALSE(published.empty()) << glove_log;
  std::lock_guard<std::mutex> lock(mutex);
  std::uint64_t glove_states = 0, rogue_states = 0;
  std::size_t first_rogue = states.size();
  for (std::size_t i = 0; i < states.size(); ++i) {
    const msg::HandState& s = states[i];
    if (s.header().source_stamp_ns() == kRogueStampNs) {
      ++rogue_states;
      first_rogue = std::min(first_rogue, i);
      continue;
    }
    ++glove_states;
    ASSERT_EQ(first_rogue, states.size()) << "a glove HandState after the rogue's, at " << i;
    ASSERT_EQ(s.header().sequence_number(), glove_states) << "gap or reorder at " << i;
    ASSERT_FALSE(s.links().empty());
    const auto& p = s.links()[0].T_world_link().position_m();
    ASSERT_LT(std::sqrt(p.x() * p.x() + p.y() * p.y() + p.z() * p.z()), 2.0)
        << "a HandState at the rogue's wrist while the glove ran, at " << i;
  }
  EXPECT_EQ(std::to_string(glove_states), published) << "every glove command, and only those";
  EXPECT_GE(first_rogue, during_glove) << "the rogue was followed while the glove ran";
  EXPECT_GT(rogue_states, 0U) << "the rogue was never followed, even after the glove's silence";

  const std::string kinematics_log = kinematics.log();
  EXPECT_NE(test::summary_value(kinematics_log, "other_writers"), "0") << kinematics_log;
  EXPECT_FALSE(test::summary_value(kinematics_log, "other_writers").empty()) << kinematics_log;
  EXPECT_EQ(test::summary_value(kinematics_log, "writers_followed"), "2") << kinematics_log;
  EXPECT_NE(kinematics_log.find("is not the one followed"), std::string::npos) << kinematics_log;
  std::cout << "glove HandStates " << glove_states << " (published " << published
            << "), rogue commands while the glove ran " << rogue_written
            << ", rogue HandStates after the take-over " << rogue_states << "\n"
            << "kinematics: "
            << kinematics_log.substr(kinematics_log.rfind("summary:") == std::string::npos
                                         ? 0
                                         : kinematics_log.rfind("summary:"))
            << "\n";
}

}  // namespace
}  // namespace vdr
