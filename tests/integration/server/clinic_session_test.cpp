#include <gtest/gtest.h>

#include "api_client.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/controller_package.hpp"

// The records a clinician corrects and relies on: patient edits and notes, what is on the leg,
// the profile named in each revision's package, and blinded trials that record only what the
// patient walked on (with corrections kept). One server for the file; each test its own patient.

namespace legtune::server {

using nlohmann::json;
using test::Client;
using test::fresh_dir;
using test::Id;
using test::options_in;
using test::Reply;
using test::RunningServer;

namespace {

RunningServer& shared() {
  static const auto dir = fresh_dir("clinic-session");
  static RunningServer server(options_in(dir));
  return server;
}

std::string patient_path(Id id, const std::string& rest = "") {
  return "/api/patients/" + std::to_string(id) + rest;
}

Id new_patient(Client& c, const json& body) {
  const Reply r = c.post("/api/patients", body);
  EXPECT_EQ(r.status, 201) << r.body.dump();
  return r.body["id"].get<Id>();
}

/// The CRC-32 of the model.bin the package directory holds, read from the files themselves.
std::string crc_on_disk(const std::string& dir) {
  return package::crc32_hex(package::read_controller_package(dir).summary.model_crc32);
}

TEST(ServerClinicSession, PatientNotesAreTheRecordedOnesAndAnEditChangesOnlyWhatItNames) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "N.T."}, {"mass_kg", 80}, {"notes", "left TF, K3"}});
  EXPECT_EQ(c.get(patient_path(id)).body["notes"], "left TF, K3");
  EXPECT_TRUE(c.get(patient_path(id)).body["fit_notes"].is_array());

  const Reply edited = c.patch(patient_path(id), {{"mass_kg", 85.5}, {"notes", "new socket"}});
  ASSERT_EQ(edited.status, 200) << edited.body.dump();
  EXPECT_EQ(edited.body["name"], "N.T.");  // not sent, kept
  EXPECT_EQ(edited.body["mass_kg"], 85.5);
  ASSERT_EQ(edited.body["warnings"].size(), 1u);
  EXPECT_NE(edited.body["warnings"][0].get<std::string>().find("85.5 kg"), std::string::npos);
  const Reply read = c.get(patient_path(id));
  EXPECT_EQ(read.body["mass_kg"], 85.5);
  EXPECT_EQ(read.body["notes"], "new socket");

  const Reply heavy = c.patch(patient_path(id), {{"mass_kg", 300}});
  EXPECT_EQ(heavy.status, 422);
  EXPECT_EQ(heavy.body["field"], "mass_kg");
  EXPECT_EQ(c.patch(patient_path(id), {{"side", "up"}}).status, 400);
  EXPECT_EQ(c.patch(patient_path(id), {{"age", 3}}).body["field"], "age");
  EXPECT_EQ(c.get(patient_path(id)).body["mass_kg"], 85.5);  // refused edits changed nothing
  EXPECT_EQ(c.patch(patient_path(999999), {{"name", "x"}}).status, 404);

  // An edit changes what the leg gets (the mass scales its torques): another page may not send one,
  // and its body is held to the same limit as every other request's.
  const auto foreign = c.raw().Patch(patient_path(id).c_str(),
                                     {{"Origin", "http://evil.example"}},
                                     json{{"mass_kg", 40}}.dump(), "application/json");
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  const auto huge = c.patch(patient_path(id), {{"notes", std::string(200000, 'x')}});
  EXPECT_EQ(huge.status, 413);
  EXPECT_EQ(c.get(patient_path(id)).body["mass_kg"], 85.5);
}

// Archiving keeps every record and only marks the patient; restoring clears the mark.
TEST(ServerClinicSession, AnArchivedPatientIsKeptMarkedAndCanBeRestored) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "A.R."}, {"mass_kg", 70}});
  ASSERT_EQ(c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 10}}}}).status,
            200);
  EXPECT_EQ(c.get(patient_path(id)).body["archived"], false);
  const Reply archived = c.patch(patient_path(id), {{"archived", true}});
  ASSERT_EQ(archived.status, 200) << archived.body.dump();
  EXPECT_EQ(archived.body["archived"], true);
  EXPECT_TRUE(archived.body["archived_utc"].is_string());
  bool listed = false;
  const Reply list = c.get("/api/patients");
  for (const json& p : list.body["patients"])
    if (p["id"] == id) listed = p["archived"] == true;
  EXPECT_TRUE(listed) << "an archived patient is listed, marked";
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 1u);
  const Reply restored = c.patch(patient_path(id), {{"archived", false}});
  EXPECT_EQ(restored.body["archived"], false);
  EXPECT_TRUE(restored.body["archived_utc"].is_null());
  EXPECT_EQ(c.get(patient_path(id)).body["name"], "A.R.");
  EXPECT_EQ(c.post("/api/patients", {{"name", "X"}, {"mass_kg", 70}, {"archived", true}}).status,
            400);
  EXPECT_EQ(c.patch(patient_path(id), {{"archived", "yes"}}).body["field"], "archived");
}

