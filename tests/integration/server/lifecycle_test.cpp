#include <gtest/gtest.h>

#include <atomic>
#include <set>

#include "api_client.hpp"
#include "legtune/package/controller_package.hpp"

// What needs a server of its own: restart persistence, the token, SSE to a second client, the
// blinded assessment end to end, and 503 while no baseline exists.

namespace legtune::server {

using test::Client;
using test::Id;
using test::Reply;
using test::RunningServer;
using test::fresh_dir;
using nlohmann::json;
using test::options_in;

namespace {

std::string patient_path(Id id, const std::string& rest = "") {
  return "/api/patients/" + std::to_string(id) + rest;
}

TEST(ServerLifecycle, IterationsSurviveARestartAndTheSessionIsRebuilt) {
  const auto dir = fresh_dir("restart");
  Id id = 0;
  json before;
  {
    RunningServer server(options_in(dir));
    Client c = server.client();
    id = c.post("/api/patients", {{"name", "R.S."}, {"mass_kg", 70}}).body["id"].get<Id>();
    c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 20}}}});
    before = c.post(patient_path(id, "/generate"),
                    {{"parameters", {{"stance_flexion_resistance_pct", 30}}}})
                 .body;
    ASSERT_EQ(before["revision"], 2);
  }
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Reply it = c.get(patient_path(id, "/iterations"));
  ASSERT_EQ(it.body["iterations"].size(), 2u);
  const Reply patient = c.get(patient_path(id));
  EXPECT_EQ(patient.body["revision"], 2);
  EXPECT_EQ(patient.body["parameters"], before["parameters"]);
  // The rebuilt session fits what the first one did: the same gauges for the same parameters.
  EXPECT_NEAR(patient.body["vaf"]["walking"]["knee"].get<double>(),
              before["vaf"]["walking"]["knee"].get<double>(), 1e-9);
  const Reply next = c.post(patient_path(id, "/generate"),
                            {{"parameters", {{"swing_knee_flexion_deg", 5}}}, {"revision", 2}});
  EXPECT_EQ(next.status, 200) << next.body.dump();
  EXPECT_EQ(next.body["revision"], 3);
  EXPECT_EQ(next.body["parameters"]["push_off_pct"], 20.0);
  std::filesystem::remove_all(dir);
}

TEST(ServerLifecycle, TokenIsRequiredOnEveryApiRequest) {
  const auto dir = fresh_dir("token");
  ServerOptions o = options_in(dir);
  o.token = "s3cret-token";
  RunningServer server(o, /*wait_ready=*/false);
  Client none(server.port()), wrong(server.port(), "guess"), right(server.port(), "s3cret-token");
  EXPECT_EQ(none.get("/api/health").status, 401);
  EXPECT_EQ(none.get("/api/health").body.contains("error"), true);
  EXPECT_EQ(wrong.get("/api/parameters").status, 401);
  EXPECT_EQ(wrong.post("/api/patients", {{"name", "x"}, {"mass_kg", 70}}).status, 401);
  EXPECT_EQ(right.get("/api/health").status, 200);
  // The page itself loads without the token (it reads it from the address's fragment).
  const auto page = none.raw().Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  // Event streams take it as a query parameter (EventSource cannot send headers).
  const auto refused = none.raw().Get("/api/events?token=guess");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 401);
  EXPECT_NE(server.server().url().find("#token=s3cret-token"), std::string::npos);
  server.wait_until_ready();
}

TEST(ServerLifecycle, AnyNonLoopbackHostGetsAGeneratedToken) {
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(is_loopback_host("192.168.1.5"));
  const std::string a = generate_token(), b = generate_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  const auto dir = fresh_dir("open-host");
  ServerOptions o = options_in(dir);
  o.host = "0.0.0.0";
  Server server(o);  // not started: binding beyond loopback is not for a test
  EXPECT_EQ(server.token().size(), 32u);
}

TEST(ServerLifecycle, ASecondClientSeesTheFirstsChange) {
  const auto dir = fresh_dir("events");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = c.post("/api/patients", {{"name", "S.E."}, {"mass_kg", 70}}).body["id"].get<Id>();
  std::atomic<bool> connected{false};
  std::string received;
  std::thread listener([&] {
    httplib::Client sse("127.0.0.1", server.port());
    sse.set_read_timeout(20, 0);
    sse.Get(patient_path(id, "/events").c_str(), [&](const char* data, std::size_t n) {
      received.append(data, n);
      if (received.find("event: connected") != std::string::npos) connected = true;
      return received.find("event: iteration") == std::string::npos ||
             received.find("\n\n", received.find("event: iteration")) == std::string::npos;
    });
  });
  for (int i = 0; i < 200 && !connected; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  EXPECT_TRUE(connected.load());  // EXPECT, not ASSERT: the listener thread must be joined
  const Reply r = c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 12}}}});
  EXPECT_EQ(r.status, 200);
  listener.join();  // ends on the iteration event, or after the client's 20 s read timeout
  const auto at = received.find("event: iteration\ndata: ");
  ASSERT_NE(at, std::string::npos) << received;
  const auto start = at + std::string("event: iteration\ndata: ").size();
  const json event = json::parse(received.substr(start, received.find('\n', start) - start));
  EXPECT_EQ(event["revision"], 1);
  EXPECT_EQ(event["parameters"]["push_off_pct"], 12.0);
}

