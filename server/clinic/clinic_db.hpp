#pragma once
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "clinic/sqlite.hpp"
#include "legtune/assess/blinded_trials.hpp"
#include "legtune/tuning/profile.hpp"

// The clinic records: patients, sessions, every generated iteration, saved profiles, exports and
// blinded assessment trials, in one SQLite file (WAL, synchronous=FULL). Every write is one
// transaction, committed when the call returns, so a response sent after it confirms what is on
// disk. Parameter sets are stored as profile JSON (io/profile_file), validated when read back.
// The schema is versioned (PRAGMA user_version) and migrated forward on open.

namespace legtune::server {

using Id = std::int64_t;

struct PatientRecord {
  Id id = 0;
  std::string name;
  double mass_kg = 0.0;
  std::string side = "unspecified";
  std::string notes;
  std::string created_utc;
  std::string archived_utc;  ///< empty while the patient is active; archived records are kept
};

/// The calibration step of the protocol: after trying a parameter's HIGH and LOW presets, which
/// one the patient preferred ("high", "low" or "neither"). The latest per parameter stands;
/// earlier ones are kept.
struct CalibrationRecord {
  Id id = 0, patient_id = 0;
  std::string parameter, preferred, notes, recorded_utc;
};

struct SessionRecord {
  Id id = 0, patient_id = 0;
  std::string date, clinician, notes, created_utc;
  int iterations = 0;
};

/// kPreset: a generate of a built-in preset's values, recorded under the preset's name.
enum class IterationKind { kGenerate, kRevert, kProfile, kPreset };
std::string_view to_string(IterationKind kind);

struct IterationRecord {
  Id patient_id = 0;
  int revision = 0;  ///< 1, 2, … per patient (0 is the baseline, never a row)
  IterationKind kind = IterationKind::kGenerate;
  std::string created_utc;
  std::optional<Id> session_id;
  std::optional<double> seconds_since_previous;
  tuning::Profile profile;  ///< the parameters (name: the loaded profile's, if any)
  std::string fit_json;     ///< fit gauges and timing, JSON text
  std::optional<int> reverted_to;
};

struct ProfileRecord {
  tuning::Profile profile;
  std::string created_utc;
};

/// An export of a recorded revision, or of a blinded trial's condition.
enum class ExportKind { kExport, kTrial };
/// The word the records and the API hold for it ("export", "trial").
std::string_view to_string(ExportKind kind);
/// The kind a stored word names, or an Error naming the word.
ExportKind export_kind(std::string_view word);

struct ExportRecord {
  std::string path, crc32, created_utc;
  ExportKind kind = ExportKind::kExport;
  int revision = 0;
  std::string name;                 ///< the manifest's profile name (neutral for a trial)
  std::optional<Id> assessment_id;  ///< the assessment of a trial export
};

struct TrialRecord {
  int index = 0;  ///< 1-based
  /// Which condition is presented first and second (stored as "AB" or "BA").
  assess::TrialOrder order{assess::Condition::kA, assess::Condition::kB};
  /// The presentation the patient preferred; nullopt for none, or while the trial is not recorded
  /// (recorded_utc empty). Stored as "first", "second", "none", or "" before it is recorded.
  std::optional<assess::Presentation> preference;
  std::string recorded_utc;
  std::string measures_json = "{}";  ///< {"first": {...}, "second": {...}}
  /// What the trial held before each correction, oldest first: [{"preference", "measures",
  /// "recorded_utc", "corrected_utc"}].
  std::string corrections_json = "[]";
};

struct AssessmentRecord {
  Id id = 0, patient_id = 0;
  std::string profile_a, profile_b;
  tuning::Profile a, b;  ///< the parameter sets, fixed when the assessment was created
  std::string created_utc, revealed_utc;
  std::string abandoned_utc;  ///< set when the clinician abandoned it (kept, never deleted)
  std::vector<TrialRecord> trials;
};

class ClinicDb {
 public:
  /// Opens (creating the file and its directory) and migrates. Throws Error naming the file.
  explicit ClinicDb(const std::filesystem::path& path);

  static int schema_version();  ///< the version this program writes
  const std::filesystem::path& path() const { return path_; }

