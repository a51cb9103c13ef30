#include "clinic/records_json.hpp"
#include "legtune/core/clock.hpp"
#include "routes/routes.hpp"

// The session report's data: everything the printable report shows, in one response.

namespace legtune::server {

using nlohmann::json;

json report_data(ApiContext& ctx, const PatientRecord& patient) {
  ctx.baseline.require_ready();
  json sessions = json::array();
  for (const SessionRecord& s : ctx.db.sessions(patient.id)) {
    json j = session_json(s);
    j.erase("patient_id");  // the report is of one patient
    sessions.push_back(std::move(j));
  }
  const std::vector<IterationRecord> iterations = ctx.db.iterations(patient.id);
  json history = iteration_history_json(iterations);
  json final_state;
  {
    auto tuning = ctx.sessions.get(patient.id);
    std::lock_guard lock(tuning->mutex);
    const tuning::Regeneration regen = tuning->apply_recorded();
    final_state = tuning_state_json(tuning->recorded, fit_json(tuning->session, regen));
    final_state["revision"] = tuning->revision;
  }
  const int revision = static_cast<int>(iterations.size());
  return {{"patient", patient_json(patient, revision, revision, nullptr)},
          {"sessions", sessions},
          {"final", final_state},
          {"iterations", history["iterations"]},
          {"minutes_per_iteration", history["minutes_per_iteration"]},
          {"minutes_per_iteration_by_activity", history["minutes_per_iteration_by_activity"]},
          {"exports", exports_json(ctx, patient.id)},
          {"assessments", assessments_json(ctx, patient.id)},
          {"calibration", calibrations_json(ctx.db.calibrations(patient.id))},
          {"virtual_leg", virtual_leg_json(ctx, patient, false)},
          {"generated_utc", utc_now_iso8601()},
          {"data", ctx.baseline.status_json()["data"]}};
}

}  // namespace legtune::server
