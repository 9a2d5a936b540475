#pragma once
// HTTP and WebSocket on one port (Boost.Beast, one I/O thread of its own).
// HTTP: the static files of StaticFileResolver and GET /stats (JSON: the
// per-client queue counters). WebSocket: the Foxglove protocol v1 over the
// hub's channels; each client gets serverInfo and advertise on connect, may
// subscribe and unsubscribe, and is sent its waiting frames in rounds, at
// most max_rate_hz rounds a second, one round at a time: while a round is
// still being written, the hub's queue coalesces and drops for that client
// alone.
//
// What it lets in (docs/viz.md, "Security"): with a token, only requests
// that carry it (access.hpp); request headers up to max_header_bytes (431
// beyond); at most max_connections connections at once (503 and closed
// beyond); an HTTP connection that has not sent a whole request within
// idle_timeout is closed (a client that sends part of a header and stops).

#include <vdr/viz/hub.hpp>
#include <vdr/viz/static_files.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace vdr::viz {

// The server cannot start: what() names the address and port and the reason.
class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServerConfig {
  std::string bind_address{"127.0.0.1"};  // IPv4 or IPv6 literal
  std::uint16_t port{8080};               // 0: any free port, see Server::port()
  double max_rate_hz{60.0};               // sending rounds per second per client, > 0
  std::string name{"vdr-viz"};            // serverInfo "name"
  std::string session_id;                 // serverInfo "sessionId"
  // SO_SNDBUF of each WebSocket connection, bytes. Frames that sit in the
  // kernel's buffer can no longer be coalesced or dropped; a small buffer
  // keeps a slow client's backlog in its hub queue, where the newest frame
  // replaces an older one. 0: the system's default.
  int send_buffer_bytes{128 * 1024};
  // When accept() fails for want of file descriptors (EMFILE, ENFILE) or
  // memory, the server stops accepting for this long, then tries again:
  // retrying at once spun a core while serving no one.
  std::chrono::milliseconds accept_backoff{100};
  // Non-empty: every HTTP request and WebSocket upgrade must carry it, as
  // ?token=, the viewer's cookie or "Authorization: Bearer" (access.hpp);
  // none: 401, a wrong one: 403. Characters as token_problem() allows.
  std::string token;
  // The request line and headers, bytes; a larger request is answered 431.
  std::size_t max_header_bytes{16 * 1024};
  // Open connections (HTTP and WebSocket); one more is answered 503 and
  // closed. At least 1.
  std::size_t max_connections{128};
  // How long an HTTP connection may take to send a whole request (header
  // and body), and may stay open between requests, before it is closed.
  std::chrono::milliseconds idle_timeout{30'000};
  // Where the server's own events go (one line each, e.g. running out of
  // file descriptors); empty: nowhere. Called on the I/O thread.
  std::function<void(const std::string&)> log;
};

class Server {
 public:
  // Binds, listens and starts serving. `hub` and `files` must outlive the
  // server. Throws ServerError (bad address, port in use, ...) or
  // std::invalid_argument for a max_rate_hz that is not positive and finite.
  Server(ServerConfig config, Hub& hub, const StaticFileResolver& files);
  // stop()s.
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The port listened on (the chosen one when the config asked for 0).
  std::uint16_t port() const;
  // Stops listening, closes every connection (WebSocket clients that still
  // read get a close frame, "going away") and joins the I/O thread. Idempotent.
  void stop();

  // The /stats document: {"name","session_id","max_rate_hz","queue_limit",
  // "uptime_s","handler_errors","accept_backoffs","connections","max_connections",
  // "refused_connections","totals":{...},"clients":[{"id","remote",
  // "subscriptions","queued","pushed","replaced","dropped","rounds",
  // "sent_frames","sent_bytes"}]}. Thread-safe.
  nlohmann::json stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdr::viz
