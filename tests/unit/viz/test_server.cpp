// The server in process, over loopback: HTTP files and /stats, the
// WebSocket handshake with its subprotocol, serverInfo and advertise,
// message data frames, status replies to bad ops, a client that never reads
// losing only its own frames, and the close on stop.

#include <vdr/viz/channels.hpp>
#include <vdr/viz/hub.hpp>
#include <vdr/viz/protocol.hpp>
#include <vdr/viz/server.hpp>
#include <vdr/viz/static_files.hpp>

#include "ws_test_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

namespace vdr::viz {
namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;
namespace websocket = boost::beast::websocket;
using nlohmann::json;
using namespace std::chrono_literals;

// With the JSON of the Foxglove protocol's text messages.
class WsClient : public test::WsTestClient {
 public:
  using WsTestClient::WsTestClient;

  json read_json() {
    const auto m = read();
    if (!m || !m->text) {
      ADD_FAILURE() << "no text message";
      return json();
    }
    return json::parse(m->data);
  }
};

// Polls `condition` every 10 ms for up to 10 s.
template <class F>
bool eventually(F condition) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

class VizServer : public ::testing::Test {
 protected:
  static fs::path make_dir() {
    const fs::path base =
        fs::temp_directory_path() / ("vdr_viz_server_" + std::to_string(::getpid()));
    fs::remove_all(base);
    fs::create_directories(base / "web");
    fs::create_directories(base / "models");
    std::ofstream(base / "web/index.html") << "<!doctype html><title>vdr</title>";
    std::ofstream(base / "web/main.js") << "export {};";
    std::ofstream(base / "secret.txt") << "secret";
    return base;
  }
  ~VizServer() override { fs::remove_all(base); }

  static ServerConfig config() {
    ServerConfig c;
    c.port = 0;
    c.session_id = "test-session";
    return c;
  }

  std::uint32_t channel_id(const std::string& topic) const {
    for (const auto& c : hub.channels()) {
      if (c.channel.topic == topic) return c.channel.id;
    }
    return 0;
  }

  std::size_t subscriptions_of(std::uint16_t local_port) const {
    for (const auto& s : hub.stats()) {
      if (s.remote == "127.0.0.1:" + std::to_string(local_port)) return s.subscriptions;
    }
    return 0;
  }

  fs::path base = make_dir();
  Hub hub{channel_table(), 4};
  StaticFileResolver files{base / "web", base / "models"};
  Server dut{config(), hub, files};
};

TEST_F(VizServer, HttpServesFilesAndStatsAndRefusesTraversal) {
  const auto index = test::http_request(dut.port(), http::verb::get, "/");
  EXPECT_EQ(index.result(), http::status::ok);
  EXPECT_EQ(index.body(), "<!doctype html><title>vdr</title>");
  EXPECT_EQ(index[http::field::content_type], "text/html; charset=utf-8");
  const auto js = test::http_request(dut.port(), http::verb::get, "/app/main.js");
  EXPECT_EQ(js.result(), http::status::ok);
  EXPECT_EQ(js[http::field::content_type], "text/javascript; charset=utf-8");
  const auto head = test::http_request(dut.port(), http::verb::head, "/app/main.js");
  EXPECT_EQ(head.result(), http::status::ok);
  EXPECT_EQ(head[http::field::content_length], "10");
  // The target goes out exactly as written here: no client normalises it.
  for (const std::string target : {"/app/../secret.txt", "/app/%2e%2e/secret.txt",
                                   "/app//etc/passwd", "/models/../secret.txt"}) {
    const auto r = test::http_request(dut.port(), http::verb::get, target);
    EXPECT_EQ(r.result(), http::status::bad_request) << target;
    EXPECT_EQ(r.body().find("secret"), std::string::npos) << target;
  }
  EXPECT_EQ(test::http_request(dut.port(), http::verb::get, "/secret.txt").result(),
            http::status::not_found);
  EXPECT_EQ(test::http_request(dut.port(), http::verb::post, "/").result(),
            http::status::method_not_allowed);
  const auto stats = test::http_request(dut.port(), http::verb::get, "/stats");
  EXPECT_EQ(stats.result(), http::status::ok);
  EXPECT_EQ(stats[http::field::content_type], "application/json");
  const json s = json::parse(stats.body());
  EXPECT_EQ(s["name"], "vdr-viz");
  EXPECT_EQ(s["queue_limit"], 4);
  EXPECT_TRUE(s["clients"].is_array());
}

TEST_F(VizServer, HandshakeEchoesTheSubprotocolThenServerInfoAndAdvertise) {
  WsClient client(dut.port(), std::string("other, ") + kSubprotocol);
  EXPECT_EQ(client.subprotocol(), kSubprotocol);
  const json info = client.read_json();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "vdr-viz");
  EXPECT_EQ(info["sessionId"], "test-session");
  EXPECT_EQ(info["capabilities"], json::array());
  EXPECT_FALSE(info.contains("supportedEncodings"));
  const json advertise = client.read_json();
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 10u);
  std::vector<std::string> topics;
  for (const auto& c : advertise["channels"]) {
    topics.push_back(c["topic"]);
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_TRUE(json::parse(c["schema"].get<std::string>()).is_object()) << c["topic"];
  }
  EXPECT_EQ(topics, (std::vector<std::string>{
                        "/tf", "/scene", "/vdr/hand_state", "/vdr/contact_set",
                        "/vdr/contact_forces", "/vdr/grasp_status", "/vdr/grasp_event",
                        "/vdr/object_state", "/vdr/topic_stats", "/vdr/grasp_state"}));
}

