#include <vdr/viz/access.hpp>

#include <vdr/viz/static_files.hpp>

#include <cctype>
#include <cstdint>

namespace vdr::viz {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Calls `f(key, value)` for each `key=value` item of `list` split at `separator`.
template <class F>
void for_each_item(std::string_view list, char separator, F f) {
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(separator, start);
    if (end == std::string_view::npos) end = list.size();
    const std::string_view item = trim(list.substr(start, end - start));
    const std::size_t eq = item.find('=');
    if (!item.empty()) {
      if (eq == std::string_view::npos) {
        f(item, std::string_view());
      } else {
        f(trim(item.substr(0, eq)), trim(item.substr(eq + 1)));
      }
    }
    start = end + 1;
  }
}

std::string_view query_of(std::string_view target) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view query = target.substr(q + 1);
  return query.substr(0, query.find('#'));
}

}  // namespace

std::string token_problem(std::string_view token) {
  if (token.empty()) return "it is empty";
  if (token.size() > kMaxTokenBytes) {
    return "it is " + std::to_string(token.size()) + " characters long, more than " +
           std::to_string(kMaxTokenBytes);
  }
  const std::size_t bad = token.find_first_not_of(kTokenCharacters);
  if (bad != std::string_view::npos) {
    return "character " + std::to_string(bad + 1) +
           " is not one of A-Z a-z 0-9 - . _ ~ (e.g. `openssl rand -hex 16` makes one)";
  }
  return "";
}

bool token_equal(std::string_view expected, std::string_view given) {
  // Every byte of `expected` is compared, whatever `given` holds; the
  // lengths are folded in, not returned early on.
  std::uint64_t diff = expected.size() ^ given.size();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = given.empty() ? 0 : static_cast<unsigned char>(given[i % given.size()]);
    diff |= static_cast<unsigned char>(expected[i]) ^ g;
  }
  return diff == 0;
}

std::optional<std::string> query_parameter(std::string_view target, std::string_view name) {
  std::optional<std::string> found;
  bool bad = false;
  for_each_item(query_of(target), '&', [&](std::string_view key, std::string_view value) {
    if (key != name || found) return;
    std::string decoded;
    if (percent_decode(value, decoded)) {
      found = std::move(decoded);
    } else {
      bad = true;
    }
  });
  if (bad) return std::nullopt;
  return found;
}

std::string without_query_parameter(std::string_view target, std::string_view name) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return std::string(target);
  const std::string_view rest = target.substr(q + 1);
  const std::size_t hash = rest.find('#');
  const std::string_view query = rest.substr(0, hash);
  std::string kept;
  std::size_t start = 0;
  while (start <= query.size()) {
    std::size_t end = query.find('&', start);
    if (end == std::string_view::npos) end = query.size();
    const std::string_view item = query.substr(start, end - start);
    const std::string_view key = item.substr(0, item.find('='));
    if (!item.empty() && key != name) {
      if (!kept.empty()) kept += '&';
      kept += item;
    }
    start = end + 1;
  }
  std::string out(target.substr(0, q));
  if (!kept.empty()) out += "?" + kept;
  if (hash != std::string_view::npos) out += rest.substr(hash);
  return out;
}

std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name) {
  std::optional<std::string> found;
  for_each_item(cookie_header, ';', [&](std::string_view key, std::string_view value) {
    if (key == name && !found) found = std::string(value);
  });
  return found;
}

bool loopback_host(std::string_view host) {
  host = trim(host);
  if (host.empty()) return true;
  std::string name;
  if (host.front() == '[') {
    const std::size_t close = host.find(']');
    if (close == std::string_view::npos) return false;
    name = std::string(host.substr(1, close - 1));
  } else {
    const std::size_t colon = host.find(':');
    if (colon != host.rfind(':')) return false;  // an IPv6 address must be in brackets
    name = std::string(host.substr(0, colon));
  }
  for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!name.empty() && name.back() == '.') name.pop_back();  // "localhost." is localhost
  if (name == "localhost" || name == "::1") return true;
  const std::string suffix = ".localhost";
  if (name.size() > suffix.size() &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return true;
  }
  // 127.a.b.c: four decimal parts of at most three digits, the first 127.
  if (name.rfind("127.", 0) != 0) return false;
  int parts = 0;
  std::size_t digits = 0;
  for (const char c : name) {
    if (c == '.') {
      if (digits == 0) return false;
      ++parts;
      digits = 0;
    } else if (c >= '0' && c <= '9' && digits < 3) {
      ++digits;
    } else {
      return false;
    }
  }
  return parts == 3 && digits > 0;
}

std::string token_cookie_name(unsigned port) { return "vdr_viz_token_" + std::to_string(port); }

AccessCheck check_access(std::string_view token, std::string_view target,
                         std::string_view cookie_header, std::string_view authorization,
                         std::string_view cookie_name) {
  AccessCheck out;
  bool any = false;
  bool all_match = true;
  const auto consider = [&](std::string_view given) {
    any = true;
    // Evaluated for every candidate: no short cut that a clock could see.
    all_match = token_equal(token, given) && all_match;
  };
  const auto query = query_parameter(target, "token");
  // A ?token= that is there but does not decode is a wrong token, not none.
  bool query_present = false;
  for_each_item(query_of(target), '&', [&](std::string_view key, std::string_view) {
    query_present = query_present || key == "token";
  });
  if (query) {
    consider(*query);
  } else if (query_present) {
    any = true;
    all_match = false;
  }
  const auto cookie = cookie_value(cookie_header, cookie_name);
  if (cookie) consider(*cookie);
  std::optional<std::string_view> bearer;
  const std::string_view auth = trim(authorization);
  if (auth.size() > 7 && (auth.substr(0, 7) == "Bearer " || auth.substr(0, 7) == "bearer ")) {
    bearer = trim(auth.substr(7));
    consider(*bearer);
  }  // another scheme (Basic, ...) carries no token of ours
  if (!any) return out;
  if (!all_match) {
    out.access = Access::kWrong;
    return out;
  }
  out.access = Access::kGranted;
  out.from_query = query.has_value();
  out.from_cookie = cookie.has_value() && !query && !bearer;
  return out;
}

}  // namespace vdr::viz
