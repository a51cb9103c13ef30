#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "api_client.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/tuning/parameters.hpp"
#include "legtune/tuning/presets.hpp"

// The API against a real server (docs/api.md): every status code, generate / preview / revert,
// profiles, export, sessions. One server for the file; each test makes its own patient.

namespace legtune::server {

using test::Client;
using test::Id;
using test::Reply;
using test::RunningServer;
using test::fresh_dir;
using nlohmann::json;
using test::options_in;

namespace {

RunningServer& shared() {
  static const auto dir = fresh_dir("api");
  static RunningServer server(options_in(dir));
  return server;
}

Id new_patient(Client& c, const std::string& name = "T.F.", double mass = 80.0) {
  const Reply r = c.post("/api/patients", {{"name", name}, {"mass_kg", mass}, {"side", "left"}});
  EXPECT_EQ(r.status, 201) << r.body.dump();
  return r.body["id"].get<Id>();
}

std::string patient_path(Id id, const std::string& rest = "") {
  return "/api/patients/" + std::to_string(id) + rest;
}

/// The largest plantarflexor (negative) ankle torque at level ground, 1.0 m/s, N·m/kg.
double level_ankle_push_off(const json& plots) {
  for (const json& task : plots["walking"]) {
    if (task["speed_mps"] == 1.0 && task["incline_deg"] == 0.0) {
      double peak = 0.0;
      for (const json& v : task["ankle"]["torque_Nm_per_kg"])
        if (v.is_number()) peak = std::max(peak, -v.get<double>());
      return peak;
    }
  }
  ADD_FAILURE() << "no level-ground task in the plot data";
  return 0.0;
}

template <class Vector>
double max_difference(const Vector& a, const Vector& b) {
  EXPECT_EQ(a.count, b.count);
  double d = 0.0;
  for (int i = 0; i < std::min(a.count, b.count); ++i) d = std::max(d, std::abs(a.values[i] - b.values[i]));
  return d;
}

TEST(ServerApi, HealthAndStatus) {
  Client c = shared().client();
  const Reply health = c.get("/api/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.body, (json{{"status", "ok"}}));
  const Reply status = c.get("/api/status");
  EXPECT_EQ(status.body["state"], "ready");
  EXPECT_EQ(status.body["progress"], 1.0);
  EXPECT_EQ(status.body["data"]["synthetic"], true);
  EXPECT_GT(status.body["baseline_fit_ms"].get<double>(), 0.0);
}

TEST(ServerApi, ParametersAreTheLibraryTable) {
  Client c = shared().client();
  const Reply r = c.get("/api/parameters");
  ASSERT_EQ(r.status, 200);
  ASSERT_EQ(r.body["parameters"].size(), tuning::kParameters.size());
  for (std::size_t i = 0; i < tuning::kParameters.size(); ++i) {
    const json& p = r.body["parameters"][i];
    EXPECT_EQ(p["key"], tuning::kParameters[i].key);
    EXPECT_EQ(p["lower"], tuning::kParameters[i].lower);
    EXPECT_EQ(p["upper"], tuning::kParameters[i].upper);
    EXPECT_EQ(p["normative"], 0.0);
    EXPECT_FALSE(p["label"].get<std::string>().empty());
  }
  EXPECT_EQ(r.body["presets"].size(), tuning::builtin_presets().size());
  // HIGH of a [−50, +60] parameter is +48 (80 % of the bound, the paper's presets).
  bool found = false;
  for (const json& preset : r.body["presets"]) {
    if (preset["name"] == "push-off-high") {
      EXPECT_EQ(preset["values"]["push_off_pct"], 48.0);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

// What the table publishes is what the service does: each parameter's `dirties` is what a first
// preview of that parameter alone regenerates, and a parameter's `linked_to` moves it along while
// split sit-stand is off. The patient's mass bounds are the ones the service enforces.
TEST(ServerApi, ParametersPublishWhatAChangeRegeneratesAndWhatItFollows) {
  Client c = shared().client();
  const json table = c.get("/api/parameters").body;
  for (const json& p : table["parameters"]) {
    const std::string key = p["key"];
    const Id id = new_patient(c);  // a preview re-solves against the patient's last one
    const Reply preview = c.post(patient_path(id, "/preview"),
                                 {{"parameters", {{key, 10}}}, {"split_sit_stand", true}});
    ASSERT_EQ(preview.status, 200) << key << preview.body.dump();
    EXPECT_EQ(preview.body["regenerated"], p["dirties"]) << key;
    if (p["linked_to"].is_null()) continue;
    const std::string leader = p["linked_to"];
    const Reply linked = c.post(patient_path(id, "/preview"), {{"parameters", {{leader, 20}}}});
    ASSERT_EQ(linked.status, 200) << linked.body.dump();
    EXPECT_EQ(linked.body["parameters"][key], 20.0) << key << " follows " << leader;
  }
  const json mass = table["patient_mass_kg"];
  const double upper = mass["upper"], lower = mass["lower"];
  EXPECT_EQ(c.post("/api/patients", {{"name", "at upper"}, {"mass_kg", upper}}).status, 201);
  EXPECT_EQ(c.post("/api/patients", {{"name", "at lower"}, {"mass_kg", lower}}).status, 201);
  EXPECT_EQ(c.post("/api/patients", {{"name", "over"}, {"mass_kg", upper + 0.5}}).status, 422);
  EXPECT_EQ(c.post("/api/patients", {{"name", "under"}, {"mass_kg", lower - 0.5}}).status, 422);
}

TEST(ServerApi, PatientsCreateListGetAndErrors) {
  Client c = shared().client();
  const Id id = new_patient(c, "A.B.", 72.5);
  const Reply got = c.get(patient_path(id));
  ASSERT_EQ(got.status, 200) << got.body.dump();
  EXPECT_EQ(got.body["name"], "A.B.");
  EXPECT_EQ(got.body["mass_kg"], 72.5);
  EXPECT_EQ(got.body["revision"], 0);
  EXPECT_EQ(got.body["parameters"]["push_off_pct"], 0.0);
  const Reply list = c.get("/api/patients");
  const auto& patients = list.body["patients"];
  EXPECT_TRUE(
      std::any_of(patients.begin(), patients.end(), [&](const json& p) { return p["id"] == id; }));

  EXPECT_EQ(c.get("/api/patients/999999").status, 404);
  EXPECT_EQ(c.get("/api/patients/abc").body["field"], "patient_id");
  EXPECT_EQ(c.get("/api/nothing-here").status, 404);

  const Reply bad_json = c.post_text("/api/patients", "{\"name\": ");
  EXPECT_EQ(bad_json.status, 400);
  EXPECT_EQ(bad_json.body["field"], "body");
  const Reply missing = c.post("/api/patients", {{"mass_kg", 70}});
  EXPECT_EQ(missing.status, 400);
  EXPECT_EQ(missing.body["field"], "name");
  const Reply unknown = c.post("/api/patients", {{"name", "x"}, {"mass_kg", 70}, {"age", 3}});
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(unknown.body["field"], "age");
  const Reply light = c.post("/api/patients", {{"name", "x"}, {"mass_kg", 10}});
  EXPECT_EQ(light.status, 422);
  EXPECT_EQ(light.body["field"], "mass_kg");
  EXPECT_EQ(light.body["value"], 10.0);
  EXPECT_EQ(light.body["lower"], 20.0);
  EXPECT_EQ(light.body["upper"], 250.0);
}

TEST(ServerApi, GenerateRefitsRecordsAndReturnsGaugesAndPlots) {
  Client c = shared().client();
  const Id id = new_patient(c);
  const Reply baseline = c.get("/api/plots/baseline");
  ASSERT_EQ(baseline.status, 200);
  const Reply r = c.post(patient_path(id, "/generate"),
                         {{"parameters", {{"push_off_pct", 30}}}, {"revision", 0}});
  ASSERT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(r.body["revision"], 1);
  EXPECT_EQ(r.body["parameters"]["push_off_pct"], 30.0);
  EXPECT_EQ(r.body["regenerated"], (json{"ankle stance"}));
  for (const char* activity : {"walking", "sit_stand"}) {
    for (const char* joint : {"knee", "ankle"}) {
      const double vaf = r.body["vaf"][activity][joint].get<double>();
      EXPECT_GT(vaf, 0.0);
      EXPECT_LE(vaf, 1.0);
    }
  }
  EXPECT_EQ(r.body["plots"]["phase_pct"].size(), 75u);
  EXPECT_EQ(r.body["plots"]["walking"].size(), baseline.body["walking"].size());
  // More push-off: a larger plantarflexor peak at level ground than the baseline's.
  EXPECT_GT(level_ankle_push_off(r.body["plots"]), level_ankle_push_off(baseline.body) * 1.05);
  const Reply iterations = c.get(patient_path(id, "/iterations"));
  ASSERT_EQ(iterations.body["iterations"].size(), 1u);
  EXPECT_EQ(iterations.body["iterations"][0]["kind"], "generate");
  EXPECT_EQ(iterations.body["iterations"][0]["parameters"]["push_off_pct"], 30.0);
}

TEST(ServerApi, GenerateErrorsNameTheField) {
  Client c = shared().client();
  const Id id = new_patient(c);
  const Reply high =
      c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 61}}}});
  EXPECT_EQ(high.status, 422);
  EXPECT_EQ(high.body["field"], "parameters.push_off_pct");
  EXPECT_EQ(high.body["value"], 61.0);
  EXPECT_EQ(high.body["lower"], -50.0);
  EXPECT_EQ(high.body["upper"], 60.0);
  // The separation rule: stand-to-sit within 60 points of sit-to-stand (40 → [−20, 60]).
  const Reply apart =
      c.post(patient_path(id, "/generate"),
             {{"split_sit_stand", true},
              {"parameters", {{"sit_to_stand_pct", 40}, {"stand_to_sit_pct", -30}}}});
  EXPECT_EQ(apart.status, 422);
  EXPECT_EQ(apart.body["field"], "parameters.stand_to_sit_pct");
  EXPECT_EQ(apart.body["lower"], -20.0);
  EXPECT_EQ(apart.body["upper"], 60.0);
  const Reply unknown = c.post(patient_path(id, "/generate"), {{"parameters", {{"stiffness", 1}}}});
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(unknown.body["field"], "parameters.stiffness");
  const Reply text =
      c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", "a"}}}});
  EXPECT_EQ(text.status, 400);
  EXPECT_EQ(text.body["field"], "parameters.push_off_pct");
  EXPECT_EQ(c.post("/api/patients/999999/generate", json::object()).status, 404);
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 0u);
}

