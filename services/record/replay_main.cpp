// vdr-replay: publishes an MCAP recording of vdr-record back onto a domain,
// the payloads as they were recorded, at the recorded pace or --rate times
// it, with the recorded topic names and types (docs/recording.md).

#include <vdr/cli/checks.hpp>
#include <vdr/dds/raw.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/mcap/mcap.hpp>
#include <vdr/record/recording.hpp>
#include <vdr/service/common.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

namespace {

using namespace vdr;
constexpr const char* kProgram = "vdr-replay";
// Below the launcher's grace period, so that a reader that never
// acknowledges cannot make the replay outlive a deployment's shutdown.
constexpr auto kAckTimeout = std::chrono::seconds(3);

struct Track {
  std::string topic;
  std::string type_name;
  dds::QosClass qos{dds::QosClass::kStream};
  std::unique_ptr<dds::RawWriter> writer;
  std::uint64_t recorded{0};
  std::uint64_t published{0};
  std::uint64_t failed{0};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vdr-replay: publishes a recording of vdr-record (MCAP) back onto a DDS domain at its "
      "original pace (or --rate times it), with the same topic names, types and payloads, so "
      "that services and the viewer can be driven from it. Every CRC of the file is checked "
      "before anything is published. docs/recording.md"};
  struct {
    std::string file;
    std::string topics_list;
    double rate = 1.0;
    int wait_readers = 0;
    double wait_timeout_s = 30.0;
    double progress_s = 1.0;
    bool list = false;
  } o;
  service::DdsOptions dds_options;
  app.add_option("file", o.file, "MCAP file written by vdr-record")->required();
  app.add_option("--rate", o.rate,
                 "Pace relative to the recording: 2 = twice as fast, 0.5 = half; 0 = as fast as "
                 "the writers go")
      ->check(cli::finite_range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--topics", o.topics_list,
                 "Comma-separated topics to publish (default: every topic of the recording)");
  record::add_dds_options(
      app, dds_options,
      "QoS class of the stream topics' writers: stream or lockstep (as the services' "
      "--qos); events and object state always use their own classes");
  app.add_option("--wait-readers", o.wait_readers,
                 "Before publishing, wait until every writer has matched this many readers")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--wait-timeout", o.wait_timeout_s, "Seconds --wait-readers waits at most")
      ->check(cli::finite_positive(cli::kMaxSeconds))
      ->capture_default_str();
  app.add_option("--progress-period", o.progress_s, "Seconds between progress lines (0: none)")
      ->check(cli::finite_range(0.0, cli::kMaxSeconds))
      ->capture_default_str();
  app.add_flag("--list", o.list, "Print the recording's topics and counts, publish nothing");
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;
  const dds::QosClass stream_class = dds_options.stream_class();

