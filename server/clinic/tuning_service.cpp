#include "clinic/tuning_service.hpp"

#include <fmt/format.h>

#include <memory>
#include <mutex>

#include "clinic/clinic_error.hpp"
#include "clinic/records_json.hpp"
#include "legtune/assess/plot_data.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/tuning/presets.hpp"

namespace legtune::server {

using nlohmann::json;

namespace {

json plots_json(Clinic& clinic, const tuning::TuningSession& session) {
  return assess::plot_data_json(
      assess::run_open_loop(session.model(), clinic.baseline.reference(), plot_settings()));
}

/// A conflict unless the client's revision (when it sent one) is the current one, with what changed
/// since the client's revision.
void check_revision(Clinic& clinic, std::optional<long long> revision, const PatientTuning& tuning,
                    Id patient) {
  if (!revision || *revision == tuning.revision) return;
  StaleRevision stale{*revision, tuning.revision, {}, {}, tuning.recorded};
  for (const IterationRecord& r : clinic.db.iterations(patient)) {
    if (r.revision <= *revision) stale.seen = r.profile.parameters;
    if (r.revision > *revision) stale.since.push_back(r);
  }
  throw ClinicError(ClinicErrorKind::kConflict,
                    "Another screen recorded revision " + std::to_string(tuning.revision) +
                        " meanwhile: nothing was recorded from this request.",
                    "revision", std::move(stale));
}

/// A plain generate of the values already recorded (a second click, a second tab that sent the
/// same values) would record a duplicate iteration: it is answered with the recorded state.
bool repeats_recorded(const PatientTuning& tuning, const Change& change) {
  return change.kind == IterationKind::kGenerate && tuning.revision > 0 &&
         change.profile.parameters == tuning.recorded.parameters &&
         change.profile.advanced == tuning.recorded.advanced;
}

/// The recorded state of the patient now, with the fit of the last refit.
TuningState recorded_state(Clinic& clinic, const PatientTuning& tuning, json fit) {
  return {tuning.recorded, std::move(fit), plots_json(clinic, tuning.session),
          tuning.revision, false,          std::nullopt};
}

/// The iteration `change` becomes. A recorded profile needs a name (profiles are validated when
/// read back): a loaded profile keeps its own; every other change is named after the iteration it
/// becomes, never after the one before it (the name reaches the package's manifest).
IterationRecord next_iteration(Id patient, const PatientTuning& tuning, const Change& change,
                               const json& fit) {
  IterationRecord record;
  record.patient_id = patient;
  record.revision = tuning.revision + 1;
  record.kind = change.kind;
  record.profile = change.profile;
  const bool named =
      change.kind == IterationKind::kProfile || change.kind == IterationKind::kPreset;
  if (!named || record.profile.name.empty())
    record.profile.name = "revision " + std::to_string(record.revision);
  record.fit_json = fit.dump();
  record.reverted_to = change.reverted_to;
  return record;
}

/// Refits to `change`, records it as the next iteration, tells the patient's other clients.
TuningState commit(Clinic& clinic, Id patient, PatientTuning& tuning, const Change& change) {
  const tuning::Regeneration regen = apply_parameters(tuning, change.profile.parameters);
  json fit = fit_json(tuning.session, regen);
  if (repeats_recorded(tuning, change)) return recorded_state(clinic, tuning, std::move(fit));
  const IterationRecord record =
      clinic.db.add_iteration(next_iteration(patient, tuning, change, fit));
  tuning.recorded = record.profile;
  tuning.revision = record.revision;
  TuningState state = recorded_state(clinic, tuning, std::move(fit));
  state.recorded = true;
  state.iteration = record;
  clinic.notifier.tell(patient, "iteration",
                       {{"revision", tuning.revision},
                        {"kind", to_string(change.kind)},
                        {"parameters", parameter_values_json(tuning.recorded.parameters)},
                        {"split_sit_stand", tuning.recorded.advanced.split_sit_stand}});
  return state;
}

}  // namespace

tuning::Regeneration apply_parameters(PatientTuning& tuning,
                                      const tuning::ClinicalParameters& parameters,
                                      std::string_view field_prefix) {
  try {
    return tuning.session.apply(parameters);
  } catch (const ViolationError& e) {  // typed: the session's one check, named as the request's
    throw ClinicError::of(e.violation(), field_prefix);
  }
}

TuningState commit_change(Clinic& clinic, Id patient, std::optional<long long> client_revision,
                          const ChangeReader& read_change) {
  clinic.baseline.require_ready();
  auto tuning = clinic.sessions.get(patient);
  std::lock_guard lock(tuning->mutex);
  check_revision(clinic, client_revision, *tuning, patient);
  return commit(clinic, patient, *tuning, read_change(*tuning));
}

TuningState preview(Clinic& clinic, Id patient,
                    const std::function<tuning::Profile(const tuning::Profile&)>& candidate) {
  clinic.baseline.require_ready();
  auto tuning = clinic.sessions.get(patient);
  std::lock_guard lock(tuning->mutex);
  const tuning::Profile profile = candidate(tuning->recorded);
  const tuning::Regeneration regen = apply_parameters(*tuning, profile.parameters);
  return {profile,
          fit_json(tuning->session, regen),
          plots_json(clinic, tuning->session),
          tuning->revision,
          false,
          std::nullopt};
}

void mark_preset(const tuning::TuningSession& session, const std::string& name, Change& change) {
  const tuning::Preset* preset = tuning::find_preset(name);
  if (preset == nullptr)
    throw ClinicError(ClinicErrorKind::kNotFound, "there is no built-in preset '" + name + "'",
                      "preset");
  for (const auto& info : tuning::kParameters) {
    const double sent = tuning::value_of(change.profile.parameters, info);
    const double wanted = tuning::value_of(preset->parameters, info);
    if (sent == wanted) continue;
    tuning::ClinicalParameters alone;
    tuning::value_of(alone, info) = wanted;
    if (sent == info.default_value && session.find_unfitted(alone)) continue;  // not available
    const std::string_view unit = info.unit == "deg" ? "°" : " %";
    throw ClinicError(
        ClinicErrorKind::kUnprocessable,
        fmt::format("These values are not the preset {}: {} is {:g}{}, the preset's is "
                    "{:g}{}.",
                    preset->label, info.label, sent, unit, wanted, unit),
        "preset", RefusedValue{sent});
  }
  change.kind = IterationKind::kPreset;
  change.profile.name = std::string(preset->name);
  change.profile.notes = std::string(preset->description);
}

Change revert_change(Clinic& clinic, Id patient, long long to) {
  Change change{tuning::Profile{}, IterationKind::kRevert, static_cast<int>(to)};
  if (to == 0) return change;  // the baseline: every parameter normative
  for (const IterationRecord& r : clinic.db.iterations(patient)) {
    if (r.revision == to) {
      change.profile = r.profile;
      return change;
    }
  }
  throw ClinicError(ClinicErrorKind::kNotFound, "patient has no iteration " + std::to_string(to),
                    "to_revision");
}

tuning::Profile find_profile(Clinic& clinic, Id patient, const std::string& name,
                             std::string_view field) {
  if (auto saved = clinic.db.profile(patient, name)) return saved->profile;
  if (const tuning::Preset* preset = tuning::find_preset(name))
    return tuning::profile_from_preset(*preset);
  throw ClinicError(ClinicErrorKind::kNotFound, "no saved profile or preset named '" + name + "'",
                    std::string(field));
}

tuning::Profile latest_profile(Clinic& clinic, Id patient) {
  const auto iterations = clinic.db.iterations(patient);
  return iterations.empty() ? tuning::Profile{} : iterations.back().profile;
}

ProfileRecord save_profile(Clinic& clinic, Id patient, const tuning::Profile& profile,
                           bool replace) {
  if (!clinic.db.save_profile(patient, profile, replace)) {
    throw ClinicError(ClinicErrorKind::kConflict,
                      "a profile named '" + profile.name + "' exists (send replace: true)", "name");
  }
  clinic.notifier.tell(patient, "profile", {{"name", profile.name}});
  return *clinic.db.profile(patient, profile.name);
}

ExportRecord export_recorded(Clinic& clinic, const PatientRecord& patient) {
  clinic.baseline.require_ready();
  auto tuning = clinic.sessions.get(patient.id);
  std::lock_guard lock(tuning->mutex);
  tuning->apply_recorded();  // a preview may have left other values applied
  const std::string name = tuning->recorded.name.empty()
                               ? "patient-" + std::to_string(patient.id) + "-revision-" +
                                     std::to_string(tuning->revision)
                               : tuning->recorded.name;
  const ExportRecord record = write_patient_package(clinic, patient, tuning->session,
                                                    tuning->revision, name, ExportKind::kExport);
  clinic.notifier.tell(patient.id, "export", export_json(record));
  return record;
}

ExportRecord write_patient_package(Clinic& clinic, const PatientRecord& patient,
                                   const tuning::TuningSession& session, int revision,
                                   const std::string& profile_name, ExportKind kind,
                                   std::optional<Id> assessment_id) {
  // The directory name comes from the patient's id only, never from user text.
  const std::filesystem::path dir = clinic.export_dir / ("patient-" + std::to_string(patient.id));
  const auto compiled =
      std::make_unique<control::ControllerModel>(control::compile_controller_model(
          session.model(), patient.mass_kg, package::open_source_leg_device_settings()));
  package::PackageInfo info;
  info.profile = profile_name;
  info.created_utc = utc_now_iso8601();
  const package::PackageSummary summary =
      package::write_controller_package(dir, *compiled, info, /*with_c_source=*/false);
  ExportRecord record;
  record.path = std::filesystem::absolute(summary.dir).lexically_normal().string();
  record.crc32 = package::crc32_hex(summary.model_crc32);
  record.created_utc = info.created_utc;
  record.kind = kind;
  record.revision = revision;
  record.name = profile_name;
  record.assessment_id = assessment_id;
  clinic.db.add_export(patient.id, record);
  return record;
}

}  // namespace legtune::server
