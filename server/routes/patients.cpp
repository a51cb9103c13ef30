#include <fmt/format.h>

#include "clinic/records_json.hpp"
#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/tuning/parameters.hpp"
#include "routes/routes.hpp"

// Patients and their sessions (date, clinician).

namespace legtune::server {

using nlohmann::json;

namespace {

json last_export_json(ApiContext& ctx, Id patient_id) {
  const auto exports = ctx.db.exports(patient_id);
  for (auto it = exports.rbegin(); it != exports.rend(); ++it)
    if (it->kind == ExportKind::kExport) return export_json(*it);
  return nullptr;
}

json patient_summary(ApiContext& ctx, const PatientRecord& p) {
  const int revision = ctx.db.current_revision(p.id);
  return patient_json(p, revision, revision, last_export_json(ctx, p.id));
}

/// The fields of `body` that it holds, read into `p`, with the rules of a new patient; `creating`
/// requires name and mass.
void read_patient_fields(const json& body, PatientRecord& p, bool creating) {
  require_known_keys(body, {"name", "mass_kg", "side", "notes", "archived"});
  if (creating && body.contains("archived"))
    throw_bad_request("archived", "a new patient cannot be archived");
  if (const auto archived = bool_field(body, "archived");
      archived && *archived != !p.archived_utc.empty())
    p.archived_utc = *archived ? utc_now_iso8601() : "";
  if (const auto name = text_field(body, kPatientNameRule, creating)) p.name = *name;
  if (const auto mass = number_field(body, "mass_kg", creating)) {
    require_in_range("mass_kg", *mass, control::kMinUserMassKg, control::kMaxUserMassKg);
    p.mass_kg = *mass;
  }
  if (const auto side = word_field(body, "side", false, 20)) {
    if (*side != "left" && *side != "right" && *side != "unspecified")
      throw_bad_request("side", "side must be left, right or unspecified");
    p.side = *side;
  }
  if (const auto notes = text_field(body, kPatientNotesRule, false)) p.notes = *notes;
}

PatientRecord patient_from_body(const json& body) {
  PatientRecord p;
  read_patient_fields(body, p, /*creating=*/true);
  return p;
}

/// PATCH: the given fields replace the recorded ones. A new mass changes the torque scale of the
/// next export (the model on the leg keeps the old one until then), which the answer says.
json update_patient(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord before = require_patient(ctx, req);
  PatientRecord after = before;
  read_patient_fields(parse_body(req.body), after, /*creating=*/false);
  ctx.db.update_patient(after);
  json j = patient_summary(ctx, after);
  json warnings = json::array();
  if (after.mass_kg != before.mass_kg) {
    warnings.push_back(fmt::format(
        "The mass changed from {:g} kg to {:g} kg: the next export scales every torque to "
        "{:g} kg; the leg keeps the old scale until then.",
        before.mass_kg, after.mass_kg, after.mass_kg));
  }
  j["warnings"] = warnings;
  ctx.notifier.tell(after.id, "patient", patient_summary(ctx, after));
  return j;
}

/// The calibration step: the preference between a parameter's HIGH and LOW presets.
CalibrationRecord calibration_from_body(const json& body, Id patient_id) {
  require_known_keys(body, {"parameter", "preferred", "notes"});
  CalibrationRecord r;
  r.patient_id = patient_id;
  r.parameter = *word_field(body, "parameter", true, 64);
  if (tuning::find_parameter(r.parameter) == nullptr)
    throw_violation(tuning::unknown_parameter("parameter", r.parameter));
  r.preferred = *word_field(body, "preferred", true, 10);
  if (r.preferred != "high" && r.preferred != "low" && r.preferred != "neither")
    throw_bad_request("preferred", "preferred must be high, low or neither");
  r.notes = text_field(body, kCalibrationNotesRule, false).value_or("");
  return r;
}

/// A new record of the patient: 201 with `record`, told to the patient's other clients as `event`.
json created(ApiContext& ctx, httplib::Response& res, Id patient, const char* event, json record) {
  ctx.notifier.tell(patient, event, record);
  res.status = 201;
  return record;
}

json patient_detail(ApiContext& ctx, const PatientRecord& p) {
  json j = patient_summary(ctx, p);
  ctx.baseline.require_ready();
  auto tuning = ctx.sessions.get(p.id);
  std::lock_guard lock(tuning->mutex);
  const tuning::Regeneration regen = tuning->apply_recorded();
  json state = tuning_state_json(tuning->recorded, fit_json(tuning->session, regen));
  // The fit's notes (what the data cannot fit) must not hide the patient's own notes.
  state["fit_notes"] = std::move(state["notes"]);
  state.erase("notes");
  j.update(state);
  return j;
}

SessionRecord session_from_body(const json& body, Id patient_id) {
  require_known_keys(body, {"date", "clinician", "notes"});
  SessionRecord s;
  s.patient_id = patient_id;
  s.date = text_field(body, kSessionDateRule, false).value_or(utc_now_iso8601().substr(0, 10));
  s.clinician = *text_field(body, kClinicianRule, true);
  s.notes = text_field(body, kSessionNotesRule, false).value_or("");
  return s;
}

}  // namespace

void register_patient_routes(httplib::Server& http, ApiContext& ctx) {
  post_json(http, "/api/patients", [&ctx](const auto& req, auto& res) {
    const PatientRecord p = ctx.db.add_patient(patient_from_body(parse_body(req.body)));
    res.status = 201;
    return patient_summary(ctx, p);
  });
  get_json(http, "/api/patients", [&ctx](const auto&, auto&) {
    json list = json::array();
    for (const auto& p : ctx.db.patients()) list.push_back(patient_summary(ctx, p));
    return json{{"patients", list}};
  });
  get_json(http, R"(/api/patients/([^/]+))", [&ctx](const auto& req, auto&) {
    return patient_detail(ctx, require_patient(ctx, req));
  });
  patch_json(http, R"(/api/patients/([^/]+))",
             [&ctx](const auto& req, auto&) { return update_patient(ctx, req); });
  http.Get(R"(/api/patients/([^/]+)/events)",
           [&ctx](const httplib::Request& req, httplib::Response& res) {
             try {
               const PatientRecord p = require_patient(ctx, req);
               const json hello{{"revision", ctx.db.current_revision(p.id)}};
               stream_events(ctx, res, patient_topic(p.id), EventHub::format("connected", hello));
             } catch (const HttpError& e) {
               send_json(res, e.status, e.body);
             } catch (const ClinicError& r) {
               send_clinic_error(res, r);
             }
           });
  post_json(http, R"(/api/patients/([^/]+)/calibrations)", [&ctx](const auto& req, auto& res) {
    const PatientRecord p = require_patient(ctx, req);
    const CalibrationRecord r =
        ctx.db.add_calibration(calibration_from_body(parse_body(req.body), p.id));
    return created(ctx, res, p.id, "calibration", calibration_json(r));
  });
  get_json(http, R"(/api/patients/([^/]+)/calibrations)", [&ctx](const auto& req, auto&) {
    return calibrations_json(ctx.db.calibrations(require_patient(ctx, req).id));
  });
  post_json(http, R"(/api/patients/([^/]+)/sessions)", [&ctx](const auto& req, auto& res) {
    const PatientRecord p = require_patient(ctx, req);
    const SessionRecord s = ctx.db.add_session(session_from_body(parse_body(req.body), p.id));
    return created(ctx, res, p.id, "session", session_json(s));
  });
  get_json(http, R"(/api/patients/([^/]+)/sessions)", [&ctx](const auto& req, auto&) {
    const PatientRecord p = require_patient(ctx, req);
    json list = json::array();
    for (const auto& s : ctx.db.sessions(p.id)) list.push_back(session_json(s));
    return json{{"sessions", list}};
  });
}

}  // namespace legtune::server
