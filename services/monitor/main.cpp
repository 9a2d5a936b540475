// vdr-monitor: without a verb (or with `stats`) watches every topic of the
// system on one domain and reports, per topic, the sample rate, the
// end-to-end latency from the glove sample, the latency of the last hop,
// sequence gaps and middleware losses; with --demo it also shows the
// operator's segment and the fingertip positions. The verbs list, info, echo,
// hz, delay and bw (verbs.cpp) look at one thing each, like `ros2 topic`.

#include "verbs.hpp"

#include <vdr/dds/shutdown.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>
#include <vdr/msg_json/msg_json.hpp>
#include <vdr/service/common.hpp>
#include <vdr/stats/stats.hpp>
#include <vdr/topics/topics.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>
#include <vdr_idl/glove.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace {
constexpr const char* kProgram = "vdr-monitor";

// Statistics of one topic. Guarded by Monitor::mutex_.
struct TopicStats {
  std::uint64_t samples{0};
  std::uint64_t samples_at_last_report{0};
  std::map<std::string, vdr::stats::SequenceTracker> sequences;  // per source_id
  std::vector<double> e2e_ms;                                    // glove sample -> reception here
  std::vector<double> hop_ms;  // previous stage -> this stage's publish
};

// 0 before any sample, for the table and the JSON.
double percentile(const std::vector<double>& v, double p) {
  return vdr::stats::percentile(v, p).value_or(0.0);
}

std::uint64_t previous_stage(const vdr::msg::StageStamps& s, int stage) {
  const std::uint64_t all[] = {s.glove_ns(), s.kinematics_ns(), s.collision_ns(), s.force_ns(),
                               s.grasp_ns()};
  for (int i = stage - 1; i >= 0; --i) {
    if (all[i] != 0) return all[i];
  }
  return 0;
}

class Monitor {
 public:
  void record(const std::string& topic, const std::string& source_id, const vdr::msg::Header& h,
              std::uint64_t this_stage_ns, int stage, const vdr::dds::SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& t = topics_[topic];
    ++t.samples;
    t.sequences[source_id].add(h.sequence_number());
    if (h.source_stamp_ns() != 0 && t.e2e_ms.size() < kMaxLatencySamples) {
      t.e2e_ms.push_back(static_cast<double>(info.reception_stamp_ns -
                                             static_cast<std::int64_t>(h.source_stamp_ns())) *
                         1e-6);
    }
    const std::uint64_t prev = previous_stage(h.stages(), stage);
    if (stage > 0 && this_stage_ns != 0 && prev != 0 && t.hop_ms.size() < kMaxLatencySamples) {
      t.hop_ms.push_back(static_cast<double>(static_cast<std::int64_t>(this_stage_ns - prev)) *
                         1e-6);
    }
  }

  void set_segment(int segment) {
    std::lock_guard<std::mutex> lock(mutex_);
    segment_ = segment;
  }

  void set_tips(std::vector<std::pair<std::string, Eigen::Vector3d>> tips) {
    std::lock_guard<std::mutex> lock(mutex_);
    tips_ = std::move(tips);
  }

  void set_forces(std::string text) {
    std::lock_guard<std::mutex> lock(mutex_);
    forces_ = std::move(text);
  }

  void set_grasp(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    grasp_ = text;
  }

