// A viewer never slows the pipeline. The grasp pipeline runs as separate
// processes with vdr-viz (deploy/deployments/viz.yaml, --max-rate-hz 20,
// --queue-limit 4), twice: once with one WebSocket client that reads, once
// with that client and a second one that does the handshake, subscribes to
// every channel and then never reads again (its socket fills up after a
// few frames). In both runs every stage delivers every sample in order; with
// the stalled client, its drop counter in /stats grows while the reading
// client loses nothing and keeps receiving frames at about the capped rate
// (frames counted, bounded by the rate times the time they took to arrive).
// The pipeline's HandState latency is printed for both runs, never asserted.

#include "viz_pipeline.hpp"
#include "ws_test_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>

namespace vdr {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr double kMaxRateHz = 20.0;
constexpr std::size_t kQueueLimit = 4;
// Every channel vdr-viz advertises (docs/viz.md, "Channels"); the robot's five stay empty here.
constexpr std::size_t kChannels = 15;

// Handshake, serverInfo and advertise, then a subscription to `topics`
// (all when empty) with subscription id = channel id. Blocking.
class Client {
 public:
  Client(std::uint16_t port, const std::vector<std::string>& topics, int receive_buffer_bytes = 0)
      : ws_(port, "foxglove.websocket.v1", receive_buffer_bytes) {
    remote_name_ = "127.0.0.1:" + std::to_string(ws_.local_port());
    const auto info = ws_.read();  // serverInfo
    const auto advertise_message = ws_.read();
    if (!info || !advertise_message) throw std::runtime_error("no serverInfo and advertise");
    const json advertise = json::parse(advertise_message->data);
    json subscriptions = json::array();
    for (const auto& c : advertise["channels"]) {
      const std::string topic = c["topic"];
      if (!topics.empty() && std::find(topics.begin(), topics.end(), topic) == topics.end())
        continue;
      channel_by_topic_[topic] = c["id"];
      subscriptions.push_back({{"id", c["id"]}, {"channelId", c["id"]}});
    }
    ws_.send_text(json{{"op", "subscribe"}, {"subscriptions", subscriptions}}.dump());
  }

  // How vdr-viz's /stats names this client.
  const std::string& remote_name() const { return remote_name_; }
  std::uint32_t channel(const std::string& topic) const { return channel_by_topic_.at(topic); }
  std::size_t subscriptions() const { return channel_by_topic_.size(); }

 protected:
  test::WsTestClient ws_;
  std::map<std::string, std::uint32_t> channel_by_topic_;
  std::string remote_name_;
};

// Reads on a thread of its own and keeps every frame's channel and stamp.
class ReadingClient : public Client {
 public:
  ReadingClient(std::uint16_t port, const std::vector<std::string>& topics) : Client(port, topics) {
    thread_ = std::thread([this] {
      for (;;) {
        const auto m = ws_.read(std::chrono::hours(1));
        if (!m) break;
        const std::string& data = m->data;
        if (data.size() < 13 || data[0] != 0x01) continue;
        std::uint32_t id = 0;
        std::uint64_t stamp = 0;
        for (int i = 0; i < 4; ++i)
          id |= std::uint32_t{static_cast<std::uint8_t>(data[1 + i])} << (8 * i);
        for (int i = 0; i < 8; ++i)
          stamp |= std::uint64_t{static_cast<std::uint8_t>(data[5 + i])} << (8 * i);
        std::lock_guard<std::mutex> lock(mutex_);
        frames_.push_back({id, stamp, std::chrono::steady_clock::now()});
      }
    });
  }
  ~ReadingClient() { stop(); }

  // Ends the reads (shutdown(2) is safe while the thread blocks in read).
  void stop() {
    if (!thread_.joinable()) return;
    ::shutdown(ws_.native_handle(), SHUT_RDWR);
    thread_.join();
  }

  struct Count {
    std::size_t frames{0};
    double span_s{0};  // from the first of them to the last, as received here
  };
  // Frames of `topic` whose stamp lies in [from_ns, to_ns].
  Count count(const std::string& topic, std::uint64_t from_ns, std::uint64_t to_ns) {
    const std::uint32_t id = channel(topic);
    std::lock_guard<std::mutex> lock(mutex_);
    Count c;
    std::optional<std::chrono::steady_clock::time_point> first, last;
    for (const auto& f : frames_) {
      if (f.subscription != id || f.stamp_ns < from_ns || f.stamp_ns > to_ns) continue;
      ++c.frames;
      if (!first) first = f.received;
      last = f.received;
    }
    if (first) c.span_s = std::chrono::duration<double>(*last - *first).count();
    return c;
  }

