// Every verb of vdr-monitor against a live deployment: the glove replays the
// scripted cylinder grasp at 100 Hz into kinematics, both started by the
// launcher on a domain private to the test case. Each verb's output is
// checked against what the deployment really does: endpoints and QoS from the
// profiles, samples a reader of the test received, the glove's rate, the
// stage stamps, the CDR size of the samples, and a mismatch made on purpose.

#include "process.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace vdr {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

const std::string kModel = std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf";
const std::string kScenario = std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml";

// glove (stream QoS, 100 Hz, the ~13 s scenario) and kinematics, on `domain`.
class Deployment {
 public:
  explicit Deployment(int domain) : domain_(domain), dir_(test::make_temp_dir("vdr-monitor-test")) {
    const std::string path = dir_ + "/pipeline.yaml";
    std::ofstream f(path);
    f << "name: monitor-test\ndomain: " << domain
      << "\nservices:\n"
         "  - name: kinematics\n"
         "    program: vdr-kinematics\n"
         "    args: [--model, "
      << kModel
      << "]\n"
         "  - name: glove\n"
         "    program: vdr-glove\n"
         "    args: [--source, scenario, --scenario, "
      << kScenario
      << ", --rate, '100', --wait-readers, '1', --wait-timeout, '20']\n"
         "    exit_ends_deployment: true\n";
    f.close();
    launcher_ = std::make_unique<test::Process>(
        std::vector<std::string>{VDR_LAUNCH, "run", path, "--bin-dir", VDR_BIN_DIR, "--run-dir",
                                 dir_ + "/run"},
        dir_ + "/launcher.log");
  }
  ~Deployment() {
    if (launcher_->running()) launcher_->signal(SIGTERM);
    launcher_->wait(20s);
  }

  // Runs vdr-monitor with `args` and --domain; returns its exit code and output.
  std::pair<int, std::string> monitor(std::vector<std::string> args) {
    args.insert(args.begin(), VDR_MONITOR);
    args.push_back("--domain");
    args.push_back(std::to_string(domain_));
    const std::string log = dir_ + "/monitor" + std::to_string(++runs_) + ".log";
    test::Process p(args, log);
    const auto status = p.wait(60s);
    return {status.value_or(-999), p.log()};
  }

  std::string launcher_log() const { return launcher_->log(); }

 private:
  int domain_;
  std::string dir_;
  std::unique_ptr<test::Process> launcher_;
  int runs_{0};
};

// The lines of `text` that are JSON objects.
std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '{') out.push_back(json::parse(line));
  }
  return out;
}

// The JSON document in `text` (list and info print one, pretty).
json document(const std::string& text) {
  const auto start = text.find("{\n");
  const auto end = text.rfind("\n}");
  if (start == std::string::npos || end == std::string::npos) return json();
  return json::parse(text.substr(start, end + 2 - start));
}

dds::ParticipantConfig config(int domain, const std::string& name) {
  dds::ParticipantConfig c;
  c.domain_id = domain;
  c.name = name;
  return c;
}

TEST(MonitorVerbs, ListShowsEveryWriterAndReaderWithParticipantAndQos) {
  const int domain = VDR_TEST_DOMAIN_BASE + 0;
  Deployment d(domain);
  // Kinematics' reader matched the glove's writer: discovery has run.
  const auto [code, out] = d.monitor({"list", "--json", "--wait", "3"});
  ASSERT_EQ(code, 0) << out;
  const json j = document(out);
  ASSERT_TRUE(j.is_object()) << out;
  std::map<std::string, json> topics;
  for (const auto& t : j["topics"]) topics[t["name"]] = t;
  ASSERT_EQ(topics.count(topics::kHandState), 1u) << out;
  const json& hs = topics[topics::kHandState];
  EXPECT_EQ(hs["types"], json::array({"vdr::msg::HandState"}));
  ASSERT_EQ(hs["writers"].size(), 1u) << hs.dump(2);
  const json& w = hs["writers"][0];
  EXPECT_NE(w["participant"].get<std::string>().find("vdr-kinematics"), std::string::npos) << w;
  EXPECT_EQ(w["vendor"], "eProsima Fast DDS");
  // stream.writer of deploy/qos/vdr_profiles.xml.
  EXPECT_EQ(w["qos"]["reliability"], "BEST_EFFORT");
  EXPECT_EQ(w["qos"]["durability"], "VOLATILE");
  EXPECT_DOUBLE_EQ(w["qos"]["deadline_s"].get<double>(), 0.02);
  EXPECT_EQ(w["qos"]["ownership"], "SHARED");
  // HandCommand: the glove writes, kinematics reads.
  const json& hc = topics[topics::kHandCommand];
  ASSERT_EQ(hc["writers"].size(), 1u) << hc.dump(2);
  EXPECT_NE(hc["writers"][0]["participant"].get<std::string>().find("vdr-glove"),
            std::string::npos);
  ASSERT_EQ(hc["readers"].size(), 1u) << hc.dump(2);
  EXPECT_NE(hc["readers"][0]["participant"].get<std::string>().find("vdr-kinematics"),
            std::string::npos);

  // The text form names the same.
  const auto [code2, text] = d.monitor({"list"});
  ASSERT_EQ(code2, 0) << text;
  EXPECT_NE(text.find("vdr/HandState  [vdr::msg::HandState]"), std::string::npos) << text;
  EXPECT_NE(text.find("BEST_EFFORT VOLATILE deadline 0.02s"), std::string::npos) << text;
}

