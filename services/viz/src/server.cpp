#include <vdr/viz/server.hpp>

#include <vdr/viz/access.hpp>
#include <vdr/viz/protocol.hpp>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>
#include <vector>

namespace vdr::viz {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

constexpr std::size_t kMaxClientMessageBytes =
    64 * 1024;  // a subscribe to every channel is < 1 KiB
constexpr std::size_t kMaxRequestBodyBytes = 64 * 1024;
constexpr std::size_t kMaxControlBacklog =
    64;                          // status replies waiting for a client that does not read
constexpr auto kStopGrace = 2s;  // for clients to answer the close frame
// After a last answer (431, 413, Connection: close) the server reads on for
// at most this long and this much before it closes: closing with unread
// bytes resets the connection, and the reset can discard the answer before
// the client has read it.
constexpr auto kLinger = 1s;
constexpr std::size_t kMaxLingerBytes = 1024 * 1024;

std::string endpoint_text(const tcp::endpoint& e) {
  const auto a = e.address();
  return (a.is_v6() ? "[" + a.to_string() + "]" : a.to_string()) + ":" + std::to_string(e.port());
}

// Sec-WebSocket-Protocol is a comma-separated list of tokens.
bool offers_subprotocol(beast::string_view header) {
  std::size_t start = 0;
  while (start <= header.size()) {
    std::size_t end = header.find(',', start);
    if (end == beast::string_view::npos) end = header.size();
    beast::string_view token = header.substr(start, end - start);
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t'))
      token.remove_prefix(1);
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
    if (token == kSubprotocol) return true;
    start = end + 1;
  }
  return false;
}

// Every session can be told to close when the server stops.
class Closable {
 public:
  virtual ~Closable() = default;
  virtual void shutdown() = 0;
};

// What the sessions share. Every member is used on the I/O thread only,
// except `hub`, `stats` (thread-safe) and the atomic counters.
struct Context {
  Hub& hub;
  const StaticFileResolver& files;
  ServerConfig config;
  std::chrono::nanoseconds round_period{0};
  std::function<nlohmann::json()> stats;
  std::vector<std::weak_ptr<Closable>> sessions;
  bool stopping{false};
  std::string cookie_name;                            // of the token, for this port
  bool loopback{false};                               // bound to a loopback address
  std::atomic<std::size_t> connections{0};            // open: one ConnectionSlot each
  std::atomic<std::uint64_t> refused_connections{0};  // answered 503 at the limit
};

// One open connection, counted against max_connections for as long as it
// lives; an HTTP session hands it on to the WebSocket session it becomes.
class ConnectionSlot {
 public:
  explicit ConnectionSlot(Context& ctx) : ctx_(ctx) { ++ctx_.connections; }
  ~ConnectionSlot() { --ctx_.connections; }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;