// The calibration step records which of a parameter's HIGH and LOW the patient preferred; the
// latest per parameter stands and every earlier one is kept.
TEST(ServerClinicSession, CalibrationPreferencesAreRecordedPerParameterTheLatestStanding) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "C.P."}, {"mass_kg", 75}});
  const std::string path = patient_path(id, "/calibrations");
  EXPECT_EQ(c.post(path, {{"parameter", "push_off_pct"}, {"preferred", "high"}}).status, 201);
  EXPECT_EQ(
      c.post(path, {{"parameter", "swing_knee_flexion_deg"}, {"preferred", "neither"}}).status,
      201);
  const Reply corrected = c.post(
      path, {{"parameter", "push_off_pct"}, {"preferred", "low"}, {"notes", "HIGH was abrupt"}});
  ASSERT_EQ(corrected.status, 201) << corrected.body.dump();
  EXPECT_EQ(corrected.body["notes"], "HIGH was abrupt");
  const Reply all = c.get(path);
  EXPECT_EQ(all.body["calibrations"].size(), 3u);
  EXPECT_EQ(all.body["preferred"],
            (json{{"push_off_pct", "low"}, {"swing_knee_flexion_deg", "neither"}}));
  EXPECT_EQ(c.post(path, {{"parameter", "push_off"}, {"preferred", "low"}}).body["field"],
            "parameter");
  EXPECT_EQ(c.post(path, {{"parameter", "push_off_pct"}, {"preferred", "maybe"}}).body["field"],
            "preferred");
  EXPECT_EQ(c.post(path, {{"parameter", "push_off_pct"}}).body["field"], "preferred");
  EXPECT_EQ(c.get(path).body["calibrations"].size(), 3u);  // refusals recorded nothing
}

TEST(ServerClinicSession, AnEditedMassScalesTheNextExport) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "M.S."}, {"mass_kg", 60}});
  const std::string path = c.post(patient_path(id, "/export"), json::object()).body["path"];
  const double before = package::read_controller_package(path).model->user_mass_kg;
  ASSERT_EQ(c.patch(patient_path(id), {{"mass_kg", 90}}).status, 200);
  c.post(patient_path(id, "/export"), json::object());
  EXPECT_DOUBLE_EQ(before, 60.0);
  EXPECT_DOUBLE_EQ(package::read_controller_package(path).model->user_mass_kg, 90.0);
}

TEST(ServerClinicSession, EachRevisionsPackageNamesThatRevision) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "P.N."}, {"mass_kg", 75}});
  for (int revision = 1; revision <= 3; ++revision) {
    const Reply g = c.post(patient_path(id, "/generate"),
                           {{"parameters", {{"push_off_pct", 10.0 * revision}}}});
    ASSERT_EQ(g.status, 200) << g.body.dump();
    const std::string dir = c.post(patient_path(id, "/export"), json::object()).body["path"];
    EXPECT_EQ(package::read_controller_package(dir).summary.manifest["profile"],
              "revision " + std::to_string(revision));
  }
}

TEST(ServerClinicSession, TheLegStateIsTheLastPackageWrittenAndSaysWhenItIsNotTheCurrentRevision) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "L.S."}, {"mass_kg", 70}});
  json leg = c.get(patient_path(id, "/leg")).body;
  EXPECT_TRUE(leg["on_leg"].is_null());
  EXPECT_EQ(leg["current_revision"], 0);
  EXPECT_FALSE(leg["current_exported"]);

  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 20}}}});
  const Reply e = c.post(patient_path(id, "/export"), json::object());
  leg = c.get(patient_path(id, "/leg")).body;
  EXPECT_EQ(leg["on_leg"]["kind"], "revision");
  EXPECT_EQ(leg["on_leg"]["revision"], 1);
  EXPECT_EQ(leg["on_leg"]["crc32"], crc_on_disk(e.body["path"]));
  EXPECT_TRUE(leg["current_exported"]);

  c.post(patient_path(id, "/generate"), {{"parameters", {{"push_off_pct", 30}}}});
  leg = c.get(patient_path(id, "/leg")).body;
  EXPECT_EQ(leg["current_revision"], 2);
  EXPECT_EQ(leg["on_leg"]["revision"], 1);
  EXPECT_FALSE(leg["current_exported"]);  // generated, not exported
}