TEST(MonitorVerbs, EchoGivesTheSamplesAReaderReceives) {
  const int domain = VDR_TEST_DOMAIN_BASE + 1;
  std::mutex mutex;
  std::map<std::uint64_t, msg::HandCommand> got;  // by sequence number
  dds::Participant participant(config(domain, "monitor-test"));
  dds::Reader<msg::HandCommand> reader(participant, topics::kHandCommand, dds::QosClass::kMonitor,
                                       [&](const msg::HandCommand& s, const dds::SampleInfo&) {
                                         std::lock_guard<std::mutex> lock(mutex);
                                         got[s.header().sequence_number()] = s;
                                       });
  Deployment d(domain);
  // The glove starts once one reader matched (kinematics, most often): the
  // test's reader may join a few samples later. Echo only once it receives,
  // so that both see the same samples.
  const auto receiving_by = std::chrono::steady_clock::now() + 20s;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!got.empty()) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now(), receiving_by) << "the test's reader got nothing";
    std::this_thread::sleep_for(10ms);
  }
  const auto [code, out] = d.monitor({"echo", "HandCommand", "--count", "20"});
  ASSERT_EQ(code, 0) << out;
  const auto samples = json_lines(out);
  ASSERT_EQ(samples.size(), 20u) << out;
  std::this_thread::sleep_for(200ms);
  std::lock_guard<std::mutex> lock(mutex);
  std::size_t compared = 0;
  for (const auto& e : samples) {
    const auto seq = e["header"]["sequence_number"].get<std::uint64_t>();
    const auto it = got.find(seq);
    if (it == got.end()) continue;  // best effort: the test's reader may have missed it
    const auto& s = it->second;
    ++compared;
    EXPECT_EQ(e["source_id"], s.source_id().to_string());
    EXPECT_EQ(e["header"]["source_stamp_ns"].get<std::uint64_t>(), s.header().source_stamp_ns());
    EXPECT_EQ(e["header"]["stages"]["glove_ns"].get<std::uint64_t>(),
              s.header().stages().glove_ns());
    EXPECT_EQ(e["T_world_wrist"]["position_m"]["z"].get<double>(),
              s.T_world_wrist().position_m().z());
    EXPECT_EQ(e["T_world_wrist"]["orientation"]["w"].get<double>(),
              s.T_world_wrist().orientation().w());
    ASSERT_EQ(e["joints"].size(), s.joints().size());
    for (std::size_t i = 0; i < s.joints().size(); ++i) {
      EXPECT_EQ(e["joints"][i]["joint"], s.joints()[i].joint().to_string());
      EXPECT_EQ(e["joints"][i]["position_rad"].get<double>(), s.joints()[i].position_rad());
    }
    EXPECT_EQ(e["closure"].get<double>(), s.closure());
  }
  EXPECT_GE(compared, 10u) << "too few samples seen by both";

  // The filter: no sample has source_id "nobody", so nothing within 2 s (exit 1).
  const auto [code2, none] =
      d.monitor({"echo", "HandCommand", "--source-id", "nobody", "--once", "--duration", "2"});
  EXPECT_EQ(code2, 1) << none;
  EXPECT_TRUE(json_lines(none).empty()) << none;
  // YAML, filtered by the glove's source_id.
  const auto [code3, yaml] =
      d.monitor({"echo", "HandCommand", "--source-id", "glove", "--once", "--yaml"});
  EXPECT_EQ(code3, 0) << yaml;
  EXPECT_NE(yaml.find("source_id: \"glove\"\nheader:\n  sequence_number: "), std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("joints:\n  - joint: \"thumb_cmc_abduction\"\n    position_rad: "),
            std::string::npos)
      << yaml;
}

