#include "clinic/clinic_db.hpp"

#include <array>
#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "clinic/record_fields.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::server {

namespace {

using nlohmann::json;

// Schema migrations, in order: migration i takes user_version i to i + 1. Never edit one that has
// shipped; append a new one.
constexpr const char* kMigrations[] = {
    R"sql(
CREATE TABLE patients (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  mass_kg REAL NOT NULL,
  side TEXT NOT NULL,
  notes TEXT NOT NULL,
  created_utc TEXT NOT NULL);
CREATE TABLE sessions (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER NOT NULL REFERENCES patients(id),
  date TEXT NOT NULL,
  clinician TEXT NOT NULL,
  notes TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  created_unix_s REAL NOT NULL);
CREATE TABLE iterations (
  patient_id INTEGER NOT NULL REFERENCES patients(id),
  revision INTEGER NOT NULL,
  kind TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  created_unix_s REAL NOT NULL,
  session_id INTEGER REFERENCES sessions(id),
  seconds_since_previous REAL,
  profile_json TEXT NOT NULL,
  fit_json TEXT NOT NULL,
  reverted_to INTEGER,
  PRIMARY KEY (patient_id, revision));
CREATE TABLE profiles (
  patient_id INTEGER NOT NULL REFERENCES patients(id),
  name TEXT NOT NULL,
  profile_json TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  PRIMARY KEY (patient_id, name));
CREATE TABLE exports (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER NOT NULL REFERENCES patients(id),
  revision INTEGER NOT NULL,
  kind TEXT NOT NULL,
  name TEXT NOT NULL,
  path TEXT NOT NULL,
  crc32 TEXT NOT NULL,
  created_utc TEXT NOT NULL);
CREATE TABLE assessments (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER NOT NULL REFERENCES patients(id),
  profile_a TEXT NOT NULL,
  profile_b TEXT NOT NULL,
  profile_a_json TEXT NOT NULL,
  profile_b_json TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  revealed_utc TEXT);
CREATE TABLE assessment_trials (
  assessment_id INTEGER NOT NULL REFERENCES assessments(id),
  trial INTEGER NOT NULL,
  condition_order TEXT NOT NULL CHECK (condition_order IN ('AB', 'BA')),
  preference TEXT NOT NULL,
  measures_json TEXT NOT NULL,
  recorded_utc TEXT NOT NULL,
  PRIMARY KEY (assessment_id, trial));
)sql",
    // 2: which assessment a trial export belongs to (a trial is recorded only after both its
    // presentations were on the leg); corrections of recorded trials; abandoned assessments;
    // edited and archived patients.
    R"sql(
ALTER TABLE exports ADD COLUMN assessment_id INTEGER REFERENCES assessments(id);
ALTER TABLE assessment_trials ADD COLUMN corrections_json TEXT NOT NULL DEFAULT '[]';
ALTER TABLE assessments ADD COLUMN abandoned_utc TEXT;
ALTER TABLE patients ADD COLUMN updated_utc TEXT;
)sql",
    // 3: archived patients; the calibration step's HIGH/LOW preference per parameter.
    R"sql(
ALTER TABLE patients ADD COLUMN archived_utc TEXT;
CREATE TABLE calibrations (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER NOT NULL REFERENCES patients(id),
  parameter TEXT NOT NULL,
  preferred TEXT NOT NULL CHECK (preferred IN ('high', 'low', 'neither')),
  notes TEXT NOT NULL,
  recorded_utc TEXT NOT NULL);
)sql",
};

constexpr int kSchemaVersion = static_cast<int>(std::size(kMigrations));

double unix_seconds_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::string profile_text(const tuning::Profile& profile) {
  return json(io::profile_to_json(profile)).dump();
}

tuning::Profile profile_of(const std::string& text) {
  return io::profile_from_json(package::parse_json(text, "clinic records"), "clinic records");
}

/// A stored trial's order and preference (written by stored_preference), or an Error naming the
/// word: the records are read back checked.
assess::TrialOrder stored_order(const std::string& text) {
  if (const auto order = order_of(text)) return *order;
  throw Error("clinic records: a trial's order is '" + text + "', not AB or BA");
}

std::string_view stored_preference(const TrialRecord& trial) {
  return trial.recorded_utc.empty() ? "" : preference_text(trial.preference);
}

std::optional<assess::Presentation> stored_preference(const std::string& text) {
  if (text.empty() || text == "none") return std::nullopt;
  if (const auto p = presentation_of(text)) return p;
  throw Error("clinic records: a trial's preference is '" + text + "', not first, second or none");
}

