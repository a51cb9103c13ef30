#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "api_client.hpp"
#include "clinic/clinic_db.hpp"
#include "clinic/clinic_error.hpp"
#include "clinic/records_json.hpp"
#include "legtune/core/error.hpp"
#include "routes/clinic_error.hpp"

// The clinic's errors reach the client through one mapping (routes/clinic_error.hpp); each kind
// is checked against docs/api.md ("Errors" and the documented 409 of a stale revision): the
// status of the row that describes it and the keys its body documents. And an export's kind,
// typed in memory, is the word the records hold.

namespace legtune::server {

using nlohmann::json;

namespace {

std::string api_md() {
  std::ifstream in(std::string(LEGTUNE_SOURCE_DIR) + "/docs/api.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ErrorRow {
  int status = 0;
  std::string when, body;
};

/// The rows of the "Errors" table: `| status | when | body |`.
std::vector<ErrorRow> documented_errors() {
  std::istringstream doc(api_md().substr(api_md().find("### Errors")));
  std::vector<ErrorRow> rows;
  for (std::string line; std::getline(doc, line) && line.rfind("## Service", 0) != 0;) {
    if (line.size() < 6 || line[0] != '|' || !std::isdigit(static_cast<unsigned char>(line[2])))
      continue;
    const auto a = line.find('|', 1), b = line.find('|', a + 1), c = line.find('|', b + 1);
    rows.push_back({std::stoi(line.substr(1, a - 1)), line.substr(a + 1, b - a - 1),
                    line.substr(b + 1, c - b - 1)});
  }
  return rows;
}

/// The row whose "when" says `phrase`.
ErrorRow row_saying(const std::string& phrase) {
  for (const ErrorRow& row : documented_errors())
    if (row.when.find(phrase) != std::string::npos) return row;
  ADD_FAILURE() << "docs/api.md's Errors table has no row saying " << phrase;
  return {};
}

/// The quoted names of the first `{…}` of `text` at its first level: a JSON example's keys, or
/// the table's shorthand (`{"error","field"}`).
std::set<std::string> documented_keys(const std::string& text) {
  const bool example = text.find("\":") != std::string::npos;
  std::set<std::string> keys;
  int depth = 0;
  for (std::size_t i = text.find('{'); i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' || c == '[') ++depth;
    if (c == '}' || c == ']') --depth;
    if (depth == 0) break;
    if (c != '"') continue;
    const std::size_t end = text.find('"', i + 1);
    const std::string name = text.substr(i + 1, end - i - 1);
    const std::size_t next = text.find_first_not_of(' ', end + 1);
    if (depth == 1 && (example ? text[next] == ':' : text[next] == ',' || text[next] == '}'))
      keys.insert(name);
    i = end;
  }
  return keys;
}

std::set<std::string> keys_of(const json& body) {
  std::set<std::string> keys;
  for (const auto& [key, value] : body.items()) keys.insert(key);
  return keys;
}

using Keys = std::set<std::string>;

TEST(ClinicErrorMapping, ABrokenRuleWithoutBoundsIsTheDocumentedBadRequest) {
  const HttpError e = http_error_of(ClinicError::of({"x", "x is wrong", false}, "parameters."));
  const ErrorRow row = row_saying("a field is missing");
  EXPECT_EQ(e.status, row.status);
  EXPECT_EQ(keys_of(e.body), documented_keys(row.body));
  EXPECT_EQ(e.body["field"], "parameters.x");
  EXPECT_EQ(e.body["error"], "x is wrong");
}

TEST(ClinicErrorMapping, AMissingRecordIsTheDocumentedNotFoundNamingItsFieldWhenOneNamedIt) {
  const ErrorRow row = row_saying("no such patient");
  const HttpError named =
      http_error_of(ClinicError(ClinicErrorKind::kNotFound, "no assessment 9", "assessment_id"));
  EXPECT_EQ(named.status, row.status);
  EXPECT_EQ(keys_of(named.body), documented_keys(row.body));
  EXPECT_EQ(named.body["field"], "assessment_id");
  const HttpError unnamed = http_error_of(ClinicError(ClinicErrorKind::kNotFound, "gone"));
  EXPECT_EQ(unnamed.status, row.status);
  EXPECT_EQ(keys_of(unnamed.body), Keys{"error"});
}

TEST(ClinicErrorMapping, AClosedAssessmentAndATrialNotOnTheLegAreTheDocumentedConflict) {
  const ErrorRow row = row_saying("assessment already revealed");
  const HttpError closed = http_error_of(
      ClinicError(ClinicErrorKind::kConflict, "The assessment is closed.", "assessment_id"));
  EXPECT_EQ(closed.status, row.status);
  EXPECT_EQ(keys_of(closed.body), documented_keys(row.body));  // {"error","field",…}
  // "`field` and `missing` name the first one missing" (docs/api.md, trials).
  const HttpError missing = http_error_of(ClinicError(ClinicErrorKind::kConflict, "not on the leg",
                                                      "second", MissingPresentation{"second"}));
  EXPECT_EQ(missing.status, row.status);
  EXPECT_EQ(missing.body["field"], "second");
  EXPECT_EQ(missing.body["missing"], "second");
  const HttpError recorded = http_error_of(ClinicError(
      ClinicErrorKind::kConflict, "recorded", "replace", AlreadyRecorded{"2026-12-25T05:00:00Z"}));
  EXPECT_EQ(recorded.status, row.status);
  EXPECT_EQ(recorded.body["field"], "replace");
  EXPECT_EQ(recorded.body["recorded_utc"], "2026-12-25T05:00:00Z");
}

/// The generate section's documented 409 (its JSON example).
std::string documented_stale_revision() {
  const std::string doc = api_md();
  const std::size_t at = doc.find("{\"error\": \"Another screen recorded revision");
  return doc.substr(at, doc.find("```", at) - at);
}

TEST(ClinicErrorMapping, AStaleRevisionIsTheDocumentedConflictWithWhatChangedSince) {
  // docs/api.md's example: the client saw revision 2 (push-off 0), revision 3 set it to 30.
  StaleRevision stale;
  stale.sent = 2;
  stale.current = 3;
  IterationRecord third;
  third.revision = 3;
  third.fit_json = "{}";
  third.profile.parameters.push_off_pct = 30;
  stale.since = {third};
  stale.recorded = third.profile;
  const HttpError e = http_error_of(
      ClinicError(ClinicErrorKind::kConflict,
                  "Another screen recorded revision 3 meanwhile: nothing was recorded from this "
                  "request.",
                  "revision", stale));
  const std::string doc = documented_stale_revision();
  EXPECT_EQ(e.status, row_saying("stale `revision`").status);
  EXPECT_EQ(keys_of(e.body), documented_keys(doc));
  const std::size_t changed = doc.find("\"changed\": ") + 11;
  EXPECT_EQ(e.body["changed"], json::parse(doc.substr(changed, doc.find('\n', changed) - changed -
                                                                   1)));  // its trailing comma
  EXPECT_EQ(e.body["value"], 2);
  EXPECT_EQ(e.body["current_revision"], 3);
  EXPECT_EQ(e.body["changes"], json::array({iteration_json(third)}));
  EXPECT_EQ(e.body["parameters"]["push_off_pct"], 30);
  EXPECT_EQ(e.body["split_sit_stand"], false);
}

TEST(ClinicErrorMapping, AValueOutOfBoundsIsTheDocumentedUnprocessableWithItsBounds) {
  const ErrorRow row = row_saying("a value out of bounds");
  const Violation v = out_of_bounds("push_off_pct", 150, -50, 100);
  const HttpError e = http_error_of(ClinicError::of(v, "parameters."));
  EXPECT_EQ(e.status, row.status);
  EXPECT_EQ(keys_of(e.body), documented_keys(row.body));
  EXPECT_EQ(e.body["field"], "parameters.push_off_pct");
  EXPECT_EQ(e.body["error"], v.message);
  EXPECT_EQ(e.body["value"], 150);
  EXPECT_EQ(e.body["lower"], -50);
  EXPECT_EQ(e.body["upper"], 100);
  // A value refused without bounds (a preset the values are not) keeps the row's first keys.
  const HttpError preset = http_error_of(
      ClinicError(ClinicErrorKind::kUnprocessable, "not the preset", "preset", RefusedValue{12}));
  EXPECT_EQ(preset.status, row.status);
  EXPECT_EQ(keys_of(preset.body), (Keys{"error", "field", "value"}));
}

TEST(ClinicErrorMapping, ABaselineNotReadyIsTheDocumentedUnavailableWithItsStateAndProgress) {
  const ErrorRow row = row_saying("the baseline model is not fitted yet");
  const HttpError e = http_error_of(
      ClinicError(ClinicErrorKind::kUnavailable, "not ready yet", "", NotReady{"fitting", 0.5}));
  EXPECT_EQ(e.status, row.status);
  EXPECT_EQ(keys_of(e.body), documented_keys(row.body));  // its first body: {"error","state",…}
  EXPECT_EQ(e.body["state"], "fitting");
  EXPECT_EQ(e.body["progress"], 0.5);
}

/// An export row written with SQL of its own, of the given stored kind.
void insert_export(const std::filesystem::path& db, Id patient, const std::string& kind) {
  sql::Connection c(db.string());
  sql::Statement q(c,
                   "INSERT INTO exports (patient_id, revision, kind, name, path, crc32, "
                   "created_utc) VALUES (?, 1, ?, 'n', '/tmp/p', '0x0', 'now')");
  q.bind(1, patient);
  q.bind(2, kind);
  q.run();
}

TEST(ExportRecords, AStoredKindReadsBackTypedAndIsTheApisWordAndAnUnknownWordIsAnError) {
  const auto path = test::fresh_dir("export-kind") / "clinic.db";
  ClinicDb db(path);
  const PatientRecord patient = db.add_patient({0, "E.K.", 70.0, "left", "", "", ""});
  insert_export(path, patient.id, "trial");
  insert_export(path, patient.id, "export");
  const std::vector<ExportRecord> exports = db.exports(patient.id);
  ASSERT_EQ(exports.size(), 2U);
  EXPECT_EQ(exports[0].kind, ExportKind::kTrial);
  EXPECT_EQ(exports[1].kind, ExportKind::kExport);
  EXPECT_EQ(export_json(exports[0])["kind"], "trial");
  EXPECT_EQ(export_json(exports[1])["kind"], "export");

  ExportRecord written = exports[0];  // written back through the records: the same word
  db.add_export(patient.id, written);
  sql::Connection c(path.string());
  sql::Statement q(c, "SELECT kind FROM exports ORDER BY id DESC LIMIT 1");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text(0), "trial");

  insert_export(path, patient.id, "Trial");
  EXPECT_THROW((void)db.exports(patient.id), Error);  // checked, not guessed
}

}  // namespace

}  // namespace legtune::server
