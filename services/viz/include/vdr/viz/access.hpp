#pragma once
// Who may use the viewer when it has a token (docs/viz.md, "Security"). A
// request carries the token in one of three places: `?token=` in its
// target (the page's URL, or a tool's WebSocket URL), the viewer's cookie
// (set on the first authorised request, so that the page's scripts, three.js,
// the meshes and the page's WebSocket carry it without knowing it), or an
// `Authorization: Bearer` header. Pure string logic; the server answers.

#include <optional>
#include <string>
#include <string_view>

namespace vdr::viz {

// Characters a token may hold: those that need no escaping in a URL query
// or a cookie value.
constexpr std::string_view kTokenCharacters =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~";
constexpr std::size_t kMaxTokenBytes = 512;

// Empty when `token` is usable, else what is wrong with it (no token text).
std::string token_problem(std::string_view token);

// Compares in a time that depends on `expected`'s length only, not on where
// `given` first differs (nor on its length): a timing side channel must not
// tell an attacker how much of a guess was right.
bool token_equal(std::string_view expected, std::string_view given);

// The value of query parameter `name` in a request target ("/?a=1&token=x"),
// percent-decoded ('+' stays '+'); nullopt when absent or badly encoded.
std::optional<std::string> query_parameter(std::string_view target, std::string_view name);
// `target` without its query parameter `name` (and without a '?' left empty).
std::string without_query_parameter(std::string_view target, std::string_view name);
// The value of cookie `name` in a Cookie header ("a=1; vdr=x"); nullopt when absent.
std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name);
// The cookie's name for a viewer on `port`: browsers keep cookies per host,
// not per port, so two viewers on one host must not share one.
std::string token_cookie_name(unsigned port);

// True when a Host header (a name or an address, with or without a port)
// names this machine's loopback: 127.x.x.x, localhost (or a name under
// .localhost), [::1]; and for an empty one. A page from elsewhere whose
// name an attacker has pointed at 127.0.0.1 (DNS rebinding) sends its own
// name, so a viewer on loopback without a token refuses any other.
bool loopback_host(std::string_view host);

enum class Access {
  kGranted,  // the token matches
  kMissing,  // no token anywhere in the request (401)
  kWrong,    // a token that does not match (403)
};

struct AccessCheck {
  Access access{Access::kMissing};
  bool from_query{false};   // granted by ?token= (the cookie should be set)
  bool from_cookie{false};  // granted by the cookie alone (a browser: check Origin)
};

// `token`: the viewer's (non-empty). The other arguments: the request's
// target and its Cookie and Authorization headers (empty when absent). A
// wrong token anywhere refuses the request, even when another place holds
// the right one.
AccessCheck check_access(std::string_view token, std::string_view target,
                         std::string_view cookie_header, std::string_view authorization,
                         std::string_view cookie_name);

}  // namespace vdr::viz
