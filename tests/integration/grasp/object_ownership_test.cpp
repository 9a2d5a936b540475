// ObjectState has one owner: the grasp service. The topic is reliable,
// transient local and EXCLUSIVE ownership (deploy/qos/vdr_profiles.xml,
// state class, the grasp service's strength 10). Three processes: the real
// vdr-grasp, a rival writer (object-state-rival) that writes the same object
// at another pose with a strength of its own, and this test's reader.
//
// - A reader that joins after the grasp service wrote the object's initial
//   state gets that state (transient local).
// - A weaker rival (strength 5) writing 200 samples, matched and acknowledged
//   by the reader, gets none of them through while the grasp service lives.
// - A stronger rival (strength 20) does get through: the control that shows
//   the reader would see a rival's samples if ownership did not stop them.
//   The grasp service sees them too, and warns that a writer outranks it.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/grasp.h>

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vdr {
namespace {

using namespace std::chrono_literals;

const std::string kDeploy = std::string(VDR_SOURCE_DIR) + "/deploy";

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The system's profiles plus "ObjectState.state.writer": the state writer
// profile with ownership strength `strength` (the topic-specific profile is
// looked up before the class's, docs/qos.md).
std::string write_profiles_with_strength(const std::string& dir, int strength) {
  const std::string base_file = dds::default_profiles_file();
  std::string xml = read_file(base_file);
  const std::string open = "<data_writer profile_name=\"state.writer\">";
  const auto begin = xml.find(open);
  const auto end = xml.find("</data_writer>", begin);
  if (begin == std::string::npos || end == std::string::npos) {
    ADD_FAILURE() << base_file << ": no state.writer profile";
    return {};
  }
  std::string profile = xml.substr(begin, end + std::string("</data_writer>").size() - begin);
  profile.replace(0, open.size(), "<data_writer profile_name=\"ObjectState.state.writer\">");
  const std::regex strength_value("<ownershipStrength><value>[0-9]+</value></ownershipStrength>");
  EXPECT_TRUE(std::regex_search(profile, strength_value)) << base_file
                                                          << ": state.writer has no "
                                                             "ownershipStrength";
  profile = std::regex_replace(
      profile, strength_value,
      "<ownershipStrength><value>" + std::to_string(strength) + "</value></ownershipStrength>");
  xml.insert(xml.find("</profiles>"), profile + "\n");
  const std::string path = dir + "/profiles_strength_" + std::to_string(strength) + ".xml";
  std::ofstream(path) << xml;
  return path;
}

struct Received {
  std::string source_id;
  double x_m;
};

class ObjectOwnershipTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir("vdr-ownership"); }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  // Runs a rival to its end; returns how many samples it wrote, after checking
  // that it matched the test's reader (so its samples were offered to it).
  int run_rival(int strength, const std::string& source_id, double x_m) {
    const std::string log = dir_ + "/rival_" + std::to_string(strength) + ".log";
    test::Process rival(
        {std::string(VDR_BIN_DIR) + "/object-state-rival", "--domain", std::to_string(kDomain),
         "--qos-file", write_profiles_with_strength(dir_, strength), "--source-id", source_id,
         "--x", std::to_string(x_m), "--rate", "100", "--duration", "2"},
        log);
    const auto code = rival.wait(30s);
    EXPECT_EQ(code, std::optional<int>(0)) << rival.log();
    std::smatch m;
    const std::string text = rival.log();
    const std::regex line("rival: wrote=([0-9]+) matched=([0-9]+)");
    if (!std::regex_search(text, m, line)) {
      ADD_FAILURE() << "rival printed no summary:\n" << text;
      return 0;
    }
    EXPECT_GE(std::stoi(m[2]), 1) << "the rival matched no reader:\n" << text;
    return std::stoi(m[1]);
  }

  static constexpr int kDomain = VDR_TEST_DOMAIN;
  std::string dir_;
};

TEST_F(ObjectOwnershipTest, OnlyTheGraspServiceOwnsTheObjectState) {
  test::Process grasp(
      {std::string(VDR_BIN_DIR) + "/vdr-grasp", "--scene",
       kDeploy + "/scenes/cylinder_on_table.yaml", "--models-dir", kDeploy + "/models", "--config",
       kDeploy + "/config/grasp.yaml", "--domain", std::to_string(kDomain)},
      dir_ + "/grasp.log");
  // The service logs this line after writing the object's initial state.
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (grasp.log().find("object 'cylinder' at world") == std::string::npos) {
    ASSERT_TRUE(grasp.running()) << grasp.log();
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "vdr-grasp did not start\n"
                                                          << grasp.log();
    std::this_thread::sleep_for(50ms);
  }

  dds::ParticipantConfig config;
  config.domain_id = kDomain;
  config.name = "ownership-test";
  dds::Participant participant(config);
  std::mutex mutex;
  std::vector<Received> received;
  dds::Reader<msg::ObjectState> reader(
      participant, topics::kObjectState, dds::QosClass::kState,
      [&](const msg::ObjectState& s, const dds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        received.push_back({s.source_id().to_string(), s.T_world_object().position_m().x()});
      });
  auto count_from = [&](const std::string& source) {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const auto& r : received) n += r.source_id == source ? 1 : 0;
    return n;
  };

  // Late joiner: the initial state written before this reader existed.
  const auto late_deadline = std::chrono::steady_clock::now() + 10s;
  while (count_from("grasp") == 0 && std::chrono::steady_clock::now() < late_deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(count_from("grasp"), 1) << "a late-joining reader did not get the current state";
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_NEAR(received.front().x_m, 0.0, 1e-12) << "not the scene's start pose";
  }

  const int weak_written = run_rival(5, "weak-rival", 1.0);
  EXPECT_EQ(weak_written, 200);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(count_from("weak-rival"), 0)
      << "samples of a weaker second writer reached the reader while the owner lives";
  EXPECT_EQ(grasp.log().find("outranks this service's"), std::string::npos)
      << "a weaker writer reported as outranking the owner:\n"
      << grasp.log();

  const int strong_written = run_rival(20, "strong-rival", 2.0);
  EXPECT_EQ(strong_written, 200);
  std::this_thread::sleep_for(300ms);
  EXPECT_GT(count_from("strong-rival"), 0)
      << "control failed: a stronger writer's samples did not reach the reader either";
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& r : received) {
      if (r.source_id == "strong-rival") {
        EXPECT_DOUBLE_EQ(r.x_m, 2.0);
      }
    }
  }
  EXPECT_EQ(count_from("grasp"), 1);
  // Ownership cannot refuse a stronger writer: the owner says so, naming it.
  const std::string log = grasp.log();
  EXPECT_NE(log.find("warning: ObjectState of 'cylinder' from another writer"), std::string::npos)
      << log;
  EXPECT_NE(log.find("source_id 'strong-rival', parent 'world') outranks this service's"),
            std::string::npos)
      << log;

  grasp.signal(SIGTERM);
  EXPECT_EQ(grasp.wait(20s), std::optional<int>(0)) << grasp.log();
  // Every sample of the stronger rival that reached the owner's reader is counted.
  std::smatch m;
  const std::string final_log = grasp.log();
  ASSERT_TRUE(std::regex_search(final_log, m, std::regex("overridden=([0-9]+)"))) << final_log;
  EXPECT_GT(std::stoi(m[1]), 0);
  EXPECT_LE(std::stoi(m[1]), strong_written);
}

}  // namespace
}  // namespace vdr
