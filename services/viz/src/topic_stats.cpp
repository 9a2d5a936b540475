#include <vdr/viz/topic_stats.hpp>

#include <vdr/stats/stats.hpp>

#include <algorithm>
#include <stdexcept>

namespace vdr::viz {

TopicStatsTracker::TopicStatsTracker(std::vector<std::string> topics, std::int64_t start_ns)
    : last_snapshot_ns_(start_ns) {
  for (auto& t : topics) {
    Topic topic;
    topic.name = std::move(t);
    topics_.push_back(std::move(topic));
  }
}

TopicStatsTracker::Topic& TopicStatsTracker::find(const std::string& topic) {
  for (auto& t : topics_) {
    if (t.name == topic) return t;
  }
  throw std::invalid_argument("topic statistics: unknown topic '" + topic + "'");
}

void TopicStatsTracker::record(const std::string& topic, std::int64_t reception_ns,
                               std::uint64_t source_stamp_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Topic& t = find(topic);
  ++t.received;
  if (source_stamp_ns == 0) return;
  const double ms =
      static_cast<double>(reception_ns - static_cast<std::int64_t>(source_stamp_ns)) * 1e-6;
  t.latency_ms[t.latencies % kWindow] = ms;
  ++t.latencies;
  t.last_latency_ms = ms;
}

nlohmann::json TopicStatsTracker::snapshot(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double interval_s = static_cast<double>(now_ns - last_snapshot_ns_) * 1e-9;
  last_snapshot_ns_ = now_ns;
  nlohmann::json list = nlohmann::json::array();
  for (auto& t : topics_) {
    const double rate_hz =
        interval_s > 0 ? static_cast<double>(t.received - t.received_at_snapshot) / interval_s
                       : 0.0;
    t.received_at_snapshot = t.received;
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(t.latencies, kWindow));
    const double p50 =
        stats::median(std::vector<double>(t.latency_ms.begin(),
                                          t.latency_ms.begin() + static_cast<std::ptrdiff_t>(n)))
            .value_or(0.0);
    list.push_back({{"topic", t.name},
                    {"received", t.received},
                    {"rate_hz", rate_hz},
                    {"latency_ms_p50", p50},
                    {"latency_ms_last", t.last_latency_ms}});
  }
  return {{"topics", list}};
}

}  // namespace vdr::viz
