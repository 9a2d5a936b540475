#pragma once
// Per DDS topic: samples received, rate, and the end-to-end latency from the
// glove sample (reception time - the sample's source stamp), for the
// /vdr/topic_stats channel.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace vdr::viz {

// Thread-safe.
class TopicStatsTracker {
 public:
  // Latencies kept per topic for the median.
  static constexpr std::size_t kWindow = 256;

  // `topics` in the order of the snapshot; `start_ns`: system clock, ns
  // since the Unix epoch, the start of the first rate interval.
  TopicStatsTracker(std::vector<std::string> topics, std::int64_t start_ns);

  // One sample of `topic` (std::invalid_argument if it is not one of the
  // topics) received at `reception_ns`; `source_stamp_ns` 0 means the sample
  // comes from no glove sample and has no latency.
  void record(const std::string& topic, std::int64_t reception_ns, std::uint64_t source_stamp_ns);

  // {"topics":[{"topic","received","rate_hz","latency_ms_p50","latency_ms_last"}]}.
  // rate_hz: samples since the previous snapshot over the time since it;
  // latencies: median of the last kWindow samples and the last one, ms (0
  // before any sample).
  nlohmann::json snapshot(std::int64_t now_ns);

 private:
  struct Topic {
    std::string name;
    std::uint64_t received{0};
    std::uint64_t received_at_snapshot{0};
    std::array<double, kWindow> latency_ms{};  // ring; the first min(latencies, kWindow) are valid
    std::uint64_t latencies{0};
    double last_latency_ms{0.0};
  };
  Topic& find(const std::string& topic);

  std::mutex mutex_;  // guards everything below
  std::vector<Topic> topics_;
  std::int64_t last_snapshot_ns_;
};

}  // namespace vdr::viz
