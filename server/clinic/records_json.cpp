#include "clinic/records_json.hpp"

#include "clinic/record_fields.hpp"
#include "legtune/io/fit_json.hpp"
#include "legtune/package/json_input.hpp"
#include "legtune/tuning/presets.hpp"

namespace legtune::server {

using nlohmann::json;

json parameter_values_json(const tuning::ClinicalParameters& parameters) {
  json values = json::object();
  for (const auto& info : tuning::kParameters)
    values[std::string(info.key)] = tuning::value_of(parameters, info);
  return values;
}

json fit_json(const tuning::TuningSession& session, const tuning::Regeneration& regen) {
  const fit::FitReport report = session.report();
  json fit = io::fit_gauges_json(report);
  // What the leg will get: every task's left-out trajectories and every parameter's realized
  // change.
  fit["left_out_trajectories"] = io::left_out_trajectories_json(report);
  fit["realized"] = io::realized_json(session.realized(), session.push_off_applied_pct());
  fit["regenerated"] = regen.regenerated();
  fit["reused"] = regen.reused();
  fit["fit_ms"] = regen.total_ms;
  return fit;
}

json tuning_state_json(const tuning::Profile& profile, const json& fit) {
  json j = fit;
  j["parameters"] = parameter_values_json(profile.parameters);
  j["split_sit_stand"] = profile.advanced.split_sit_stand;
  return j;
}

/// The clinical name of the preset a preset iteration recorded (null for other kinds).
json preset_label(const IterationRecord& r) {
  if (r.kind != IterationKind::kPreset) return nullptr;
  const tuning::Preset* preset = tuning::find_preset(r.profile.name);
  return preset == nullptr ? json(r.profile.name) : json(preset->label);
}

json iteration_json(const IterationRecord& r) {
  json fit = package::parse_json(r.fit_json, "clinic records");
  return {{"revision", r.revision},
          {"kind", to_string(r.kind)},
          {"created_utc", r.created_utc},
          {"session_id", r.session_id ? json(*r.session_id) : json(nullptr)},
          {"seconds_since_previous",
           r.seconds_since_previous ? json(*r.seconds_since_previous) : json(nullptr)},
          {"parameters", parameter_values_json(r.profile.parameters)},
          {"split_sit_stand", r.profile.advanced.split_sit_stand},
          {"fit", fit},
          {"reverted_to", r.reverted_to ? json(*r.reverted_to) : json(nullptr)},
          {"profile", r.kind == IterationKind::kProfile || r.kind == IterationKind::kPreset
                          ? json(r.profile.name)
                          : json(nullptr)},
          {"preset_label", preset_label(r)}};
}

namespace {

/// Mean minutes of the timed iterations, null without any.
struct MinutesMean {
  double seconds = 0.0;
  int timed = 0;
  void add(double s) {
    seconds += s;
    ++timed;
  }
  json minutes() const { return timed > 0 ? json(seconds / 60.0 / timed) : json(nullptr); }
};

/// Whether an iteration changed a parameter of `activity` from the one before it.
bool changes_activity(const tuning::ClinicalParameters& before,
                      const tuning::ClinicalParameters& after, ModelActivity activity) {
  for (const auto& info : tuning::kParameters)
    if (tuning::parameter_activity(info) == activity &&
        tuning::value_of(before, info) != tuning::value_of(after, info))
      return true;
  return false;
}

}  // namespace

json iteration_history_json(const std::vector<IterationRecord>& iterations) {
  json list = json::array();
  MinutesMean all, walking, sit_stand;  // the paper reports walking and sit-stand separately
  tuning::ClinicalParameters before;    // the baseline: every parameter normative
  for (const IterationRecord& r : iterations) {
    list.push_back(iteration_json(r));
    if (r.seconds_since_previous) {
      all.add(*r.seconds_since_previous);
      if (changes_activity(before, r.profile.parameters, ModelActivity::kWalking))
        walking.add(*r.seconds_since_previous);
      if (changes_activity(before, r.profile.parameters, ModelActivity::kSitStand))
        sit_stand.add(*r.seconds_since_previous);
    }
    before = r.profile.parameters;
  }
  return {{"iterations", list},
          {"minutes_per_iteration", all.minutes()},
          {"minutes_per_iteration_by_activity",
           {{"walking", walking.minutes()}, {"sit_stand", sit_stand.minutes()}}}};
}

json patient_json(const PatientRecord& p, int revision, int iterations, const json& last_export) {
  return {{"id", p.id},
          {"name", p.name},
          {"mass_kg", p.mass_kg},
          {"side", p.side},
          {"notes", p.notes},
          {"created_utc", p.created_utc},
          {"revision", revision},
          {"iterations", iterations},
          {"last_export", last_export},
          {"archived", !p.archived_utc.empty()},
          {"archived_utc", p.archived_utc.empty() ? json(nullptr) : json(p.archived_utc)}};
}

json export_json(const ExportRecord& r) {
  return fields_json(r, kExportFields);
}

json session_json(const SessionRecord& s) {
  return fields_json(s, kSessionFields);
}

json calibration_json(const CalibrationRecord& r) {
  return fields_json(r, kCalibrationFields);
}

json calibrations_json(const std::vector<CalibrationRecord>& records) {
  json all = json::array();
  json latest = json::object();
  for (const CalibrationRecord& r : records) {
    all.push_back(calibration_json(r));
    latest[r.parameter] = r.preferred;
  }
  return {{"calibrations", all}, {"preferred", latest}};
}

}  // namespace legtune::server