TEST(MonitorVerbs, HzReportsTheGloveRate) {
  const int domain = VDR_TEST_DOMAIN_BASE + 2;
  Deployment d(domain);
  const auto [code, out] =
      d.monitor({"hz", "HandCommand", "--count", "3", "--window", "100", "--json"});
  ASSERT_EQ(code, 0) << out;
  const auto reports = json_lines(out);
  ASSERT_EQ(reports.size(), 3u) << out;
  const json& last = reports.back();
  // 100 Hz from the glove; a wide band for a loaded machine.
  EXPECT_GT(last["rate_hz"].get<double>(), 50.0) << last;
  EXPECT_LT(last["rate_hz"].get<double>(), 150.0) << last;
  EXPECT_LE(last["period_s"]["min"].get<double>(), last["period_s"]["mean"].get<double>());
  EXPECT_GE(last["period_s"]["max"].get<double>(), last["period_s"]["mean"].get<double>());
  EXPECT_GE(last["period_s"]["std_dev"].get<double>(), 0.0);
  // The text form.
  const auto [code2, text] = d.monitor({"hz", "vdr/HandState", "--once"});
  ASSERT_EQ(code2, 0) << text;
  EXPECT_NE(text.find("average rate: "), std::string::npos) << text;
}

TEST(MonitorVerbs, DelayReportsPositiveLatencyPerHop) {
  const int domain = VDR_TEST_DOMAIN_BASE + 3;
  Deployment d(domain);
  const auto [code, out] = d.monitor({"delay", "HandState", "--count", "2", "--json"});
  ASSERT_EQ(code, 0) << out;
  const auto reports = json_lines(out);
  ASSERT_EQ(reports.size(), 2u) << out;
  const json& r = reports.back();
  EXPECT_GT(r["e2e_s"]["n"].get<std::size_t>(), 0u) << r;
  EXPECT_GT(r["e2e_s"]["mean"].get<double>(), 0.0) << r;
  ASSERT_TRUE(r["hops_s"].contains("glove -> kinematics")) << r;
  const json& hop = r["hops_s"]["glove -> kinematics"];
  EXPECT_GT(hop["mean"].get<double>(), 0.0) << r;
  EXPECT_GE(hop["min"].get<double>(), 0.0) << r;
  // The whole is at least its last hop.
  EXPECT_GE(r["e2e_s"]["mean"].get<double>(), hop["mean"].get<double>()) << r;
  EXPECT_GT(r["delivery_s"]["mean"].get<double>(), 0.0) << r;
}

TEST(MonitorVerbs, BwIsTheSerializedSizeTimesTheRate) {
  const int domain = VDR_TEST_DOMAIN_BASE + 4;
  msg::HandState sample;
  {
    dds::Participant participant(config(domain, "monitor-test"));
    dds::Reader<msg::HandState> reader(participant, topics::kHandState, dds::QosClass::kMonitor);
    Deployment d(domain);
    ASSERT_TRUE(reader.take(sample, nullptr, 30s)) << d.launcher_log();
    const auto [code, out] =
        d.monitor({"bw", "HandState", "--count", "2", "--window", "100", "--json"});
    ASSERT_EQ(code, 0) << out;
    const auto reports = json_lines(out);
    ASSERT_EQ(reports.size(), 2u) << out;
    const json& r = reports.back();
    // The size on the wire, measured here by serializing a received sample.
    eprosima::fastcdr::FastBuffer buffer;
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.serialize_encapsulation();
    sample.serialize(cdr);
    const double bytes = static_cast<double>(cdr.getSerializedDataLength());
    ASSERT_GT(bytes, 1000.0);  // 26 link poses and 22 joints with their names
    // Every HandState of the model has the same size.
    EXPECT_EQ(r["size_bytes"]["min"].get<double>(), bytes) << r;
    EXPECT_EQ(r["size_bytes"]["max"].get<double>(), bytes) << r;
    // About 100 samples a second of that size; a wide band for a loaded machine.
    EXPECT_GT(r["bytes_per_s"].get<double>(), 50.0 * bytes) << r;
    EXPECT_LT(r["bytes_per_s"].get<double>(), 150.0 * bytes) << r;
  }
}

