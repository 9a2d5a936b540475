#pragma once
// Helpers of the space-link tests: participants on a segment, a reader that
// records the one-way latency (source timestamp to reception, both on this
// host's system clock) of every sample it receives, and the setup of a
// crossing test (one writer, its readers, each on a participant of its own).

#include <vdr/dds/dds.hpp>

#include <vdr_idl/glove.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vdr::dds::link_test {

inline ParticipantConfig participant_config(const std::string& name, int domain,
                                            const std::string& segment,
                                            const std::string& link_text,
                                            const std::string& profiles_file,
                                            const std::string& profile) {
  ParticipantConfig c;
  c.domain_id = domain;
  c.name = name;
  c.segment = segment;
  c.link = link::parse_link_config(link_text);
  c.profiles_file = profiles_file;
  c.participant_profile = profile;
  return c;
}

inline msg::HandCommand command(std::uint64_t seq) {
  msg::HandCommand c;
  c.source_id("link-test");
  c.header().sequence_number(seq);
  c.closure(0.5);
  return c;
}

// Latency samples of one reader, keyed by sequence number (duplicates would
// show as a count above one).
class LatencyLog {
 public:
  void add(std::uint64_t seq, const SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex_);
    latency_s_[seq].push_back(static_cast<double>(info.reception_stamp_ns - info.source_stamp_ns) *
                              1e-9);
  }
  std::size_t distinct() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latency_s_.size();
  }
  std::map<std::uint64_t, std::vector<double>> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latency_s_;
  }
  std::vector<double> latencies() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> out;
    for (const auto& [seq, values] : latency_s_)
      out.insert(out.end(), values.begin(), values.end());
    return out;
  }
  // Waits until `count` distinct samples arrived or `timeout` passed.
  bool wait_for(std::size_t count, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (distinct() < count) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::uint64_t, std::vector<double>> latency_s_;
};

// A reader whose callback fills a LatencyLog. `participant` must outlive it.
struct LoggingReader {
  LoggingReader(Participant& participant, const std::string& topic, QosClass qos)
      : log(std::make_unique<LatencyLog>()),
        reader(participant, topic, qos,
               [l = log.get()](const msg::HandCommand& c, const SampleInfo& info) {
                 l->add(c.header().sequence_number(), info);
               }) {}
  std::unique_ptr<LatencyLog> log;
  Reader<msg::HandCommand> reader;
};

inline double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// Writes samples 1..count at a fixed period on absolute deadlines.
inline void write_periodic(Writer<msg::HandCommand>& writer, std::uint64_t count,
                           std::chrono::microseconds period) {
  auto next = std::chrono::steady_clock::now();
  for (std::uint64_t seq = 1; seq <= count; ++seq) {
    writer.write(command(seq));
    next += period;
    std::this_thread::sleep_until(next);
  }
}

// One HandCommand writer and its logging readers on one topic, each on a
// participant of its own, made from the given configs (the writer's first).
// The entities go before the participants (members in that order).
class Crossing {
 public:
  Crossing(const ParticipantConfig& writer_config,
           const std::vector<ParticipantConfig>& reader_configs, const std::string& topic,
           QosClass qos) {
    participants_.push_back(std::make_unique<Participant>(writer_config));
    for (const auto& c : reader_configs) participants_.push_back(std::make_unique<Participant>(c));
    writer_ = std::make_unique<Writer<msg::HandCommand>>(*participants_.front(), topic, qos);
    for (std::size_t i = 1; i < participants_.size(); ++i) {
      readers_.push_back(std::make_unique<LoggingReader>(*participants_[i], topic, qos));
    }
  }

  // Discovery both ways within `timeout`: the writer matched every reader and
  // every reader the writer.
  ::testing::AssertionResult matched(std::chrono::milliseconds timeout) const {
    const int readers = static_cast<int>(readers_.size());
    if (!writer_->wait_for_readers(readers, timeout)) {
      return ::testing::AssertionFailure()
             << "the writer matched " << writer_->stats().matched_readers << " of " << readers
             << " readers";
    }
    for (std::size_t i = 0; i < readers_.size(); ++i) {
      if (!readers_[i]->reader.wait_for_writers(1, timeout)) {
        return ::testing::AssertionFailure() << "reader " << i << " matched no writer";
      }
    }
    return ::testing::AssertionSuccess();
  }

  // Writes samples 1..count every `period`, then waits up to `settle` for
  // reader `i` to hold all of them.
  void write_and_wait(std::uint64_t count, std::chrono::microseconds period,
                      std::chrono::milliseconds settle, std::size_t i = 0) {
    write_periodic(*writer_, count, period);
    log(i).wait_for(count, settle);
  }
  // Reader `i` holds the latencies of at least 95 % of `count` samples: best
  // effort over UDP on a loaded machine may lose a few, no more.
  ::testing::AssertionResult received_most(std::uint64_t count, std::size_t i = 0) {
    const std::size_t received = log(i).latencies().size();
    if (received >= count * 95 / 100) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "reader " << i << " received " << received << " of " << count << " samples";
  }

  Writer<msg::HandCommand>& writer() { return *writer_; }
  // The log of reader `i`, in the order of the reader configs.
  LatencyLog& log(std::size_t i = 0) { return *readers_.at(i)->log; }

 private:
  // [0] the writer's, then one per reader.
  std::vector<std::unique_ptr<Participant>> participants_;
  std::unique_ptr<Writer<msg::HandCommand>> writer_;
  std::vector<std::unique_ptr<LoggingReader>> readers_;
};

}  // namespace vdr::dds::link_test
