#include <gtest/gtest.h>

#include "api_client.hpp"

// POST /api/patients/{id}/virtual-leg against a real server (docs/api.md): the last generated
// model against the baseline on the simulated leg, in clinical words.

namespace legtune::server {

using nlohmann::json;
using test::Client;
using test::Id;
using test::Reply;
using test::RunningServer;

namespace {

RunningServer& server() {
  static const auto dir = test::fresh_dir("virtual-leg");
  static RunningServer s(test::options_in(dir));
  return s;
}

std::string patient_path(Id id, const std::string& rest) {
  return "/api/patients/" + std::to_string(id) + rest;
}

TEST(ServerVirtualLeg, TheGeneratedModelAgainstTheBaselineOnTheSimulatedLeg) {
  Client c = server().client();
  const Reply p = c.post("/api/patients", {{"name", "V.L."}, {"mass_kg", 75.0}, {"side", "left"}});
  ASSERT_EQ(p.status, 201) << p.body.dump();
  const Id id = p.body["id"].get<Id>();
  // Before any Generate both are the baseline: the same simulation.
  const Reply same = c.post(patient_path(id, "/virtual-leg"), json::object());
  ASSERT_EQ(same.status, 200) << same.body.dump();
  ASSERT_EQ(same.body["baseline"]["tasks"].size(), 3u);
  EXPECT_EQ(same.body["baseline"]["tasks"], same.body["tuned"]["tasks"]);

  const Reply g = c.post(patient_path(id, "/generate"),
                         {{"parameters", {{"swing_knee_flexion_deg", 10}}}, {"revision", 0}});
  ASSERT_EQ(g.status, 200) << g.body.dump();
  const Reply r = c.post(patient_path(id, "/virtual-leg"), json::object());
  ASSERT_EQ(r.status, 200) << r.body.dump();
  for (std::size_t i = 0; i < 3; ++i) {
    const double before = r.body["baseline"]["tasks"][i]["swing"]["knee_peak_flexion_deg"];
    const double after = r.body["tuned"]["tasks"][i]["swing"]["knee_peak_flexion_deg"];
    EXPECT_GE(after - before, 8.0);
    EXPECT_LE(after - before, 12.0);
  }
  ASSERT_EQ(r.body["summary"].size(), 3u);
  EXPECT_NE(r.body["summary"][1].get<std::string>().find("peak swing flexion"), std::string::npos);
  const json& curves = r.body["swing_curves"];
  EXPECT_EQ(curves["phase_pct"].size(), curves["tuned_knee_deg"].size());
  EXPECT_GT(curves["phase_pct"].size(), 50u);
  EXPECT_EQ(r.body["user_mass_kg"], 75.0);
  // The session report carries the same simulation of the final model.
  const Reply report = c.get(patient_path(id, "/report"));
  ASSERT_EQ(report.status, 200) << report.body.dump();
  EXPECT_EQ(report.body["virtual_leg"]["summary"], r.body["summary"]);
  EXPECT_EQ(report.body["virtual_leg"]["tuned"]["tasks"], r.body["tuned"]["tasks"]);
}

TEST(ServerVirtualLeg, ErrorsNameTheFieldOrThePatient) {
  Client c = server().client();
  const Reply unknown = c.post("/api/patients/999999/virtual-leg", json::object());
  EXPECT_EQ(unknown.status, 404);
  const Reply p = c.post("/api/patients", {{"name", "V.E."}, {"mass_kg", 70.0}, {"side", "right"}});
  const Id id = p.body["id"].get<Id>();
  const Reply bad = c.post(patient_path(id, "/virtual-leg"), {{"tasks", "all"}});
  EXPECT_EQ(bad.status, 400) << bad.body.dump();
  EXPECT_NE(bad.body.dump().find("tasks"), std::string::npos) << bad.body.dump();
}

}  // namespace
}  // namespace legtune::server