TEST(MonitorVerbs, InfoNamesTheIncompatiblePolicy) {
  const int domain = VDR_TEST_DOMAIN_BASE + 5;
  // A reader that requests RELIABLE delivery of HandState, which kinematics
  // writes best effort: it can never match.
  dds::Participant participant(config(domain, "monitor-test-probe"));
  dds::Reader<msg::HandState> probe(participant, topics::kHandState, dds::QosClass::kLockstep);
  Deployment d(domain);
  const auto [code, out] = d.monitor({"info", "vdr/HandState", "--json", "--wait", "3"});
  ASSERT_EQ(code, 0) << out;
  const json j = document(out);
  ASSERT_TRUE(j.is_object()) << out;
  bool writer_seen = false;
  for (const auto& e : j["endpoints"]) {
    writer_seen |= e["kind"] == "writer" &&
                   e["participant"].get<std::string>().find("vdr-kinematics") != std::string::npos;
  }
  ASSERT_TRUE(writer_seen) << out;
  bool reliability = false;
  for (const auto& i : j["incompatibilities"]) {
    // Only the probe is out of line: the deployment's own endpoints match.
    EXPECT_EQ(i["reader"]["participant"], "monitor-test-probe") << i;
    if (i["policy"] == "RELIABILITY") {
      reliability = true;
      EXPECT_EQ(i["offered"], "BEST_EFFORT");
      EXPECT_EQ(i["requested"], "RELIABLE");
      EXPECT_NE(i["writer"]["participant"].get<std::string>().find("vdr-kinematics"),
                std::string::npos);
    }
  }
  EXPECT_TRUE(reliability) << out;
  // Fast DDS agrees: the probe never matched the writer that info saw.
  EXPECT_EQ(probe.stats().matched_writers, 0);

  const auto [code2, text] = d.monitor({"info", "HandState_typo", "--wait", "1"});
  EXPECT_EQ(code2, 1) << text;
  EXPECT_NE(text.find("topic 'HandState_typo': no writer or reader discovered"), std::string::npos)
      << text;
}

