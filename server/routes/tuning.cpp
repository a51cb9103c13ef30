#include "clinic/records_json.hpp"
#include "clinic/tuning_service.hpp"
#include "http/request_json.hpp"
#include "routes/parameter_request.hpp"
#include "routes/routes.hpp"

// Generate (recorded), preview (not recorded), revert, the iteration history, saved profiles:
// each reads its request and writes the answer; the tuning service does the rest.

namespace legtune::server {

using nlohmann::json;

namespace {

/// The answer to a change or a preview: the state's parameters and fit, its plots and, for a
/// change, its revision, whether this request recorded it and the iteration it recorded.
json state_json(const TuningState& state, bool change) {
  json out = tuning_state_json(state.profile, state.fit);
  if (change) {
    out["revision"] = state.revision;
    out["recorded"] = state.recorded;
  }
  out["plots"] = state.plots;
  if (state.iteration) out["iteration"] = iteration_json(*state.iteration);
  return out;
}

/// Reads the body (`keys` allowed) and its client revision, then commits the change `read_change`
/// reads from it under the patient's lock.
template <class ReadChange>
json change_route(ApiContext& ctx, const httplib::Request& req,
                  std::initializer_list<std::string_view> keys, ReadChange read_change) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, keys);
  ctx.baseline.require_ready();
  const auto revision = integer_field(body, "revision", false);
  return state_json(
      commit_change(ctx, patient.id, revision,
                    [&](const PatientTuning& tuning) { return read_change(body, tuning); }),
      true);
}

json preview_route(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"parameters", "split_sit_stand", "revision"});
  return state_json(preview(ctx, patient.id,
                            [&body](const tuning::Profile& recorded) {
                              return candidate_profile(recorded, body);
                            }),
                    false);
}

json profile_json(const ProfileRecord& r) {
  return {{"name", r.profile.name},
          {"notes", r.profile.notes},
          {"parameters", parameter_values_json(r.profile.parameters)},
          {"split_sit_stand", r.profile.advanced.split_sit_stand},
          {"created_utc", r.created_utc}};
}

json save_profile_route(ApiContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"name", "notes", "parameters", "split_sit_stand", "replace"});
  tuning::Profile profile = latest_profile(ctx, patient.id);
  if (body.contains("parameters") || body.contains("split_sit_stand"))
    profile = candidate_profile(profile, body);
  // The library's rules (characters, control characters), before anything is recorded.
  profile.name = *text_field(body, kProfileNameRule, true);
  profile.notes = text_field(body, kProfileNotesRule, false).value_or("");
  const bool replace = bool_field(body, "replace").value_or(false);
  res.status = 201;
  return profile_json(save_profile(ctx, patient.id, profile, replace));
}

}  // namespace

void register_tuning_routes(httplib::Server& http, ApiContext& ctx) {
  post_json(http, R"(/api/patients/([^/]+)/generate)", [&ctx](const auto& req, auto&) {
    return change_route(
        ctx, req, {"parameters", "split_sit_stand", "revision", "preset"},
        [](const json& body, const PatientTuning& tuning) {
          Change change{candidate_profile(tuning.recorded, body), IterationKind::kGenerate,
                        std::nullopt};
          if (const auto preset = text_field(body, kProfileNameRule, false, "", "preset"))
            mark_preset(tuning.session, *preset, change);
          return change;
        });
  });
  post_json(http, R"(/api/patients/([^/]+)/preview)",
            [&ctx](const auto& req, auto&) { return preview_route(ctx, req); });
  post_json(http, R"(/api/patients/([^/]+)/revert)", [&ctx](const auto& req, auto&) {
    const Id patient = path_integer(req, 1, "patient_id");
    return change_route(ctx, req, {"to_revision", "revision"},
                        [&ctx, patient](const json& body, const PatientTuning&) {
                          return revert_change(ctx, patient,
                                               *integer_field(body, "to_revision", true));
                        });
  });
  get_json(http, R"(/api/patients/([^/]+)/iterations)", [&ctx](const auto& req, auto&) {
    return iteration_history_json(ctx.db.iterations(require_patient(ctx, req).id));
  });
  post_json(http, R"(/api/patients/([^/]+)/profiles)",
            [&ctx](const auto& req, auto& res) { return save_profile_route(ctx, req, res); });
  get_json(http, R"(/api/patients/([^/]+)/profiles)", [&ctx](const auto& req, auto&) {
    const PatientRecord patient = require_patient(ctx, req);
    json list = json::array();
    for (const auto& r : ctx.db.profiles(patient.id)) list.push_back(profile_json(r));
    return json{{"profiles", list}};
  });
  post_json(http, R"(/api/patients/([^/]+)/profiles/load)", [&ctx](const auto& req, auto&) {
    const Id patient = path_integer(req, 1, "patient_id");
    return change_route(ctx, req, {"name", "revision"},
                        [&ctx, patient](const json& body, const PatientTuning&) {
                          const std::string name = *text_field(body, kProfileNameRule, true);
                          return Change{find_profile(ctx, patient, name, "name"),
                                        IterationKind::kProfile, std::nullopt};
                        });
  });
}

}  // namespace legtune::server
