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

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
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

  // The connection still works: a subscription is taken and its samples arrive.
  void expect_still_served(WsClient& client) {
    client.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":7}]})");
    ASSERT_TRUE(eventually([&] { return subscriptions_of(client.local_port()) == 1; }));
    hub.publish(kGraspEventChannel, 9, R"({"kind":"attached"})");
    const auto m = client.read();
    ASSERT_TRUE(m && !m->text);
    EXPECT_EQ(parse_message_data_frame(m->data).payload, R"({"kind":"attached"})");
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
  // On loopback without a token: a request for another host name (a page
  // whose name was pointed at 127.0.0.1) is refused.
  EXPECT_EQ(
      test::http_request(dut.port(), http::verb::get, "/", {{"Host", "evil.example:80"}}).result(),
      http::status::forbidden);
  EXPECT_EQ(
      test::http_request(dut.port(), http::verb::get, "/", {{"Host", "localhost:80"}}).result(),
      http::status::ok);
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
  ASSERT_EQ(advertise["channels"].size(), 15u);
  std::vector<std::string> topics;
  for (const auto& c : advertise["channels"]) {
    topics.push_back(c["topic"]);
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_TRUE(json::parse(c["schema"].get<std::string>()).is_object()) << c["topic"];
  }
  EXPECT_EQ(topics,
            (std::vector<std::string>{"/tf", "/scene", "/vdr/hand_state", "/vdr/contact_set",
                                      "/vdr/contact_forces", "/vdr/grasp_status",
                                      "/vdr/grasp_event", "/vdr/object_state", "/vdr/topic_stats",
                                      "/vdr/grasp_state", "/robot/tf", "/robot/scene",
                                      "/robot/state", "/robot/command_ack", "/robot/predictive"}));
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
  expect_still_served(client);
}

