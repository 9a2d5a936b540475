// What vdr-viz lets in, probed from outside: the real program on loopback,
// requests written byte for byte on raw sockets (no client library
// normalises a target or a header). With a token, no request and no
// WebSocket upgrade is served without it; no path outside its roots is
// served however it is spelt; headers beyond the limit are answered 431,
// connections beyond the limit 503; a client that sends part of a header
// and stops is closed; a package:// mesh outside the models folder, found
// through --package-path, is served under its listed URL, and nothing
// beside it. Every case starts its own vdr-viz (DDS domain VDR_TEST_DOMAIN;
// it only reads, so the cases do not disturb each other).

#include "process.hpp"
#include "ws_test_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vdr {
namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kModels = std::string(VDR_SOURCE_DIR) + "/deploy/models";
constexpr const char* kToken = "3f9c2a7d51e84b06a1c4d2e8f0b7a963";
constexpr const char* kSubprotocol = "foxglove.websocket.v1";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One vdr-viz on any free port, stopped (SIGTERM) at the end.
class Viz {
 public:
  explicit Viz(const std::string& name, const std::vector<std::string>& args = {},
               bool expect_start = true)
      : dir_(test::make_temp_dir(name)) {
    std::vector<std::string> argv{
        VDR_VIZ,        "--port", "0", "--domain", std::to_string(VDR_TEST_DOMAIN),
        "--models-dir", kModels};
    bool has_model = false;
    for (const auto& a : args) has_model = has_model || a == "--model";
    if (!has_model) {
      argv.push_back("--model");
      argv.push_back(kModels + "/vdr_hand.urdf");
    }
    argv.insert(argv.end(), args.begin(), args.end());
    process_ = std::make_unique<test::Process>(argv, dir_ + "/viz.log");
    if (!expect_start) return;
    const std::regex port_line(R"(viewer at http://127\.0\.0\.1:([0-9]+)/)");
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    std::smatch m;
    std::string text;
    while (std::chrono::steady_clock::now() < deadline && process_->running()) {
      text = log();
      if (std::regex_search(text, m, port_line)) {
        port_ = static_cast<std::uint16_t>(std::stoi(m[1]));
        return;
      }
      std::this_thread::sleep_for(50ms);
    }
    ADD_FAILURE() << "vdr-viz printed no port:\n" << log();
  }
  ~Viz() {
    if (process_->running()) {
      process_->signal(SIGTERM);
      const auto status = process_->wait(15s);
      EXPECT_TRUE(status.has_value() && *status == 0) << log();
    }
    if (!::testing::Test::HasFailure()) fs::remove_all(dir_);
  }
  std::uint16_t port() const { return port_; }
  std::string log() const { return process_->log(); }
  const std::string& dir() const { return dir_; }
  std::optional<int> wait(std::chrono::milliseconds timeout) { return process_->wait(timeout); }

 private:
  std::string dir_;
  std::unique_ptr<test::Process> process_;
  std::uint16_t port_{0};
};

int connect_to(std::uint16_t port) {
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

bool send_all(int fd, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads until the server closes (true) or `timeout` passes (false).
bool read_until_closed(int fd, std::string& out, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left <= 0ms) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) return true;  // EOF, or reset: closed either way
    out.append(buffer, static_cast<std::size_t>(n));
  }
}

// Sends `request` as it is, returns everything the server answers until it closes.
std::string exchange_raw(std::uint16_t port, const std::string& request) {
  const int fd = connect_to(port);
  if (fd < 0) return "connect failed";
  std::string out;
  if (send_all(fd, request)) read_until_closed(fd, out, 10s);
  ::close(fd);
  return out;
}

// A GET of `target`, exactly as written, with extra header lines.
std::string get(std::uint16_t port, const std::string& target, const std::string& headers = "") {
  return exchange_raw(port, "GET " + target +
                                " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n" +
                                headers + "Connection: close\r\n\r\n");
}

int status_of(const std::string& response) {
  static const std::regex status_line(R"(^HTTP/1\.1 ([0-9]{3}) )");
  std::smatch m;
  if (!std::regex_search(response, m, status_line)) return 0;
  return std::stoi(m[1]);
}