TEST(ServerApi, SitToStandSetsBothDirectionsUnlessSplit) {
  Client c = shared().client();
  const Id id = new_patient(c);
  const Reply r =
      c.post(patient_path(id, "/generate"), {{"parameters", {{"sit_to_stand_pct", 20}}}});
  ASSERT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(r.body["parameters"]["stand_to_sit_pct"], 20.0);
  const Reply split =
      c.post(patient_path(id, "/generate"),
             {{"split_sit_stand", true}, {"parameters", {{"stand_to_sit_pct", -10}}}});
  ASSERT_EQ(split.status, 200) << split.body.dump();
  EXPECT_EQ(split.body["parameters"]["sit_to_stand_pct"], 20.0);
  EXPECT_EQ(split.body["parameters"]["stand_to_sit_pct"], -10.0);
}

TEST(ServerApi, StaleRevisionIs409WithWhatChanged) {
  Client c = shared().client();
  const Id id = new_patient(c);
  ASSERT_EQ(c.post(patient_path(id, "/generate"),
                   {{"parameters", {{"push_off_pct", 10}}}, {"revision", 0}})
                .status,
            200);
  const Reply stale = c.post(patient_path(id, "/generate"),
                             {{"parameters", {{"swing_knee_flexion_deg", 5}}}, {"revision", 0}});
  EXPECT_EQ(stale.status, 409);
  EXPECT_EQ(stale.body["field"], "revision");
  EXPECT_EQ(stale.body["current_revision"], 1);
  EXPECT_EQ(stale.body["changed"]["push_off_pct"], (json{{"from", 0.0}, {"to", 10.0}}));
  EXPECT_EQ(stale.body["changes"].size(), 1u);
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 1u);
}

