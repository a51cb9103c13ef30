#include "clinic/assessment_service.hpp"

#include <mutex>
#include <random>

#include "clinic/clinic_error.hpp"
#include "clinic/tuning_service.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::server {

using assess::Presentation;
using nlohmann::json;

namespace {

constexpr std::array kPresentations{Presentation::kFirst, Presentation::kSecond};

/// Recording a trial and revealing read the assessment, check it, then write: one at a time, so a
/// trial is never stored after the reveal that summarised the assessment without it.
std::mutex& assessment_writes() {
  static std::mutex mutex;
  return mutex;
}

std::string name_of(Presentation p) {
  return std::string(presentation_name(p));
}

assess::OutcomeMeasures outcome_of(const json& m) {
  assess::OutcomeMeasures out;
  if (m.contains("sit_to_stand_s") && m["sit_to_stand_s"].is_number())
    out.sit_to_stand_s = m["sit_to_stand_s"].get<double>();
  if (m.contains("walk_s") && m["walk_s"].is_number()) out.walk_s = m["walk_s"].get<double>();
  if (m.contains("observations")) out.observations = m["observations"].get<std::string>();
  return out;
}

assess::TrialOutcome outcome_of(const TrialRecord& t) {
  assess::TrialOutcome out;
  out.order = t.order;
  out.recorded = !t.recorded_utc.empty();
  out.preference = t.preference;
  const json m = measures_of(t);
  for (std::size_t p = 0; p < 2; ++p)
    if (m.contains(name_of(kPresentations[p])))
      out.measures[p] = outcome_of(m[name_of(kPresentations[p])]);
  return out;
}

TrialRecord& require_trial(AssessmentRecord& a, long long n) {
  for (TrialRecord& t : a.trials)
    if (t.index == n) return t;
  throw ClinicError(ClinicErrorKind::kNotFound,
                    "assessment " + std::to_string(a.id) + " has no trial " + std::to_string(n),
                    "trial");
}

/// A conflict once the assessment is revealed or abandoned: its trials are closed.
void require_open(const AssessmentRecord& a) {
  if (!a.revealed_utc.empty())
    throw ClinicError(ClinicErrorKind::kConflict,
                      "The assessment has been revealed: its trials are closed.", "assessment_id");
  if (!a.abandoned_utc.empty())
    throw ClinicError(ClinicErrorKind::kConflict,
                      "The assessment was abandoned: its trials are closed.", "assessment_id");
}

/// A conflict unless both presentations of the trial were put on the leg (a preference between two
/// conditions the patient did not both walk on records nothing real).
void require_both_presented(const std::vector<ExportRecord>& exports, const AssessmentRecord& a,
                            const TrialRecord& trial) {
  const auto exported = presentation_exports(exports, a.id, trial.index);
  for (std::size_t p = 0; p < 2; ++p) {
    if (exported[p]) continue;
    const std::string name = name_of(kPresentations[p]);
    throw ClinicError(
        ClinicErrorKind::kConflict,
        "Trial " + std::to_string(trial.index) + "'s " + name +
            " condition has not been put on the leg yet: put it on the leg and let the "
            "patient try it before recording the trial.",
        name, MissingPresentation{name});
  }
}

/// A recorded trial is corrected only on purpose (`replace`); what it held is kept.
void keep_correction(TrialRecord& trial, bool replace) {
  if (trial.recorded_utc.empty()) return;
  if (!replace) {
    throw ClinicError(ClinicErrorKind::kConflict,
                      "Trial " + std::to_string(trial.index) +
                          " is already recorded. To correct it, send the corrected values with "
                          "replace: true; the earlier record is kept.",
                      "replace", AlreadyRecorded{trial.recorded_utc});
  }
  json corrections = corrections_of(trial);
  corrections.push_back({{"preference", preference_text(trial.preference)},
                         {"measures", measures_of(trial)},
                         {"recorded_utc", trial.recorded_utc},
                         {"corrected_utc", utc_now_iso8601()}});
  trial.corrections_json = corrections.dump();
}

void publish(Clinic& clinic, Id patient, json event) {
  clinic.notifier.tell(patient, "assessment", std::move(event));
}

/// How an assessment is closed (abandoned or revealed): the other closing, which refuses it (a
/// conflict with `refusal`); the time it stamps once (a second request changes nothing); the record
/// of it; the event the patient's other clients are told.
struct Closing {
  std::string AssessmentRecord::*refused_by;
  const char* refusal;
  std::string AssessmentRecord::*stamp;
  void (ClinicDb::*record)(Id, const std::string&);
  const char* event;
};

AssessmentRecord close(Clinic& clinic, Id patient, Id assessment_id, const Closing& closing) {
  std::lock_guard lock(assessment_writes());
  AssessmentRecord a = require_assessment(clinic, patient, assessment_id);
  if (!(a.*closing.refused_by).empty())
    throw ClinicError(ClinicErrorKind::kConflict, closing.refusal, "assessment_id");
  if ((a.*closing.stamp).empty()) {
    a.*closing.stamp = utc_now_iso8601();
    (clinic.db.*closing.record)(a.id, a.*closing.stamp);
    publish(clinic, patient, {{"id", a.id}, {"event", closing.event}});
  }
  return a;
}

}  // namespace

std::string trial_name(int index, Presentation presentation) {
  return "trial-" + std::to_string(index) + "-" + name_of(presentation);
}

json measures_of(const TrialRecord& t) {
  return package::parse_json(t.measures_json, "clinic records");
}

