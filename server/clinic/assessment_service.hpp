#pragma once
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clinic/clinic.hpp"

// The assessment service: the blinded A/B assessment's life. Create (orders drawn and hidden),
// put a trial's presentation on the leg under a neutral name, record the preference and outcome
// measures (a correction keeps what it replaces), abandon, reveal, and the summary once revealed.
// Writes of one assessment are serialised, so a trial is never stored after the reveal that
// summarised the assessment without it. The errors are ClinicErrors (clinic/clinic_error.hpp: not
// found, conflict, unprocessable).

namespace legtune::server {

inline constexpr int kMaxTrials = 20;

/// "trial-<index>-first" / "-second": the neutral name of a presentation's export.
std::string trial_name(int index, assess::Presentation presentation);

/// The assessment of the patient; not found naming "assessment_id".
AssessmentRecord require_assessment(Clinic& clinic, Id patient, Id assessment_id);

/// A new assessment of profiles `profile_a` and `profile_b` (saved profiles or presets, not found
/// naming the field) in `trials` trials, each order drawn at random; unprocessable for a profile
/// the data cannot realise (its trial's export would fail in front of the patient and so unblind
/// it). Tells the patient's other clients.
AssessmentRecord create_assessment(Clinic& clinic, Id patient, const std::string& profile_a,
                                   const std::string& profile_b, int trials);

/// A request on one trial: its index (read after the assessment is found) and the body's reading
/// (after the trial is found open: a closed assessment is a conflict whatever the body says).
template <class Body>
struct TrialRequest {
  Id assessment_id = 0;
  std::function<long long()> index;
  std::function<Body()> read_body;
};

/// The preference and measures a trial's record carries ({"first": {...}, "second": {...}}).
struct TrialEntry {
  std::optional<assess::Presentation> preference;
  nlohmann::json measures;
  bool replace = false;
};

struct TrialExport {
  std::string name;
  ExportRecord record;
};

/// Puts the requested presentation of an open trial on the leg (its condition's parameters under
/// the neutral trial_name) and tells the patient's other clients. The baseline must be ready.
TrialExport export_trial(Clinic& clinic, const PatientRecord& patient,
                         const TrialRequest<assess::Presentation>& request);
struct RecordedTrial {
  AssessmentRecord assessment;  ///< as it was when the trial was recorded
  TrialRecord trial;
  std::vector<ExportRecord> exports;  ///< the patient's
};
/// Records an open trial once both its presentations were on the leg (a conflict otherwise); a
/// recorded trial only with `replace`, keeping what it held. Tells the patient's other clients.
RecordedTrial record_trial(Clinic& clinic, Id patient, const TrialRequest<TrialEntry>& request);
/// Abandons the assessment (a conflict once revealed); kept, never deleted. Idempotent.
AssessmentRecord abandon_assessment(Clinic& clinic, Id patient, Id assessment_id);
/// Reveals the assessment (a conflict once abandoned). Idempotent.
AssessmentRecord reveal_assessment(Clinic& clinic, Id patient, Id assessment_id);

/// When each presentation of trial `index` of assessment `id` was last put on the leg, if ever.
std::array<std::optional<std::string>, 2> presentation_exports(
    const std::vector<ExportRecord>& exports, Id id, int index);
/// A trial's stored measures and corrections, as JSON.
nlohmann::json measures_of(const TrialRecord& trial);
nlohmann::json corrections_of(const TrialRecord& trial);
/// The summary per condition of the recorded trials (what the reveal shows).
assess::BlindedSummary summary(const AssessmentRecord& a);

}  // namespace legtune::server
