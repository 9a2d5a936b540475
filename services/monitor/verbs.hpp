#pragma once
// The verbs of vdr-monitor besides the summary (docs/tools.md).

#include <vdr/dds/dds.hpp>

#include <cstddef>
#include <optional>
#include <string>

namespace vdr::monitor {

struct DiscoveryOptions {
  double wait_s{2.0};  // how long discovery runs before the answer
  bool json{false};
};

// For echo, hz, delay and bw. count 0: no limit; duration 0: until a signal.
struct StreamOptions {
  bool once{false};
  std::size_t count{0};
  double duration_s{0.0};
  double interval_s{1.0};    // hz, delay, bw: seconds between reports
  std::size_t window{1000};  // hz, delay, bw: newest samples a report covers
  bool json{false};          // hz, delay, bw: one JSON object per report
  bool yaml{false};          // echo
  std::string source_id;     // echo filter
  std::string object_id;     // echo filter (ObjectState)
};

// The full topic name of `name` ("HandState" or "vdr/HandState"); nullopt
// when it is none of the project's topics.
std::optional<std::string> resolve_topic(const std::string& name);
// "vdr/HandCommand, vdr/HandState, ..." for error messages.
std::string known_topics();

int run_list(const dds::ParticipantConfig& config, const DiscoveryOptions& options);
int run_info(const dds::ParticipantConfig& config, const std::string& topic,
             const DiscoveryOptions& options);
int run_echo(const dds::ParticipantConfig& config, const std::string& topic,
             const StreamOptions& options);
// verb: "hz", "delay" or "bw".
int run_rates(const dds::ParticipantConfig& config, const std::string& verb,
              const std::string& topic, const StreamOptions& options);

}  // namespace vdr::monitor