json corrections_of(const TrialRecord& t) {
  return package::parse_json(t.corrections_json, "clinic records");
}

AssessmentRecord require_assessment(Clinic& clinic, Id patient, Id assessment_id) {
  auto a = clinic.db.assessment(patient, assessment_id);
  if (!a)
    throw ClinicError(ClinicErrorKind::kNotFound, "no assessment " + std::to_string(assessment_id),
                      "assessment_id");
  return *a;
}

AssessmentRecord create_assessment(Clinic& clinic, Id patient, const std::string& profile_a,
                                   const std::string& profile_b, int trials) {
  AssessmentRecord a;
  a.patient_id = patient;
  a.profile_a = profile_a;
  a.profile_b = profile_b;
  a.a = find_profile(clinic, patient, a.profile_a, "profile_a");
  a.b = find_profile(clinic, patient, a.profile_b, "profile_b");
  // A profile the data cannot realise (a sit-stand preset on walking-only data) would fail at its
  // trial's export, in front of the patient, and so unblind the assessment: refused now.
  clinic.baseline.require_ready();
  for (const auto& [profile, field] :
       {std::pair{&a.a, "profile_a."}, std::pair{&a.b, "profile_b."}}) {
    if (const auto unfitted = clinic.baseline.session().find_unfitted(profile->parameters))
      throw ClinicError::of(*unfitted, field);
  }
  const auto orders =
      assess::blinded_orders(static_cast<std::size_t>(trials), std::random_device{}());
  for (std::size_t i = 0; i < orders.size(); ++i)
    a.trials.push_back({static_cast<int>(i + 1), orders[i], std::nullopt, "", "{}"});
  a = clinic.db.add_assessment(a);
  publish(clinic, patient, {{"id", a.id}, {"event", "created"}});
  return a;
}

TrialExport export_trial(Clinic& clinic, const PatientRecord& patient,
                         const TrialRequest<Presentation>& request) {
  std::lock_guard writes(assessment_writes());  // not between an abandon's check and write
  AssessmentRecord a = require_assessment(clinic, patient.id, request.assessment_id);
  const TrialRecord& trial = require_trial(a, request.index());
  require_open(a);
  const Presentation p = request.read_body();
  const bool is_a = trial.order[p == Presentation::kFirst ? 0 : 1] == assess::Condition::kA;
  clinic.baseline.require_ready();
  auto tuning = clinic.sessions.get(patient.id);
  std::lock_guard lock(tuning->mutex);
  // Created on data that could fit both conditions; a restart on other data may not
  // (unprocessable).
  apply_parameters(*tuning, (is_a ? a.a : a.b).parameters, is_a ? "profile_a." : "profile_b.");
  const std::string name = trial_name(trial.index, p);
  ExportRecord r = write_patient_package(clinic, patient, tuning->session, tuning->revision, name,
                                         ExportKind::kTrial, a.id);
  clinic.notifier.tell(patient.id, "export", {{"name", name}});
  return {name, std::move(r)};
}

RecordedTrial record_trial(Clinic& clinic, Id patient, const TrialRequest<TrialEntry>& request) {
  std::lock_guard lock(assessment_writes());
  AssessmentRecord a = require_assessment(clinic, patient, request.assessment_id);
  TrialRecord& trial = require_trial(a, request.index());
  require_open(a);
  const TrialEntry entry = request.read_body();  // the whole body, before the trial's state
  auto exports = clinic.db.exports(patient);
  require_both_presented(exports, a, trial);
  keep_correction(trial, entry.replace);
  trial.preference = entry.preference;
  trial.measures_json = entry.measures.dump();
  trial.recorded_utc = utc_now_iso8601();
  clinic.db.record_trial(a.id, trial);
  publish(clinic, patient, {{"id", a.id}, {"event", "trial"}, {"trial", trial.index}});
  TrialRecord recorded = trial;
  return {std::move(a), std::move(recorded), std::move(exports)};
}

AssessmentRecord abandon_assessment(Clinic& clinic, Id patient, Id assessment_id) {
  return close(clinic, patient, assessment_id,
               {&AssessmentRecord::revealed_utc,
                "The assessment has been revealed: it is complete and stays as it is.",
                &AssessmentRecord::abandoned_utc, &ClinicDb::abandon, "abandoned"});
}

AssessmentRecord reveal_assessment(Clinic& clinic, Id patient, Id assessment_id) {
  return close(
      clinic, patient, assessment_id,
      {&AssessmentRecord::abandoned_utc, "The assessment was abandoned: it cannot be revealed.",
       &AssessmentRecord::revealed_utc, &ClinicDb::reveal, "revealed"});
}

std::array<std::optional<std::string>, 2> presentation_exports(
    const std::vector<ExportRecord>& exports, Id id, int index) {
  std::array<std::optional<std::string>, 2> out;
  for (const ExportRecord& r : exports) {
    if (r.kind != ExportKind::kTrial || r.assessment_id != id) continue;
    for (std::size_t p = 0; p < 2; ++p)
      if (r.name == trial_name(index, kPresentations[p])) out[p] = r.created_utc;
  }
  return out;
}

assess::BlindedSummary summary(const AssessmentRecord& a) {
  std::vector<assess::TrialOutcome> outcomes;
  for (const TrialRecord& t : a.trials) outcomes.push_back(outcome_of(t));
  return assess::summarize(outcomes);
}

}  // namespace legtune::server