// The whole grasp pipeline (deploy/deployments/grasp.yaml): ObjectState,
// keyed by object, filtered by --object-id; every hop of GraspStatus.
TEST(MonitorVerbs, GraspPipelineObjectFilterAndEveryHop) {
  const int domain = VDR_TEST_DOMAIN_BASE + 7;
  const std::string dir = test::make_temp_dir("vdr-monitor-test");
  std::mutex mutex;
  std::map<std::uint64_t, msg::ObjectState> objects;  // by sequence number
  dds::Participant participant(config(domain, "monitor-test"));
  // The glove of grasp.yaml waits for a second HandCommand reader: this one.
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand,
                                         dds::QosClass::kMonitor);
  dds::Reader<msg::ObjectState> reader(participant, topics::kObjectState, dds::QosClass::kState,
                                       [&](const msg::ObjectState& s, const dds::SampleInfo&) {
                                         std::lock_guard<std::mutex> lock(mutex);
                                         objects[s.header().sequence_number()] = s;
                                       });
  test::Process launcher(
      {VDR_LAUNCH, "run", std::string(VDR_SOURCE_DIR) + "/deploy/deployments/grasp.yaml",
       "--domain", std::to_string(domain), "--bin-dir", VDR_BIN_DIR, "--run-dir", dir + "/run"},
      dir + "/launcher.log");
  auto monitor = [&](std::vector<std::string> args) {
    args.insert(args.begin(), VDR_MONITOR);
    args.push_back("--domain");
    args.push_back(std::to_string(domain));
    test::Process p(args, dir + "/monitor.log");
    const auto status = p.wait(60s);
    const std::string log = p.log();
    std::remove((dir + "/monitor.log").c_str());
    return std::make_pair(status.value_or(-999), log);
  };

  const auto [code, out] =
      monitor({"echo", "ObjectState", "--object-id", "cylinder", "--count", "5"});
  ASSERT_EQ(code, 0) << out << launcher.log();
  const auto samples = json_lines(out);
  ASSERT_EQ(samples.size(), 5u) << out;
  std::this_thread::sleep_for(200ms);
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& e : samples) {
      EXPECT_EQ(e["object_id"], "cylinder");
      const auto it = objects.find(e["header"]["sequence_number"].get<std::uint64_t>());
      ASSERT_NE(it, objects.end()) << e;  // reliable: the test's reader has every one
      EXPECT_EQ(e["parent_frame"], it->second.parent_frame().to_string());
      EXPECT_EQ(e["T_world_object"]["position_m"]["z"].get<double>(),
                it->second.T_world_object().position_m().z());
      EXPECT_EQ(e["attached"].get<bool>(), it->second.attached());
    }
  }
  const auto [code2, none] =
      monitor({"echo", "ObjectState", "--object-id", "table", "--once", "--duration", "2"});
  EXPECT_EQ(code2, 1) << none;  // the table is a support, not a moving object
  EXPECT_TRUE(json_lines(none).empty()) << none;
  const auto [code3, wrong] = monitor({"echo", "HandState", "--object-id", "cylinder"});
  EXPECT_EQ(code3, 2) << wrong;
  EXPECT_NE(wrong.find("--object-id filters vdr/ObjectState only"), std::string::npos) << wrong;

  const auto [code4, delay] = monitor({"delay", "GraspStatus", "--once", "--json"});
  ASSERT_EQ(code4, 0) << delay;
  const auto reports = json_lines(delay);
  ASSERT_EQ(reports.size(), 1u) << delay;
  for (const char* hop :
       {"glove -> kinematics", "kinematics -> collision", "collision -> force", "force -> grasp"}) {
    ASSERT_TRUE(reports[0]["hops_s"].contains(hop)) << hop << ": " << delay;
    EXPECT_GT(reports[0]["hops_s"][hop]["mean"].get<double>(), 0.0) << hop << ": " << delay;
  }
  launcher.signal(SIGTERM);
  launcher.wait(20s);
}

TEST(MonitorVerbs, ListAndInfoShowAnotherVendorsEndpoints) {
#ifndef VDR_DDSPERF
  GTEST_SKIP() << "ddsperf not found: install Debian's cyclonedds-tools (deploy/vdr does)";
#else
  const int domain = VDR_TEST_DOMAIN_BASE + 6;
  const std::string dir = test::make_temp_dir("vdr-monitor-test");
  // Cyclone DDS's ddsperf publishing its own topic, reliable, at 10 Hz.
  test::Process cyclone({VDR_DDSPERF, "-i", std::to_string(domain), "-D", "30", "pub", "10Hz"},
                        dir + "/ddsperf.log");
  std::vector<std::string> args{VDR_MONITOR,           "list", "--json", "--wait", "3", "--domain",
                                std::to_string(domain)};
  test::Process list(args, dir + "/list.log");
  ASSERT_EQ(list.wait(60s).value_or(-999), 0) << list.log();
  const json j = document(list.log());
  ASSERT_TRUE(j.is_object()) << list.log();
  const json* data = nullptr;
  for (const auto& t : j["topics"]) {
    if (t["name"] == "DDSPerfRDataKS") data = &t;
  }
  ASSERT_NE(data, nullptr) << list.log() << cyclone.log();
  EXPECT_EQ((*data)["types"], json::array({"KeyedSeq"}));
  ASSERT_EQ((*data)["writers"].size(), 1u) << data->dump(2);
  const json& w = (*data)["writers"][0];
  EXPECT_EQ(w["vendor"], "Eclipse Cyclone DDS");
  EXPECT_EQ(w["qos"]["reliability"], "RELIABLE");
  EXPECT_TRUE(w["qos"]["deadline_s"].is_null());  // infinite

  args[1] = "info";
  args[2] = "DDSPerfRDataKS";
  test::Process info(args, dir + "/info.log");
  ASSERT_EQ(info.wait(60s).value_or(-999), 0) << info.log();
  EXPECT_NE(info.log().find("writer of (unnamed) (Eclipse Cyclone DDS)"), std::string::npos)
      << info.log();
  EXPECT_NE(info.log().find("incompatibilities: none"), std::string::npos) << info.log();
  cyclone.signal(SIGINT);
  cyclone.wait(10s);
#endif
}

}  // namespace
}  // namespace vdr