 private:
  struct Frame {
    std::uint32_t subscription;
    std::uint64_t stamp_ns;  // message time: when vdr-viz received the sample
    std::chrono::steady_clock::time_point received;
  };
  std::thread thread_;
  std::mutex mutex_;
  std::vector<Frame> frames_;
};

json get_stats(std::uint16_t port) {
  return json::parse(test::http_request(port, boost::beast::http::verb::get, "/stats").body());
}

std::optional<json> client_stats(const json& stats, const std::string& remote) {
  for (const auto& c : stats["clients"]) {
    if (c["remote"] == remote) return c;
  }
  return std::nullopt;
}

struct RunResult {
  double hand_latency_p50_ms{0};
  std::uint64_t published{0};
  double window_s{0};       // glove time from the first to the last HandState
  ReadingClient::Count tf;  // of the run's samples
  ReadingClient::Count hand_state;
  json reader_end;
  json stalled_mid;
  json stalled_end;
  json reader_mid;
};

void run(int domain, bool with_stalled_client, RunResult& out) {
  test::VizPipeline pipeline(domain, with_stalled_client ? "vdr-viz-stalled" : "vdr-viz-reading",
                             {"--max-rate-hz", "20", "--queue-limit", "4"});
  SCOPED_TRACE("logs in " + pipeline.dir());
  ASSERT_NO_FATAL_FAILURE(pipeline.start());
  const std::uint16_t port = pipeline.viz_port();

  ReadingClient reader(port, {"/tf", "/vdr/hand_state"});
  std::optional<Client> stalled;
  // A tiny receive window: after the first frames nothing more gets through.
  if (with_stalled_client) stalled.emplace(port, std::vector<std::string>{}, 4096);
  const auto subscribed_deadline = std::chrono::steady_clock::now() + 20s;
  for (;;) {
    const json s = get_stats(port);
    const auto r = client_stats(s, reader.remote_name());
    bool ready = r && (*r)["subscriptions"] == 2;
    if (stalled) {
      const auto st = client_stats(s, stalled->remote_name());
      ready = ready && st && (*st)["subscriptions"] == kChannels;
    }
    if (ready) break;
    ASSERT_LT(std::chrono::steady_clock::now(), subscribed_deadline) << s.dump(2);
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(reader.subscriptions(), 2u);
  if (stalled) {
    ASSERT_EQ(stalled->subscriptions(), kChannels);
  }

  pipeline.release_glove();
  // Midway (5 s of the 13 s scenario), and at the end.
  const auto mid_deadline = std::chrono::steady_clock::now() + 60s;
  while (pipeline.recording().hands() < 500 && std::chrono::steady_clock::now() < mid_deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(pipeline.recording().hands(), 500u) << "the pipeline did not run";
  const json mid = get_stats(port);
  ASSERT_NO_FATAL_FAILURE(pipeline.wait_until_done());
  std::this_thread::sleep_for(500ms);  // the last rounds go out
  const json end = get_stats(port);
  const std::string stalled_name = stalled ? stalled->remote_name() : "";
  reader.stop();
  stalled.reset();
  ASSERT_NO_FATAL_FAILURE(pipeline.stop());

  auto& rec = pipeline.recording();
  out.published = pipeline.published();
  // Every stage delivered every glove sample, in order.
  EXPECT_EQ(test::check_complete(rec.hand_sequences, out.published), "") << "HandState";
  EXPECT_EQ(test::check_complete(rec.contact_sequences, out.published), "") << "ContactSet";
  EXPECT_EQ(test::check_complete(rec.force_sequences, out.published), "") << "ContactForces";
  EXPECT_EQ(test::check_complete(rec.status_sequences, out.published), "") << "GraspStatus";
  out.hand_latency_p50_ms = test::median(rec.hand_latency_ms);
  ASSERT_FALSE(rec.hand_states.empty());
  const std::uint64_t first = rec.hand_states.begin()->first;
  const std::uint64_t last = rec.hand_states.rbegin()->first;
  out.window_s = static_cast<double>(last - first) * 1e-9;
  out.tf = reader.count("/tf", first, last);
  out.hand_state = reader.count("/vdr/hand_state", first, last);
  const auto reader_mid = client_stats(mid, reader.remote_name());
  const auto reader_end = client_stats(end, reader.remote_name());
  ASSERT_TRUE(reader_mid && reader_end) << end.dump(2);
  out.reader_mid = *reader_mid;
  out.reader_end = *reader_end;
  if (with_stalled_client) {
    const auto s_mid = client_stats(mid, stalled_name);
    const auto s_end = client_stats(end, stalled_name);
    ASSERT_TRUE(s_mid && s_end) << end.dump(2);
    out.stalled_mid = *s_mid;
    out.stalled_end = *s_end;
  }
}

// The reading client: nothing dropped (two channels, each coalesced, never
// more than the limit of four waiting), and frames at about the capped
// rate: a round holds at most one frame per channel and rounds start at
// least 1 / kMaxRateHz apart, so N frames of a channel take at least
// (N - 1) / kMaxRateHz to arrive (two frames more of slack: delivery jitter
// at either end of the span); and the sender keeps up, at least 40 % of
// the cap over the time they took (a loaded machine, or a sanitizer build,
// slows the pipeline, whose frames then arrive over a longer time: the
// count is bounded by that time, not by the run's glove time).
void expect_reader_served(const RunResult& r) {
  EXPECT_EQ(r.reader_end["dropped"], 0) << r.reader_end.dump();
  EXPECT_GT(r.window_s, 5.0);
  for (const auto& [name, c] :
       {std::pair{"/tf", r.tf}, std::pair{"/vdr/hand_state", r.hand_state}}) {
    EXPECT_GT(c.frames, 10u) << name;
    EXPECT_LE(static_cast<double>(c.frames), kMaxRateHz * c.span_s + 3.0)
        << name << ": " << c.frames << " frames in " << c.span_s << " s";
    EXPECT_GE(static_cast<double>(c.frames), 0.4 * kMaxRateHz * c.span_s)
        << name << ": " << c.frames << " frames in " << c.span_s << " s";
    EXPECT_LT(c.frames, r.published) << name << ": not one frame per sample";
  }
}

TEST(VizBackpressure, AStalledClientDropsItsOwnFramesAndNeverSlowsThePipeline) {
  RunResult reading_only;
  run(VDR_TEST_DOMAIN, false, reading_only);
  ASSERT_FALSE(HasFatalFailure());
  expect_reader_served(reading_only);

  RunResult with_stalled;
  run(VDR_TEST_DOMAIN + 1, true, with_stalled);
  ASSERT_FALSE(HasFatalFailure());
  expect_reader_served(with_stalled);
  // The stalled client's queue stays within the limit and sheds the oldest
  // frames, more and more, while its socket accepts nothing more.
  const json& s_mid = with_stalled.stalled_mid;
  const json& s_end = with_stalled.stalled_end;
  EXPECT_GT(s_mid["dropped"].get<std::uint64_t>(), 0u) << s_mid.dump();
  EXPECT_GT(s_end["dropped"].get<std::uint64_t>(), s_mid["dropped"].get<std::uint64_t>())
      << s_end.dump();
  EXPECT_LE(s_end["queued"].get<std::size_t>(), kQueueLimit);
  const auto stalled_sent =
      s_end["sent_frames"].get<std::uint64_t>() - s_mid["sent_frames"].get<std::uint64_t>();
  const auto reader_sent = with_stalled.reader_end["sent_frames"].get<std::uint64_t>() -
                           with_stalled.reader_mid["sent_frames"].get<std::uint64_t>();
  EXPECT_LT(stalled_sent * 4, reader_sent)
      << "the stalled client was sent " << stalled_sent << " frames in the second half, the "
      << "reading one " << reader_sent;

  std::cout << std::fixed << std::setprecision(2)
            << "HandState latency p50 (glove sample -> test reader): "
            << reading_only.hand_latency_p50_ms << " ms with one reading client, "
            << with_stalled.hand_latency_p50_ms << " ms with a stalled client as well\n"
            << "reading client, /tf frames of the run (" << with_stalled.window_s
            << " s of glove time): " << reading_only.tf.frames << " in " << reading_only.tf.span_s
            << " s and " << with_stalled.tf.frames << " in " << with_stalled.tf.span_s << " s (cap "
            << kMaxRateHz << " Hz), of " << with_stalled.published << " HandStates\n"
            << "stalled client: dropped " << s_mid["dropped"] << " midway, " << s_end["dropped"]
            << " at the end; replaced " << s_end["replaced"] << ", sent " << s_end["sent_frames"]
            << ", queued " << s_end["queued"] << "\n";
}

}  // namespace
}  // namespace vdr
