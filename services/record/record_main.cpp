// vdr-record: every topic of the system on one domain (or those of
// --topics) to an MCAP file, each message the CDR payload exactly as it
// arrived, with the IDL as its schema (docs/recording.md).

#include <vdr/dds/raw.hpp>
#include <vdr/dds/shutdown.hpp>
#include <vdr/mcap/mcap.hpp>
#include <vdr/record/recording.hpp>
#include <vdr/service/common.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

namespace {

using namespace vdr;
constexpr const char* kProgram = "vdr-record";

struct TopicCount {
  std::uint64_t messages{0};
  std::uint64_t bytes{0};
};

// The open file and what went into it. Every member is guarded by `mutex`.
struct Recorder {
  std::mutex mutex;
  mcap::Writer* writer{nullptr};
  // Channel ids by topic, filled once every reader exists; until then
  // samples wait in `pending` (transient-local history can arrive while the
  // readers are still being made).
  std::map<std::string, std::uint16_t> channels;
  bool ready{false};
  struct Pending {
    std::string topic;
    dds::RawSample sample;
    dds::SampleInfo info;
  };
  std::vector<Pending> pending;
  std::map<std::string, std::uint32_t> sequence;
  std::map<std::string, TopicCount> counts;
  std::string error;  // first write error; recording stops on it

  void write_locked(const std::string& topic, const dds::RawSample& s,
                    const dds::SampleInfo& info) {
    if (!error.empty()) return;
    try {
      writer->write(channels.at(topic), ++sequence[topic],
                    static_cast<std::uint64_t>(info.reception_stamp_ns),
                    static_cast<std::uint64_t>(info.source_stamp_ns), s.cdr.data(), s.cdr.size());
      auto& c = counts[topic];
      ++c.messages;
      c.bytes += s.cdr.size();
    } catch (const mcap::McapError& e) {
      error = e.what();
      dds::request_shutdown();
    }
  }

  void on_sample(const std::string& topic, const dds::RawSample& s, const dds::SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!ready) {
      pending.push_back({topic, s, info});
      return;
    }
    write_locked(topic, s, info);
  }
};

