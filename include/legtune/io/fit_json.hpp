#pragma once
#include <nlohmann/json.hpp>

#include "legtune/fit/model_fit.hpp"
#include "legtune/tuning/realized.hpp"

// JSON of the fit settings (stored in the model file) and of the fit report (`legtune fit
// --report`, and its summary in the model file). Degrees and percent only here, with the unit in
// every key.

namespace legtune::io {

nlohmann::json settings_json(const fit::ModelFitSettings& settings);
/// The walking tasks whose stance fit was not accepted: [{"joint","speed_mps","incline_deg",
/// "reason"}] (left out of the model, bridged by their neighbours).
nlohmann::json excluded_tasks_json(const fit::FitReport& report);
/// The walking tasks whose fit left some subjects' trajectories out: [{"joint", "speed_mps",
/// "incline_deg", "trajectories_kept", "trajectories_total", "left_out": [{"subject",
/// "normalized_error_pct", "task_normalized_error_pct", "why"}]}] (the model file's fit summary).
nlohmann::json left_out_trajectories_json(const fit::FitReport& report);
/// The fit gauges the tuning interface shows: {"vaf": {"walking": {"knee","ankle"}, "sit_stand":
/// {"knee","ankle"}}, "activities": {"walking", "sit_stand"}, "notes": [...], "unavailable":
/// [{"activity": "walking" | "sit_stand", "reason"}], "excluded": [...]}. Walking VAF is the mean
/// stance VAF over the accepted tasks; VAF as fractions, null for an activity the model does not
/// hold ("unavailable" says why and what data would add it; "notes" says the same in one line).
nlohmann::json fit_gauges_json(const fit::FitReport& report);
/// The report: stance[] rows, vaf, kinematic, sit_stand, fit_ms, plus the continuity nodes.
nlohmann::json report_json(const fit::FitReport& report);
/// What each parameter realized (tuning/realized.hpp): {"level": {push_off_pct,
/// knee_stiffness_pct_at_stance_pct: {"0", "10", "20", "30"}, swing_peak_flexion_change_deg},
/// "walking": [per task], "sit_to_stand": {...} | null, "stand_to_sit": {...} | null}.
/// `push_off_applied_pct`: what the fit applied to the level reference to realize the request.
nlohmann::json realized_json(const tuning::RealizedChanges& realized, double push_off_applied_pct);

}  // namespace legtune::io
