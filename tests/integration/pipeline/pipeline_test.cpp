// glove (scripted scenario) and kinematics as separate processes, started by
// the launcher on a domain private to this test. Under the lockstep profile
// every command must arrive, in order, and every HandState must equal forward
// kinematics of its command.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/hand.h>

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace vdr {
namespace {

using namespace std::chrono_literals;

const std::string kModel = std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf";
const std::string kScenario = std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml";

Eigen::Isometry3d pose(const msg::Pose& p) {
  const Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                             p.orientation().z());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position_m().x(), p.position_m().y(), p.position_m().z());
  return T;
}

template <class T>
std::vector<T> drain(dds::Reader<T>& reader, std::size_t expected, std::chrono::seconds timeout) {
  std::vector<T> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  T sample;
  while (out.size() < expected && std::chrono::steady_clock::now() < deadline) {
    if (reader.take(sample, nullptr, 200ms)) out.push_back(sample);
  }
  // Anything beyond the expected count is a defect too: collect it.
  while (reader.take(sample, nullptr, 300ms)) out.push_back(sample);
  return out;
}

TEST(Pipeline, EveryCommandArrivesInOrderAndHandStateEqualsForwardKinematics) {
  const auto shm_before = test::fastdds_shm_entries();
  const std::string dir = test::make_temp_dir("vdr-pipeline-test");
  const std::string deployment = dir + "/pipeline.yaml";
  constexpr double kRateHz = 100.0;
  constexpr double kDurationS = 3.0;
  const std::size_t expected = static_cast<std::size_t>(kDurationS * kRateHz) + 1;
  {
    std::ofstream f(deployment);
    f << "name: pipeline-test\n"
         "domain: "
      << VDR_TEST_DOMAIN
      << "\n"
         "services:\n"
         "  - name: kinematics\n"
         "    program: vdr-kinematics\n"
         "    args: [--model, "
      << kModel
      << ", --qos, lockstep]\n"
         "  - name: glove\n"
         "    program: vdr-glove\n"
         "    args: [--source, scenario, --scenario, "
      << kScenario
      << ", --qos, lockstep,\n"
         "           --rate, '"
      << kRateHz << "', --duration, '" << kDurationS
      << "',\n"
         "           --wait-readers, '2', --wait-timeout, '20']\n"
         "    exit_ends_deployment: true\n";
  }

  dds::ParticipantConfig config;
  config.domain_id = VDR_TEST_DOMAIN;
  config.name = "pipeline-test";
  dds::Participant participant(config);
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand,
                                         dds::QosClass::kLockstep);
  dds::Reader<msg::HandState> states(participant, topics::kHandState, dds::QosClass::kLockstep);

  test::Process launcher(
      {VDR_LAUNCH, "run", deployment, "--bin-dir", VDR_BIN_DIR, "--run-dir", dir + "/run"},
      dir + "/launcher.log");
  const auto status = launcher.wait(90s);
  ASSERT_TRUE(status.has_value()) << "launcher did not finish:\n" << launcher.log();
  ASSERT_EQ(*status, 0) << launcher.log();

  // A tick the glove could not serve on time is skipped, not made up, so the
  // number published (from its summary) is the number every stage must deliver.
  std::ifstream glove_log(dir + "/run/glove.log"), kin_log(dir + "/run/kinematics.log");
  std::stringstream g, k;
  g << glove_log.rdbuf();
  k << kin_log.rdbuf();
  const std::regex published_re("summary: published=([0-9]+) skipped_ticks=([0-9]+)");
  std::smatch m;
  const std::string glove_text = g.str();
  ASSERT_TRUE(std::regex_search(glove_text, m, published_re)) << glove_text;
  const std::size_t published = std::stoul(m[1]);
  const std::size_t skipped = std::stoul(m[2]);
  EXPECT_EQ(published + skipped, expected) << glove_text;
  // Not vacuous: most ticks were served even on a loaded machine.
  ASSERT_GE(published, expected / 2) << "the glove skipped most of its ticks:\n" << glove_text;

  const auto got_commands = drain(commands, published, 20s);
  const auto got_states = drain(states, published, 20s);
  ASSERT_EQ(got_commands.size(), published);
  ASSERT_EQ(got_states.size(), published);
  for (std::size_t i = 0; i < published; ++i) {
    ASSERT_EQ(got_commands[i].header().sequence_number(), i + 1) << "gap or reorder at " << i;
    ASSERT_EQ(got_states[i].header().sequence_number(), i + 1) << "gap or reorder at " << i;
    ASSERT_EQ(got_states[i].header().source_stamp_ns(), got_commands[i].header().source_stamp_ns());
    ASSERT_GE(got_states[i].header().stages().kinematics_ns(),
              got_states[i].header().stages().glove_ns());
  }

  // Independent check: forward kinematics of each command, clamped into the limits.
  const model::Model hand = model::Model::from_urdf_file(kModel);
  kinematics::Workspace ws(hand);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
  hand.clamp(q);
  double worst_m = 0.0;
  std::size_t tips_checked = 0;
  for (std::size_t i = 0; i < published; ++i) {
    const auto& cmd = got_commands[i];
    for (const auto& j : cmd.joints()) {
      const auto& joint = hand.joint(j.joint().to_string());
      ASSERT_GE(joint.q_index, 0) << joint.name;
      q[joint.q_index] = j.position_rad();
    }
    Eigen::VectorXd qc = q;
    hand.clamp(qc);
    kinematics::forward_kinematics(hand, pose(cmd.T_world_wrist()), qc, ws);
    const auto& links = got_states[i].links();
    ASSERT_EQ(links.size(), hand.links().size());
    for (const auto& l : links) {
      const auto& link = hand.link(l.link().to_string());
      const double err = (pose(l.T_world_link()).translation() -
                          ws.T_world_link[static_cast<std::size_t>(link.index)].translation())
                             .norm();
      worst_m = std::max(worst_m, err);
      if (link.name.size() > 4 && link.name.compare(link.name.size() - 4, 4, "_tip") == 0) {
        ++tips_checked;
      }
    }
  }
  EXPECT_LE(worst_m, 1e-9);
  EXPECT_EQ(tips_checked, 5 * published);
  std::cout << "commands " << published << ", largest link position error " << worst_m << " m\n";

  // Both services ended cleanly and left no shared-memory segments behind.
  EXPECT_NE(k.str().find("summary: processed=" + std::to_string(published)), std::string::npos)
      << k.str();
  EXPECT_EQ(test::fastdds_shm_entries(), shm_before);
}

}  // namespace
}  // namespace vdr
