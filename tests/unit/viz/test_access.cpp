// Who may use the viewer when it has a token: where a request may carry it,
// that a wrong one anywhere refuses the request, and the string logic of
// queries and cookies behind it.

#include <vdr/viz/access.hpp>

#include <gtest/gtest.h>

namespace vdr::viz {
namespace {

constexpr const char* kToken = "s3cret-Token_1.2~";
constexpr const char* kCookie = "vdr_viz_token_8080";

AccessCheck check(const std::string& target, const std::string& cookie = "",
                  const std::string& authorization = "") {
  return check_access(kToken, target, cookie, authorization, kCookie);
}

TEST(VizAccess, TokenCharactersAndLength) {
  EXPECT_EQ(token_problem("3f9c2a7d51e84b06a1c4d2e8f0b7a963"), "");
  EXPECT_EQ(token_problem(kToken), "");
  EXPECT_NE(token_problem("").find("empty"), std::string::npos);
  EXPECT_NE(token_problem("a b").find("character 2"), std::string::npos);
  EXPECT_NE(token_problem("a;b").find("character 2"), std::string::npos);
  EXPECT_NE(token_problem("a%41").find("character 2"), std::string::npos);
  EXPECT_NE(token_problem(std::string(513, 'a')).find("513 characters"), std::string::npos);
  EXPECT_EQ(token_problem(std::string(512, 'a')), "");
}

TEST(VizAccess, TokenEqualOnlyForTheSameBytes) {
  EXPECT_TRUE(token_equal("abc", "abc"));
  EXPECT_FALSE(token_equal("abc", "abd"));
  EXPECT_FALSE(token_equal("abc", "ab"));
  EXPECT_FALSE(token_equal("abc", "abca"));
  EXPECT_FALSE(token_equal("abc", "abcabc"));  // compared cyclically, lengths still differ
  EXPECT_FALSE(token_equal("abc", ""));
  EXPECT_FALSE(token_equal("aaaa", "a"));
  EXPECT_TRUE(token_equal("", ""));
}

TEST(VizAccess, QueryParametersAndCookies) {
  EXPECT_EQ(query_parameter("/?token=abc", "token"), "abc");
  EXPECT_EQ(query_parameter("/app/x.js?v=2&token=a%2Db#frag", "token"), "a-b");
  EXPECT_EQ(query_parameter("/?mytoken=abc", "token"), std::nullopt);
  EXPECT_EQ(query_parameter("/?token=%zz", "token"), std::nullopt);
  EXPECT_EQ(query_parameter("/token=abc", "token"), std::nullopt);
  EXPECT_EQ(query_parameter("/?token=", "token"), "");
  EXPECT_EQ(query_parameter("/?token=a&token=b", "token"), "a");

  EXPECT_EQ(without_query_parameter("/?token=abc", "token"), "/");
  EXPECT_EQ(without_query_parameter("/index.html?a=1&token=abc&b=2#x", "token"),
            "/index.html?a=1&b=2#x");
  EXPECT_EQ(without_query_parameter("/?mytoken=1", "token"), "/?mytoken=1");
  EXPECT_EQ(without_query_parameter("/", "token"), "/");

  EXPECT_EQ(cookie_value("a=1; vdr_viz_token_8080=xyz; b=2", kCookie), "xyz");
  EXPECT_EQ(cookie_value("vdr_viz_token_8080=xyz", kCookie), "xyz");
  EXPECT_EQ(cookie_value("vdr_viz_token_80800=xyz", kCookie), std::nullopt);
  EXPECT_EQ(cookie_value("", kCookie), std::nullopt);
  EXPECT_EQ(token_cookie_name(8080), kCookie);
}

TEST(VizAccess, LoopbackHostNames) {
  for (const char* host :
       {"127.0.0.1", "127.0.0.1:8080", "127.1.2.3:1", "localhost", "LOCALHOST:8080", "localhost.",
        "viz.localhost:8080", "[::1]", "[::1]:8080", ""}) {
    EXPECT_TRUE(loopback_host(host)) << host;
  }
  for (const char* host :
       {"evil.example", "evil.example:8080", "127.0.0.1.evil.example", "localhost.evil.example",
        "128.0.0.1", "127.0.0", "127.0.0.1.1", "127.0.0.1000", "127..0.1", "10.0.0.1:8080",
        "[::2]:8080", "::1", "[::1", "0.0.0.0:8080"}) {
    EXPECT_FALSE(loopback_host(host)) << host;
  }
}

TEST(VizAccess, GrantedByQueryCookieOrBearer) {
  const auto q = check(std::string("/?token=") + kToken);
  EXPECT_EQ(q.access, Access::kGranted);
  EXPECT_TRUE(q.from_query);
  EXPECT_FALSE(q.from_cookie);
  const auto c = check("/app/main.js", std::string("theme=dark; ") + kCookie + "=" + kToken);
  EXPECT_EQ(c.access, Access::kGranted);
  EXPECT_FALSE(c.from_query);
  EXPECT_TRUE(c.from_cookie);
  const auto b = check("/stats", "", std::string("Bearer ") + kToken);
  EXPECT_EQ(b.access, Access::kGranted);
  EXPECT_FALSE(b.from_query);
  EXPECT_FALSE(b.from_cookie);
  // The query's token percent-encoded is the same token.
  EXPECT_EQ(check("/?token=s3cret%2DToken_1.2~").access, Access::kGranted);
}

TEST(VizAccess, MissingOrWrongAnywhereIsRefused) {
  EXPECT_EQ(check("/").access, Access::kMissing);
  EXPECT_EQ(check("/", "theme=dark").access, Access::kMissing);
  EXPECT_EQ(check("/", "vdr_viz_token_9090=" + std::string(kToken)).access, Access::kMissing);
  EXPECT_EQ(check("/", "", "Basic dXNlcjpwYXNz").access, Access::kMissing);
  EXPECT_EQ(check("/?token=wrong").access, Access::kWrong);
  EXPECT_EQ(check("/?token=").access, Access::kWrong);
  EXPECT_EQ(check("/?token=%zz").access, Access::kWrong);
  EXPECT_EQ(check(std::string("/?token=") + kToken + "x").access, Access::kWrong);
  EXPECT_EQ(check("/", std::string(kCookie) + "=wrong").access, Access::kWrong);
  EXPECT_EQ(check("/", "", "Bearer wrong").access, Access::kWrong);
  // The right token in one place does not excuse a wrong one in another.
  EXPECT_EQ(check(std::string("/?token=") + kToken, std::string(kCookie) + "=old").access,
            Access::kWrong);
  EXPECT_EQ(check("/?token=wrong", std::string(kCookie) + "=" + kToken).access, Access::kWrong);
  EXPECT_EQ(check("/", std::string(kCookie) + "=" + kToken, "Bearer wrong").access, Access::kWrong);
}

}  // namespace
}  // namespace vdr::viz