 private:
  Context& ctx_;
};

// One Foxglove WebSocket client. All of its handlers run on the one I/O
// thread, so it needs no lock. Invariants: at most one write and one read
// in flight; `writing_` is true while a write is; `round_` holds the frames
// of the round being written, `round_pos_` the next one.
class WsSession : public Closable, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, Context& ctx, std::unique_ptr<ConnectionSlot> slot)
      : ws_(std::move(socket)), timer_(ws_.get_executor()), ctx_(ctx), slot_(std::move(slot)) {}
  ~WsSession() override {
    if (client_ != 0) ctx_.hub.remove_client(client_);
  }

  void run(http::request<http::string_body> req) {
    auto& socket = beast::get_lowest_layer(ws_).socket();
    beast::error_code ec;
    remote_ = endpoint_text(socket.remote_endpoint(ec));
    socket.set_option(tcp::no_delay(true), ec);
    if (ctx_.config.send_buffer_bytes > 0) {
      socket.set_option(net::socket_base::send_buffer_size(ctx_.config.send_buffer_bytes), ec);
    }
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::server, "vdr-viz");
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
    }));
    ws_.read_message_max(kMaxClientMessageBytes);
    ws_.auto_fragment(false);
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  void shutdown() override {
    closing_ = true;
    timer_.cancel();
    if (writing_ || client_ == 0) {
      // A write that has not finished may never finish (a client that does
      // not read), and a handshake in progress cannot be closed: no close
      // handshake for them.
      fail();
    } else {
      start_close();
    }
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec || ctx_.stopping) return;
    client_ = ctx_.hub.add_client(remote_);
    std::vector<Channel> channels;
    for (const auto& c : ctx_.hub.channels()) channels.push_back(c.channel);
    control_.push_back(server_info_message(ctx_.config.name, ctx_.config.session_id));
    control_.push_back(advertise_message(channels));
    write_next();
    do_read();
    schedule_round();
  }

  void do_read() {
    ws_.async_read(in_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) return fail();
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    if (ws_.got_text()) {
      try {
        handle_text(text);
      } catch (const std::exception& e) {
        // Whatever a message does, the client hears why and is read on.
        send_status(std::string("message not handled: ") + e.what());
      }
    } else {
      send_status(
          "binary client messages are not supported: this server advertises no "
          "clientPublish capability");
    }
    do_read();
  }

  void handle_text(const std::string& text) {
    ClientOp op;
    try {
      op = parse_client_op(text);
    } catch (const ProtocolError& e) {
      return send_status(e.what());
    }
    if (const auto* sub = std::get_if<SubscribeOp>(&op)) {
      for (const auto& s : sub->subscriptions) {
        try {
          ctx_.hub.subscribe(client_, s.id, s.channel_id);
        } catch (const HubError& e) {
          send_status(std::string("subscribe: ") + e.what());
        }
      }
    } else if (const auto* unsub = std::get_if<UnsubscribeOp>(&op)) {
      for (const auto id : unsub->subscription_ids) {
        try {
          ctx_.hub.unsubscribe(client_, id);
        } catch (const HubError& e) {
          send_status(std::string("unsubscribe: ") + e.what());
        }
      }
    }
  }

  void send_status(const std::string& message) {
    if (closing_ || control_.size() >= kMaxControlBacklog) return;
    control_.push_back(status_message(StatusLevel::kError, message));
    if (!writing_) write_next();
  }

  void schedule_round() {
    // Rounds start at least one period apart: at most max_rate_hz a second.
    timer_.expires_after(ctx_.round_period);
    timer_.async_wait(beast::bind_front_handler(&WsSession::on_round, shared_from_this()));
  }

  void on_round(beast::error_code ec) {
    if (ec || closed_ || closing_) return;
    // A round still being written holds this one back: meanwhile the hub
    // coalesces (and, past the limit, drops) this client's frames.
    if (!writing_) {
      ctx_.hub.take_round(client_, round_);
      if (!round_.empty()) write_next();
    }
    schedule_round();
  }

  void write_next() {
    if (closed_) return;
    if (!control_.empty() && !closing_) {
      writing_ = true;
      ws_.text(true);
      ws_.async_write(
          net::buffer(control_.front()),
          beast::bind_front_handler(&WsSession::on_control_written, shared_from_this()));
      return;
    }
    if (round_pos_ < round_.size() && !closing_) {
      writing_ = true;
      const OutgoingFrame& f = round_[round_pos_];
      header_ = message_data_header(f.subscription_id, f.timestamp_ns);
      const std::array<net::const_buffer, 2> buffers{net::buffer(header_), net::buffer(*f.payload)};
      ws_.binary(true);
      ws_.async_write(buffers,
                      beast::bind_front_handler(&WsSession::on_frame_written, shared_from_this()));
      return;
    }
    writing_ = false;
    round_.clear();
    round_pos_ = 0;
    if (closing_) start_close();
  }

  void on_control_written(beast::error_code ec, std::size_t) {
    if (ec) return fail();
    control_.pop_front();
    write_next();
  }

  void on_frame_written(beast::error_code ec, std::size_t bytes) {
    if (ec) return fail();
    ctx_.hub.record_sent(client_, 1, bytes);
    ++round_pos_;
    write_next();
  }

  void start_close() {
    if (close_started_ || closed_) return;
    close_started_ = true;
    ws_.async_close(websocket::close_code::going_away,
                    beast::bind_front_handler(&WsSession::on_close, shared_from_this()));
  }

  void on_close(beast::error_code) { fail(); }

  // Ends the connection: every operation in flight completes with an error
  // and lets go of the session.
  void fail() {
    if (closed_) return;
    closed_ = true;
    timer_.cancel();
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer in_;
  net::steady_timer timer_;
  Context& ctx_;
  std::unique_ptr<ConnectionSlot> slot_;
  std::uint64_t client_{0};  // 0 until the handshake is done
  std::string remote_;
  std::deque<std::string> control_;  // text messages to send before any frame
  std::vector<OutgoingFrame> round_;
  std::size_t round_pos_{0};
  std::array<std::uint8_t, kMessageDataHeaderBytes> header_{};  // of the frame being written
  bool writing_{false};
  bool closing_{false};        // the server stops: no new writes, close once idle
  bool close_started_{false};  // a close frame is on its way
  bool closed_{false};         // the socket is closed
};