IterationKind iteration_kind(const std::string& text) {
  if (text == "revert") return IterationKind::kRevert;
  if (text == "profile") return IterationKind::kProfile;
  if (text == "preset") return IterationKind::kPreset;
  return IterationKind::kGenerate;
}

IterationRecord read_iteration(const sql::Statement& q) {
  IterationRecord r;
  r.patient_id = q.integer(0);
  r.revision = static_cast<int>(q.integer(1));
  r.kind = iteration_kind(q.text(2));
  r.created_utc = q.text(3);
  r.session_id = q.optional_integer(4);
  r.seconds_since_previous = q.optional_real(5);
  r.profile = profile_of(q.text(6));
  r.fit_json = q.text(7);
  if (const auto to = q.optional_integer(8)) r.reverted_to = static_cast<int>(*to);
  return r;
}

PatientRecord read_patient(const sql::Statement& q) {
  return {q.integer(0), q.text(1), q.real(2), q.text(3), q.text(4), q.text(5), q.text(6)};
}

void read_column(const sql::Statement& q, int column, Id& value) {
  value = q.integer(column);
}
void read_column(const sql::Statement& q, int column, int& value) {
  value = static_cast<int>(q.integer(column));
}
void read_column(const sql::Statement& q, int column, std::string& value) {
  value = q.text(column);
}
void read_column(const sql::Statement& q, int column, std::optional<Id>& value) {
  value = q.optional_integer(column);
}
void read_column(const sql::Statement& q, int column, ExportKind& value) {
  value = export_kind(q.text(column));
}

/// A row whose columns are the record's fields in order (clinic/record_fields.hpp).
template <class Record, std::size_t N>
Record read_fields(const sql::Statement& q, const std::array<Field<Record>, N>& fields) {
  Record r;
  for (std::size_t i = 0; i < N; ++i) {
    std::visit([&](auto member) { read_column(q, static_cast<int>(i), r.*member); },
               fields[i].member);
  }
  return r;
}

/// SELECT of the record's fields (each a column) from the patient's rows of `table`, oldest first.
template <class Record, std::size_t N>
std::string select_fields(const std::array<Field<Record>, N>& fields, std::string_view table) {
  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < N; ++i)
    sql += std::string(i ? ", " : "") + std::string(fields[i].name);
  return sql + " FROM " + std::string(table) + " WHERE patient_id = ? ORDER BY id";
}

CalibrationRecord read_calibration(const sql::Statement& q) {
  return read_fields(q, kCalibrationFields);
}

SessionRecord read_session(const sql::Statement& q) {
  return read_fields(q, kSessionFields);
}

ProfileRecord read_profile(const sql::Statement& q) {
  return {profile_of(q.text(0)), q.text(1)};
}

ExportRecord read_export(const sql::Statement& q) {
  return read_fields(q, kExportFields);
}

TrialRecord read_trial(const sql::Statement& q) {
  return {static_cast<int>(q.integer(0)),
          stored_order(q.text(1)),
          stored_preference(q.text(2)),
          q.text(3),
          q.text(4),
          q.text(5)};
}

Id read_id(const sql::Statement& q) {
  return q.integer(0);
}

/// An assessment's row (its trials are read apart).
AssessmentRecord read_assessment(const sql::Statement& q) {
  AssessmentRecord a;
  a.id = q.integer(0);
  a.patient_id = q.integer(1);
  a.profile_a = q.text(2);
  a.profile_b = q.text(3);
  a.a = profile_of(q.text(4));
  a.b = profile_of(q.text(5));
  a.created_utc = q.text(6);
  a.revealed_utc = q.text(7);
  a.abandoned_utc = q.text(8);
  return a;
}

template <class Row>
std::optional<Row> first(std::vector<Row> rows) {
  if (rows.empty()) return std::nullopt;
  return std::move(rows.front());
}

}  // namespace

/// The export kinds' words, each written once: the records store them, the API shows them.
constexpr std::array<std::pair<ExportKind, std::string_view>, 2> kExportKindWords{{
    {ExportKind::kExport, "export"},
    {ExportKind::kTrial, "trial"},
}};

std::string_view to_string(ExportKind kind) {
  for (const auto& [k, word] : kExportKindWords)
    if (k == kind) return word;
  throw Error("clinic records: an export kind without a word");
}

ExportKind export_kind(std::string_view word) {
  for (const auto& [k, w] : kExportKindWords)
    if (w == word) return k;
  throw Error("clinic records: an export's kind is '" + std::string(word) +
              "', not export or trial");
}

