#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "api_client.hpp"
#include "raw_socket.hpp"

// What a careless or hostile client cannot wear out: bodies beyond the limit however they are
// framed or encoded, held event streams and slow connections, the connection count.

namespace legtune::server {

using test::Client;
using test::fresh_dir;
using test::options_in;
using test::RawConnection;
using test::RunningServer;
using namespace std::chrono_literals;

namespace {

std::string request_head(int port, const std::string& method, const std::string& path,
                         const std::string& extra = "") {
  const std::string authority = "127.0.0.1:" + std::to_string(port);
  return method + " " + path + " HTTP/1.1\r\nHost: " + authority + "\r\nOrigin: http://" +
         authority + "\r\n" + extra;
}

std::string status_line(const std::string& reply) {
  return reply.substr(0, reply.find("\r\n"));
}

std::string deflated(const std::string& text) {
  uLongf size = compressBound(static_cast<uLong>(text.size()));
  std::string out(size, '\0');
  EXPECT_EQ(
      compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(text.data()), static_cast<uLong>(text.size()), 9),
      Z_OK);
  out.resize(size);
  return out;
}

TEST(ServerLimits, AChunkedBodyIsLimitedOnTheBytesRead) {
  const auto dir = fresh_dir("limits-chunked");
  RunningServer server(options_in(dir), /*wait_ready=*/false);
  RawConnection c(server.port());
  ASSERT_TRUE(c.connected());
  ASSERT_TRUE(c.send(request_head(server.port(), "POST", "/api/patients",
                                  "Content-Type: application/json\r\n"
                                  "Transfer-Encoding: chunked\r\n\r\n")));
  // A valid JSON object whose name alone is 1 MiB, in 16 KiB chunks: refused once 64 KiB have
  // arrived, so the server stops reading (a send may then fail: the connection is closed).
  const std::string chunk(16 * 1024, 'x');
  c.send("a\r\n{\"name\":\"x\r\n");
  for (int i = 0; i < 64; ++i) {
    if (!c.send("4000\r\n" + chunk + "\r\n")) break;
  }
  const std::string reply = c.receive(10s, "}");
  EXPECT_EQ(status_line(reply), "HTTP/1.1 413 Payload Too Large") << reply.substr(0, 300);
  EXPECT_NE(reply.find("\"limit_bytes\":65536"), std::string::npos) << reply.substr(0, 300);
  std::filesystem::remove_all(dir);
}

TEST(ServerLimits, ACompressedBodyIsLimitedOnItsInflatedSize) {
  const auto dir = fresh_dir("limits-gzip");
  RunningServer server(options_in(dir), /*wait_ready=*/false);
  // 4 MiB of JSON that deflates to a few kB: within the limit on the wire, 64 times over it
  // inflated.
  const std::string json_text = "{\"name\":\"" + std::string(4 << 20, 'x') + "\",\"mass_kg\":70}";
  const std::string body = deflated(json_text);
  ASSERT_LT(body.size(), 64u * 1024u);
  RawConnection c(server.port());
  ASSERT_TRUE(c.send(request_head(server.port(), "POST", "/api/patients",
                                  "Content-Type: application/json\r\nContent-Encoding: deflate\r\n"
                                  "Content-Length: " +
                                      std::to_string(body.size()) + "\r\n\r\n") +
                     body));
  const std::string reply = c.receive(10s, "}");
  EXPECT_EQ(status_line(reply), "HTTP/1.1 413 Payload Too Large") << reply.substr(0, 300);
  // A small compressed body is still read (the limit is on size, not on the encoding).
  const std::string small = deflated(R"({"name":"Z.C.","mass_kg":70})");
  RawConnection d(server.port());
  ASSERT_TRUE(d.send(request_head(server.port(), "POST", "/api/patients",
                                  "Content-Type: application/json\r\nContent-Encoding: deflate\r\n"
                                  "Content-Length: " +
                                      std::to_string(small.size()) + "\r\n\r\n") +
                     small));
  EXPECT_EQ(status_line(d.receive(10s, "}")), "HTTP/1.1 201 Created");
  std::filesystem::remove_all(dir);
}

TEST(ServerLimits, ASlowClientIsClosedAtTheHeaderDeadline) {
  const auto dir = fresh_dir("limits-slow");
  ServerOptions o = options_in(dir);
  o.header_deadline_ms = 1000;
  RunningServer server(o, /*wait_ready=*/false);
  RawConnection slow(server.port());
  ASSERT_TRUE(slow.send("GET /api/health HTTP/1.1\r\nX-Pad: "));
  // One more byte every 100 ms: each read succeeds well within any per-read timeout.
  const auto start = std::chrono::steady_clock::now();
  bool refused = false;
  for (int i = 0; i < 60 && !refused; ++i) {
    refused = !slow.send("a");
    slow.receive(100ms);
    refused = refused || slow.closed();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(refused) << "a client trickling its headers was still served after " << seconds
                       << " s";
  EXPECT_LT(seconds, 4.0);
  std::filesystem::remove_all(dir);
}

TEST(ServerLimits, EventStreamsAreCappedWithAClear503) {
  const auto dir = fresh_dir("limits-sse");
  ServerOptions o = options_in(dir);
  o.max_event_streams = 3;
  RunningServer server(o, /*wait_ready=*/false);
  std::vector<RawConnection> streams;
  for (int i = 0; i < 3; ++i) {
    streams.emplace_back(server.port());
    ASSERT_TRUE(streams.back().send(request_head(server.port(), "GET", "/api/events") + "\r\n"));
    EXPECT_NE(streams.back().receive(5s, "event: status").find("event: status"), std::string::npos);
  }
  RawConnection fourth(server.port());
  ASSERT_TRUE(fourth.send(request_head(server.port(), "GET", "/api/events") + "\r\n"));
  const std::string reply = fourth.receive(5s, "}");
  EXPECT_EQ(status_line(reply), "HTTP/1.1 503 Service Unavailable") << reply.substr(0, 300);
  EXPECT_NE(reply.find("too many event streams"), std::string::npos);
  streams.clear();  // closed: their slots come back once the server notices
  bool reopened = false;
  for (int i = 0; i < 40 && !reopened; ++i) {
    RawConnection again(server.port());
    again.send(request_head(server.port(), "GET", "/api/events") + "\r\n");
    reopened = again.receive(2s, "\r\n\r\n").rfind("HTTP/1.1 200", 0) == 0;
    if (!reopened) std::this_thread::sleep_for(500ms);
  }
  EXPECT_TRUE(reopened);
  std::filesystem::remove_all(dir);
}

TEST(ServerLimits, ConnectionsBeyondTheCapAreRefusedNotQueued) {
  const auto dir = fresh_dir("limits-conns");
  ServerOptions o = options_in(dir);
  o.max_connections = 8;
  RunningServer server(o, /*wait_ready=*/false);
  std::vector<RawConnection> held;
  for (int i = 0; i < 8; ++i) held.emplace_back(server.port());
  std::this_thread::sleep_for(300ms);  // accepted and counted
  RawConnection ninth(server.port());
  ninth.send(request_head(server.port(), "GET", "/api/health") + "\r\n");
  const std::string reply = ninth.receive(5s, "}");
  EXPECT_EQ(status_line(reply), "HTTP/1.1 503 Service Unavailable") << reply.substr(0, 300);
  EXPECT_NE(reply.find("8 connections open"), std::string::npos) << reply;
  held.clear();
  std::filesystem::remove_all(dir);
}

/// The probe's reproduction: 48 held event streams and 48 clients trickling their headers (one
/// byte each per 200 ms) took all 48 request threads, and /api/health timed out.
TEST(ServerLimits, HealthAnswersUnderHeldStreamsAndSlowClients) {
  const auto dir = fresh_dir("limits-held");
  RunningServer server(options_in(dir), /*wait_ready=*/false);
  const int port = server.port();
  std::vector<RawConnection> streams, slow;
  for (int i = 0; i < 48; ++i) {
    streams.emplace_back(port);
    streams.back().send(request_head(port, "GET", "/api/events") + "\r\n");
    slow.emplace_back(port);
    slow.back().send("GET /api/health HTTP/1.1\r\n");
  }
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    while (!done) {
      for (auto& s : slow) s.send("X");
      std::this_thread::sleep_for(200ms);
    }
  });
  std::this_thread::sleep_for(500ms);
  httplib::Client health("127.0.0.1", port);
  health.set_read_timeout(3, 0);
  health.set_connection_timeout(3, 0);
  int answered = 0;
  double slowest_ms = 0.0;
  for (int i = 0; i < 5; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = health.Get("/api/health");
    slowest_ms =
        std::max(slowest_ms,
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    answered += r && r->status == 200 ? 1 : 0;
  }
  done = true;
  trickle.join();
  EXPECT_EQ(answered, 5);
  std::cout << "health: 5 of 5 answered, slowest " << slowest_ms << " ms\n";
  std::filesystem::remove_all(dir);
}

TEST(ServerLimits, PatientSessionsAreEvictedAndRebuiltFromTheRecords) {
  const auto dir = fresh_dir("limits-sessions");
  ServerOptions o = options_in(dir);
  o.max_patient_sessions = 2;
  RunningServer server(o);
  Client c = server.client();
  std::vector<test::Id> ids;
  for (int i = 0; i < 5; ++i) {
    const auto id = c.post("/api/patients", {{"name", "P" + std::to_string(i)}, {"mass_kg", 70}})
                        .body["id"]
                        .get<test::Id>();
    const auto r = c.post("/api/patients/" + std::to_string(id) + "/generate",
                          {{"parameters", {{"push_off_pct", 10 + i}}}});
    ASSERT_EQ(r.status, 200) << r.body.dump();
    ids.push_back(id);
    EXPECT_LE(server.server().patient_sessions_in_memory(), 2u);
  }
  // Every patient, evicted or not, answers its own recorded state (rebuilt from the records),
  // and a further change continues from it.
  for (int i = 0; i < 5; ++i) {
    const std::string path = "/api/patients/" + std::to_string(ids[i]);
    const auto p = c.get(path);
    EXPECT_EQ(p.body["revision"], 1);
    EXPECT_EQ(p.body["parameters"]["push_off_pct"], 10.0 + i);
    EXPECT_LE(server.server().patient_sessions_in_memory(), 2u);
  }
  const auto next = c.post("/api/patients/" + std::to_string(ids[0]) + "/generate",
                           {{"parameters", {{"swing_knee_flexion_deg", 5}}}, {"revision", 1}});
  EXPECT_EQ(next.status, 200) << next.body.dump();
  EXPECT_EQ(next.body["parameters"]["push_off_pct"], 10.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::server