template <class Body>
void common_headers(http::response<Body>& res, bool keep_alive) {
  res.set(http::field::server, "vdr-viz");
  res.set(http::field::cache_control, "no-cache");
  res.keep_alive(keep_alive);
}

// One HTTP connection: static files, /stats, and the WebSocket upgrade.
class HttpSession : public Closable, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Context& ctx)
      : stream_(std::move(socket)), ctx_(ctx), slot_(std::make_unique<ConnectionSlot>(ctx)) {}

  void run() { do_read(); }

  void shutdown() override {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.socket().close(ec);
  }

 private:
  using Request = http::request<http::string_body>;

  void do_read() {
    parser_.emplace();
    parser_->body_limit(kMaxRequestBodyBytes);
    parser_->header_limit(static_cast<std::uint32_t>(
        std::min<std::size_t>(ctx_.config.max_header_bytes, UINT32_MAX)));
    // For the whole request: a client that sends a header byte by byte, or
    // part of one and then nothing, is closed when it runs out.
    stream_.expires_after(ctx_.config.idle_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream) return do_close();
    if (ctx_.stopping) return;
    if (ec == http::error::header_limit) {
      return send(last_answer(http::status::request_header_fields_too_large,
                              "request line and headers longer than " +
                                  std::to_string(ctx_.config.max_header_bytes) + " bytes\n"));
    }
    if (ec == http::error::body_limit) {
      return send(last_answer(
          http::status::payload_too_large,
          "request body longer than " + std::to_string(kMaxRequestBodyBytes) + " bytes\n"));
    }
    // A timeout (idle, or a request that never ends) or a malformed request.
    if (ec) return;
    set_cookie_.clear();
    const Request& req = parser_->get();
    if (ctx_.config.token.empty() && ctx_.loopback &&
        !loopback_host(
            std::string_view(req[http::field::host].data(), req[http::field::host].size()))) {
      return send(text(req, http::status::forbidden,
                       "Host '" + std::string(req[http::field::host]) +
                           "' is not this machine: vdr-viz on a loopback address without a "
                           "token answers requests for 127.0.0.1, localhost or [::1] only\n",
                       false));
    }
    if (!ctx_.config.token.empty()) {
      const AccessCheck access = check_access(
          ctx_.config.token, std::string_view(req.target().data(), req.target().size()),
          std::string_view(req[http::field::cookie].data(), req[http::field::cookie].size()),
          std::string_view(req[http::field::authorization].data(),
                           req[http::field::authorization].size()),
          ctx_.cookie_name);
      if (access.access == Access::kMissing) {
        auto res =
            text(req, http::status::unauthorized,
                 "vdr-viz needs its token: open http://" + std::string(req[http::field::host]) +
                     "/?token=<token> (docs/viz.md, Security)\n",
                 req.keep_alive());
        res.set(http::field::www_authenticate, "Bearer realm=\"vdr-viz\"");
        return send(std::move(res));
      }
      if (access.access == Access::kWrong) {
        return send(text(req, http::status::forbidden, "wrong token\n", req.keep_alive()));
      }
      // A cookie goes with every request the browser makes to this host,
      // also from other sites' pages: a WebSocket it alone authorises must
      // come from the viewer's own page.
      if (access.from_cookie && websocket::is_upgrade(req) && !same_origin(req)) {
        return send(
            text(req, http::status::forbidden,
                 "WebSocket from another origin (" + std::string(req[http::field::origin]) + ")\n",
                 req.keep_alive()));
      }
      if (access.from_query) {
        set_cookie_ =
            ctx_.cookie_name + "=" + ctx_.config.token + "; Path=/; HttpOnly; SameSite=Strict";
      }
    }
    if (websocket::is_upgrade(parser_->get())) {
      if (!offers_subprotocol(parser_->get()[http::field::sec_websocket_protocol])) {
        return send(text(parser_->get(), http::status::bad_request,
                         std::string("vdr-viz speaks the Foxglove WebSocket protocol: offer the "
                                     "subprotocol ") +
                             kSubprotocol + "\n",
                         false));
      }
      auto ws = std::make_shared<WsSession>(stream_.release_socket(), ctx_, std::move(slot_));
      ctx_.sessions.push_back(ws);
      ws->run(parser_->release());
      return;
    }
    handle(parser_->release());
  }

  // The Origin header, when there is one, names this host.
  static bool same_origin(const Request& req) {
    const auto origin = req[http::field::origin];
    if (origin.empty()) return true;
    const std::string host(req[http::field::host]);
    return !host.empty() && (origin == "http://" + host || origin == "https://" + host);
  }

  // An answer after which the connection closes (the request could not be
  // read to its end).
  http::response<http::string_body> last_answer(http::status status, std::string body) {
    http::response<http::string_body> res{status, 11};
    common_headers(res, false);
    res.set(http::field::content_type, "text/plain; charset=utf-8");
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
  }

  http::response<http::string_body> text(const Request& req, http::status status, std::string body,
                                         bool keep_alive,
                                         const char* type = "text/plain; charset=utf-8") {
    http::response<http::string_body> res{status, req.version()};
    common_headers(res, keep_alive);
    res.set(http::field::content_type, type);
    if (req.method() != http::verb::head) {
      res.body() = std::move(body);
      res.prepare_payload();
    } else {
      res.content_length(body.size());
    }
    return res;
  }

  void handle(Request req) {
    const bool keep_alive = req.keep_alive();
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      auto res = text(req, http::status::method_not_allowed, "only GET and HEAD\n", keep_alive);
      res.set(http::field::allow, "GET, HEAD");
      return send(std::move(res));
    }
    const beast::string_view target = req.target();
    const std::string_view path(target.data(), target.substr(0, target.find('?')).size());
    // The page's URL with ?token= becomes the same URL without it: the
    // cookie now holds the token, the address bar and the history do not.
    if (!set_cookie_.empty() && (path == "/" || path == "/index.html")) {
      http::response<http::string_body> res{http::status::see_other, req.version()};
      common_headers(res, keep_alive);
      res.set(http::field::location,
              without_query_parameter(std::string_view(target.data(), target.size()), "token"));
      res.content_length(0);
      return send(std::move(res));
    }
    if (path == "/stats") {
      return send(
          text(req, http::status::ok, ctx_.stats().dump(2) + "\n", keep_alive, "application/json"));
    }
    const StaticFile file = ctx_.files.resolve(std::string_view(target.data(), target.size()));
    if (file.status != 200) {
      const auto status = file.status == 400 ? http::status::bad_request : http::status::not_found;
      return send(text(req, status, file.reason + "\n", keep_alive));
    }
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(file.path.c_str(), beast::file_mode::scan, ec);
    if (ec) return send(text(req, http::status::not_found, "not readable\n", keep_alive));
    const auto size = body.size();
    if (req.method() == http::verb::head) {
      http::response<http::empty_body> res{http::status::ok, req.version()};
      common_headers(res, keep_alive);
      res.set(http::field::content_type, file.content_type);
      res.content_length(size);
      return send(std::move(res));
    }
    http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                        std::make_tuple(http::status::ok, req.version())};
    common_headers(res, keep_alive);
    res.set(http::field::content_type, file.content_type);
    res.content_length(size);
    send(std::move(res));
  }

  template <class Body>
  void send(http::response<Body>&& res) {
    auto message = std::make_shared<http::response<Body>>(std::move(res));
    if (!set_cookie_.empty()) message->set(http::field::set_cookie, set_cookie_);
    response_ = message;
    stream_.expires_after(ctx_.config.idle_timeout);
    http::async_write(
        stream_, *message,
        beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), message->need_eof()));
  }

  void on_write(bool close, beast::error_code ec, std::size_t) {
    if (ec) return;
    if (close) return do_close();
    response_.reset();
    do_read();
  }

  void do_close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(kLinger);
    linger();
  }

  // Reads and drops what the client still sends, until it closes, kLinger
  // passes or kMaxLingerBytes came; then the session ends and closes.
  void linger() {
    stream_.async_read_some(net::buffer(scratch_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->lingered_ += n;
                              if (!ec && self->lingered_ < kMaxLingerBytes) self->linger();
                            });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<void> response_;  // the response being written
  Context& ctx_;
  std::unique_ptr<ConnectionSlot> slot_;  // null once handed to a WebSocket session
  std::string set_cookie_;  // Set-Cookie of the answer to the current request; empty: none
  std::array<char, 4096> scratch_{};
  std::size_t lingered_{0};  // bytes dropped while lingering
};

}  // namespace