std::string header_of(const std::string& response, const std::string& name) {
  const std::regex line("\r\n" + name + ": ([^\r]*)\r\n", std::regex::icase);
  std::smatch m;
  return std::regex_search(response, m, line) ? std::string(m[1]) : "";
}

std::string body_of(const std::string& response) {
  const auto at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

std::string bearer() { return std::string("Authorization: Bearer ") + kToken + "\r\n"; }

TEST(VizSecurity, EveryRequestAndTheWebSocketNeedTheToken) {
  ::setenv("VDR_VIZ_TOKEN", kToken, 1);
  Viz viz("vdr-viz-token");
  ::unsetenv("VDR_VIZ_TOKEN");
  ASSERT_NE(viz.port(), 0);
  const auto port = viz.port();
  const std::string cookie_name = "vdr_viz_token_" + std::to_string(port);

  for (const std::string target : {"/", "/index.html", "/app/main.js", "/stats",
                                   "/models/vdr_hand.urdf", "/three/build/three.module.js"}) {
    const std::string r = get(port, target);
    EXPECT_EQ(status_of(r), 401) << target << "\n" << r;
    EXPECT_EQ(header_of(r, "WWW-Authenticate"), "Bearer realm=\"vdr-viz\"") << r;
    EXPECT_EQ(status_of(get(port, target + "?token=x" + kToken)), 403) << target;
    EXPECT_EQ(status_of(get(port, target, "Cookie: " + cookie_name + "=" + kToken + "x\r\n")), 403)
        << target;
    EXPECT_EQ(status_of(get(port, target, "Authorization: Bearer wrong\r\n")), 403) << target;
  }
  // A right token beside a wrong one is still refused.
  EXPECT_EQ(status_of(get(port, std::string("/stats?token=") + kToken,
                          "Authorization: Bearer wrong\r\n")),
            403);
  EXPECT_EQ(
      status_of(get(port, "/stats", "Cookie: vdr_viz_token_1=" + std::string(kToken) + "\r\n")),
      401)
      << "another port's cookie counts";

  // The page's URL with the token: the cookie, and the same URL without it.
  const std::string first = get(port, std::string("/?token=") + kToken);
  ASSERT_EQ(status_of(first), 303) << first;
  EXPECT_EQ(header_of(first, "Location"), "/");
  EXPECT_EQ(header_of(first, "Set-Cookie"),
            cookie_name + "=" + kToken + "; Path=/; HttpOnly; SameSite=Strict");
  const std::string cookie = "Cookie: theme=dark; " + cookie_name + "=" + kToken + "\r\n";
  const std::string page = get(port, "/", cookie);
  EXPECT_EQ(status_of(page), 200) << page;
  EXPECT_NE(body_of(page).find("<html"), std::string::npos);
  EXPECT_EQ(header_of(page, "Set-Cookie"), "");
  EXPECT_EQ(status_of(get(port, "/app/main.js", cookie)), 200);
  EXPECT_EQ(status_of(get(port, "/models/vdr_hand.urdf", cookie)), 200);
  EXPECT_EQ(status_of(get(port, "/stats", bearer())), 200);
  EXPECT_EQ(status_of(get(port, std::string("/stats?token=") + kToken)), 200);

  // The WebSocket upgrade, raw: refused before any handshake without the token.
  const std::string upgrade =
      "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
      "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: "
      "dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: " +
      kSubprotocol + "\r\n";
  EXPECT_EQ(status_of(exchange_raw(port, upgrade + "\r\n")), 401);
  EXPECT_EQ(status_of(exchange_raw(port, upgrade + "Authorization: Bearer nope\r\n\r\n")), 403);
  // A tool's URL with ?token=, a page's cookie from its own origin: served.
  const auto server_info = [](test::WsTestClient& c) {
    const auto m = c.read(10s);
    return m && m->text && json::parse(m->data)["op"] == "serverInfo";
  };
  test::WsTestClient tool(port, kSubprotocol, 0, std::string("/?token=") + kToken);
  EXPECT_TRUE(server_info(tool));
  test::WsTestClient page_ws(port, kSubprotocol, 0, "/",
                             {{"Cookie", cookie_name + "=" + kToken},
                              {"Origin", "http://127.0.0.1:" + std::to_string(port)}});
  EXPECT_TRUE(server_info(page_ws));
  // The cookie alone from another site's page: refused.
  EXPECT_THROW(test::WsTestClient(
                   port, kSubprotocol, 0, "/",
                   {{"Cookie", cookie_name + "=" + kToken}, {"Origin", "http://evil.example"}}),
               boost::beast::system_error);
  EXPECT_EQ(viz.log().find(kToken), std::string::npos) << "the token is in the log";
}

TEST(VizSecurity, ATokenThatCannotBeUsedStopsTheStart) {
  const std::string dir = test::make_temp_dir("vdr-viz-bad-token");
  std::ofstream(dir + "/token") << "has spaces in it\n";
  Viz viz("vdr-viz-bad-token", {"--token-file", dir + "/token"}, false);
  const auto status = viz.wait(30s);
  ASSERT_TRUE(status.has_value()) << viz.log();
  EXPECT_EQ(*status, 1) << viz.log();
  EXPECT_NE(viz.log().find("--token-file '" + dir + "/token': not a usable token: character 4"),
            std::string::npos)
      << viz.log();
  fs::remove_all(dir);
}

TEST(VizSecurity, NoPathOutsideItsRootsIsServedHoweverSpelt) {
  Viz viz("vdr-viz-traversal");
  ASSERT_NE(viz.port(), 0);
  const auto port = viz.port();
  ASSERT_EQ(status_of(get(port, "/models/vdr_hand.urdf")), 200) << "the control request";
  // Another host name for this address (DNS rebinding): refused on loopback without a token.
  const std::string rebound =
      exchange_raw(port, "GET /stats HTTP/1.1\r\nHost: evil.example:" + std::to_string(port) +
                             "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(rebound), 403) << rebound;
  EXPECT_EQ(rebound.find("\"clients\""), std::string::npos);
  const std::string passwd = read_file("/etc/passwd");
  for (const std::string target : {
           "/app/../../../../../../../etc/passwd",
           "/app/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
           "/app/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/etc/passwd",
           "/app/..%2f..%2f..%2f..%2f..%2f..%2f..%2fetc%2fpasswd",
           "/app/%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2f%2e%2e%2fetc%2fpasswd",
           "/app/%252e%252e/%252e%252e/%252e%252e/%252e%252e/%252e%252e/%252e%252e/etc/passwd",
           "/app/%252e%252e%252f%252e%252e%252fetc%252fpasswd",
           "/app/..\\..\\..\\..\\..\\..\\..\\etc\\passwd",
           "/app/%5c..%5c..%5c..%5c..%5c..%5c..%5c..%5cetc%5cpasswd",
           "/app/index.html%00.js",
           "/app/%00",
           "/app//etc/passwd",
           "/app/%2fetc%2fpasswd",
           "/app/./../../../../../../../etc/passwd",
           "/models/../../../../../../../etc/passwd",
           "/models/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
           "/models//etc/passwd",
           "/three/../../../../../../../../etc/passwd",
           "/meshes/0/../../../../../../etc/passwd",
           "/meshes/../../../../../../etc/passwd",
           "/../../../../../../etc/passwd",
           "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
           "/etc/passwd",
       }) {
    const std::string r = get(port, target);
    const int status = status_of(r);
    EXPECT_TRUE(status == 400 || status == 404) << target << "\n" << r;
    EXPECT_EQ(r.find("root:"), std::string::npos) << target;
    if (!passwd.empty()) {
      EXPECT_EQ(r.find(passwd.substr(0, 16)), std::string::npos) << target;
    }
  }
  // A raw NUL or a raw backslash in the request line: refused (400, or the
  // parser drops the connection), never a file.
  for (const std::string& target :
       {std::string("/app/index.html\0.js", 19), std::string("/app/..\\..\\etc\\passwd")}) {
    const std::string r = get(port, target);
    EXPECT_NE(status_of(r), 200) << r;
    EXPECT_EQ(r.find("root:"), std::string::npos);
  }
}

TEST(VizSecurity, OversizedRequestHeadersAre431) {
  Viz viz("vdr-viz-headers", {"--max-header-kib", "16"});
  ASSERT_NE(viz.port(), 0);
  const auto port = viz.port();
  const std::string under =
      get(port, "/models/vdr_hand.urdf", "X-Pad: " + std::string(15 * 1024, 'a') + "\r\n");
  EXPECT_EQ(status_of(under), 200) << under.substr(0, 200);
  const std::string over =
      get(port, "/models/vdr_hand.urdf", "X-Pad: " + std::string(20 * 1024, 'a') + "\r\n");
  EXPECT_EQ(status_of(over), 431) << over.substr(0, 200);
  std::string many;
  for (int i = 0; i < 2000; ++i) many += "X-H" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(status_of(get(port, "/", many)), 431);
  EXPECT_EQ(status_of(get(port, "/models/vdr_hand.urdf")), 200) << "served after";
}

TEST(VizSecurity, ConnectionsBeyondTheLimitAre503) {
  Viz viz("vdr-viz-connections", {"--max-connections", "4"});
  ASSERT_NE(viz.port(), 0);
  const auto port = viz.port();
  std::vector<int> held;
  for (int i = 0; i < 4; ++i) held.push_back(connect_to(port));
  for (const int fd : held) ASSERT_GE(fd, 0);
  // Accepted in order: the fifth is one too many.
  const std::string refused = get(port, "/models/vdr_hand.urdf");
  EXPECT_EQ(status_of(refused), 503) << refused;
  EXPECT_EQ(header_of(refused, "Retry-After"), "1");
  ::close(held.back());
  held.pop_back();
  // Once one closes, the next is served (the server sees the close soon).
  int status = 0;
  for (int attempt = 0; attempt < 100 && status != 200; ++attempt) {
    status = status_of(get(port, "/stats"));
    if (status != 200) std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(status, 200);
  const json stats = json::parse(body_of(get(port, "/stats")));
  EXPECT_EQ(stats["max_connections"], 4);
  EXPECT_GE(stats["refused_connections"].get<int>(), 1);
  for (const int fd : held) ::close(fd);
  EXPECT_NE(viz.log().find("connection limit of 4 reached"), std::string::npos) << viz.log();
}

TEST(VizSecurity, AClientThatStopsSendingIsClosedAfterTheIdleTimeout) {
  Viz viz("vdr-viz-slowloris", {"--idle-timeout", "1"});
  ASSERT_NE(viz.port(), 0);
  const auto port = viz.port();
  // Part of a header, then nothing.
  const int partial = connect_to(port);
  ASSERT_GE(partial, 0);
  ASSERT_TRUE(send_all(partial, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: "));
  // Nothing at all.
  const int silent = connect_to(port);
  ASSERT_GE(silent, 0);
  // A header trickled one byte at a time: the timeout is for the whole request.
  const int trickle = connect_to(port);
  ASSERT_GE(trickle, 0);
  const std::string slow = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n" + std::string(4000, 'X');
  bool trickle_closed = false;
  for (std::size_t i = 0; i < slow.size() && !trickle_closed; ++i) {
    if (!send_all(trickle, slow.substr(i, 1))) trickle_closed = true;
    pollfd p{trickle, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      char c;
      trickle_closed = ::recv(trickle, &c, 1, 0) <= 0;
    }
  }
  EXPECT_TRUE(trickle_closed) << "a byte every 100 ms kept the connection open";
  std::string out;
  EXPECT_TRUE(read_until_closed(partial, out, 20s)) << "the partial header is still open";
  EXPECT_EQ(out, "") << "answered a request that never ended";
  EXPECT_TRUE(read_until_closed(silent, out, 20s)) << "the silent connection is still open";
  ::close(partial);
  ::close(silent);
  ::close(trickle);
  EXPECT_EQ(status_of(get(port, "/models/vdr_hand.urdf")), 200) << "served after";
}

// The hand of a vendor, ROS style: its URDF in one folder, its package (a
// package.xml and the meshes) in another, reached through --package-path.
TEST(VizSecurity, APackageMeshOutsideTheModelsFolderIsServedAndNothingBesideIt) {
  const fs::path dir = test::make_temp_dir("vdr-viz-package");
  const fs::path package = dir / "packages" / "acme_gripper";
  fs::create_directories(package / "meshes");
  fs::create_directories(dir / "robot");
  std::ofstream(package / "package.xml")
      << "<?xml version=\"1.0\"?>\n<package format=\"2\"><name>acme_gripper</name>"
         "<version>1.0.0</version></package>\n";
  fs::copy_file(kModels + "/meshes/sphere_r10mm_ico3.stl", package / "meshes" / "finger.stl");
  std::ofstream(package / "meshes" / "unlisted.stl") << "solid unlisted\nendsolid unlisted\n";
  const fs::path urdf = dir / "robot" / "gripper.urdf";
  std::ofstream(urdf)
      << R"(<robot name="acme"><link name="base_link"><visual><geometry>)"
      << R"(<mesh filename="package://acme_gripper/meshes/finger.stl" scale="0.001 0.001 0.001"/>)"
      << R"(</geometry></visual></link></robot>)";

  {
    // Without the package path the package is not found, and vdr-viz says so.
    Viz lost("vdr-viz-package-lost", {"--model", urdf.string()}, false);
    const auto status = lost.wait(30s);
    ASSERT_TRUE(status.has_value());
    EXPECT_EQ(*status, 1) << lost.log();
    EXPECT_NE(lost.log().find("package://acme_gripper/meshes/finger.stl"), std::string::npos)
        << lost.log();
  }

  ::setenv("VDR_VIZ_TOKEN", kToken, 1);
  Viz viz("vdr-viz-package",
          {"--model", urdf.string(), "--package-path", (dir / "packages").string()});
  ::unsetenv("VDR_VIZ_TOKEN");
  ASSERT_NE(viz.port(), 0) << viz.log();
  const auto port = viz.port();

  // The mesh's URL, from /scene (channel 2, latched).
  test::WsTestClient client(port, kSubprotocol, 0, std::string("/?token=") + kToken);
  ASSERT_TRUE(client.read(10s));  // serverInfo
  ASSERT_TRUE(client.read(10s));  // advertise
  client.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  const auto frame = client.read(10s);
  ASSERT_TRUE(frame && !frame->text);
  ASSERT_GT(frame->data.size(), 13u);
  const json scene = json::parse(frame->data.substr(13));  // after the 13-byte frame header
  ASSERT_EQ(scene["entities"].size(), 1u) << scene.dump();
  const std::string url = scene["entities"][0]["models"].at(0)["url"];
  EXPECT_EQ(url, "/meshes/0/finger.stl");

  const std::string mesh = get(port, url, bearer());
  ASSERT_EQ(status_of(mesh), 200) << mesh.substr(0, 300);
  EXPECT_EQ(header_of(mesh, "Content-Type"), "model/stl");
  EXPECT_EQ(body_of(mesh), read_file(package / "meshes" / "finger.stl"));
  EXPECT_EQ(status_of(get(port, url)), 401) << "a listed mesh without the token";
  for (const std::string& target : std::vector<std::string>{
           "/meshes/0/unlisted.stl", "/meshes/1/finger.stl", "/meshes/0/%66inger.stl",
           "/meshes/0/finger.stl/", "/meshes/0/../0/finger.stl", "/meshes/0", "/meshes/",
           "/meshes/0/" + (package / "meshes" / "unlisted.stl").string()}) {
    const std::string r = get(port, target, bearer());
    EXPECT_EQ(status_of(r), 404) << target << "\n" << r;
  }
  EXPECT_NE(
      status_of(get(port, "/models/../" + package.string() + "/meshes/unlisted.stl", bearer())),
      200);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vdr