  dds::install_shutdown_handlers();
  try {
    mcap::Reader reader(o.file);
    // Every CRC first: a corrupt file is refused before anything is published.
    std::map<std::uint16_t, std::uint64_t> counts;
    std::uint64_t first_ns = 0, last_ns = 0, total = 0;
    reader.messages([&](const mcap::MessageView& m) {
      if (total++ == 0) first_ns = m.log_time_ns;
      first_ns = std::min(first_ns, m.log_time_ns);
      last_ns = std::max(last_ns, m.log_time_ns);
      ++counts[m.channel_id];
      return true;
    });

    std::set<std::string> wanted;
    if (!o.topics_list.empty()) {
      std::stringstream in(o.topics_list);
      std::string name;
      while (std::getline(in, name, ',')) {
        if (name.empty()) continue;
        const record::TopicInfo* t = record::find_topic(name);
        bool found = false;
        for (const auto& [id, c] : reader.channels()) {
          found = found || c.topic == name || (t != nullptr && c.topic == t->topic);
        }
        if (!found) {
          std::string have;
          for (const auto& [id, c] : reader.channels())
            have += (have.empty() ? "" : ", ") + c.topic;
          std::cerr << kProgram << ": --topics: '" << name << "' is not in " << o.file
                    << " (it has: " << (have.empty() ? "no topic" : have) << ")\n";
          return 2;
        }
        wanted.insert(t != nullptr ? t->topic : name);
      }
    }

    // Declared before the tracks: their writers must be deleted before it.
    std::unique_ptr<dds::Participant> participant;
    std::map<std::uint16_t, Track> tracks;
    for (const auto& [id, c] : reader.channels()) {
      if (!wanted.empty() && wanted.count(c.topic) == 0) continue;
      const auto schema = reader.schemas().find(c.schema_id);
      if (schema == reader.schemas().end() || c.message_encoding != "cdr") {
        throw std::runtime_error(o.file + ": channel '" + c.topic +
                                 "' has no schema or is not CDR: not a recording of vdr-record");
      }
      Track track;
      track.topic = c.topic;
      track.type_name = schema->second.name;
      const auto& types = dds::raw_type_names();
      if (std::find(types.begin(), types.end(), track.type_name) == types.end()) {
        throw std::runtime_error(o.file + ": channel '" + c.topic + "' has type '" +
                                 track.type_name + "', which is not a type of idl/*.idl");
      }
      // The system's class for its topics; the recorded class for others.
      if (const record::TopicInfo* t = record::find_topic(c.topic)) {
        track.qos = record::qos_class_for(*t, stream_class);
      } else if (auto m = c.metadata.find("qos_class"); m != c.metadata.end()) {
        track.qos = dds::qos_class_from_string(m->second).value_or(dds::QosClass::kStream);
        if (track.qos == dds::QosClass::kStream || track.qos == dds::QosClass::kLockstep) {
          track.qos = stream_class;
        }
      }
      track.recorded = counts[id];
      tracks.emplace(id, std::move(track));
    }

    const double span_s = static_cast<double>(last_ns - first_ns) * 1e-9;
    {
      std::ostringstream line;
      line.setf(std::ios::fixed);
      line.precision(1);
      line << o.file << ": " << total << " messages over " << span_s << " s, "
           << reader.channels().size() << " topics";
      service::log(kProgram, line.str());
      for (const auto& [id, c] : reader.channels()) {
        std::ostringstream t;
        t << "  " << c.topic << " (" << reader.schemas().at(c.schema_id).name << "): " << counts[id]
          << " messages" << (tracks.count(id) ? "" : " (not published)");
        service::log(kProgram, t.str());
      }
    }
    if (o.list) return 0;
    if (tracks.empty()) {
      service::log(kProgram, "nothing to publish");
      return 0;
    }

    dds::ParticipantConfig config;
    config.domain_id = dds_options.domain_id;
    config.profiles_file = dds_options.profiles_file;
    config.name = std::string(kProgram);
    participant = std::make_unique<dds::Participant>(config);
    for (auto& [id, t] : tracks) {
      t.writer = std::make_unique<dds::RawWriter>(*participant, t.topic, t.type_name, t.qos);
    }
    if (o.wait_readers > 0) {
      const auto deadline =
          std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::milliseconds>(
                                                 std::chrono::duration<double>(o.wait_timeout_s));
      for (auto& [id, t] : tracks) {
        while (!t.writer->wait_for_readers(o.wait_readers, std::chrono::milliseconds(100))) {
          if (dds::shutdown_requested()) return 0;
          if (std::chrono::steady_clock::now() >= deadline) {
            std::cerr << kProgram << ": " << t.topic << ": " << t.writer->stats().matched_readers
                      << " of " << o.wait_readers << " readers matched after " << o.wait_timeout_s
                      << " s (--wait-readers)\n";
            return 1;
          }
        }
      }
    }
    std::uint64_t selected = 0;
    for (const auto& [id, t] : tracks) selected += t.recorded;
    {
      std::ostringstream line;
      line << "publishing " << selected << " messages on domain " << participant->domain_id()
           << (o.rate > 0 ? " at rate x" : " as fast as the writers go");
      if (o.rate > 0) line << o.rate;
      service::log(kProgram, line.str());
    }

    const auto start = std::chrono::steady_clock::now();
    auto next_progress = start + std::chrono::duration<double>(o.progress_s);
    std::uint64_t published = 0;
    std::optional<std::uint64_t> t0_ns;
    reader.messages([&](const mcap::MessageView& m) {
      auto it = tracks.find(m.channel_id);
      if (it == tracks.end()) return true;
      if (!t0_ns) t0_ns = m.log_time_ns;
      if (o.rate > 0 && m.log_time_ns > *t0_ns) {
        const auto due =
            start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(static_cast<double>(m.log_time_ns - *t0_ns) *
                                                      1e-9 / o.rate));
        const auto wait = due - std::chrono::steady_clock::now();
        if (wait > std::chrono::steady_clock::duration::zero() && dds::sleep_or_shutdown(wait)) {
          return false;
        }
      }
      if (dds::shutdown_requested()) return false;
      Track& t = it->second;
      if (t.writer->write(m.data, m.size)) {
        ++t.published;
        ++published;
      } else {
        ++t.failed;
      }
      const auto now = std::chrono::steady_clock::now();
      if (o.progress_s > 0 && now >= next_progress) {
        std::ostringstream line;
        line.setf(std::ios::fixed);
        line.precision(1);
        line << std::chrono::duration<double>(now - start).count() << " s  " << published << " of "
             << selected << " published";
        service::log(kProgram, line.str());
        next_progress += std::chrono::duration<double>(o.progress_s);
      }
      return true;
    });
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bool acked = true;
    for (auto& [id, t] : tracks) acked = t.writer->wait_for_acknowledgments(kAckTimeout) && acked;

    std::ostringstream summary;
    summary.setf(std::ios::fixed);
    summary.precision(2);
    summary << "summary: " << published << " messages in " << elapsed << " s (recorded span "
            << span_s << " s, pace x" << (elapsed > 0 ? span_s / elapsed : 0.0) << ")"
            << (acked ? "" : "; some readers did not acknowledge everything");
    service::log(kProgram, summary.str());
    for (const auto& [id, t] : tracks) {
      std::ostringstream line;
      line << "  " << t.topic << " (" << dds::to_string(t.qos) << "): " << t.published << " of "
           << t.recorded << " published"
           << (t.failed ? ", " + std::to_string(t.failed) + " refused" : "");
      service::log(kProgram, line.str());
    }
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
