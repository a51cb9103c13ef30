#include <gtest/gtest.h>

#include <filesystem>

#include "api_client.hpp"
#include "http/request_policy.hpp"

// Who may change the leg: another page in the clinician's browser (CSRF), a name of an attacker's
// resolving to 127.0.0.1 (DNS rebinding), a host name that only looks like a loopback address,
// and the token's edge cases. Each probe below is a request a hostile page or client can send.

namespace legtune::server {

using nlohmann::json;
using test::Client;
using test::fresh_dir;
using test::Id;
using test::options_in;
using test::RunningServer;

namespace {

std::string own_origin(int port) {
  return "http://127.0.0.1:" + std::to_string(port);
}

httplib::Result raw_post(int port, const std::string& path, const httplib::Headers& headers,
                         const std::string& body, const char* type) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  return c.Post(path.c_str(), headers, body, type);
}

/// A GET that stops at the end of the first event when the answer is an event stream (a stream
/// wrongly accepted must fail the test, not hold it open).
httplib::Result raw_get(int port, const std::string& path, const httplib::Headers& headers) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  httplib::Response head;
  std::string body;
  auto r = c.Get(
      path.c_str(), headers,
      [&](const httplib::Response& response) {
        head = response;
        return true;
      },
      [&](const char* data, std::size_t n) {
        body.append(data, n);
        return body.find("\n\n") == std::string::npos;
      });
  if (!r && !body.empty()) {  // stopped inside a stream: what arrived is the answer
    auto response = std::make_unique<httplib::Response>(head);
    response->body = body;
    return httplib::Result(std::move(response), httplib::Error::Success);
  }
  if (r) r->body = body;
  return r;
}

std::size_t iteration_count(Client& c, Id id) {
  return c.get("/api/patients/" + std::to_string(id) + "/iterations").body["iterations"].size();
}

TEST(RequestPolicy, LoopbackIsDecidedByTheAddressNotANamesPrefix) {
  EXPECT_FALSE(is_loopback_address("127.foo.example"));
  EXPECT_FALSE(is_loopback_host("127.foo.example"));
  EXPECT_FALSE(is_loopback_address("127.0.0.1.evil.example"));
  EXPECT_FALSE(is_loopback_address("localhost.evil.example"));
  EXPECT_FALSE(is_loopback_address("128.0.0.1"));
  EXPECT_FALSE(is_loopback_address("0x7f.0.0.1"));  // inet_aton's forms are not addresses here
  EXPECT_FALSE(is_loopback_address(""));
  EXPECT_FALSE(is_loopback_address("::2"));
  EXPECT_TRUE(is_loopback_address("127.0.0.1"));
  EXPECT_TRUE(is_loopback_address("127.255.3.4"));
  EXPECT_TRUE(is_loopback_address("LOCALHOST"));
  EXPECT_TRUE(is_loopback_address("::1"));
  EXPECT_TRUE(is_loopback_address("::ffff:127.0.0.9"));
  EXPECT_FALSE(is_loopback_address("::ffff:10.0.0.1"));
  EXPECT_TRUE(is_loopback_host("[::1]"));
  // So a name that only begins like one gets a token, as every non-loopback host does.
  const auto dir = fresh_dir("policy-name");
  ServerOptions o = options_in(dir);
  o.host = "127.foo.example";
  Server server(o);  // not bound: the name does not resolve
  EXPECT_EQ(server.token().size(), 32u);
  std::filesystem::remove_all(dir);
}

TEST(RequestPolicy, AuthoritiesParseStrictly) {
  const auto a = parse_authority("127.0.0.1:8080", 80);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  const auto b = parse_authority("[::1]:9", 80);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->host, "::1");
  EXPECT_EQ(b->port, 9);
  EXPECT_EQ(parse_authority("LocalHost", 80)->port, 80);
  EXPECT_EQ(parse_authority("LocalHost", 80)->host, "localhost");
  for (const char* bad : {"", ":80", "::1:80", "host:0", "host:65536", "host:8x", "a b:80", "[::1",
                          "[nonsense]:80", "evil.example@127.0.0.1:80", "h/x:80"})
    EXPECT_FALSE(parse_authority(bad, 80)) << bad;
}

/// A request as the policy sees it before any route: Host, and Authorization when `token` is set.
httplib::Request addressed(const std::string& host, const std::string& token = "") {
  httplib::Request req;
  req.method = "GET";
  req.path = "/api/patients";
  req.headers.emplace("Host", host);
  if (!token.empty()) req.headers.emplace("Authorization", "Bearer " + token);
  return req;
}

TEST(RequestPolicy, WildcardIsDecidedByTheAddress) {
  for (const char* any : {"0.0.0.0", "::", "[::]", "::0", "0:0:0:0:0:0:0:0", "[0::0]"}) {
    EXPECT_TRUE(is_wildcard_address(any)) << any;
    EXPECT_FALSE(is_loopback_host(any)) << any;
  }
  for (const char* one : {"", "*", "0", "0.0.0.1", "0.0.0.0.example", "::1", "[::1]", "127.0.0.1",
                          "localhost", "[::"})
    EXPECT_FALSE(is_wildcard_address(one)) << one;
}

