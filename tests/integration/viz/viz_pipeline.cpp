#include "viz_pipeline.hpp"

#include <vdr/launcher/deployment.hpp>
#include <vdr/topics/topics.hpp>

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace vdr::test {
namespace {

using namespace std::chrono_literals;

const std::string kDeployment = std::string(VDR_SOURCE_DIR) + "/deploy/deployments/viz.yaml";

// YAML single-quoted scalar.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void replace_value(launcher::ServiceSpec& s, const std::string& option, const std::string& value) {
  for (std::size_t i = 0; i + 1 < s.args.size(); ++i) {
    if (s.args[i].text == option) {
      s.args[i + 1].text = value;
      return;
    }
  }
  ADD_FAILURE() << kDeployment << ": service " << s.name << " has no " << option;
}

// deploy/deployments/viz.yaml for the test: vdr-viz on any free port; the
// glove waits for the test's HandCommand reader as well, and neither is
// critical nor ends the deployment (the test stops it once every stage has
// handled the last sample).
void write_deployment(int domain, const std::vector<std::string>& extra_viz_args,
                      const std::string& path) {
  launcher::DeploymentSpec spec = launcher::parse_deployment_file(kDeployment);
  std::set<std::string> names;
  for (auto& s : spec.services) {
    names.insert(s.name);
    if (s.name == "glove") {
      replace_value(s, "--wait-readers", "3");
      s.critical = false;
      s.exit_ends_deployment = false;
    }
    if (s.name == "viz") {
      replace_value(s, "--port", "0");
      s.args.push_back({"--report-period", ""});
      s.args.push_back({"1", ""});
      for (const auto& a : extra_viz_args) s.args.push_back({a, ""});
    }
  }
  EXPECT_EQ(names,
            (std::set<std::string>{"viz", "glove", "kinematics", "collision", "force", "grasp"}));
  std::ofstream f(path);
  f << "name: " << spec.name << "-test\ndomain: " << domain << "\nservices:\n";
  for (const auto& s : spec.services) {
    f << "  - name: " << s.name << "\n    program: " << quoted(s.program.text) << "\n    args: [";
    for (std::size_t i = 0; i < s.args.size(); ++i) f << (i ? ", " : "") << quoted(s.args[i].text);
    f << "]\n    critical: " << (s.critical ? "true" : "false")
      << "\n    exit_ends_deployment: " << (s.exit_ends_deployment ? "true" : "false") << "\n";
    if (s.segment) f << "    segment: " << link::to_string(*s.segment) << "\n";
  }
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string check_complete(const std::vector<std::uint64_t>& sequences, std::uint64_t published) {
  if (sequences.size() != published) {
    return std::to_string(sequences.size()) + " samples for " + std::to_string(published) +
           " published";
  }
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    if (sequences[i] != i + 1) {
      return "sequence " + std::to_string(sequences[i]) + " at position " + std::to_string(i);
    }
  }
  return "";
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

VizPipeline::VizPipeline(int domain, const std::string& name,
                         std::vector<std::string> extra_viz_args)
    : domain_(domain) {
  shm_before_ = fastdds_shm_entries();
  dir_ = make_temp_dir(name);
  write_deployment(domain, extra_viz_args, dir_ + "/viz.yaml");
}

VizPipeline::~VizPipeline() {
  commands_.reset();
  if (launcher_ && launcher_->running()) {
    launcher_->signal(SIGTERM);
    launcher_->wait(20s);
  }
  if (!dir_.empty() && !::testing::Test::HasFailure()) std::filesystem::remove_all(dir_);
}

std::string VizPipeline::log(const std::string& service) const {
  return read_text_file(dir_ + "/run/" + service + ".log");
}

void VizPipeline::start() {
  dds::ParticipantConfig config;
  config.domain_id = domain_;
  config.name = "viz-test";
  participant_ = std::make_unique<dds::Participant>(config);
  // ObjectState (keep last 1) on a participant of its own, so that its
  // callbacks never wait behind the bulky lockstep topics.
  dds::ParticipantConfig state_config = config;
  state_config.name = "viz-test-state";
  state_participant_ = std::make_unique<dds::Participant>(state_config);
  using dds::QosClass;
  using dds::SampleInfo;
  PipelineRecording& rec = rec_;
  hand_ = std::make_unique<dds::Reader<msg::HandState>>(
      *participant_, topics::kHandState, QosClass::kLockstep,
      [&rec](const msg::HandState& s, const SampleInfo& i) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.hand_states[s.header().source_stamp_ns()] = s;
        rec.hand_sequences.push_back(s.header().sequence_number());
        rec.hand_latency_ms.push_back(
            static_cast<double>(i.reception_stamp_ns -
                                static_cast<std::int64_t>(s.header().source_stamp_ns())) *
            1e-6);
      });
  contacts_ = std::make_unique<dds::Reader<msg::ContactSet>>(
      *participant_, topics::kContactSet, QosClass::kLockstep,
      [&rec](const msg::ContactSet& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.contact_sequences.push_back(s.header().sequence_number());
      });
  forces_ = std::make_unique<dds::Reader<msg::ContactForces>>(
      *participant_, topics::kContactForces, QosClass::kLockstep,
      [&rec](const msg::ContactForces& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.force_sequences.push_back(s.header().sequence_number());
      });
  statuses_ = std::make_unique<dds::Reader<msg::GraspStatus>>(
      *participant_, topics::kGraspStatus, QosClass::kLockstep,
      [&rec](const msg::GraspStatus& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.status_sequences.push_back(s.header().sequence_number());
        rec.statuses_by_sequence[s.header().sequence_number()] = s;
      });
  objects_ = std::make_unique<dds::Reader<msg::ObjectState>>(
      *state_participant_, topics::kObjectState, QosClass::kState,
      [&rec](const msg::ObjectState& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.objects[s.header().source_stamp_ns()] = s;
      });

  launcher_ = std::make_unique<Process>(
      std::vector<std::string>{VDR_LAUNCH, "run", dir_ + "/viz.yaml", "--bin-dir", VDR_BIN_DIR,
                               "--run-dir", dir_ + "/run", "--timeout", "150"},
      dir_ + "/launcher.log");
  ASSERT_TRUE(hand_->wait_for_writers(1, 30s)) << "kinematics did not come up\n"
                                               << launcher_->log();
  ASSERT_TRUE(contacts_->wait_for_writers(1, 30s)) << "collision did not come up\n"
                                                   << launcher_->log();
  ASSERT_TRUE(forces_->wait_for_writers(1, 30s)) << "force did not come up\n" << launcher_->log();
  ASSERT_TRUE(statuses_->wait_for_writers(1, 30s)) << "grasp did not come up\n" << launcher_->log();
  ASSERT_TRUE(objects_->wait_for_writers(1, 30s)) << launcher_->log();
  // vdr-viz prints its port once its readers and its server are up.
  const std::regex port_line(R"(viewer at http://127\.0\.0\.1:([0-9]+)/)");
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  std::smatch m;
  std::string viz_log;
  while (std::chrono::steady_clock::now() < deadline) {
    viz_log = log("viz");
    if (std::regex_search(viz_log, m, port_line)) break;
    ASSERT_TRUE(launcher_->running()) << "the deployment ended early:\n" << launcher_->log();
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(std::regex_search(viz_log, m, port_line)) << "no port from vdr-viz:\n" << viz_log;
  viz_port_ = static_cast<std::uint16_t>(std::stoi(m[1]));
}

void VizPipeline::release_glove() {
  commands_ = std::make_unique<dds::Reader<msg::HandCommand>>(*participant_, topics::kHandCommand,
                                                              dds::QosClass::kLockstep);
}

void VizPipeline::finish() {
  ASSERT_NO_FATAL_FAILURE(wait_until_done());
  stop();
}

void VizPipeline::wait_until_done() {
  ASSERT_TRUE(launcher_) << "not started";
  const std::regex summary("summary: published=([0-9]+) skipped_ticks=([0-9]+)");
  const auto glove_deadline = std::chrono::steady_clock::now() + 60s;
  std::smatch m;
  std::string glove_log;
  while (std::chrono::steady_clock::now() < glove_deadline) {
    glove_log = log("glove");
    if (std::regex_search(glove_log, m, summary)) break;
    ASSERT_TRUE(launcher_->running()) << "the deployment ended early:\n" << launcher_->log();
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(std::regex_search(glove_log, m, summary)) << "no glove summary:\n" << glove_log;
  published_ = std::stoull(m[1]);
  const auto stages_deadline = std::chrono::steady_clock::now() + 30s;
  while (rec_.statuses() < published_ && std::chrono::steady_clock::now() < stages_deadline) {
    std::this_thread::sleep_for(50ms);
  }
}

void VizPipeline::stop() {
  ASSERT_TRUE(launcher_) << "not started";
  launcher_->signal(SIGTERM);
  const auto status = launcher_->wait(30s);
  ASSERT_TRUE(status.has_value()) << "launcher did not stop:\n" << launcher_->log();
  EXPECT_EQ(*status, 0) << launcher_->log();
  for (const std::string s : {"glove", "kinematics", "collision", "force", "grasp", "viz"}) {
    EXPECT_NE(log(s).find("summary:"), std::string::npos) << s << ":\n" << log(s);
  }
  commands_.reset();
  objects_.reset();
  statuses_.reset();
  forces_.reset();
  contacts_.reset();
  hand_.reset();
  state_participant_.reset();
  participant_.reset();
  EXPECT_EQ(fastdds_shm_entries(), shm_before_);
}

}  // namespace vdr::test