std::string_view to_string(IterationKind kind) {
  switch (kind) {
    case IterationKind::kRevert:
      return "revert";
    case IterationKind::kProfile:
      return "profile";
    case IterationKind::kPreset:
      return "preset";
    case IterationKind::kGenerate:
      break;
  }
  return "generate";
}

std::filesystem::path default_clinic_db_path() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg != nullptr && *xdg != '\0')
    return std::filesystem::path(xdg) / "legtune" / "clinic.db";
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0')
    throw Error("serve: neither XDG_DATA_HOME nor HOME is set: give --db FILE");
  return std::filesystem::path(home) / ".local" / "share" / "legtune" / "clinic.db";
}

static std::string prepared_path(const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  return path.string();
}

ClinicDb::ClinicDb(const std::filesystem::path& path) : path_(path), db_(prepared_path(path)) {
  db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON");
  migrate();
}

int ClinicDb::schema_version() {
  return kSchemaVersion;
}

void ClinicDb::migrate() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "PRAGMA user_version");
  q.step();
  int version = static_cast<int>(q.integer(0));
  if (version > kSchemaVersion) {
    throw Error("clinic records " + path_.string() + ": schema version " + std::to_string(version) +
                " is newer than this legtune's (" + std::to_string(kSchemaVersion) +
                "): update legtune");
  }
  for (; version < kSchemaVersion; ++version) {
    sql::Transaction t(db_);
    db_.exec(kMigrations[version]);
    db_.exec("PRAGMA user_version = " + std::to_string(version + 1));
    t.commit();
  }
}

PatientRecord ClinicDb::add_patient(const PatientRecord& patient) {
  PatientRecord r = patient;
  r.created_utc = utc_now_iso8601();
  r.id =
      write("INSERT INTO patients (name, mass_kg, side, notes, created_utc) VALUES (?, ?, ?, ?, ?)",
            r.name, r.mass_kg, r.side, r.notes, r.created_utc);
  return r;
}

std::string_view condition_name(assess::Condition condition) {
  return condition == assess::Condition::kA ? "A" : "B";
}

std::string_view presentation_name(assess::Presentation presentation) {
  return presentation == assess::Presentation::kFirst ? "first" : "second";
}

std::optional<assess::Presentation> presentation_of(std::string_view name) {
  for (const auto p : {assess::Presentation::kFirst, assess::Presentation::kSecond})
    if (name == presentation_name(p)) return p;
  return std::nullopt;
}

std::string order_text(const assess::TrialOrder& order) {
  return std::string(condition_name(order[0])) + std::string(condition_name(order[1]));
}

std::optional<assess::TrialOrder> order_of(std::string_view text) {
  using assess::Condition;
  for (const assess::TrialOrder order :
       {assess::TrialOrder{Condition::kA, Condition::kB}, {Condition::kB, Condition::kA}})
    if (text == order_text(order)) return order;
  return std::nullopt;
}

std::string_view preference_text(std::optional<assess::Presentation> preference) {
  return preference ? presentation_name(*preference) : "none";
}

template <class... T>
void ClinicDb::run_locked(const char* sql, const T&... values) {
  sql::Statement(db_, sql).bind_all(values...).run();
}

template <class Body>
auto ClinicDb::transaction(Body&& body) {
  std::lock_guard lock(mutex_);
  sql::Transaction t(db_);
  auto result = body();
  t.commit();
  return result;
}

template <class... T>
Id ClinicDb::write(const char* sql, const T&... values) {
  return transaction([&] {
    run_locked(sql, values...);
    return db_.last_insert_id();
  });
}

template <class Row, class... T>
std::vector<Row> ClinicDb::select(const char* sql, Row (*read)(const sql::Statement&),
                                  const T&... values) {
  std::lock_guard lock(mutex_);
  return select_locked(sql, read, values...);
}

template <class Row, class... T>
std::vector<Row> ClinicDb::select_locked(const char* sql, Row (*read)(const sql::Statement&),
                                         const T&... values) {
  sql::Statement q(db_, sql);
  q.bind_all(values...);
  std::vector<Row> out;
  while (q.step()) out.push_back(read(q));
  return out;
}

std::vector<PatientRecord> ClinicDb::patients() {
  return select(
      "SELECT id, name, mass_kg, side, notes, created_utc, archived_utc FROM patients ORDER BY id",
      read_patient);
}

std::optional<PatientRecord> ClinicDb::patient(Id id) {
  return first(select(
      "SELECT id, name, mass_kg, side, notes, created_utc, archived_utc FROM patients WHERE id = ?",
      read_patient, id));
}