// Bound to every interface, the service is reached by whatever name or address the network
// gives it, so Host cannot be checked against one: the token is what keeps others out. Every
// spelling of the unspecified address gets a token, any Host naming the port is accepted with
// it, and nothing is accepted without it, not even from a loopback Host.
TEST(RequestPolicy, AWildcardHostNeedsTheTokenFromEveryAddress) {
  for (const char* any : {"[::]", "::", "0.0.0.0"}) {
    const auto dir = fresh_dir("policy-wildcard");
    ServerOptions o = options_in(dir);
    o.host = any;
    Server server(o);  // not bound: listening on every interface is not for a test
    ASSERT_EQ(server.token().size(), 32u) << any;
    EXPECT_EQ(server.url().rfind("http://127.0.0.1:", 0), 0u) << server.url();
    RequestPolicy policy(any, server.token());
    policy.set_port(8080);
    for (const char* host :
         {"127.0.0.1:8080", "[::1]:8080", "192.168.1.5:8080", "clinic-pc:8080", "[fe80::1]:8080"}) {
      const auto without = policy.check(addressed(host));
      ASSERT_TRUE(without) << any << " " << host;
      EXPECT_EQ(without->status, 401) << any << " " << host;
      EXPECT_FALSE(policy.check(addressed(host, server.token()))) << any << " " << host;
      EXPECT_EQ(policy.check(addressed(host, server.token().substr(1)))->status, 401);
    }
    EXPECT_EQ(policy.check(addressed("127.0.0.1:8081", server.token()))->status, 403);
    std::filesystem::remove_all(dir);
  }
}

TEST(RequestPolicy, TokenComparisonRefusesEmptyPrefixAndLongerTokens) {
  EXPECT_TRUE(same_secret("s3cret-token", "s3cret-token"));
  EXPECT_FALSE(same_secret("", "s3cret-token"));
  EXPECT_FALSE(same_secret("s3cret", "s3cret-token"));
  EXPECT_FALSE(same_secret("s3cret-token-and-more", "s3cret-token"));
  EXPECT_FALSE(same_secret("s3cret-tokeN", "s3cret-token"));
  EXPECT_FALSE(same_secret("", ""));  // no token in force is never "presented"
}

TEST(RequestPolicy, AnotherPageCannotChangeTheLeg) {
  const auto dir = fresh_dir("policy-csrf");
  RunningServer server(options_in(dir));
  const int port = server.port();
  Client c = server.client();
  const Id id = c.post("/api/patients", {{"name", "C.S."}, {"mass_kg", 70}}).body["id"].get<Id>();
  const std::string base = "/api/patients/" + std::to_string(id);
  const std::string body = R"({"parameters":{"push_off_pct":60}})";
  // The probe's reproduction: a form-like text/plain body from another origin.
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "application/json"}) {
    const auto r =
        raw_post(port, base + "/generate", {{"Origin", "http://evil.example"}}, body, type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << type << " " << r->body;
    EXPECT_NE(r->body.find("Origin"), std::string::npos) << r->body;
    EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));
    const auto e =
        raw_post(port, base + "/export", {{"Origin", "http://evil.example"}}, "{}", type);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->status, 403) << e->body;
  }
  // Another loopback port is another origin too.
  const auto other = raw_post(port, base + "/generate", {{"Origin", own_origin(port + 1)}}, body,
                              "application/json");
  EXPECT_EQ(other->status, 403);
  const auto null_origin =
      raw_post(port, base + "/generate", {{"Origin", "null"}}, body, "application/json");
  EXPECT_EQ(null_origin->status, 403);
  // Neither an Origin nor the token: refused (a browser always sends Origin on a POST).
  const auto bare = raw_post(port, base + "/generate", {}, body, "application/json");
  EXPECT_EQ(bare->status, 403) << bare->body;
  // The own Origin with a body not declared JSON: refused (no preflight-free cross-origin body).
  const auto plain =
      raw_post(port, base + "/generate", {{"Origin", own_origin(port)}}, body, "text/plain");
  EXPECT_EQ(plain->status, 415) << plain->body;
  EXPECT_EQ(iteration_count(c, id), 0u);
  EXPECT_FALSE(
      std::filesystem::exists(server.server().export_dir() / ("patient-" + std::to_string(id))));
  // What the page sends is accepted.
  const auto own =
      raw_post(port, base + "/generate", {{"Origin", own_origin(port)}}, body, "application/json");
  EXPECT_EQ(own->status, 200) << own->body;
  EXPECT_EQ(iteration_count(c, id), 1u);
  std::filesystem::remove_all(dir);
}