struct Server::Impl {
  Impl(ServerConfig config, Hub& hub, const StaticFileResolver& files)
      : ctx{hub, files, std::move(config), {}, {}, {}, false, {}, false, {0}, {0}} {}

  void do_accept() {
    acceptor->async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !acceptor->is_open()) return;
      if (out_of_resources(ec)) return back_off(ec);
      if (backing_off) {
        backing_off = false;
        log("accepting connections again");
      }
      if (!ec && ctx.connections >= ctx.config.max_connections) {
        refuse(std::move(socket));
      } else if (!ec) {
        if (at_limit) {
          at_limit = false;
          log("serving new connections again");
        }
        auto& s = ctx.sessions;
        s.erase(std::remove_if(s.begin(), s.end(), [](const auto& w) { return w.expired(); }),
                s.end());
        auto session = std::make_shared<HttpSession>(std::move(socket), ctx);
        s.push_back(session);
        session->run();
      }
      do_accept();
    });
  }

  // At max_connections: a short 503, written without waiting (it fits a
  // fresh socket's send buffer), and closed. Logged once per episode.
  void refuse(tcp::socket socket) {
    ++ctx.refused_connections;
    if (!at_limit) {
      at_limit = true;
      log("connection limit of " + std::to_string(ctx.config.max_connections) +
          " reached: new connections are answered 503 (logged once)");
    }
    static const std::string kBody = "too many connections\n";
    static const std::string kAnswer =
        "HTTP/1.1 503 Service Unavailable\r\nServer: vdr-viz\r\nContent-Type: text/plain; "
        "charset=utf-8\r\nRetry-After: 1\r\nConnection: close\r\nContent-Length: " +
        std::to_string(kBody.size()) + "\r\n\r\n" + kBody;
    beast::error_code ec;
    socket.non_blocking(true, ec);
    socket.write_some(net::buffer(kAnswer), ec);
    socket.shutdown(tcp::socket::shutdown_both, ec);
    socket.close(ec);
  }

  // EMFILE, ENFILE, ENOBUFS, ENOMEM: accept() fails at once as long as they
  // last, and the connection stays in the backlog.
  static bool out_of_resources(const beast::error_code& ec) {
    return ec == net::error::no_descriptors || ec == net::error::no_buffer_space ||
           ec == net::error::no_memory ||
           (ec.category() == boost::system::system_category() && ec.value() == ENFILE);
  }

  // Stops accepting for accept_backoff; logs once per episode.
  void back_off(const beast::error_code& ec) {
    ++accept_backoffs;
    if (!backing_off) {
      backing_off = true;
      log("cannot accept a connection: " + ec.message() + "; retrying every " +
          std::to_string(ctx.config.accept_backoff.count()) +
          " ms until a connection closes (logged once)");
    }
    backoff_timer->expires_after(ctx.config.accept_backoff);
    backoff_timer->async_wait([this](beast::error_code e) {
      if (e || ctx.stopping || !acceptor->is_open()) return;
      do_accept();
    });
  }

  void log(const std::string& line) const {
    if (ctx.config.log) ctx.config.log(line);
  }

  // Declared before the io_context: sessions still refer to it while the
  // io_context destroys the handlers that own them.
  Context ctx;
  // Both reset by stop(), the acceptor first: destroying the io_context
  // destroys every session still held by a pending handler, so that no
  // connection outlives stop().
  std::unique_ptr<net::io_context> ioc{std::make_unique<net::io_context>(1)};
  std::unique_ptr<tcp::acceptor> acceptor{std::make_unique<tcp::acceptor>(*ioc)};
  // Reset by stop() before the io_context, as the acceptor.
  std::unique_ptr<net::steady_timer> backoff_timer{std::make_unique<net::steady_timer>(*ioc)};
  bool backing_off{false};  // accept() last failed for want of resources (I/O thread)
  bool at_limit{false};     // the last connection was refused at max_connections (I/O thread)
  std::atomic<std::uint64_t> accept_backoffs{0};
  std::uint16_t port{0};
  std::thread thread;
  std::promise<void> finished;
  std::future<void> finished_future{finished.get_future()};
  std::atomic<std::uint64_t> handler_errors{0};
  std::chrono::steady_clock::time_point started{std::chrono::steady_clock::now()};
  std::mutex stop_mutex;
  bool stopped{false};  // guarded by stop_mutex
};