TEST(ServerApi, ConcurrentGeneratesOnOneRevisionOneWins) {
  const Id id = [] {
    Client c = shared().client();
    return new_patient(c);
  }();
  Reply a, b;
  std::thread ta([&] {
    Client c = shared().client();
    a = c.post(patient_path(id, "/generate"),
               {{"parameters", {{"push_off_pct", 15}}}, {"revision", 0}});
  });
  std::thread tb([&] {
    Client c = shared().client();
    b = c.post(patient_path(id, "/generate"),
               {{"parameters", {{"push_off_pct", -15}}}, {"revision", 0}});
  });
  ta.join();
  tb.join();
  EXPECT_EQ(std::min(a.status, b.status), 200);
  EXPECT_EQ(std::max(a.status, b.status), 409);
  Client c = shared().client();
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 1u);
}

// A second Generate of the recorded values (a double click, or a second tab that learnt the first
// tab's values and sends them again) records no duplicate iteration; a change of the split does.
TEST(ServerApi, AGenerateOfTheRecordedValuesRecordsNothing) {
  Client c = shared().client();
  const Id id = new_patient(c);
  const json values = {{"push_off_pct", 20}, {"swing_knee_flexion_deg", 5}};
  const Reply first =
      c.post(patient_path(id, "/generate"), {{"parameters", values}, {"revision", 0}});
  ASSERT_EQ(first.status, 200) << first.body.dump();
  EXPECT_EQ(first.body["recorded"], true);
  const Reply again =
      c.post(patient_path(id, "/generate"), {{"parameters", values}, {"revision", 1}});
  ASSERT_EQ(again.status, 200) << again.body.dump();
  EXPECT_EQ(again.body["recorded"], false);
  EXPECT_EQ(again.body["revision"], 1);
  EXPECT_FALSE(again.body.contains("iteration"));
  EXPECT_EQ(again.body["parameters"]["push_off_pct"], 20.0);
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 1u);
  const Reply split = c.post(patient_path(id, "/generate"),
                             {{"parameters", values}, {"split_sit_stand", true}, {"revision", 1}});
  ASSERT_EQ(split.status, 200) << split.body.dump();
  EXPECT_EQ(split.body["recorded"], true);
  EXPECT_EQ(split.body["revision"], 2);
}