void ClinicDb::update_patient(const PatientRecord& p) {
  write(
      "UPDATE patients SET name = ?, mass_kg = ?, side = ?, notes = ?, updated_utc = ?, "
      "archived_utc = NULLIF(?, '') WHERE id = ?",
      p.name, p.mass_kg, p.side, p.notes, utc_now_iso8601(), p.archived_utc, p.id);
}

CalibrationRecord ClinicDb::add_calibration(CalibrationRecord r) {
  r.recorded_utc = utc_now_iso8601();
  r.id = write(
      "INSERT INTO calibrations (patient_id, parameter, preferred, notes, recorded_utc) "
      "VALUES (?, ?, ?, ?, ?)",
      r.patient_id, r.parameter, r.preferred, r.notes, r.recorded_utc);
  return r;
}

std::vector<CalibrationRecord> ClinicDb::calibrations(Id patient_id) {
  return select(select_fields(kCalibrationFields, "calibrations").c_str(), read_calibration,
                patient_id);
}

SessionRecord ClinicDb::add_session(const SessionRecord& session) {
  SessionRecord r = session;
  r.created_utc = utc_now_iso8601();
  r.id = write(
      "INSERT INTO sessions (patient_id, date, clinician, notes, created_utc, created_unix_s) "
      "VALUES (?, ?, ?, ?, ?, ?)",
      r.patient_id, r.date, r.clinician, r.notes, r.created_utc, unix_seconds_now());
  return r;
}

std::vector<SessionRecord> ClinicDb::sessions(Id patient_id) {
  return select(
      "SELECT s.id, s.patient_id, s.date, s.clinician, s.notes, s.created_utc, "
      "(SELECT COUNT(*) FROM iterations i WHERE i.session_id = s.id) "
      "FROM sessions s WHERE s.patient_id = ? ORDER BY s.id",
      read_session, patient_id);
}

int ClinicDb::current_revision(Id patient_id) {
  return static_cast<int>(
      select("SELECT COALESCE(MAX(revision), 0) FROM iterations WHERE patient_id = ?", read_id,
             patient_id)
          .at(0));
}

IterationRecord ClinicDb::add_iteration(IterationRecord iteration) {
  return transaction([&] { return insert_iteration(std::move(iteration)); });
}

IterationRecord ClinicDb::insert_iteration(IterationRecord r) {
  const double now = unix_seconds_now();
  sql::Statement last(db_,
                      "SELECT revision, created_unix_s FROM iterations WHERE patient_id = ? "
                      "ORDER BY revision DESC LIMIT 1");
  last.bind(1, r.patient_id);
  const bool has_previous = last.step();
  const int current = has_previous ? static_cast<int>(last.integer(0)) : 0;
  if (r.revision != current + 1) {
    throw Error("clinic records: iteration " + std::to_string(r.revision) + " of patient " +
                std::to_string(r.patient_id) + " does not follow revision " +
                std::to_string(current));
  }
  std::optional<double> previous_s;
  if (has_previous) previous_s = last.real(1);
  sql::Statement session(db_,
                         "SELECT id, created_unix_s FROM sessions WHERE patient_id = ? "
                         "ORDER BY id DESC LIMIT 1");
  session.bind(1, r.patient_id);
  if (session.step()) {
    r.session_id = session.integer(0);
    // The first iteration of a session counts from the session's start.
    if (!previous_s || *previous_s < session.real(1)) previous_s = session.real(1);
  }
  r.seconds_since_previous =
      previous_s ? std::optional(std::max(0.0, now - *previous_s)) : std::nullopt;
  r.created_utc = utc_now_iso8601();
  run_locked(
      "INSERT INTO iterations (patient_id, revision, kind, created_utc, created_unix_s, "
      "session_id, seconds_since_previous, profile_json, fit_json, reverted_to) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
      r.patient_id, r.revision, to_string(r.kind), r.created_utc, now, r.session_id,
      r.seconds_since_previous, profile_text(r.profile), r.fit_json, r.reverted_to);
  return r;
}

std::vector<IterationRecord> ClinicDb::iterations(Id patient_id) {
  return select(
      "SELECT patient_id, revision, kind, created_utc, session_id, seconds_since_previous, "
      "profile_json, fit_json, reverted_to FROM iterations WHERE patient_id = ? ORDER BY revision",
      read_iteration, patient_id);
}

bool ClinicDb::save_profile(Id patient_id, const tuning::Profile& profile, bool replace) {
  return transaction([&] {
    sql::Statement exists(db_, "SELECT 1 FROM profiles WHERE patient_id = ? AND name = ?");
    exists.bind_all(patient_id, profile.name);
    if (exists.step() && !replace) return false;  // nothing written
    run_locked(
        "INSERT OR REPLACE INTO profiles (patient_id, name, profile_json, created_utc) "
        "VALUES (?, ?, ?, ?)",
        patient_id, profile.name, profile_text(profile), utc_now_iso8601());
    return true;
  });
}