  // demo: segment, pipeline rates, fingertips, grasp. Otherwise: every topic's rate.
  std::string progress_line(double interval_s, bool demo) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream line;
    line << std::fixed << std::setprecision(0);
    auto rate = [&](TopicStats& t) {
      const double r = static_cast<double>(t.samples - t.samples_at_last_report) / interval_s;
      t.samples_at_last_report = t.samples;
      return r;
    };
    if (!demo) {
      for (auto& [topic, t] : topics_) {
        line << std::string(topic).substr(4) << " " << rate(t) << " Hz  ";
      }
      if (topics_.empty()) line << "no samples yet";
      return line.str();
    }
    line << "segment " << std::setw(9) << std::left
         << vdr::msg_json::segment_name(static_cast<vdr::msg::Segment>(segment_),
                                        vdr::msg_json::EnumStyle::kShortName)
         << std::right;
    for (const char* topic : {vdr::topics::kHandCommand, vdr::topics::kHandState}) {
      line << " | " << std::string(topic).substr(4) << " " << std::setw(4) << rate(topics_[topic])
           << " Hz";
    }
    line << std::setprecision(1);
    for (const auto& [name, p] : tips_) {
      line << " | " << name.substr(0, name.find('_')) << " (" << p.x() * 1e3 << "," << p.y() * 1e3
           << "," << p.z() * 1e3 << ") mm";
    }
    if (!forces_.empty()) line << " | " << forces_;
    if (!grasp_.empty()) line << " | " << grasp_;
    return line.str();
  }

  // Seconds since the last HandCommand; negative before the first one.
  double seconds_since_last_command() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_command_ == std::chrono::steady_clock::time_point{}) return -1.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_command_).count();
  }

  void command_seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    last_command_ = std::chrono::steady_clock::now();
  }

  nlohmann::json summary() {
    std::lock_guard<std::mutex> lock(mutex_);
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [topic, t] : topics_) {
      if (t.samples == 0) continue;
      // Events carry the sequence number of the sample that caused them:
      // they are sparse by nature, so only their order is checked. Elsewhere
      // a repeated number is out of order too.
      const bool sparse = topic == vdr::topics::kGraspEvent;
      std::uint64_t gaps = 0, reordered = 0;
      for (const auto& [source, tracker] : t.sequences) {
        const auto& c = tracker.counts();
        gaps += sparse ? 0 : c.gaps;
        reordered += c.late + (sparse ? 0 : c.repeated);
      }
      j[topic] = {{"samples", t.samples},
                  {"sequence_gaps", gaps},
                  {"reordered", reordered},
                  {"e2e_latency_ms",
                   {{"p50", percentile(t.e2e_ms, 0.5)},
                    {"p99", percentile(t.e2e_ms, 0.99)},
                    {"max", percentile(t.e2e_ms, 1.0)}}},
                  {"hop_latency_ms",
                   {{"p50", percentile(t.hop_ms, 0.5)}, {"p99", percentile(t.hop_ms, 0.99)}}}};
    }
    return j;
  }

 private:
  static constexpr std::size_t kMaxLatencySamples = 1'000'000;
  std::mutex mutex_;
  std::map<std::string, TopicStats> topics_;
  int segment_{0};
  std::vector<std::pair<std::string, Eigen::Vector3d>> tips_;
  std::string grasp_;
  std::string forces_;  // "F thumb 9.8 N index ..." of the last ContactForces
  std::chrono::steady_clock::time_point last_command_{};  // epoch until the first HandCommand
};

void print_summary(const nlohmann::json& j, std::ostream& out) {
  out << std::left << std::setw(20) << "topic" << std::right << std::setw(9) << "samples"
      << std::setw(7) << "gaps" << std::setw(12) << "e2e p50 ms" << std::setw(12) << "e2e p99 ms"
      << std::setw(12) << "hop p50 ms"
      << "\n";
  out << std::fixed << std::setprecision(3);
  for (const auto& [topic, t] : j.items()) {
    out << std::left << std::setw(20) << topic << std::right << std::setw(9)
        << t["samples"].get<std::uint64_t>() << std::setw(7)
        << t["sequence_gaps"].get<std::uint64_t>() << std::setw(12)
        << t["e2e_latency_ms"]["p50"].get<double>() << std::setw(12)
        << t["e2e_latency_ms"]["p99"].get<double>() << std::setw(12)
        << t["hop_latency_ms"]["p50"].get<double>() << "\n";
  }
}

struct StatsOptions {
  double duration_s{0.0};
  double interval_s{1.0};
  bool demo{false};
  double until_quiet_s{0.0};
  std::string json_path;
  std::string hand{std::string(VDR_SOURCE_DIR) + "/deploy/models/vdr_hand.urdf"};
};