TEST(ServerApi, PreviewIsARealRefitThatIsNotRecorded) {
  Client c = shared().client();
  const Id id = new_patient(c);
  const Reply export_before = c.post(patient_path(id, "/export"), json::object());
  ASSERT_EQ(export_before.status, 200) << export_before.body.dump();
  const auto knee_stiffness_before =
      package::read_controller_package(export_before.body["path"].get<std::string>())
          .model->stance[0]
          .stiffness;
  const Reply preview = c.post(patient_path(id, "/preview"),
                               {{"parameters", {{"stance_flexion_resistance_pct", 40}}}});
  ASSERT_EQ(preview.status, 200) << preview.body.dump();
  EXPECT_FALSE(preview.body.contains("revision"));
  EXPECT_EQ(preview.body["regenerated"], (json{"knee stance"}));
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 0u);
  EXPECT_EQ(c.get(patient_path(id)).body["parameters"]["stance_flexion_resistance_pct"], 0.0);
  // Export after a preview sends the recorded model, not the previewed one: its knee stance
  // stiffness equals the first export's (to refit round-off; warm starts differ) and differs from
  // the previewed model's.
  const Reply export_after = c.post(patient_path(id, "/export"), json::object());
  const package::LoadedPackage after =
      package::read_controller_package(export_after.body["path"].get<std::string>());
  c.post(patient_path(id, "/generate"), {{"parameters", {{"stance_flexion_resistance_pct", 40}}}});
  const Reply export_previewed = c.post(patient_path(id, "/export"), json::object());
  const package::LoadedPackage previewed =
      package::read_controller_package(export_previewed.body["path"].get<std::string>());
  EXPECT_LT(max_difference(after.model->stance[0].stiffness, knee_stiffness_before), 1e-6);
  EXPECT_GT(max_difference(previewed.model->stance[0].stiffness, knee_stiffness_before), 1e-3);
}