TEST_F(VizServer, HandshakeWithoutTheSubprotocolIsRefused) {
  EXPECT_THROW(WsClient(dut.port(), ""), boost::beast::system_error);
  EXPECT_THROW(WsClient(dut.port(), "json"), boost::beast::system_error);
}

TEST_F(VizServer, SubscribedSamplesArriveAsMessageDataFrames) {
  hub.publish(kSceneChannel, 77, R"({"entities":[]})");  // latched before anyone subscribed
  WsClient client(dut.port(), kSubprotocol);
  client.read_json();
  client.read_json();
  client.send_text(
      R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":3},{"id":6,"channelId":2}]})");
  ASSERT_TRUE(eventually([&] { return subscriptions_of(client.local_port()) == 2; }));
  const auto latched = client.read();
  ASSERT_TRUE(latched && !latched->text);
  const MessageData scene = parse_message_data_frame(latched->data);
  EXPECT_EQ(scene.subscription_id, 6u);
  EXPECT_EQ(scene.timestamp_ns, 77u);
  EXPECT_EQ(scene.payload, R"({"entities":[]})");

  hub.publish(kHandStateChannel, 1'700'000'000'000'000'123ull, R"({"sequence":1})");
  const auto m = client.read();
  ASSERT_TRUE(m && !m->text);
  const MessageData d = parse_message_data_frame(m->data);
  EXPECT_EQ(d.subscription_id, 5u);
  EXPECT_EQ(d.timestamp_ns, 1'700'000'000'000'000'123ull);
  EXPECT_EQ(d.payload, R"({"sequence":1})");

  client.send_text(R"({"op":"unsubscribe","subscriptionIds":[5]})");
  ASSERT_TRUE(eventually([&] { return subscriptions_of(client.local_port()) == 1; }));
  hub.publish(kHandStateChannel, 2, R"({"sequence":2})");
  hub.publish(kSceneChannel, 3, R"({"entities":[1]})");
  const auto after = client.read();
  ASSERT_TRUE(after);
  EXPECT_EQ(parse_message_data_frame(after->data).subscription_id, 6u) << "unsubscribed frame sent";
}

TEST_F(VizServer, BadOpsGetAnErrorStatusAndTheConnectionStaysUp) {
  WsClient client(dut.port(), kSubprotocol);
  client.read_json();
  client.read_json();
  auto expect_status = [&](const std::string& needle) {
    const json s = client.read_json();
    EXPECT_EQ(s["op"], "status");
    EXPECT_EQ(s["level"], 2);
    EXPECT_NE(s["message"].get<std::string>().find(needle), std::string::npos) << s.dump();
  };
  client.send_text("{not json");
  expect_status("not JSON");
  client.send_text(R"({"op":"fly"})");
  expect_status("unknown op 'fly'");
  client.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})");
  expect_status("unknown channel 99");
  client.send_text(R"({"op":"unsubscribe","subscriptionIds":[8]})");
  expect_status("no subscription with id 8");
  client.send_binary(std::string("\x01\x00\x00\x00\x00", 5));
  expect_status("binary client messages are not supported");
  // Still served.
  client.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":7}]})");
  ASSERT_TRUE(eventually([&] { return subscriptions_of(client.local_port()) == 1; }));
  hub.publish(kGraspEventChannel, 9, R"({"kind":"attached"})");
  const auto m = client.read();
  ASSERT_TRUE(m && !m->text);
  EXPECT_EQ(parse_message_data_frame(m->data).payload, R"({"kind":"attached"})");
}