void add_stats_options(CLI::App& app, StatsOptions& o) {
  app.add_option("--duration", o.duration_s,
                 "Stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--interval", o.interval_s, "Seconds between progress lines")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--demo", o.demo, "Progress line with segment, rates and fingertip positions");
  app.add_option("--hand", o.hand,
                 "Hand URDF whose description (<hand>.hand.yaml) names the fingertips --demo shows")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--until-quiet", o.until_quiet_s,
                 "Stop once HandCommand has been silent this many seconds after it started")
      ->check(CLI::PositiveNumber);
  app.add_option("--json", o.json_path, "Write the summary as JSON to this file");
}

// The summary of every topic: rates while it runs, latencies and gaps at the end.
void run_stats(const vdr::dds::ParticipantConfig& config, const StatsOptions& options) {
  using namespace vdr;
  const double duration_s = options.duration_s;
  const double interval_s = options.interval_s;
  const bool demo = options.demo;
  const double until_quiet_s = options.until_quiet_s;
  const std::string& json_path = options.json_path;
  Monitor monitor;
  // The fingertips --demo shows, from the hand description (no name rule).
  std::set<std::string> fingertips;
  if (demo) {
    const model::HandDescription hand =
        model::find_hand_description(model::Model::from_urdf_file(options.hand));
    for (const std::string& warning : hand.warnings) std::cerr << "warning: " << warning << "\n";
    for (const model::Fingertip& f : hand.fingertips) fingertips.insert(f.link);
  }
  dds::Participant participant(config);
  // The monitor class requests nothing any writer cannot offer.
  const auto stream = dds::QosClass::kMonitor;
  using dds::SampleInfo;
  dds::Reader<msg::HandCommand> commands(participant, topics::kHandCommand, stream,
                                         [&](const msg::HandCommand& s, const SampleInfo& i) {
                                           monitor.record(topics::kHandCommand,
                                                          s.source_id().to_string(), s.header(),
                                                          s.header().stages().glove_ns(), 0, i);
                                           monitor.set_segment(static_cast<int>(s.segment()));
                                           monitor.command_seen();
                                         });
  dds::Reader<msg::HandState> states(
      participant, topics::kHandState, stream, [&](const msg::HandState& s, const SampleInfo& i) {
        monitor.record(topics::kHandState, s.source_id().to_string(), s.header(),
                       s.header().stages().kinematics_ns(), 1, i);
        std::vector<std::pair<std::string, Eigen::Vector3d>> tips;
        for (const auto& l : s.links()) {
          const std::string n = l.link().to_string();
          if (fingertips.count(n) > 0) {
            tips.emplace_back(n, service::from_msg(l.T_world_link().position_m()));
          }
        }
        monitor.set_tips(std::move(tips));
      });
  dds::Reader<msg::ContactSet> contacts(
      participant, topics::kContactSet, stream, [&](const msg::ContactSet& s, const SampleInfo& i) {
        monitor.record(topics::kContactSet, s.source_id().to_string(), s.header(),
                       s.header().stages().collision_ns(), 2, i);
      });
  dds::Reader<msg::ContactForces> forces(
      participant, topics::kContactForces, stream,
      [&](const msg::ContactForces& s, const SampleInfo& i) {
        monitor.record(topics::kContactForces, s.source_id().to_string(), s.header(),
                       s.header().stages().force_ns(), 3, i);
        std::ostringstream f;
        f << std::fixed << std::setprecision(1);
        for (const auto& c : s.forces()) {
          const std::string link = c.link().to_string();
          f << (f.tellp() > 0 ? " " : "F ") << link.substr(0, link.find('_')) << " "
            << c.total_force_n() << " N";
        }
        monitor.set_forces(f.str());
      });
  dds::Reader<msg::GraspStatus> status(
      participant, topics::kGraspStatus, stream,
      [&](const msg::GraspStatus& s, const SampleInfo& i) {
        monitor.record(topics::kGraspStatus, s.source_id().to_string(), s.header(),
                       s.header().stages().grasp_ns(), 4, i);
        std::ostringstream g;
        g << std::fixed << std::setprecision(2) << "grasp "
          << msg_json::segment_name(s.segment(), msg_json::EnumStyle::kShortName)
          << (s.attached() ? " attached to " + s.parent_frame().to_string() : "") << " (a) "
          << (s.coplanar_axis().satisfied() ? "ok " : "no ") << s.coplanar_axis().margin()
          << " (b) " << (s.force_balance().satisfied() ? "ok " : "no ")
          << s.force_balance().margin() << " N (c) "
          << (s.friction_cone().satisfied() ? "ok " : "no ") << s.friction_cone().margin();
        monitor.set_grasp(g.str());
      });
  dds::Reader<msg::GraspEvent> events(participant, topics::kGraspEvent, dds::QosClass::kEvent,
                                      [&](const msg::GraspEvent& s, const SampleInfo& i) {
                                        monitor.record(topics::kGraspEvent,
                                                       s.source_id().to_string(), s.header(),
                                                       s.header().stages().grasp_ns(), 4, i);
                                        service::log(kProgram, "event: " + s.reason().to_string());
                                      });
  dds::Reader<msg::ObjectState> objects(participant, topics::kObjectState, dds::QosClass::kState,
                                        [&](const msg::ObjectState& s, const SampleInfo& i) {
                                          monitor.record(topics::kObjectState,
                                                         s.object_id().to_string(), s.header(),
                                                         s.header().stages().grasp_ns(), 4, i);
                                        });

  const bool tty = isatty(STDOUT_FILENO) == 1;
  const auto start = std::chrono::steady_clock::now();
  while (!dds::shutdown_requested()) {
    const bool stopped =
        dds::sleep_or_shutdown(std::chrono::milliseconds(static_cast<long>(interval_s * 1000)));
    if (!stopped) {
      const std::string line = monitor.progress_line(interval_s, demo);
      if (tty) {
        std::cout << "\r\033[K" << line << std::flush;
      } else {
        std::cout << line << std::endl;
      }
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    if (duration_s > 0 && elapsed.count() >= duration_s) break;
    if (until_quiet_s > 0 && monitor.seconds_since_last_command() > until_quiet_s) break;
  }
  if (tty) std::cout << "\n";
  const nlohmann::json summary = monitor.summary();
  std::cout << "summary:\n";
  print_summary(summary, std::cout);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw std::runtime_error("cannot write '" + json_path + "'");
    out << summary.dump(2) << "\n";
  }
}