  PatientRecord add_patient(const PatientRecord& patient);
  std::vector<PatientRecord> patients();
  std::optional<PatientRecord> patient(Id id);
  /// Replaces the patient's name, mass, side, notes and archived time (the id and creation time
  /// stay).
  void update_patient(const PatientRecord& patient);

  CalibrationRecord add_calibration(CalibrationRecord record);
  /// Oldest first.
  std::vector<CalibrationRecord> calibrations(Id patient_id);

  SessionRecord add_session(const SessionRecord& session);
  std::vector<SessionRecord> sessions(Id patient_id);

  /// Appends the next iteration; revision must be the current one + 1 (checked in the
  /// transaction). Fills in created_utc, session_id (the latest session) and the time since the
  /// previous iteration (or since that session's start). Returns the stored record.
  IterationRecord add_iteration(IterationRecord iteration);
  std::vector<IterationRecord> iterations(Id patient_id);
  int current_revision(Id patient_id);

  /// Saves a profile (replacing one of that name when `replace`). false: the name is taken.
  bool save_profile(Id patient_id, const tuning::Profile& profile, bool replace);
  std::vector<ProfileRecord> profiles(Id patient_id);
  std::optional<ProfileRecord> profile(Id patient_id, const std::string& name);

  void add_export(Id patient_id, const ExportRecord& record);
  std::vector<ExportRecord> exports(Id patient_id);

  AssessmentRecord add_assessment(AssessmentRecord assessment);
  std::vector<AssessmentRecord> assessments(Id patient_id);
  std::optional<AssessmentRecord> assessment(Id patient_id, Id assessment_id);
  void record_trial(Id assessment_id, const TrialRecord& trial);
  void reveal(Id assessment_id, const std::string& revealed_utc);
  void abandon(Id assessment_id, const std::string& abandoned_utc);

 private:
  void migrate();
  /// Runs `body` under the lock as one transaction (committed when it returns, rolled back when
  /// it throws); returns what it returns.
  template <class Body>
  auto transaction(Body&& body);
  IterationRecord insert_iteration(IterationRecord iteration);  ///< in add_iteration's transaction
  AssessmentRecord insert_assessment(AssessmentRecord assessment);  ///< in add_assessment's
  /// Runs statement `sql` with `values` bound to its parameters in order, the caller holding the
  /// lock (and its transaction).
  template <class... T>
  void run_locked(const char* sql, const T&... values);
  /// The same under the lock, as one transaction; returns the row id of the last insert.
  template <class... T>
  Id write(const char* sql, const T&... values);
  /// The rows of query `sql` with `values` bound, each read by `read`, under the lock.
  template <class Row, class... T>
  std::vector<Row> select(const char* sql, Row (*read)(const sql::Statement&), const T&... values);
  /// The same, the caller holding the lock.
  template <class Row, class... T>
  std::vector<Row> select_locked(const char* sql, Row (*read)(const sql::Statement&),
                                 const T&... values);
  /// Runs `update` (an UPDATE of one time column with parameters utc, id) in one transaction.
  void stamp_assessment(const char* update, Id assessment_id, const std::string& utc);

  std::filesystem::path path_;
  std::mutex mutex_;  ///< one statement sequence at a time on the shared connection
  sql::Connection db_;
};

/// The words of the records and of the API for the assessment's values, each written once here:
/// a condition "A" / "B", a presentation "first" / "second", an order "AB" / "BA", a preference
/// "first" / "second" / "none". The readers return nullopt for any other word.
std::string_view condition_name(assess::Condition condition);
std::string_view presentation_name(assess::Presentation presentation);
std::optional<assess::Presentation> presentation_of(std::string_view name);
std::string order_text(const assess::TrialOrder& order);
std::optional<assess::TrialOrder> order_of(std::string_view text);
/// A recorded trial's preference: a presentation's name, or "none".
std::string_view preference_text(std::optional<assess::Presentation> preference);

/// $XDG_DATA_HOME/legtune/clinic.db, or ~/.local/share/legtune/clinic.db.
std::filesystem::path default_clinic_db_path();

}  // namespace legtune::server