Server::Server(ServerConfig config, Hub& hub, const StaticFileResolver& files) {
  if (!(config.max_rate_hz > 0.0) || !std::isfinite(config.max_rate_hz)) {
    throw std::invalid_argument("max rate must be a positive number of rounds per second, not " +
                                std::to_string(config.max_rate_hz));
  }
  if (!config.token.empty()) {
    if (const std::string problem = token_problem(config.token); !problem.empty()) {
      throw std::invalid_argument("the token cannot be used: " + problem);
    }
  }
  if (config.max_connections == 0) throw std::invalid_argument("max connections must be >= 1");
  if (config.max_header_bytes == 0) throw std::invalid_argument("max header bytes must be >= 1");
  if (config.idle_timeout <= std::chrono::milliseconds::zero()) {
    throw std::invalid_argument("the idle timeout must be positive");
  }
  impl_ = std::make_unique<Impl>(std::move(config), hub, files);
  Impl& s = *impl_;
  s.ctx.round_period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / s.ctx.config.max_rate_hz));
  s.ctx.stats = [this] { return stats(); };

  const std::string where = s.ctx.config.bind_address + ":" + std::to_string(s.ctx.config.port);
  beast::error_code ec;
  const auto address = net::ip::make_address(s.ctx.config.bind_address, ec);
  if (ec)
    throw ServerError("cannot listen on " + where + ": '" + s.ctx.config.bind_address +
                      "' is not an IP address");
  const tcp::endpoint endpoint(address, s.ctx.config.port);
  s.acceptor->open(endpoint.protocol(), ec);
  if (!ec) s.acceptor->set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor->bind(endpoint, ec);
  if (!ec) s.acceptor->listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw ServerError("cannot listen on " + where + ": " + ec.message());
  s.port = s.acceptor->local_endpoint().port();
  s.ctx.cookie_name = token_cookie_name(s.port);
  s.ctx.loopback = address.is_loopback();
  s.do_accept();
  s.thread = std::thread([&s] {
    for (;;) {
      try {
        s.ioc->run();
        break;
      } catch (const std::exception&) {
        // One handler failed (counted in /stats); its connection is gone,
        // the others go on.
        ++s.handler_errors;
      }
    }
    s.finished.set_value();
  });
}

