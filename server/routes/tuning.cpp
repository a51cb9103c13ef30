#include <fmt/format.h>

#include "clinic/tuning_json.hpp"
#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "legtune/assess/plot_data.hpp"
#include "legtune/tuning/presets.hpp"
#include "routes/routes.hpp"

// Generate (recorded), preview (not recorded), revert, the iteration history, saved profiles.

namespace legtune::server {

using nlohmann::json;

namespace {

json plots_json(ApiContext& ctx, const tuning::TuningSession& session) {
  return assess::plot_data_json(
      assess::run_open_loop(session.model(), ctx.baseline.reference(), plot_settings()));
}

/// 409 unless the client's revision (when it sent one) is the current one, with what changed
/// since the client's revision.
void check_revision(ApiContext& ctx, const json& body, const PatientTuning& tuning, Id patient) {
  const auto revision = integer_field(body, "revision", false);
  if (!revision || *revision == tuning.revision) return;
  json changes = json::array();
  tuning::ClinicalParameters seen;  // the parameters at the client's revision (baseline: zero)
  for (const IterationRecord& r : ctx.db.iterations(patient)) {
    if (r.revision <= *revision) seen = r.profile.parameters;
    if (r.revision > *revision) changes.push_back(iteration_json(r));
  }
  json changed = json::object();
  for (const auto& info : tuning::kParameters) {
    const double from = tuning::value_of(seen, info),
                 to = tuning::value_of(tuning.recorded.parameters, info);
    if (from != to) changed[std::string(info.key)] = {{"from", from}, {"to", to}};
  }
  throw_conflict({{"error", "Another screen recorded revision " + std::to_string(tuning.revision) +
                                " meanwhile: nothing was recorded from this request."},
                  {"field", "revision"},
                  {"value", *revision},
                  {"current_revision", tuning.revision},
                  {"changes", changes},
                  {"changed", changed},
                  {"parameters", parameter_values_json(tuning.recorded.parameters)},
                  {"split_sit_stand", tuning.recorded.advanced.split_sit_stand}});
}

struct Change {
  tuning::Profile profile;
  IterationKind kind = IterationKind::kGenerate;
  std::optional<int> reverted_to;
};

/// Refits the session to `parameters`; a parameter the data cannot tune (a sit-stand value on
/// walking-only data) is the client's mistake, answered 422 naming it, not a server error.
tuning::Regeneration apply_parameters(PatientTuning& tuning,
                                      const tuning::ClinicalParameters& parameters) {
  try {
    return tuning.session.apply(parameters);
  } catch (const ViolationError& e) {  // typed: the session's one check, named as the request's
    throw_violation(e.violation(), "parameters.");
  }
}

/// A plain generate of the values already recorded (a second click, a second tab that sent the
/// same values) would record a duplicate iteration: it is answered with the recorded state.
bool repeats_recorded(const PatientTuning& tuning, const Change& change) {
  return change.kind == IterationKind::kGenerate && tuning.revision > 0 &&
         change.profile.parameters == tuning.recorded.parameters &&
         change.profile.advanced == tuning.recorded.advanced;
}

/// The answer to a change: the recorded state and its revision, and whether this request
/// recorded it.
json recorded_state(ApiContext& ctx, const PatientTuning& tuning, const json& fit, bool recorded) {
  json out = tuning_state_json(tuning.recorded, fit);
  out["revision"] = tuning.revision;
  out["recorded"] = recorded;
  out["plots"] = plots_json(ctx, tuning.session);
  return out;
}

/// Refits to `change`, records it as the next iteration, tells the patient's other clients.
json commit(ApiContext& ctx, Id patient, PatientTuning& tuning, const Change& change) {
  const tuning::Regeneration regen = apply_parameters(tuning, change.profile.parameters);
  json fit = fit_json(tuning.session, regen);
  if (repeats_recorded(tuning, change)) return recorded_state(ctx, tuning, fit, false);
  IterationRecord record;
  record.patient_id = patient;
  record.revision = tuning.revision + 1;
  record.kind = change.kind;
  record.profile = change.profile;
  // A recorded profile needs a name (profiles are validated when read back). A loaded profile
  // keeps its own; every other change is named after the iteration it becomes, never after the
  // one before it (the name reaches the package's manifest).
  const bool named =
      change.kind == IterationKind::kProfile || change.kind == IterationKind::kPreset;
  if (!named || record.profile.name.empty())
    record.profile.name = "revision " + std::to_string(record.revision);
  record.fit_json = fit.dump();
  record.reverted_to = change.reverted_to;
  record = ctx.db.add_iteration(record);
  tuning.recorded = record.profile;
  tuning.revision = record.revision;
  json out = recorded_state(ctx, tuning, fit, true);
  out["iteration"] = iteration_json(record);
  ctx.hub.publish(patient_topic(patient), "iteration",
                  {{"revision", tuning.revision},
                   {"kind", to_string(change.kind)},
                   {"parameters", out["parameters"]},
                   {"split_sit_stand", out["split_sit_stand"]}});
  return out;
}

/// Runs `make_change` under the patient's lock after the revision check, then commits it.
template <class MakeChange>
json change_route(ApiContext& ctx, const httplib::Request& req,
                  std::initializer_list<std::string_view> keys, MakeChange make_change) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, keys);
  ctx.baseline.require_ready();
  auto tuning = ctx.sessions.get(patient.id);
  std::lock_guard lock(tuning->mutex);
  check_revision(ctx, body, *tuning, patient.id);
  return commit(ctx, patient.id, *tuning, make_change(body, *tuning));
}

