#pragma once
#include <nlohmann/json.hpp>
#include <string_view>

#include "clinic/clinic_db.hpp"
#include "clinic/patient_sessions.hpp"
#include "legtune/tuning/profile.hpp"
#include "legtune/tuning/session.hpp"

// The JSON shapes of tuning state and of the clinic records in responses and events (docs/api.md):
// parameter sets, fit gauges (also stored with each iteration), iterations, patients, sessions,
// exports, calibrations. Values in the parameter table's units.

namespace legtune::server {

/// {key: value} for the five parameters, in table order.
nlohmann::json parameter_values_json(const tuning::ClinicalParameters& parameters);
/// The fit gauges and what the last regeneration did: {vaf, excluded, regenerated, reused, fit_ms}.
nlohmann::json fit_json(const tuning::TuningSession& session, const tuning::Regeneration& regen);
/// The response of generate / preview / revert / profile load (without "revision"/"iteration").
nlohmann::json tuning_state_json(const tuning::Profile& profile, const nlohmann::json& fit);
nlohmann::json iteration_json(const IterationRecord& iteration);
/// {"iterations": [...], "minutes_per_iteration": mean of the timed ones, or null}.
nlohmann::json iteration_history_json(const std::vector<IterationRecord>& iterations);
nlohmann::json patient_json(const PatientRecord& patient, int revision, int iterations,
                            const nlohmann::json& last_export);
nlohmann::json export_json(const ExportRecord& record);
nlohmann::json session_json(const SessionRecord& session);
nlohmann::json calibration_json(const CalibrationRecord& record);
/// {"calibrations": [every record, oldest first], "preferred": {parameter: the latest preference}}.
nlohmann::json calibrations_json(const std::vector<CalibrationRecord>& records);

}  // namespace legtune::server