Server::~Server() { stop(); }

std::uint16_t Server::port() const { return impl_->port; }

void Server::stop() {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.stop_mutex);
  if (s.stopped) return;
  s.stopped = true;
  net::post(*s.ioc, [&s] {
    s.ctx.stopping = true;
    beast::error_code ec;
    s.acceptor->close(ec);
    s.backoff_timer->cancel();
    for (auto& w : s.ctx.sessions) {
      if (auto session = w.lock()) session->shutdown();
    }
    s.ctx.sessions.clear();
  });
  // Once every connection is closed the I/O thread runs out of work.
  if (s.finished_future.wait_for(kStopGrace) != std::future_status::ready) s.ioc->stop();
  s.thread.join();
  s.acceptor.reset();
  s.backoff_timer.reset();
  s.ioc.reset();
}

nlohmann::json Server::stats() const {
  const Impl& s = *impl_;
  nlohmann::json clients = nlohmann::json::array();
  for (const auto& c : s.ctx.hub.stats()) {
    clients.push_back({{"id", c.id},
                       {"remote", c.remote},
                       {"subscriptions", c.subscriptions},
                       {"queued", c.queued},
                       {"pushed", c.pushed},
                       {"replaced", c.replaced},
                       {"dropped", c.dropped},
                       {"rounds", c.rounds},
                       {"sent_frames", c.sent_frames},
                       {"sent_bytes", c.sent_bytes}});
  }
  const HubTotals t = s.ctx.hub.totals();
  return {{"name", s.ctx.config.name},
          {"session_id", s.ctx.config.session_id},
          {"max_rate_hz", s.ctx.config.max_rate_hz},
          {"queue_limit", s.ctx.hub.queue_limit()},
          {"uptime_s",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - s.started).count()},
          {"handler_errors", s.handler_errors.load()},
          {"accept_backoffs", s.accept_backoffs.load()},
          {"connections", s.ctx.connections.load()},
          {"max_connections", s.ctx.config.max_connections},
          {"refused_connections", s.ctx.refused_connections.load()},
          {"totals",
           {{"clients", t.clients},
            {"published", t.published},
            {"replaced", t.replaced},
            {"dropped", t.dropped},
            {"sent_frames", t.sent_frames}}},
          {"clients", clients}};
}

}  // namespace vdr::viz
