#include <gtest/gtest.h>

#include "api_client.hpp"
#include "clinic/blinding.hpp"
#include "clinic/clinic_db.hpp"
#include "legtune/core/error.hpp"
#include "legtune/package/controller_package.hpp"

// The blinding rule (one function, clinic/blinding.hpp) decides what of an assessment and of its
// trial exports may be shown; the trial records are typed in memory and stored as the words the
// schema has always held ("AB"/"BA"; "", "first", "second", "none").

namespace legtune::server {

using assess::Condition;
using assess::Presentation;
using nlohmann::json;
using test::Client;
using test::fresh_dir;
using test::options_in;
using test::Reply;
using test::RunningServer;

namespace {

ExportRecord trial_export(Id assessment) {
  ExportRecord r;
  r.kind = ExportKind::kTrial;
  r.crc32 = "0x01234567";
  r.assessment_id = assessment;
  return r;
}

TEST(BlindingRule, ATrialsChecksumIsShownOnlyOnceItsAssessmentIsRevealed) {
  AssessmentRecord blinded;
  blinded.id = 7;
  EXPECT_FALSE(disclosure(blinded).conditions);
  EXPECT_FALSE(disclosure(blinded).checksums);
  EXPECT_FALSE(checksum_shown(trial_export(7), &blinded));

  AssessmentRecord revealed = blinded;
  revealed.revealed_utc = "2026-12-25T05:00:00Z";
  EXPECT_TRUE(disclosure(revealed).conditions);
  EXPECT_TRUE(checksum_shown(trial_export(7), &revealed));
  // Another assessment's reveal says nothing of this trial; an unknown assessment hides it.
  EXPECT_FALSE(checksum_shown(trial_export(8), &revealed));
  EXPECT_FALSE(checksum_shown(trial_export(7), nullptr));

  ExportRecord revision;  // an export of a recorded revision hides nothing
  revision.crc32 = "0x89ABCDEF";
  EXPECT_TRUE(checksum_shown(revision, nullptr));
}

using Words = std::pair<std::string, std::string>;

/// The words stored in the trial's row, read with SQL of its own.
Words stored_words(const std::filesystem::path& db, Id assessment) {
  sql::Connection c(db.string());
  sql::Statement q(c,
                   "SELECT condition_order, preference FROM assessment_trials "
                   "WHERE assessment_id = ? AND trial = 1");
  q.bind(1, assessment);
  EXPECT_TRUE(q.step());
  return {q.text(0), q.text(1)};
}

TEST(TrialRecords, AStoredOrderAndPreferenceReadBackTypedAndWriteBackAsTheirWords) {
  const auto dir = fresh_dir("trial-records");
  const auto path = dir / "clinic.db";
  ClinicDb db(path);
  const PatientRecord patient = db.add_patient({0, "T.R.", 70.0, "left", "", "", ""});
  AssessmentRecord a;
  a.patient_id = patient.id;
  a.profile_a = a.profile_b = "x";
  a.a.name = a.b.name = "x";
  a.trials.push_back({1, {Condition::kB, Condition::kA}, std::nullopt, "", "{}"});
  a = db.add_assessment(a);
  EXPECT_EQ(stored_words(path, a.id), Words("BA", ""));

  TrialRecord t = db.assessment(patient.id, a.id)->trials.at(0);
  EXPECT_EQ(t.order, (assess::TrialOrder{Condition::kB, Condition::kA}));
  EXPECT_FALSE(t.preference);
  t.preference = Presentation::kSecond;
  t.recorded_utc = "2026-12-25T05:00:00Z";
  db.record_trial(a.id, t);
  EXPECT_EQ(stored_words(path, a.id), Words("BA", "second"));
  EXPECT_EQ(db.assessment(patient.id, a.id)->trials.at(0).preference, Presentation::kSecond);
  t.preference = std::nullopt;  // recorded, no preference
  db.record_trial(a.id, t);
  EXPECT_EQ(stored_words(path, a.id).second, "none");

  {  // a row written by another program (or an older one) reads back as its words say
    sql::Connection c(path.string());
    sql::Statement(c, "UPDATE assessment_trials SET condition_order = 'AB', preference = 'first'")
        .run();
  }
  t = db.assessment(patient.id, a.id)->trials.at(0);
  EXPECT_EQ(t.order, (assess::TrialOrder{Condition::kA, Condition::kB}));
  EXPECT_EQ(t.preference, Presentation::kFirst);
  {
    sql::Connection c(path.string());
    sql::Statement(c, "UPDATE assessment_trials SET preference = 'maybe'").run();
  }
  EXPECT_THROW((void)db.assessment(patient.id, a.id), Error);  // checked, not guessed
}

TEST(TrialRecords, TheWordsOfTheApiAreTheRecordsWords) {
  EXPECT_EQ(order_text({Condition::kA, Condition::kB}), "AB");
  EXPECT_EQ(order_text({Condition::kB, Condition::kA}), "BA");
  EXPECT_FALSE(order_of("ab"));
  EXPECT_EQ(presentation_of("second"), Presentation::kSecond);
  EXPECT_FALSE(presentation_of("none"));
  EXPECT_EQ(preference_text(std::nullopt), "none");
  EXPECT_EQ(preference_text(Presentation::kFirst), "first");
}

/// Through the API: the leg shows a trial's checksum (the one of the package on disk) only after
/// the reveal; the export history never carries it (docs/api.md).
TEST(BlindingRule, TheLegShowsATrialsChecksumOnlyAfterTheReveal) {
  const auto dir = fresh_dir("blinding-rule");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = c.post("/api/patients", {{"name", "B.R."}, {"mass_kg", 70}}).body["id"].get<Id>();
  const std::string patient = "/api/patients/" + std::to_string(id);
  const Reply created =
      c.post(patient + "/assessments",
             {{"profile_a", "baseline"}, {"profile_b", "baseline"}, {"trials", 1}});
  ASSERT_EQ(created.status, 201) << created.body.dump();
  const std::string base = patient + "/assessments/" + std::to_string(created.body["id"].get<Id>());
  const Reply put = c.post(base + "/trials/1/export", {{"presentation", "first"}});
  ASSERT_EQ(put.status, 200) << put.body.dump();
  const std::string on_disk = package::crc32_hex(
      package::read_controller_package(put.body["path"].get<std::string>()).summary.model_crc32);

  EXPECT_TRUE(c.get(patient + "/leg").body["on_leg"]["crc32"].is_null());
  ASSERT_EQ(c.post(base + "/reveal", json::object()).status, 200);
  const json leg = c.get(patient + "/leg").body["on_leg"];
  EXPECT_EQ(leg["crc32"], on_disk);
  EXPECT_TRUE(leg["revision"].is_null());  // a trial is no revision, revealed or not
  const json exports = c.get(patient + "/exports").body["exports"];
  ASSERT_EQ(exports.size(), 1u);
  EXPECT_FALSE(exports[0].contains("crc32"));
}

}  // namespace
}  // namespace legtune::server