// "id":1e400 is beyond double's range: the JSON parser's out_of_range used to
// escape the read handler, so the client got no status and was never read again.
TEST_F(VizServer, ANumberBeyondDoubleGetsAnErrorStatusAndTheConnectionKeepsWorking) {
  WsClient client(dut.port(), kSubprotocol);
  client.read_json();
  client.read_json();
  client.send_text(R"({"op":"subscribe","subscriptions":[{"id":1e400,"channelId":7}]})");
  const json s = client.read_json();
  EXPECT_EQ(s["op"], "status");
  EXPECT_EQ(s["level"], 2);
  EXPECT_NE(s["message"].get<std::string>().find("1e400"), std::string::npos) << s.dump();
  client.send_text(R"({"op":"unsubscribe","subscriptionIds":[1e400]})");
  EXPECT_EQ(client.read_json()["op"], "status");
  expect_still_served(client);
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

// A raw request and everything the server answers until it closes (10 s at most).
std::string raw_exchange(std::uint16_t port, const std::string& request);
int connect_raw(std::uint16_t port);

// The limits in process: a token on HTTP and the upgrade, the header limit
// (431), the connection limit (503) and the idle timeout, with small limits.
class VizServerLimits : public ::testing::Test {
 protected:
  static ServerConfig config() {
    ServerConfig c;
    c.port = 0;
    c.token = "tok-123";
    c.max_header_bytes = 2048;
    c.max_connections = 3;
    c.idle_timeout = 2s;  // long enough to count the held connections first
    return c;
  }
  std::string get(const std::string& target, const std::string& headers = "") {
    return raw_exchange(dut.port(), "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + headers +
                                        "Connection: close\r\n\r\n");
  }
  Hub hub{channel_table(), 4};
  StaticFileResolver files{"/nonexistent", "/nonexistent"};
  Server dut{config(), hub, files};
};

TEST_F(VizServerLimits, TokenHeadersConnectionsAndIdleClients) {
  const std::string bearer = "Authorization: Bearer tok-123\r\n";
  EXPECT_EQ(get("/stats").substr(0, 12), "HTTP/1.1 401");
  EXPECT_EQ(get("/stats?token=tok-12").substr(0, 12), "HTTP/1.1 403");
  EXPECT_EQ(get("/stats", bearer).substr(0, 12), "HTTP/1.1 200");
  const std::string redirect = get("/?token=tok-123&x=1");
  EXPECT_EQ(redirect.substr(0, 12), "HTTP/1.1 303");
  EXPECT_NE(redirect.find("\r\nLocation: /?x=1\r\n"), std::string::npos) << redirect;
  EXPECT_NE(redirect.find("\r\nSet-Cookie: vdr_viz_token_" + std::to_string(dut.port()) +
                          "=tok-123; Path=/; HttpOnly; SameSite=Strict\r\n"),
            std::string::npos)
      << redirect;
  EXPECT_THROW(WsClient(dut.port(), kSubprotocol), boost::beast::system_error);
  {
    test::WsTestClient ws(dut.port(), kSubprotocol, 0, "/?token=tok-123");
    EXPECT_TRUE(ws.read());
  }

  EXPECT_EQ(get("/stats", bearer + "X-Pad: " + std::string(1500, 'a') + "\r\n").substr(0, 12),
            "HTTP/1.1 200");
  EXPECT_EQ(get("/stats", bearer + "X-Pad: " + std::string(3000, 'a') + "\r\n").substr(0, 12),
            "HTTP/1.1 431");

  // Three open connections that send nothing: the fourth is answered 503.
  std::vector<int> held;
  for (int i = 0; i < 3; ++i) held.push_back(connect_raw(dut.port()));
  ASSERT_TRUE(eventually([&] { return dut.stats()["connections"] == 3; }));
  EXPECT_EQ(get("/stats", bearer).substr(0, 12), "HTTP/1.1 503");
  EXPECT_EQ(dut.stats()["refused_connections"], 1);
  // They say nothing: each is closed after the idle timeout, and the server serves again.
  for (const int fd : held) {
    pollfd p{fd, POLLIN, 0};
    ASSERT_GT(poll(&p, 1, 10000), 0) << "an idle connection stayed open";
    char c;
    EXPECT_LE(::recv(fd, &c, 1, 0), 0) << "sent data instead of closing";
    ::close(fd);
  }
  ASSERT_TRUE(eventually([&] { return dut.stats()["connections"] == 0; }));
  EXPECT_EQ(get("/stats", bearer).substr(0, 12), "HTTP/1.1 200");
}

TEST(VizServerLimitsErrors, BadTokensAndLimitsAreRefused) {
  Hub hub(channel_table(), 4);
  StaticFileResolver files("/nonexistent", "/nonexistent");
  ServerConfig c;
  c.port = 0;
  c.token = "with space";
  EXPECT_THROW(Server(c, hub, files), std::invalid_argument);
  c.token = "";
  c.max_connections = 0;
  EXPECT_THROW(Server(c, hub, files), std::invalid_argument);
  c.max_connections = 1;
  c.idle_timeout = 0ms;
  EXPECT_THROW(Server(c, hub, files), std::invalid_argument);
}

// CPU time (user + system) of process `pid` so far, in clock ticks.
long cpu_ticks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Fields after the command name, which is in parentheses and may hold spaces.
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stol(field);
    if (i == 15) stime = std::stol(field);
  }
  return utime + stime;
}

// Everything readable on `fd` within `timeout`, appended to `out`.
void read_available(int fd, std::string& out, std::chrono::milliseconds timeout) {
  pollfd p{fd, POLLIN, 0};
  char buffer[4096];
  while (poll(&p, 1, static_cast<int>(timeout.count())) > 0) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
    timeout = 0ms;
  }
}