TEST(RequestPolicy, RequestsAddressedToAnotherNameAreRefused) {
  const auto dir = fresh_dir("policy-rebind");
  RunningServer server(options_in(dir));
  const int port = server.port();
  const std::string evil = "evil.example:" + std::to_string(port);
  for (const char* path : {"/api/patients", "/api/events", "/api/status", "/"}) {
    const auto r = raw_get(port, path, {{"Host", evil}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << path;
    EXPECT_EQ(r->body.find("\"patients\""), std::string::npos);
  }
  EXPECT_EQ(
      raw_get(port, "/api/status", {{"Host", "127.0.0.1:" + std::to_string(port + 1)}})->status,
      403);
  EXPECT_EQ(
      raw_get(port, "/api/status", {{"Host", "127.foo.example:" + std::to_string(port)}})->status,
      403);
  EXPECT_EQ(raw_get(port, "/api/status", {{"Host", "localhost:" + std::to_string(port)}})->status,
            200);
  EXPECT_EQ(raw_get(port, "/api/status", {{"Host", "[::1]:" + std::to_string(port)}})->status, 200);
  EXPECT_EQ(raw_get(port, "/api/status", {})->status, 200);  // 127.0.0.1:PORT
  std::filesystem::remove_all(dir);
}

TEST(RequestPolicy, CorsIsAnsweredAndGrantsNothing) {
  const auto dir = fresh_dir("policy-cors");
  RunningServer server(options_in(dir), /*wait_ready=*/false);
  const int port = server.port();
  httplib::Client c("127.0.0.1", port);
  httplib::Request preflight;
  preflight.method = "OPTIONS";
  preflight.path = "/api/patients";
  preflight.headers = {{"Origin", "http://evil.example"},
                       {"Access-Control-Request-Method", "POST"},
                       {"Access-Control-Request-Headers", "content-type"}};
  const auto refused = c.send(preflight);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_FALSE(refused->has_header("Access-Control-Allow-Origin"));
  preflight.headers = {{"Origin", own_origin(port)}};
  const auto own = c.send(preflight);
  ASSERT_TRUE(own);
  EXPECT_EQ(own->status, 204);
  EXPECT_FALSE(own->has_header("Access-Control-Allow-Origin"));
  EXPECT_NE(own->get_header_value("Allow").find("POST"), std::string::npos);
  // A cross-origin GET (fetch with mode cors sends Origin) is refused, not just unreadable.
  EXPECT_EQ(raw_get(port, "/api/status", {{"Origin", "http://evil.example"}})->status, 403);
  std::filesystem::remove_all(dir);
}

TEST(RequestPolicy, ThePageCarriesItsSecurityHeaders) {
  const auto dir = fresh_dir("policy-headers");
  RunningServer server(options_in(dir), /*wait_ready=*/false);
  const auto page = raw_get(server.port(), "/", {});
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  const std::string csp = page->get_header_value("Content-Security-Policy");
  EXPECT_NE(csp.find("frame-ancestors 'none'"), std::string::npos) << csp;
  EXPECT_NE(csp.find("script-src 'self'"), std::string::npos) << csp;
  EXPECT_EQ(page->get_header_value("X-Frame-Options"), "DENY");
  EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
  std::filesystem::remove_all(dir);
}

TEST(RequestPolicy, TokenEdgeCasesAndWhereTheQueryMayCarryIt) {
  const auto dir = fresh_dir("policy-token");
  ServerOptions o = options_in(dir);
  o.token = "s3cret-token";
  RunningServer server(o, /*wait_ready=*/false);
  const int port = server.port();
  for (const char* header : {"Bearer ", "Bearer s3cret", "Bearer s3cret-token-and-more",
                             "Bearer S3CRET-TOKEN", "s3cret-token", "Basic s3cret-token"}) {
    EXPECT_EQ(raw_get(port, "/api/health", {{"Authorization", header}})->status, 401) << header;
  }
  EXPECT_EQ(raw_get(port, "/api/health", {{"Authorization", "Bearer s3cret-token"}})->status, 200);
  // Only event streams take the token in the query.
  for (const char* path : {"/api/health?token=s3cret-token", "/api/patients?token=s3cret-token",
                           "/api/eventsx?token=s3cret-token"})
    EXPECT_EQ(raw_get(port, path, {})->status, 401) << path;
  EXPECT_EQ(raw_get(port, "/api/events?token=", {})->status, 401);
  EXPECT_EQ(raw_get(port, "/api/events?token=s3cret", {})->status, 401);
  httplib::Client sse("127.0.0.1", port);
  sse.set_read_timeout(20, 0);
  std::string first;
  const auto stream = sse.Get("/api/events?token=s3cret-token", [&](const char* d, std::size_t n) {
    first.append(d, n);
    return false;  // the first bytes are enough
  });
  EXPECT_NE(first.find("event: status"), std::string::npos) << first;
  // With the token, a client that is not a browser needs no Origin.
  const auto created = raw_post(port, "/api/patients", {{"Authorization", "Bearer s3cret-token"}},
                                R"({"name":"T.K.","mass_kg":70})", "application/json");
  EXPECT_NE(created->status, 403) << created->body;
  server.wait_until_ready();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::server