struct Assessment {
  Id patient = 0, id = 0;
  std::string base;
};

Assessment new_assessment(Client& c, int trials) {
  Assessment a;
  a.patient = new_patient(c, {{"name", "A.B."}, {"mass_kg", 80}});
  const Reply created =
      c.post(patient_path(a.patient, "/assessments"),
             {{"profile_a", "baseline"}, {"profile_b", "push-off-high"}, {"trials", trials}});
  EXPECT_EQ(created.status, 201) << created.body.dump();
  a.id = created.body["id"].get<Id>();
  a.base = patient_path(a.patient, "/assessments/" + std::to_string(a.id));
  return a;
}

Reply put_on_leg(Client& c, const Assessment& a, int trial, const char* presentation) {
  return c.post(a.base + "/trials/" + std::to_string(trial) + "/export",
                {{"presentation", presentation}});
}

TEST(ServerClinicSession, ATrialRecordsOnlyAfterBothItsConditionsWereOnTheLeg) {
  Client c = shared().client();
  const Assessment a = new_assessment(c, 2);
  Reply r = c.post(a.base + "/trials/1", {{"preference", "first"}});
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(r.body["missing"], "first");
  ASSERT_EQ(put_on_leg(c, a, 1, "first").status, 200);
  r = c.post(a.base + "/trials/1", {{"preference", "first"}});
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(r.body["missing"], "second");
  // Trial 2's presentations do not count for trial 1, nor another assessment's for this one.
  ASSERT_EQ(put_on_leg(c, a, 2, "second").status, 200);
  EXPECT_EQ(c.post(a.base + "/trials/1", {{"preference", "first"}}).body["missing"], "second");
  ASSERT_EQ(put_on_leg(c, a, 1, "second").status, 200);
  r = c.post(a.base + "/trials/1", {{"preference", "first"}});
  EXPECT_EQ(r.status, 200) << r.body.dump();
  EXPECT_FALSE(r.body["first"]["exported_utc"].is_null());

  // While blinded, what is on the leg is a trial without its checksum.
  const json leg = c.get(patient_path(a.patient, "/leg")).body;
  EXPECT_EQ(leg["on_leg"]["kind"], "trial");
  EXPECT_TRUE(leg["on_leg"]["crc32"].is_null());
  EXPECT_FALSE(leg["current_exported"]);
}

TEST(ServerClinicSession, ARecordedTrialIsCorrectedOnlyOnPurposeAndTheEarlierRecordIsKept) {
  Client c = shared().client();
  const Assessment a = new_assessment(c, 1);
  put_on_leg(c, a, 1, "first");
  put_on_leg(c, a, 1, "second");
  ASSERT_EQ(
      c.post(a.base + "/trials/1", {{"preference", "first"}, {"first", {{"sit_to_stand_s", 14.0}}}})
          .status,
      200);
  const Reply stale = c.post(a.base + "/trials/1", {{"preference", "second"}});
  EXPECT_EQ(stale.status, 409);
  EXPECT_EQ(stale.body["field"], "replace");
  EXPECT_EQ(c.get(a.base).body["trials"][0]["preference"], "first");

  const Reply fixed =
      c.post(a.base + "/trials/1",
             {{"preference", "second"}, {"first", {{"sit_to_stand_s", 14.5}}}, {"replace", true}});
  ASSERT_EQ(fixed.status, 200) << fixed.body.dump();
  const json trial = c.get(a.base).body["trials"][0];
  EXPECT_EQ(trial["preference"], "second");
  EXPECT_EQ(trial["measures"]["first"]["sit_to_stand_s"], 14.5);
  ASSERT_EQ(trial["corrections"].size(), 1u);
  EXPECT_EQ(trial["corrections"][0]["preference"], "first");
  EXPECT_EQ(trial["corrections"][0]["measures"]["first"]["sit_to_stand_s"], 14.0);
}

TEST(ServerClinicSession, AnAbandonedAssessmentIsKeptMarkedAndClosed) {
  Client c = shared().client();
  const Assessment a = new_assessment(c, 1);
  const Reply abandoned = c.post(a.base + "/abandon", json::object());
  ASSERT_EQ(abandoned.status, 200) << abandoned.body.dump();
  EXPECT_TRUE(abandoned.body["abandoned"]);
  EXPECT_EQ(put_on_leg(c, a, 1, "first").status, 409);
  EXPECT_EQ(c.post(a.base + "/reveal", json::object()).status, 409);
  const json list = c.get(patient_path(a.patient, "/assessments")).body["assessments"];
  ASSERT_EQ(list.size(), 1u);
  EXPECT_TRUE(list[0]["abandoned"]);
  EXPECT_EQ(list[0].dump().find("\"condition\""), std::string::npos);  // still blinded
}