std::string progress_line(Recorder& r, double elapsed_s, const mcap::Writer& w) {
  std::lock_guard<std::mutex> lock(r.mutex);
  std::ostringstream line;
  std::uint64_t total = 0, bytes = 0;
  for (const auto& [topic, c] : r.counts) {
    total += c.messages;
    bytes += c.bytes;
  }
  line.setf(std::ios::fixed);
  line.precision(1);
  line << elapsed_s << " s  " << total << " messages, " << record::human_bytes(bytes)
       << " payload, file " << record::human_bytes(static_cast<double>(w.file_bytes()));
  for (const auto& [topic, c] : r.counts) {
    line << " | " << topic.substr(topic.rfind('/') + 1) << " " << c.messages;
  }
  return line.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vdr-record: records every topic of the system on a DDS domain (or those of --topics) to "
      "an MCAP file: each message the CDR payload as it came off the wire (message encoding "
      "cdr), the IDL as schema (omgidl), log time = reception, publish time = source "
      "timestamp, the QoS in each channel's metadata; zstd-compressed chunks, indexed. Stops on "
      "SIGINT/SIGTERM or after --duration, always finishing the file. docs/recording.md"};
  std::string out_path;
  std::string topics_list;
  double duration_s = 0.0;
  double progress_s = 1.0;
  std::string compression = "zstd";
  std::size_t chunk_size = 1 << 20;
  service::DdsOptions dds_options;
  app.add_option("-o,--out", out_path, "MCAP file to write (created or truncated)")->required();
  app.add_option("--topics", topics_list,
                 "Comma-separated topics to record, e.g. vdr/HandState,GraspEvent (default: all "
                 "seven topics of the system)");
  app.add_option("--duration", duration_s, "Stop after this many seconds (0: until a signal)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  record::add_dds_options(
      app, dds_options,
      "QoS class of the stream topics' writers to record: stream or lockstep (the "
      "services' --qos); events and object state always use their own classes");
  app.add_option("--compression", compression, "Chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  app.add_option("--chunk-size", chunk_size, "Uncompressed bytes per chunk")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30))
      ->capture_default_str();
  app.add_option("--progress-period", progress_s, "Seconds between progress lines (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;

  std::vector<record::TopicInfo> topics;
  try {
    topics = record::select_topics(topics_list);
  } catch (const std::invalid_argument& e) {
    std::cerr << kProgram << ": --topics: " << e.what() << "\n";
    return 2;
  }
  const dds::QosClass stream_class = dds_options.stream_class();

  dds::install_shutdown_handlers();
  Recorder recorder;
  try {
    mcap::WriterOptions options;
    options.compression =
        compression == "zstd" ? mcap::Compression::kZstd : mcap::Compression::kNone;
    options.chunk_size_bytes = chunk_size;
    options.library = kProgram;
    mcap::Writer writer(out_path, options);
    recorder.writer = &writer;

    dds::ParticipantConfig config;
    config.domain_id = dds_options.domain_id;
    config.profiles_file = dds_options.profiles_file;
    config.name = std::string(kProgram);
    dds::Participant participant(config);

    std::vector<std::unique_ptr<dds::RawReader>> readers;
    for (const auto& t : topics) {
      readers.push_back(std::make_unique<dds::RawReader>(
          participant, t.topic, t.type_name, record::qos_class_for(t, stream_class),
          [&recorder, topic = t.topic](const dds::RawSample& s, const dds::SampleInfo& info) {
            recorder.on_sample(topic, s, info);
          }));
    }
    {
      std::lock_guard<std::mutex> lock(recorder.mutex);
      std::map<std::string, std::uint16_t> schemas;
      for (std::size_t i = 0; i < topics.size(); ++i) {
        const auto& t = topics[i];
        auto [it, fresh] = schemas.try_emplace(t.type_name, 0);
        if (fresh)
          it->second = writer.add_schema(t.type_name, "omgidl", record::schema_text(t.idl_file));
        const dds::QosClass qos = record::qos_class_for(t, stream_class);
        const auto reader_qos = dds::reader_profile_qos(readers[i]->profile());
        recorder.channels[t.topic] =
            writer.add_channel(it->second, t.topic, "cdr",
                               {{"qos_class", std::string(dds::to_string(qos))},
                                {"reader_profile", readers[i]->profile()},
                                {"reliability", reader_qos.reliability},
                                {"durability", reader_qos.durability},
                                {"history", reader_qos.history},
                                {"domain", std::to_string(participant.domain_id())}});
        recorder.counts[t.topic];
      }
      for (const auto& p : recorder.pending) recorder.write_locked(p.topic, p.sample, p.info);
      recorder.pending.clear();
      recorder.ready = true;
    }
    service::log(kProgram, "recording " + std::to_string(topics.size()) + " topics of domain " +
                               std::to_string(participant.domain_id()) + " to " + out_path);

    const auto start = std::chrono::steady_clock::now();
    auto next_progress = start + std::chrono::duration<double>(progress_s);
    for (;;) {
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - start).count();
      if (duration_s > 0 && elapsed >= duration_s) break;
      if (progress_s > 0 && now >= next_progress) {
        service::log(kProgram, progress_line(recorder, elapsed, writer));
        next_progress += std::chrono::duration<double>(progress_s);
      }
      if (dds::sleep_or_shutdown(std::chrono::milliseconds(50))) break;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // No callback may run once the file is closed.
    readers.clear();
    std::lock_guard<std::mutex> lock(recorder.mutex);
    if (!recorder.error.empty()) {
      std::cerr << kProgram << ": " << recorder.error << "\n";
      return 1;
    }
    writer.close();
    const auto& stats = writer.statistics();
    std::ostringstream summary;
    summary.setf(std::ios::fixed);
    summary.precision(1);
    std::uint64_t payload = 0;
    for (const auto& [topic, c] : recorder.counts) payload += c.bytes;
    const double ratio = writer.compressed_chunk_bytes() > 0
                             ? static_cast<double>(writer.uncompressed_chunk_bytes()) /
                                   static_cast<double>(writer.compressed_chunk_bytes())
                             : 0.0;
    summary << "summary: " << out_path << ": " << stats.message_count << " messages in " << elapsed
            << " s, payload " << record::human_bytes(static_cast<double>(payload)) << ", file "
            << record::human_bytes(static_cast<double>(writer.file_bytes())) << ", "
            << stats.chunk_count << " chunks (" << compression << ", ratio ";
    summary.precision(2);
    summary << ratio << ")";
    service::log(kProgram, summary.str());
    for (const auto& [topic, c] : recorder.counts) {
      std::ostringstream line;
      line << "  " << topic << ": " << c.messages << " messages, "
           << record::human_bytes(static_cast<double>(c.bytes));
      service::log(kProgram, line.str());
    }
  } catch (const mcap::McapError& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