TEST(ServerApi, RevertMakesAnEarlierIterationCurrent) {
  Client c = shared().client();
  const Id id = new_patient(c);
  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 20}}}});
  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 40}}}});
  const Reply back = c.post(patient_path(id, "/revert"), {{"to_revision", 1}, {"revision", 2}});
  ASSERT_EQ(back.status, 200) << back.body.dump();
  EXPECT_EQ(back.body["revision"], 3);
  EXPECT_EQ(back.body["parameters"]["push_off_pct"], 20.0);
  EXPECT_EQ(back.body["iteration"]["kind"], "revert");
  EXPECT_EQ(back.body["iteration"]["reverted_to"], 1);
  const Reply base = c.post(patient_path(id, "/revert"), {{"to_revision", 0}});
  EXPECT_EQ(base.body["parameters"]["push_off_pct"], 0.0);
  const Reply missing = c.post(patient_path(id, "/revert"), {{"to_revision", 99}});
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.body["field"], "to_revision");
}

TEST(ServerApi, ProfilesSaveListLoadByName) {
  Client c = shared().client();
  const Id id = new_patient(c);
  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 25}}}});
  const Reply saved = c.post(patient_path(id, "/profiles"), {{"name", "tuned"}});
  ASSERT_EQ(saved.status, 201) << saved.body.dump();
  EXPECT_EQ(saved.body["parameters"]["push_off_pct"], 25.0);
  EXPECT_EQ(c.post(patient_path(id, "/profiles"), {{"name", "tuned"}}).status, 409);
  EXPECT_EQ(c.post(patient_path(id, "/profiles"), {{"name", "tuned"}, {"replace", true}}).status,
            201);
  c.post(patient_path(id, "/revert"), {{"to_revision", 0}});
  const Reply loaded = c.post(patient_path(id, "/profiles/load"), {{"name", "tuned"}});
  ASSERT_EQ(loaded.status, 200) << loaded.body.dump();
  EXPECT_EQ(loaded.body["parameters"]["push_off_pct"], 25.0);
  EXPECT_EQ(loaded.body["iteration"]["kind"], "profile");
  EXPECT_EQ(loaded.body["iteration"]["profile"], "tuned");
  const Reply preset = c.post(patient_path(id, "/profiles/load"), {{"name", "push-off-low"}});
  EXPECT_EQ(preset.body["parameters"]["push_off_pct"], -40.0);
  const Reply missing = c.post(patient_path(id, "/profiles/load"), {{"name", "nope"}});
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.body["field"], "name");
  EXPECT_EQ(c.get(patient_path(id, "/profiles")).body["profiles"].size(), 1u);
}

TEST(ServerApi, ExportWritesAPackageTheLegCanLoad) {
  Client c = shared().client();
  const Id id = new_patient(c, "E.X.", 90.0);
  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 10}}}});
  const Reply r = c.post(patient_path(id, "/export"), json::object());
  ASSERT_EQ(r.status, 200) << r.body.dump();
  const std::filesystem::path path = r.body["path"].get<std::string>();
  EXPECT_EQ(path.filename(), "patient-" + std::to_string(id));
  EXPECT_EQ(std::filesystem::canonical(path.parent_path()),
            std::filesystem::canonical(shared().server().export_dir()));
  // Read back independently through the package reader (checksums, validation).
  const package::LoadedPackage package = package::read_controller_package(path);
  EXPECT_EQ(package::crc32_hex(package.summary.model_crc32), r.body["crc32"]);
  EXPECT_EQ(package.model->user_mass_kg, 90.0);
  EXPECT_EQ(r.body["revision"], 1);
  const Reply list = c.get(patient_path(id, "/exports"));
  ASSERT_EQ(list.body["exports"].size(), 1u);
  EXPECT_EQ(c.get(patient_path(id)).body["last_export"]["crc32"], r.body["crc32"]);
}

TEST(ServerApi, SessionsTimeTheIterations) {
  Client c = shared().client();
  const Id id = new_patient(c);
  const Reply s = c.post(patient_path(id, "/sessions"),
                         {{"clinician", "A. Clinician"}, {"date", "2026-12-14"}});
  ASSERT_EQ(s.status, 201) << s.body.dump();
  EXPECT_EQ(c.post(patient_path(id, "/sessions"), json::object()).body["field"], "clinician");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 5}}}});
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 6}}}});
  const Reply it = c.get(patient_path(id, "/iterations"));
  ASSERT_EQ(it.body["iterations"].size(), 2u);
  for (const json& i : it.body["iterations"]) {
    EXPECT_EQ(i["session_id"], s.body["id"]);
    EXPECT_GE(i["seconds_since_previous"].get<double>(), 0.04);  // slept 50 ms before each
  }
  EXPECT_GT(it.body["minutes_per_iteration"].get<double>(), 0.0);
  const Reply sessions = c.get(patient_path(id, "/sessions"));
  EXPECT_EQ(sessions.body["sessions"][0]["iterations"], 2);
  const Reply report = c.get(patient_path(id, "/report"));
  ASSERT_EQ(report.status, 200) << report.body.dump();
  EXPECT_EQ(report.body["final"]["parameters"]["push_off_pct"], 6.0);
  EXPECT_EQ(report.body["iterations"].size(), 2u);
  EXPECT_EQ(report.body["sessions"].size(), 1u);
}

