#pragma once
// A blocking WebSocket client and an HTTP request for the tests of vdr-viz's
// server, in process (test_server) and against the real program
// (viz_backpressure_test). Header-only; every read has a deadline.

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vdr::test {

struct WsMessage {
  bool text{false};
  std::string data;
};

class WsTestClient {
 public:
  using Stream = boost::beast::websocket::stream<boost::asio::ip::tcp::socket>;

  // Connects to 127.0.0.1:`port` and does the handshake, offering
  // `subprotocol` (none when empty). `receive_buffer_bytes` > 0: SO_RCVBUF,
  // set before connecting, so that a client that stops reading fills up soon.
  // `target`: the request target of the upgrade; `headers`: added to it
  // (Cookie, Origin, ...). Throws boost::beast::system_error when refused.
  WsTestClient(std::uint16_t port, const std::string& subprotocol, int receive_buffer_bytes = 0,
               const std::string& target = "/",
               const std::vector<std::pair<std::string, std::string>>& headers = {}) {
    namespace http = boost::beast::http;
    namespace websocket = boost::beast::websocket;
    auto& s = ws_.next_layer();
    s.open(boost::asio::ip::tcp::v4());
    if (receive_buffer_bytes > 0) {
      s.set_option(boost::asio::socket_base::receive_buffer_size(receive_buffer_bytes));
    }
    s.connect({boost::asio::ip::make_address("127.0.0.1"), port});
    ws_.set_option(
        websocket::stream_base::decorator([subprotocol, headers](websocket::request_type& req) {
          if (!subprotocol.empty()) req.set(http::field::sec_websocket_protocol, subprotocol);
          for (const auto& [name, value] : headers) req.set(name, value);
        }));
    websocket::response_type res;
    ws_.handshake(res, "127.0.0.1:" + std::to_string(port), target);
    subprotocol_ = std::string(res[http::field::sec_websocket_protocol]);
  }

  const std::string& subprotocol() const { return subprotocol_; }
  std::uint16_t local_port() const { return ws_.next_layer().local_endpoint().port(); }
  // For shutdown(2) from another thread while one blocks in read().
  int native_handle() { return ws_.next_layer().native_handle(); }

  // The next message, or nullopt on error or at the deadline (last_error()
  // then says which: timed_out at the deadline).
  std::optional<WsMessage> read(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    bool done = false;
    boost::beast::error_code ec;
    ws_.async_read(buffer_, [&](boost::beast::error_code e, std::size_t) {
      done = true;
      ec = e;
    });
    ioc_.restart();
    ioc_.run_for(timeout);
    if (!done) {
      ws_.next_layer().cancel();
      ioc_.restart();
      ioc_.run();
      last_error_ = boost::asio::error::timed_out;
      return std::nullopt;
    }
    last_error_ = ec;
    if (ec) return std::nullopt;
    WsMessage m{ws_.got_text(), boost::beast::buffers_to_string(buffer_.data())};
    buffer_.consume(buffer_.size());
    return m;
  }

  void send_text(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }
  void send_binary(const std::string& data) {
    ws_.binary(true);
    ws_.write(boost::asio::buffer(data));
  }

  boost::beast::error_code last_error() const { return last_error_; }
  boost::beast::websocket::close_reason close_reason() const { return ws_.reason(); }

 private:
  boost::asio::io_context ioc_;
  Stream ws_{ioc_};
  boost::beast::flat_buffer buffer_;
  std::string subprotocol_;
  boost::beast::error_code last_error_;
};

// One HTTP/1.1 request to 127.0.0.1:`port` and its whole response.
// `headers` are added to the request (Cookie, Authorization, ...).
inline boost::beast::http::response<boost::beast::http::string_body> http_request(
    std::uint16_t port, boost::beast::http::verb verb, const std::string& target,
    const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  namespace http = boost::beast::http;
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket s(ioc);
  s.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  http::request<http::empty_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  for (const auto& [name, value] : headers) req.set(name, value);
  http::write(s, req);
  boost::beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(verb == http::verb::head);
  http::read(s, buffer, parser);
  return parser.release();
}

}  // namespace vdr::test