json preview(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"parameters", "split_sit_stand", "revision"});
  ctx.baseline.require_ready();
  auto tuning = ctx.sessions.get(patient.id);
  std::lock_guard lock(tuning->mutex);
  const tuning::Profile candidate = candidate_profile(tuning->recorded, body);
  const tuning::Regeneration regen = apply_parameters(*tuning, candidate.parameters);
  json out = tuning_state_json(candidate, fit_json(tuning->session, regen));
  out["plots"] = plots_json(ctx, tuning->session);
  return out;
}

/// A generate that says it is preset `name`: recorded as that preset when the values sent are the
/// preset's, except those this session's data cannot fit, which stay normative (404 for an
/// unknown preset, 422 naming the first value that differs).
void mark_preset(const tuning::TuningSession& session, const std::string& name, Change& change) {
  const tuning::Preset* preset = tuning::find_preset(name);
  if (preset == nullptr) throw_not_found("preset", "there is no built-in preset '" + name + "'");
  for (const auto& info : tuning::kParameters) {
    const double sent = tuning::value_of(change.profile.parameters, info);
    const double wanted = tuning::value_of(preset->parameters, info);
    if (sent == wanted) continue;
    tuning::ClinicalParameters alone;
    tuning::value_of(alone, info) = wanted;
    if (sent == info.default_value && session.find_unfitted(alone)) continue;  // not available
    const std::string_view unit = info.unit == "deg" ? "°" : " %";
    throw HttpError(422,
                    {{"error", fmt::format("These values are not the preset {}: {} is {:g}{}, "
                                           "the preset's is {:g}{}.",
                                           preset->label, info.label, sent, unit, wanted, unit)},
                     {"field", "preset"},
                     {"value", sent}});
  }
  change.kind = IterationKind::kPreset;
  change.profile.name = std::string(preset->name);
  change.profile.notes = std::string(preset->description);
}

Change revert_change(ApiContext& ctx, Id patient, const json& body) {
  const long long to = *integer_field(body, "to_revision", true);
  Change change{tuning::Profile{}, IterationKind::kRevert, static_cast<int>(to)};
  if (to == 0) return change;  // the baseline: every parameter normative
  for (const IterationRecord& r : ctx.db.iterations(patient)) {
    if (r.revision == to) {
      change.profile = r.profile;
      return change;
    }
  }
  throw_not_found("to_revision", "patient has no iteration " + std::to_string(to));
}

/// A saved profile of the patient, else a built-in preset; 404 naming `field` when neither.
tuning::Profile find_profile(ApiContext& ctx, Id patient, const std::string& name,
                             std::string_view field) {
  if (auto saved = ctx.db.profile(patient, name)) return saved->profile;
  if (const tuning::Preset* preset = tuning::find_preset(name))
    return tuning::profile_from_preset(*preset);
  throw_not_found(field, "no saved profile or preset named '" + name + "'");
}

json profile_json(const ProfileRecord& r) {
  return {{"name", r.profile.name},
          {"notes", r.profile.notes},
          {"parameters", parameter_values_json(r.profile.parameters)},
          {"split_sit_stand", r.profile.advanced.split_sit_stand},
          {"created_utc", r.created_utc}};
}

json save_profile(ApiContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"name", "notes", "parameters", "split_sit_stand", "replace"});
  tuning::Profile profile;
  {
    const auto tuning = ctx.db.iterations(patient.id);
    if (!tuning.empty()) profile = tuning.back().profile;
  }
  if (body.contains("parameters") || body.contains("split_sit_stand"))
    profile = candidate_profile(profile, body);
  // The library's rules (characters, control characters), before anything is recorded.
  profile.name = *text_field(body, kProfileNameRule, true);
  profile.notes = text_field(body, kProfileNotesRule, false).value_or("");
  if (!ctx.db.save_profile(patient.id, profile, bool_field(body, "replace").value_or(false))) {
    throw_conflict({{"error", "a profile named '" + profile.name + "' exists (send replace: true)"},
                    {"field", "name"}});
  }
  ctx.hub.publish(patient_topic(patient.id), "profile", {{"name", profile.name}});
  res.status = 201;
  return profile_json(*ctx.db.profile(patient.id, profile.name));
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
            [&ctx](const auto& req, auto&) { return preview(ctx, req); });
  post_json(http, R"(/api/patients/([^/]+)/revert)", [&ctx](const auto& req, auto&) {
    const Id patient = path_integer(req, 1, "patient_id");
    return change_route(ctx, req, {"to_revision", "revision"},
                        [&ctx, patient](const json& body, const PatientTuning&) {
                          return revert_change(ctx, patient, body);
                        });
  });
  get_json(http, R"(/api/patients/([^/]+)/iterations)", [&ctx](const auto& req, auto&) {
    return iteration_history_json(ctx.db.iterations(require_patient(ctx, req).id));
  });
  post_json(http, R"(/api/patients/([^/]+)/profiles)",
            [&ctx](const auto& req, auto& res) { return save_profile(ctx, req, res); });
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

tuning::Profile resolve_profile(ApiContext& ctx, Id patient, const std::string& name,
                                std::string_view field) {
  return find_profile(ctx, patient, name, field);
}

}  // namespace legtune::server