TEST(ServerApi, BodyTooLargeIs413) {
  Client c = shared().client();
  const std::string big = "{\"name\": \"" + std::string(70 * 1024, 'x') + "\", \"mass_kg\": 70}";
  const Reply r = c.post_text("/api/patients", big);
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(r.body["limit_bytes"], 64 * 1024);
}

TEST(ServerApi, ABodyThatIsNotUtf8Is400NotAServerError) {
  // fuzz_api_body's first finding: a key with a byte that is not UTF-8 was read, and the error
  // naming it could not be written: 500 "request failed".
  Client c = shared().client();
  const Reply r = c.post_text("/api/patients", "{\"name\": \"x\", \"mass_kg\": 70, \"si\xf4_de\": 1}");
  EXPECT_EQ(r.status, 400) << r.body.dump();
  EXPECT_EQ(r.body["field"], "body");
  EXPECT_EQ(r.body["error"], "the body is not valid UTF-8: [json.exception.type_error.316] "
                             "invalid UTF-8 byte at index 33: 0x5F");  // where the sequence breaks
  // Its second: the JSON reader's message quotes the input near the error and may cut it inside
  // a character; it is quoted with escapes, so the answer can be written.
  const std::string cut = "{\"x\": \"\xc6\x84\xdd\x96\", \"y\": \xc6\x84 }";
  const Reply bad = c.post_text("/api/patients", cut);
  EXPECT_EQ(bad.status, 400) << bad.body.dump();
  EXPECT_EQ(bad.body["field"], "body");
  EXPECT_EQ(bad.body["error"].get<std::string>().rfind("the body is not valid JSON: '", 0), 0u)
      << bad.body.dump();
}

TEST(ServerApi, StaticFilesAreEmbeddedAndPathsCannotEscape) {
  Client c = shared().client();
  const auto index = c.raw().Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->get_header_value("Content-Type").find("text/html"), std::string::npos);
  const auto uplot = c.raw().Get("/vendor/uPlot.iife.min.js");
  ASSERT_TRUE(uplot);
  EXPECT_EQ(uplot->status, 200);
  EXPECT_GT(uplot->body.size(), 10000u);
  for (const char* path : {"/../CMakeLists.txt", "/%2e%2e/%2e%2e/etc/passwd",
                           "/vendor/../../README.md", "/..%2f..%2fCMakeLists.txt", "/etc/passwd"}) {
    const auto r = c.raw().Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_NE(r->status, 200) << path;
  }
}

TEST(ServerApi, NamesAreDataNeverPaths) {
  Client c = shared().client();
  const Id id = new_patient(c, "../../etc/passwd");
  const std::string evil = "../../../tmp/legtune-evil-profile";
  ASSERT_EQ(c.post(patient_path(id, "/profiles"), {{"name", evil}}).status, 201);
  ASSERT_EQ(c.post(patient_path(id, "/profiles/load"), {{"name", evil}}).status, 200);
  const Reply e = c.post(patient_path(id, "/export"), json::object());
  ASSERT_EQ(e.status, 200);
  EXPECT_EQ(std::filesystem::path(e.body["path"].get<std::string>()).filename(),
            "patient-" + std::to_string(id));
  EXPECT_FALSE(std::filesystem::exists("/tmp/legtune-evil-profile"));
  for (const auto& entry : std::filesystem::directory_iterator(shared().server().export_dir()))
    EXPECT_EQ(entry.path().filename().string().rfind("patient-", 0), 0u) << entry.path();
  // The package's manifest carries the profile name as data.
  EXPECT_EQ(package::read_controller_package(e.body["path"].get<std::string>())
                .summary.manifest["profile"],
            evil);
}

}  // namespace
}  // namespace legtune::server