TEST(ServerClinicSession, AGenerateOfAPresetsValuesIsRecordedAsThatPreset) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "P.R."}, {"mass_kg", 70}});
  const json table = c.get("/api/parameters").body;
  json high;
  for (const json& p : table["presets"])
    if (p["name"] == "stance-flexion-resistance-high") high = p;
  ASSERT_EQ(high["level"], "high");
  ASSERT_EQ(high["parameter"], "stance_flexion_resistance_pct");
  EXPECT_EQ(high["label"], "Stance flexion resistance HIGH");

  const Reply unknown = c.post(patient_path(id, "/generate"),
                               {{"parameters", high["values"]}, {"preset", "nope"}});
  EXPECT_EQ(unknown.status, 404);
  EXPECT_EQ(unknown.body["field"], "preset");
  json other = high["values"];
  other["push_off_pct"] = 10;
  const Reply differs =
      c.post(patient_path(id, "/generate"), {{"parameters", other}, {"preset", high["name"]}});
  EXPECT_EQ(differs.status, 422);
  EXPECT_EQ(differs.body["field"], "preset");
  EXPECT_EQ(c.get(patient_path(id, "/iterations")).body["iterations"].size(), 0u);

  const Reply ok =
      c.post(patient_path(id, "/generate"), {{"parameters", high["values"]}, {"preset", high["name"]}});
  ASSERT_EQ(ok.status, 200) << ok.body.dump();
  EXPECT_EQ(ok.body["iteration"]["kind"], "preset");
  EXPECT_EQ(ok.body["iteration"]["profile"], high["name"]);
  EXPECT_EQ(ok.body["iteration"]["preset_label"], high["label"]);
  const std::string dir = c.post(patient_path(id, "/export"), json::object()).body["path"];
  EXPECT_EQ(package::read_controller_package(dir).summary.manifest["profile"], high["name"]);
}

TEST(ServerClinicSession, MinutesPerIterationAreReportedPerActivityAsThePaperDoes) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "M.I."}, {"mass_kg", 70}});
  c.post(patient_path(id, "/sessions"), {{"clinician", "A. Clinician"}});
  const json steps[] = {
      {{"parameters", {{"push_off_pct", 20}}}},
      {{"parameters", {{"sit_to_stand_pct", 20}}}},
      {{"parameters", {{"swing_knee_flexion_deg", 5}, {"sit_to_stand_pct", 10}}}},
      {{"split_sit_stand", true}}};  // no value changed: neither activity
  for (const json& body : steps)
    ASSERT_EQ(c.post(patient_path(id, "/generate"), body).status, 200);
  const json history = c.get(patient_path(id, "/iterations")).body;
  const json& it = history["iterations"];
  ASSERT_EQ(it.size(), 4u);
  auto s = [&](int i) { return it[i]["seconds_since_previous"].get<double>(); };
  const json& by = history["minutes_per_iteration_by_activity"];
  EXPECT_NEAR(by["walking"].get<double>(), (s(0) + s(2)) / 2 / 60, 1e-12);
  EXPECT_NEAR(by["sit_stand"].get<double>(), (s(1) + s(2)) / 2 / 60, 1e-12);
  EXPECT_NEAR(history["minutes_per_iteration"].get<double>(), (s(0) + s(1) + s(2) + s(3)) / 4 / 60,
              1e-12);
  EXPECT_EQ(c.get(patient_path(id, "/report")).body["minutes_per_iteration_by_activity"], by);
}

TEST(ServerClinicSession, AnIntegerPastTheSignedRangeIsRefusedAsWrittenNotWrapped) {
  Client c = shared().client();
  const Id id = new_patient(c, {{"name", "I.W."}, {"mass_kg", 70}});
  const Reply r = c.post_text(patient_path(id, "/assessments"),
                              R"({"profile_a":"baseline","profile_b":"push-off-high",)"
                              R"("trials":18446744073709551615})");
  EXPECT_EQ(r.status, 400) << r.body.dump();
  EXPECT_EQ(r.body["field"], "trials");
  const std::string text = r.body["error"];
  EXPECT_NE(text.find("18446744073709551615"), std::string::npos) << text;
  EXPECT_EQ(text.find("-1"), std::string::npos) << text;
  EXPECT_EQ(c.get(patient_path(id, "/assessments")).body["assessments"].size(), 0u);
}

}  // namespace

}  // namespace legtune::server