TEST_F(VizServer, AClientThatNeverReadsLosesOnlyItsOwnFrames) {
  // A small receive window: the stalled client's socket fills after a few frames.
  WsClient stalled(dut.port(), kSubprotocol, 4096);
  stalled.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":7}]})");
  WsClient reader(dut.port(), kSubprotocol);
  reader.read_json();
  reader.read_json();
  reader.send_text(R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":7}]})");
  ASSERT_TRUE(eventually([&] {
    return subscriptions_of(stalled.local_port()) == 1 &&
           subscriptions_of(reader.local_port()) == 1;
  }));
  // Events are never coalesced: every one must reach the reader, in order.
  constexpr int kEvents = 150;
  const std::string padding(32 * 1024, 'x');
  for (int i = 0; i < kEvents; ++i) {
    hub.publish(kGraspEventChannel, static_cast<std::uint64_t>(i),
                R"({"i":)" + std::to_string(i) + R"(,"pad":")" + padding + R"("})");
    const auto m = reader.read();
    ASSERT_TRUE(m && !m->text) << "event " << i;
    const MessageData d = parse_message_data_frame(m->data);
    ASSERT_EQ(d.timestamp_ns, static_cast<std::uint64_t>(i));
  }
  ClientStats s, r;
  const auto read_stats = [&] {
    for (const auto& c : hub.stats()) {
      if (c.remote == "127.0.0.1:" + std::to_string(stalled.local_port())) s = c;
      if (c.remote == "127.0.0.1:" + std::to_string(reader.local_port())) r = c;
    }
  };
  // The reader has every frame; the server counts a frame as sent once its
  // write completes, which may be just after the client read it.
  EXPECT_TRUE(eventually([&] {
    read_stats();
    return r.sent_frames == static_cast<std::uint64_t>(kEvents);
  }));
  EXPECT_EQ(r.dropped, 0u);
  EXPECT_EQ(r.sent_frames, static_cast<std::uint64_t>(kEvents));
  EXPECT_LE(s.queued, hub.queue_limit());
  EXPECT_GT(s.dropped, static_cast<std::uint64_t>(kEvents) / 2) << "sent " << s.sent_frames;
  EXPECT_EQ(s.pushed, static_cast<std::uint64_t>(kEvents));
  const json stats = dut.stats();
  EXPECT_EQ(stats["clients"].size(), 2u);
}

TEST_F(VizServer, StopSaysGoingAwayToClients) {
  WsClient client(dut.port(), kSubprotocol);
  client.read_json();
  client.read_json();
  // The client reads while the server stops: it answers the close frame.
  std::thread stopper([&] {
    std::this_thread::sleep_for(100ms);
    dut.stop();
  });
  EXPECT_FALSE(client.read());
  stopper.join();
  EXPECT_EQ(client.last_error(), websocket::error::closed);
  EXPECT_EQ(client.close_reason().code, websocket::close_code::going_away);
  dut.stop();  // idempotent
}

TEST_F(VizServer, StopClosesAClientThatDoesNotReadToo) {
  WsClient client(dut.port(), kSubprotocol, 4096);
  client.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":7}]})");
  ASSERT_TRUE(eventually([&] { return subscriptions_of(client.local_port()) == 1; }));
  const std::string padding(64 * 1024, 'x');
  for (int i = 0; i < 20; ++i) hub.publish(kGraspEventChannel, 1, padding);
  ASSERT_TRUE(eventually([&] {
    for (const auto& c : hub.stats()) {
      if (c.dropped > 0) return true;
    }
    return false;
  }));
  dut.stop();
  EXPECT_TRUE(hub.stats().empty()) << "the connection outlived stop()";
}

TEST(VizServerErrors, ErrorsNameTheAddress) {
  Hub hub(channel_table(), 4);
  StaticFileResolver files("/nonexistent", "/nonexistent");
  ServerConfig c;
  c.bind_address = "not-an-address";
  try {
    Server dut(c, hub, files);
    FAIL();
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("'not-an-address' is not an IP address"),
              std::string::npos);
  }
  ServerConfig first;
  first.port = 0;
  Server taken(first, hub, files);
  ServerConfig second;
  second.port = taken.port();
  try {
    Server dut(second, hub, files);
    FAIL();
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(taken.port())),
              std::string::npos)
        << e.what();
  }
  ServerConfig bad_rate;
  bad_rate.port = 0;
  bad_rate.max_rate_hz = 0.0;
  EXPECT_THROW(Server(bad_rate, hub, files), std::invalid_argument);
}

}  // namespace
}  // namespace vdr::viz
