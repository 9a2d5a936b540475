// The viewer's HTTP requests (vdr-viz): the bytes of one request through the
// parser the server reads them with (Boost.Beast, with the server's body
// limit), then what the server does with a parsed request: the WebSocket
// upgrade test, the token check (access.hpp) and the route to a static file
// (StaticFileResolver, with the server's web root and models folder and one
// listed mesh outside them). No sockets. A file that the resolver serves must
// lie inside one of its roots or be the listed mesh; a request the token
// check grants must hold the token (query, cookie or Bearer).

#include "fuzz_support.hpp"

#include <vdr/viz/access.hpp>
#include <vdr/viz/static_files.hpp>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace fs = std::filesystem;

constexpr std::size_t kMaxRequestBodyBytes = 64 * 1024;  // as services/viz/src/server.cpp
constexpr std::uint32_t kMaxHeaderBytes = 16 * 1024;     // ServerConfig's default
constexpr const char* kToken = "fuzz-token";
constexpr const char* kCookie = "vdr_viz_token_8080";
const char* const kListedMesh = VDR_SOURCE_DIR "/docs/viz_screenshot.png";

bool inside(const fs::path& root, const fs::path& file) {
  std::error_code ec;
  const fs::path canonical_root = fs::canonical(root, ec);
  if (ec) return false;
  const auto [root_end, file_end] =
      std::mismatch(canonical_root.begin(), canonical_root.end(), file.begin(), file.end());
  return root_end == canonical_root.end();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const vdr::viz::StaticFileResolver files(
      VDR_SOURCE_DIR "/services/viz/web", VDR_SOURCE_DIR "/deploy/models",
      {{"/meshes/0/viz_screenshot.png", fs::canonical(kListedMesh)}});
  http::request_parser<http::string_body> parser;
  parser.body_limit(kMaxRequestBodyBytes);
  parser.header_limit(kMaxHeaderBytes);
  parser.eager(true);
  beast::error_code ec;
  beast::string_view rest(reinterpret_cast<const char*>(data), size);
  // As Beast's read loop feeds it: the unconsumed bytes again while the parser
  // takes some; after need_more only more bytes (here: none, the peer closes).
  while (!rest.empty() && !parser.is_done()) {
    const std::size_t used = parser.put(boost::asio::buffer(rest.data(), rest.size()), ec);
    if (ec == http::error::need_more) {
      ec = {};
      break;
    }
    if (ec) return 0;
    if (used == 0) break;
    rest.remove_prefix(used);
  }
  if (!parser.is_done()) {
    // The connection closes here; with nothing received the server ends the
    // session without a parse (end_of_stream), and Beast requires as much.
    if (!parser.got_some()) return 0;
    parser.put_eof(ec);
    if (ec || !parser.is_done()) return 0;
  }
  const http::request<http::string_body>& req = parser.get();
  (void)boost::beast::websocket::is_upgrade(req);
  (void)req[http::field::sec_websocket_protocol];
  (void)req.keep_alive();
  const beast::string_view target = req.target();
  const std::string_view target_text(target.data(), target.size());
  const auto sv = [](beast::string_view v) { return std::string_view(v.data(), v.size()); };
  const std::string_view cookie = sv(req[http::field::cookie]);
  const std::string_view authorization = sv(req[http::field::authorization]);
  const vdr::viz::AccessCheck access =
      vdr::viz::check_access(kToken, target_text, cookie, authorization, kCookie);
  if (access.access == vdr::viz::Access::kGranted &&
      vdr::viz::query_parameter(target_text, "token") != kToken &&
      vdr::viz::cookie_value(cookie, kCookie) != kToken &&
      authorization.find(kToken) == std::string_view::npos) {
    std::fprintf(stderr, "target '%s' granted without the token\n", std::string(target).c_str());
    std::abort();
  }
  (void)vdr::viz::without_query_parameter(target_text, "token");
  const vdr::viz::StaticFile file = files.resolve(target_text);
  if (file.status == 200 && !inside(files.web_root(), file.path) &&
      !inside(files.models_dir(), file.path) && file.path != fs::canonical(kListedMesh)) {
    std::fprintf(stderr, "target '%s' served '%s', outside the roots\n",
                 std::string(target).c_str(), file.path.c_str());
    std::abort();
  }
  return 0;
}