int connect_raw(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && ::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

std::string raw_exchange(std::uint16_t port, const std::string& request) {
  const int fd = connect_raw(port);
  if (fd < 0) return "connect failed";
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  std::string out;
  pollfd p{fd, POLLIN, 0};
  char buffer[4096];
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

// At its file-descriptor limit with 400 clients, vdr-viz's acceptor used to
// spin at 100 % CPU serving no one. The server runs in a child whose
// RLIMIT_NOFILE is 64; 200 connections (that never send a request) exhaust
// it. The server logs it once, backs off (CPU well below a core), and once
// they close it serves a WebSocket client again.
TEST(VizServerDescriptors, AtTheLimitTheAcceptorBacksOffAndServesAgainWhenClientsClose) {
  int port_pipe[2], log_pipe[2], stop_pipe[2];
  ASSERT_EQ(pipe(port_pipe), 0);
  ASSERT_EQ(pipe(log_pipe), 0);
  ASSERT_EQ(pipe(stop_pipe), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(port_pipe[0]);
    ::close(log_pipe[0]);
    ::close(stop_pipe[1]);
    const rlimit limit{64, 64};
    if (setrlimit(RLIMIT_NOFILE, &limit) != 0) _exit(3);
    {
      Hub hub(channel_table(), 4);
      StaticFileResolver files("/nonexistent", "/nonexistent");
      ServerConfig c;
      c.port = 0;
      const int log_fd = log_pipe[1];
      c.log = [log_fd](const std::string& line) {
        const std::string text = line + "\n";
        [[maybe_unused]] const auto n = ::write(log_fd, text.data(), text.size());
      };
      Server dut(c, hub, files);
      const std::uint16_t port = dut.port();
      if (::write(port_pipe[1], &port, sizeof port) != sizeof port) _exit(4);
      char byte = 0;
      [[maybe_unused]] const auto n = ::read(stop_pipe[0], &byte, 1);  // until the parent says
      dut.stop();
    }
    _exit(0);
  }
  ::close(port_pipe[1]);
  ::close(log_pipe[1]);
  ::close(stop_pipe[0]);
  std::uint16_t port = 0;
  ASSERT_EQ(::read(port_pipe[0], &port, sizeof port), static_cast<ssize_t>(sizeof port));

  std::vector<int> clients;
  for (int i = 0; i < 200; ++i) {
    const int fd = connect_raw(port);
    if (fd >= 0) clients.push_back(fd);
  }
  EXPECT_GT(clients.size(), 64U) << "the backlog took too few connections to reach the limit";
  std::string log;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (log.find("cannot accept") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    read_available(log_pipe[0], log, 100ms);
  }
  ASSERT_NE(log.find("cannot accept a connection: Too many open files"), std::string::npos) << log;

  // Spinning took a whole core (100 ticks a second); backing off, a few wakes.
  const long ticks_per_s = sysconf(_SC_CLK_TCK);
  const long before = cpu_ticks(child);
  std::this_thread::sleep_for(1s);
  const long used = cpu_ticks(child) - before;
  EXPECT_LT(used, ticks_per_s / 4) << used << " ticks of CPU in 1 s at the descriptor limit";
  std::cout << "CPU of the server at its descriptor limit: " << used << " of " << ticks_per_s
            << " ticks in 1 s\n";
  read_available(log_pipe[0], log, 0ms);

  for (const int fd : clients) ::close(fd);
  bool served = false;
  for (int attempt = 0; attempt < 100 && !served; ++attempt) {
    try {
      WsClient client(port, kSubprotocol);
      const auto m = client.read(5s);
      served = m && m->text && json::parse(m->data)["op"] == "serverInfo";
    } catch (const std::exception&) {
      std::this_thread::sleep_for(100ms);  // a slot is not free yet
    }
  }
  EXPECT_TRUE(served) << "no WebSocket client served after the others closed";
  read_available(log_pipe[0], log, 200ms);
  // Once per episode at the limit, not once per attempt (ten a second): a
  // connection that closes while the others are being opened can end an
  // episode and let the next one begin, so a few episodes may be logged.
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = log.find(what); at != std::string::npos; at = log.find(what, at + 1)) ++n;
    return n;
  };
  const std::size_t stuck = count("cannot accept"), again = count("accepting connections again");
  EXPECT_GE(stuck, 1u) << log;
  EXPECT_LE(stuck, 3u) << "logged per attempt, not per episode:\n" << log;
  EXPECT_TRUE(again == stuck || again + 1 == stuck) << "episodes do not alternate:\n" << log;
  EXPECT_NE(log.find("accepting connections again"), std::string::npos) << log;

  ::close(stop_pipe[1]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  ::close(port_pipe[0]);
  ::close(log_pipe[0]);
}

}  // namespace
}  // namespace vdr::viz