TEST(ServerLifecycle, BlindedAssessmentHidesThenRevealsAndSummarizes) {
  const auto dir = fresh_dir("assessment");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = c.post("/api/patients", {{"name", "A.B."}, {"mass_kg", 70}}).body["id"].get<Id>();
  c.post(patient_path(id, "/generate"), {{"parameters", {{"sit_to_stand_pct", 20}}}});
  ASSERT_EQ(c.post(patient_path(id, "/profiles"), {{"name", "tuned"}}).status, 201);
  // The model checksum of each condition, from ordinary exports.
  c.post(patient_path(id, "/profiles/load"), {{"name", "baseline"}});
  const std::string crc_a = c.post(patient_path(id, "/export"), json::object()).body["crc32"];
  c.post(patient_path(id, "/profiles/load"), {{"name", "tuned"}});
  const std::string crc_b = c.post(patient_path(id, "/export"), json::object()).body["crc32"];
  ASSERT_NE(crc_a, crc_b);

  EXPECT_EQ(c.post(patient_path(id, "/assessments"),
                   {{"profile_a", "baseline"}, {"profile_b", "tuned"}, {"trials", 0}})
                .body["field"],
            "trials");
  EXPECT_EQ(c.post(patient_path(id, "/assessments"),
                   {{"profile_a", "baseline"}, {"profile_b", "nope"}, {"trials", 2}})
                .body["field"],
            "profile_b");
  const Reply created = c.post(patient_path(id, "/assessments"),
                               {{"profile_a", "baseline"}, {"profile_b", "tuned"}, {"trials", 2}});
  ASSERT_EQ(created.status, 201) << created.body.dump();
  const Id aid = created.body["id"].get<Id>();
  const std::string base = patient_path(id, "/assessments/" + std::to_string(aid));
  ASSERT_EQ(created.body["trials"].size(), 2u);
  EXPECT_FALSE(created.body.dump().find("condition") != std::string::npos);  // hidden

  std::map<std::string, std::string> exported_crc;  // presentation name → model CRC
  for (int n = 1; n <= 2; ++n) {
    for (const char* p : {"first", "second"}) {
      const Reply e =
          c.post(base + "/trials/" + std::to_string(n) + "/export", {{"presentation", p}});
      ASSERT_EQ(e.status, 200) << e.body.dump();
      EXPECT_FALSE(e.body.contains("crc32"));
      const package::LoadedPackage package =
          package::read_controller_package(e.body["path"].get<std::string>());
      EXPECT_EQ(package.summary.manifest["profile"], e.body["name"]);
      exported_crc[e.body["name"].get<std::string>()] =
          package::crc32_hex(package.summary.model_crc32);
    }
  }
  const Reply bad =
      c.post(base + "/trials/1", {{"preference", "first"}, {"first", {{"walk_s", -1}}}});
  EXPECT_EQ(bad.status, 422);
  EXPECT_EQ(bad.body["field"], "first.walk_s");
  EXPECT_EQ(c.post(base + "/trials/9", {{"preference", "none"}}).status, 404);
  ASSERT_EQ(
      c.post(base + "/trials/1", {{"preference", "first"},
                                  {"first", {{"sit_to_stand_s", 14.5}, {"observations", "smooth"}}},
                                  {"second", {{"sit_to_stand_s", 15.5}}}})
          .status,
      200);
  ASSERT_EQ(c.post(base + "/trials/2", {{"preference", "none"}}).status, 200);
  EXPECT_EQ(c.get(base).body.dump().find("\"condition\""), std::string::npos);

  const Reply revealed = c.post(base + "/reveal", json::object());
  ASSERT_EQ(revealed.status, 200) << revealed.body.dump();
  const json& t1 = revealed.body["trials"][0];
  const std::string first = t1["first"]["condition"], second = t1["second"]["condition"];
  EXPECT_NE(first, second);
  // Each exported presentation carried its hidden condition's model.
  for (int n = 0; n < 2; ++n) {
    for (const char* p : {"first", "second"}) {
      const json& presentation = revealed.body["trials"][n][p];
      const std::string expected = presentation["condition"] == "A" ? crc_a : crc_b;
      EXPECT_EQ(exported_crc[presentation["name"].get<std::string>()], expected)
          << presentation.dump();
    }
  }
  const json& summary = revealed.body["summary"];
  EXPECT_EQ(summary[first]["preferred"], 1);
  EXPECT_EQ(summary[second]["preferred"], 0);
  EXPECT_EQ(summary["no_preference"], 1);
  EXPECT_EQ(summary[first]["sit_to_stand_s"]["mean"], 14.5);
  EXPECT_EQ(summary[second]["sit_to_stand_s"]["mean"], 15.5);
  EXPECT_EQ(summary[first]["observations"], (json{"smooth"}));
  EXPECT_EQ(summary["A"]["profile"], "baseline");
  EXPECT_EQ(c.post(base + "/trials/2", {{"preference", "first"}}).status, 409);
  std::filesystem::remove_all(dir);
}

TEST(ServerLifecycle, WithoutABaselineModelEndpointsAnswer503) {
  const auto dir = fresh_dir("no-baseline");
  ServerOptions o = options_in(dir);
  o.data = (dir / "missing.csv").string();
  RunningServer server(o, /*wait_ready=*/false);
  Client c = server.client();
  json status;
  for (int i = 0; i < 100; ++i) {
    status = c.get("/api/status").body;
    if (status["state"] == "failed") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(status["state"], "failed") << status.dump();
  EXPECT_EQ(c.get("/api/health").status, 200);
  const Id id = c.post("/api/patients", {{"name", "N.B."}, {"mass_kg", 70}}).body["id"].get<Id>();
  const Reply r = c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 1}}}});
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(r.body["state"], "failed");
  EXPECT_EQ(c.get("/api/plots/baseline").status, 503);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::server