std::vector<ProfileRecord> ClinicDb::profiles(Id patient_id) {
  return select(
      "SELECT profile_json, created_utc FROM profiles WHERE patient_id = ? "
      "ORDER BY created_utc, name",
      read_profile, patient_id);
}

std::optional<ProfileRecord> ClinicDb::profile(Id patient_id, const std::string& name) {
  return first(
      select("SELECT profile_json, created_utc FROM profiles WHERE patient_id = ? AND name = ?",
             read_profile, patient_id, name));
}

void ClinicDb::add_export(Id patient_id, const ExportRecord& r) {
  write(
      "INSERT INTO exports (patient_id, revision, kind, name, path, crc32, created_utc, "
      "assessment_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
      patient_id, r.revision, to_string(r.kind), r.name, r.path, r.crc32, r.created_utc,
      r.assessment_id);
}

std::vector<ExportRecord> ClinicDb::exports(Id patient_id) {
  return select(select_fields(kExportFields, "exports").c_str(), read_export, patient_id);
}

AssessmentRecord ClinicDb::add_assessment(AssessmentRecord assessment) {
  return transaction([&] { return insert_assessment(std::move(assessment)); });
}

AssessmentRecord ClinicDb::insert_assessment(AssessmentRecord a) {
  a.created_utc = utc_now_iso8601();
  run_locked(
      "INSERT INTO assessments (patient_id, profile_a, profile_b, profile_a_json, "
      "profile_b_json, created_utc) VALUES (?, ?, ?, ?, ?, ?)",
      a.patient_id, a.profile_a, a.profile_b, profile_text(a.a), profile_text(a.b), a.created_utc);
  a.id = db_.last_insert_id();
  for (const TrialRecord& trial : a.trials) {
    run_locked(
        "INSERT INTO assessment_trials (assessment_id, trial, condition_order, "
        "preference, measures_json, recorded_utc) VALUES (?, ?, ?, ?, ?, ?)",
        a.id, trial.index, order_text(trial.order), stored_preference(trial), trial.measures_json,
        trial.recorded_utc);
  }
  return a;
}

std::vector<AssessmentRecord> ClinicDb::assessments(Id patient_id) {
  std::vector<AssessmentRecord> out;
  for (Id id :
       select("SELECT id FROM assessments WHERE patient_id = ? ORDER BY id", read_id, patient_id))
    if (auto a = assessment(patient_id, id)) out.push_back(std::move(*a));
  return out;
}

std::optional<AssessmentRecord> ClinicDb::assessment(Id patient_id, Id assessment_id) {
  std::lock_guard lock(mutex_);  // the row and its trials as one reading
  auto a = first(select_locked(
      "SELECT id, patient_id, profile_a, profile_b, profile_a_json, profile_b_json, created_utc, "
      "COALESCE(revealed_utc, ''), COALESCE(abandoned_utc, '') FROM assessments "
      "WHERE id = ? AND patient_id = ?",
      read_assessment, assessment_id, patient_id));
  if (a)
    a->trials = select_locked(
        "SELECT trial, condition_order, preference, recorded_utc, measures_json, "
        "corrections_json FROM assessment_trials WHERE assessment_id = ? ORDER BY trial",
        read_trial, a->id);
  return a;
}

void ClinicDb::record_trial(Id assessment_id, const TrialRecord& trial) {
  write(
      "UPDATE assessment_trials SET preference = ?, measures_json = ?, recorded_utc = ?, "
      "corrections_json = ? WHERE assessment_id = ? AND trial = ?",
      stored_preference(trial), trial.measures_json, trial.recorded_utc, trial.corrections_json,
      assessment_id, trial.index);
}

void ClinicDb::reveal(Id assessment_id, const std::string& revealed_utc) {
  stamp_assessment("UPDATE assessments SET revealed_utc = ? WHERE id = ?", assessment_id,
                   revealed_utc);
}

void ClinicDb::abandon(Id assessment_id, const std::string& abandoned_utc) {
  stamp_assessment("UPDATE assessments SET abandoned_utc = ? WHERE id = ?", assessment_id,
                   abandoned_utc);
}

void ClinicDb::stamp_assessment(const char* update, Id assessment_id, const std::string& utc) {
  write(update, utc, assessment_id);
}

}  // namespace legtune::server