// --domain and --qos-file for the verbs (their --source-id is a filter).
constexpr std::array<const char*, 7> kVerbs{"stats", "list", "info", "echo", "hz", "delay", "bw"};
}  // namespace

int main(int argc, char** argv) {
  using namespace vdr;
  if (argc > 1 && argv[1][0] != '-' &&
      std::find_if(kVerbs.begin(), kVerbs.end(),
                   [&](const char* v) { return std::string(argv[1]) == v; }) == kVerbs.end()) {
    std::cerr << kProgram << ": unknown verb '" << argv[1]
              << "'; verbs: stats, list, info, echo, hz, delay, bw (" << kProgram << " --help)\n";
    return 2;
  }
  CLI::App app{
      "Topic monitor. Without a verb: the summary of `stats` (rates, latencies end to end and "
      "per hop, sequence gaps of every VDR topic on a domain). Verbs in the manner of "
      "`ros2 topic`: list, info, echo, hz, delay, bw (docs/tools.md).",
      kProgram};
  app.require_subcommand(0, 1);
  StatsOptions stats;
  service::DdsOptions dds_options;
  add_stats_options(app, stats);
  service::add_dds_options(app, dds_options, "monitor");

  auto* stats_cmd = app.add_subcommand(
      "stats",
      "Rates while running; at the end, per topic: samples, sequence gaps, latency end "
      "to end and of the last hop (the same as no verb)");
  add_stats_options(*stats_cmd, stats);
  service::add_domain_options(*stats_cmd, dds_options);

  monitor::DiscoveryOptions discovery;
  auto add_discovery = [&](CLI::App* cmd) {
    cmd->add_option("--wait", discovery.wait_s, "Seconds of discovery before the answer")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_flag("--json", discovery.json, "JSON instead of text");
    service::add_domain_options(*cmd, dds_options);
  };
  auto* list_cmd = app.add_subcommand(
      "list",
      "Every discovered topic with its types, writers and readers (participant, vendor, "
      "QoS), from builtin discovery; any vendor's endpoints included");
  add_discovery(list_cmd);
  std::string topic;
  auto* info_cmd = app.add_subcommand(
      "info",
      "Every endpoint of TOPIC with its QoS, and the QoS incompatibilities between its "
      "writers and readers, naming the policy");
  info_cmd->add_option("topic", topic, "Topic name (e.g. vdr/HandState)")->required();
  add_discovery(info_cmd);

  monitor::StreamOptions stream;
  auto add_stream = [&](CLI::App* cmd, bool reports) {
    cmd->add_option("topic", topic,
                    "One of: " + monitor::known_topics() + " (the vdr/ may be left out)")
        ->required();
    cmd->add_flag("--once", stream.once,
                  reports ? "Print one report, then exit" : "Print one sample, then exit");
    cmd->add_option("--count", stream.count,
                    reports ? "Exit after N reports" : "Exit after N samples")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--duration", stream.duration_s, "Exit after S seconds")
        ->check(CLI::PositiveNumber);
    service::add_domain_options(*cmd, dds_options);
    if (!reports) return;
    cmd->add_option("--interval", stream.interval_s, "Seconds between reports")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--window", stream.window, "Newest samples a report covers")
        ->check(CLI::Range(2, 10'000'000))
        ->capture_default_str();
    cmd->add_flag("--json", stream.json, "One JSON object per report");
  };
  auto* echo_cmd = app.add_subcommand(
      "echo", "Samples of TOPIC, every field, as JSON (one object a line) or YAML");
  add_stream(echo_cmd, false);
  echo_cmd->add_flag("--yaml", stream.yaml, "YAML documents (separated by ---) instead of JSON");
  echo_cmd->add_option("--source-id", stream.source_id, "Only samples of this source_id");
  echo_cmd->add_option("--object-id", stream.object_id,
                       "Only samples of this object_id (vdr/ObjectState)");
  auto* hz_cmd = app.add_subcommand(
      "hz", "Rate of TOPIC over a window: mean, min/max period, std dev (like ros2 topic hz)");
  add_stream(hz_cmd, true);
  auto* delay_cmd = app.add_subcommand(
      "delay",
      "Latency of TOPIC from the header's stage stamps: end to end from the glove "
      "sample, every hop, and delivery to this reader");
  add_stream(delay_cmd, true);
  auto* bw_cmd = app.add_subcommand(
      "bw", "Bytes per second of TOPIC, from each sample's serialized (CDR) size");
  add_stream(bw_cmd, true);

  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  dds::install_shutdown_handlers();
  try {
    const dds::ParticipantConfig config = dds_options.participant_config(kProgram);
    if (list_cmd->parsed()) return monitor::run_list(config, discovery);
    if (info_cmd->parsed()) {
      // A project topic may be named short; any other name is taken as is (other systems'
      // topics are discovered too).
      return monitor::run_info(config, monitor::resolve_topic(topic).value_or(topic), discovery);
    }
    for (auto* cmd : {echo_cmd, hz_cmd, delay_cmd, bw_cmd}) {
      if (!cmd->parsed()) continue;
      const auto full = monitor::resolve_topic(topic);
      if (!full) {
        std::cerr << kProgram << " " << cmd->get_name() << ": unknown topic '" << topic
                  << "'; topics: " << monitor::known_topics() << "\n";
        return 2;
      }
      if (cmd == echo_cmd) return monitor::run_echo(config, *full, stream);
      return monitor::run_rates(config, cmd->get_name(), *full, stream);
    }
    run_stats(config, stats);
  } catch (const std::exception& e) {
    service::log(kProgram, std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}
