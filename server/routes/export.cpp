#include "clinic/tuning_json.hpp"
#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "routes/routes.hpp"

// Export to the leg, the export history, and the session report's data.

namespace legtune::server {

using nlohmann::json;

ExportRecord write_patient_package(ApiContext& ctx, const PatientRecord& patient,
                                   const tuning::TuningSession& session, int revision,
                                   const std::string& profile_name, const std::string& kind,
                                   std::optional<Id> assessment_id) {
  // The directory name comes from the patient's id only, never from user text.
  const std::filesystem::path dir = ctx.export_dir / ("patient-" + std::to_string(patient.id));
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
  ctx.db.add_export(patient.id, record);
  return record;
}

namespace {

json export_current(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  require_known_keys(parse_body(req.body), {});
  ctx.baseline.require_ready();
  auto tuning = ctx.sessions.get(patient.id);
  std::lock_guard lock(tuning->mutex);
  tuning->apply_recorded();  // a preview may have left other values applied
  const std::string name = tuning->recorded.name.empty()
                               ? "patient-" + std::to_string(patient.id) + "-revision-" +
                                     std::to_string(tuning->revision)
                               : tuning->recorded.name;
  const ExportRecord record =
      write_patient_package(ctx, patient, tuning->session, tuning->revision, name, "export");
  json out = export_json(record);
  ctx.hub.publish(patient_topic(patient.id), "export", out);
  return out;
}

json exports_list(ApiContext& ctx, const PatientRecord& patient) {
  json list = json::array();
  for (const ExportRecord& r : ctx.db.exports(patient.id)) {
    json j = export_json(r);
    if (r.kind == "trial") j.erase("crc32");  // would tell blinded conditions apart
    list.push_back(j);
  }
  return list;
}

/// What the leg holds: the patient's latest export (all of them go to one package directory),
/// and whether it is the current revision. A blinded trial's checksum and revision are withheld.
json leg_state(ApiContext& ctx, const PatientRecord& patient) {
  const auto exports = ctx.db.exports(patient.id);
  const int current = ctx.db.current_revision(patient.id);
  json on_leg = nullptr;
  bool current_exported = false;
  if (!exports.empty()) {
    const ExportRecord& last = exports.back();
    const bool trial = last.kind == "trial";
    const bool shown = !trial || trial_export_revealed(ctx, patient.id, last);
    on_leg = {{"kind", trial ? "trial" : "revision"},
              {"revision", trial ? json(nullptr) : json(last.revision)},
              {"crc32", shown ? json(last.crc32) : json(nullptr)},
              {"exported_utc", last.created_utc},
              {"name", last.name},
              {"assessment_id", last.assessment_id ? json(*last.assessment_id) : json(nullptr)}};
    current_exported = !trial && last.revision == current;
  }
  return {
      {"on_leg", on_leg}, {"current_revision", current}, {"current_exported", current_exported}};
}

}  // namespace

json report_data(ApiContext& ctx, const PatientRecord& patient);

void register_export_routes(httplib::Server& http, ApiContext& ctx) {
  post_json(http, R"(/api/patients/([^/]+)/export)",
            [&ctx](const auto& req, auto&) { return export_current(ctx, req); });
  get_json(http, R"(/api/patients/([^/]+)/exports)", [&ctx](const auto& req, auto&) {
    return json{{"exports", exports_list(ctx, require_patient(ctx, req))}};
  });
  get_json(http, R"(/api/patients/([^/]+)/leg)",
           [&ctx](const auto& req, auto&) { return leg_state(ctx, require_patient(ctx, req)); });
  get_json(http, R"(/api/patients/([^/]+)/report)",
           [&ctx](const auto& req, auto&) { return report_data(ctx, require_patient(ctx, req)); });
}

}  // namespace legtune::server
