#include "clinic/blinding.hpp"
#include "clinic/records_json.hpp"
#include "clinic/tuning_service.hpp"
#include "http/request_json.hpp"
#include "routes/routes.hpp"

// Export to the leg, the export history, what the leg holds, and the session report's data.

namespace legtune::server {

using nlohmann::json;

namespace {

json export_route(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  require_known_keys(parse_body(req.body), {});
  return export_json(export_recorded(ctx, patient));
}

/// What the leg holds: the patient's latest export (all of them go to one package directory),
/// and whether it is the current revision. A trial is no revision; its checksum is shown as the
/// blinding rule says.
json leg_state(ApiContext& ctx, const PatientRecord& patient) {
  const auto exports = ctx.db.exports(patient.id);
  const int current = ctx.db.current_revision(patient.id);
  json on_leg = nullptr;
  bool current_exported = false;
  if (!exports.empty()) {
    const ExportRecord& last = exports.back();
    const bool trial = last.kind == ExportKind::kTrial;
    const auto assessment =
        last.assessment_id ? ctx.db.assessment(patient.id, *last.assessment_id) : std::nullopt;
    on_leg = {{"kind", trial ? "trial" : "revision"},
              {"revision", trial ? json(nullptr) : json(last.revision)},
              {"crc32", checksum_shown(last, assessment ? &*assessment : nullptr) ? json(last.crc32)
                                                                                  : json(nullptr)},
              {"exported_utc", last.created_utc},
              {"name", last.name},
              {"assessment_id", last.assessment_id ? json(*last.assessment_id) : json(nullptr)}};
    current_exported = !trial && last.revision == current;
  }
  return {
      {"on_leg", on_leg}, {"current_revision", current}, {"current_exported", current_exported}};
}

}  // namespace

json exports_json(ApiContext& ctx, Id patient) {
  json list = json::array();
  for (const ExportRecord& r : ctx.db.exports(patient)) {
    json j = export_json(r);
    if (!checksum_shown(r, nullptr)) j.erase("crc32");
    list.push_back(j);
  }
  return list;
}

json report_data(ApiContext& ctx, const PatientRecord& patient);

void register_export_routes(httplib::Server& http, ApiContext& ctx) {
  post_json(http, R"(/api/patients/([^/]+)/export)",
            [&ctx](const auto& req, auto&) { return export_route(ctx, req); });
  get_json(http, R"(/api/patients/([^/]+)/exports)", [&ctx](const auto& req, auto&) {
    return json{{"exports", exports_json(ctx, require_patient(ctx, req).id)}};
  });
  get_json(http, R"(/api/patients/([^/]+)/leg)",
           [&ctx](const auto& req, auto&) { return leg_state(ctx, require_patient(ctx, req)); });
  get_json(http, R"(/api/patients/([^/]+)/report)",
           [&ctx](const auto& req, auto&) { return report_data(ctx, require_patient(ctx, req)); });
}

}  // namespace legtune::server
