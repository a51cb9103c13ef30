#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "clinic/clinic.hpp"

// The tuning service: what a change of a patient's parameters does (the revision check, the refit,
// the iteration recorded, the patient's other clients told), previews, reverts, presets, saved
// profiles and exports to the leg. The routes read the request and write the answer's JSON; the
// errors are ClinicErrors (clinic/clinic_error.hpp: not found, conflict, unprocessable naming the
// field).

namespace legtune::server {

/// A change to a patient's parameters, as a request asks it.
struct Change {
  tuning::Profile profile;
  IterationKind kind = IterationKind::kGenerate;
  std::optional<int> reverted_to;
};

/// The state a change or a preview leaves: its parameters, the fit gauges (fit_json) and the plots
/// of the session now applied.
struct TuningState {
  tuning::Profile profile;
  nlohmann::json fit;
  nlohmann::json plots;
  int revision = 0;                          ///< the patient's recorded revision
  bool recorded = false;                     ///< whether this request recorded an iteration
  std::optional<IterationRecord> iteration;  ///< the iteration it recorded
};

/// Reads the change from the request under the patient's lock (it may build on the recorded state).
using ChangeReader = std::function<Change(const PatientTuning&)>;

/// Under the patient's lock: a conflict (with what changed since) unless `client_revision`, when
/// given, is the current revision; refits to the change (unprocessable naming a parameter the data
/// cannot tune); records it as the next iteration unless it is a plain generate of the recorded
/// values; tells the patient's other clients. The baseline must be ready.
TuningState commit_change(Clinic& clinic, Id patient, std::optional<long long> client_revision,
                          const ChangeReader& read_change);
/// The state of the candidate profile `candidate(recorded)`, nothing recorded.
TuningState preview(Clinic& clinic, Id patient,
                    const std::function<tuning::Profile(const tuning::Profile&)>& candidate);

/// Marks a generate as preset `name` when the values sent are the preset's, except those this
/// session's data cannot fit, which stay normative (not found for an unknown preset, unprocessable
/// naming the first value that differs).
void mark_preset(const tuning::TuningSession& session, const std::string& name, Change& change);
/// A revert to iteration `to` (0: the baseline); not found when the patient has no such iteration.
Change revert_change(Clinic& clinic, Id patient, long long to);

/// A saved profile of the patient, else a built-in preset of that name; not found naming `field`.
tuning::Profile find_profile(Clinic& clinic, Id patient, const std::string& name,
                             std::string_view field);
/// The parameters of the patient's last iteration (the baseline's before any).
tuning::Profile latest_profile(Clinic& clinic, Id patient);
/// Saves the profile (a conflict when its name is taken and not `replace`) and tells the patient's
/// other clients; returns it as stored.
ProfileRecord save_profile(Clinic& clinic, Id patient, const tuning::Profile& profile,
                           bool replace);

/// Exports the patient's recorded parameters to the leg, named after the loaded profile or the
/// revision (a preview may have left other values applied), and tells the patient's other
/// clients. The baseline must be ready.
ExportRecord export_recorded(Clinic& clinic, const PatientRecord& patient);
/// Refits the patient's session to `parameters` (the caller holds the patient's lock). A parameter
/// the data cannot tune (a sit-stand value on walking-only data) is the client's mistake,
/// answered unprocessable naming it under `field_prefix` (the request's "parameters.", an
/// assessment's "profile_b."), not a server error.
tuning::Regeneration apply_parameters(PatientTuning& tuning,
                                      const tuning::ClinicalParameters& parameters,
                                      std::string_view field_prefix = "parameters.");
/// Writes the controller package of the session's current model, scaled to the patient's mass,
/// into <export dir>/patient-<id>/ (atomically, by the io library) with `profile_name` in its
/// manifest; records it. The caller holds the patient's lock.
ExportRecord write_patient_package(Clinic& clinic, const PatientRecord& patient,
                                   const tuning::TuningSession& session, int revision,
                                   const std::string& profile_name, ExportKind kind,
                                   std::optional<Id> assessment_id = std::nullopt);

}  // namespace legtune::server
