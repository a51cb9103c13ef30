#include "clinic/assessment_service.hpp"
#include "clinic/blinding.hpp"
#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "routes/routes.hpp"

// The blinded A/B assessment's routes: each reads its request, calls the assessment service and
// writes the assessment as the blinding rule lets it be shown.

namespace legtune::server {

using assess::Presentation;
using nlohmann::json;

namespace {

constexpr double kMaxOutcomeSeconds = 3600.0;
constexpr std::array kPresentations{Presentation::kFirst, Presentation::kSecond};

json measure_json(const assess::MeasureSummary& s) {
  return {{"n", s.n},
          {"mean", s.mean ? json(*s.mean) : json(nullptr)},
          {"sd", s.sd ? json(*s.sd) : json(nullptr)}};
}

json summary_json(const AssessmentRecord& a) {
  const assess::BlindedSummary s = summary(a);
  json j{{"no_preference", s.no_preference}, {"trials_recorded", s.trials_recorded}};
  for (const auto c : {assess::Condition::kA, assess::Condition::kB}) {
    const auto& cs = s.conditions[static_cast<std::size_t>(c)];
    j[std::string(condition_name(c))] = {
        {"profile", c == assess::Condition::kA ? a.profile_a : a.profile_b},
        {"preferred", cs.preferred},
        {"sit_to_stand_s", measure_json(cs.sit_to_stand_s)},
        {"walk_s", measure_json(cs.walk_s)},
        {"observations", cs.observations}};
  }
  return j;
}

json trial_json(const TrialRecord& t, const Disclosure& shown,
                const std::vector<ExportRecord>& exports, Id assessment_id) {
  const bool recorded = !t.recorded_utc.empty();
  json j{{"index", t.index},
         {"preference", recorded ? json(preference_text(t.preference)) : json(nullptr)},
         {"recorded_utc", recorded ? json(t.recorded_utc) : json(nullptr)},
         {"measures", measures_of(t)},
         {"corrections", corrections_of(t)}};
  const auto exported = presentation_exports(exports, assessment_id, t.index);
  for (std::size_t p = 0; p < 2; ++p) {
    json presentation{{"name", trial_name(t.index, kPresentations[p])},
                      {"exported_utc", exported[p] ? json(*exported[p]) : json(nullptr)}};
    if (shown.conditions) presentation["condition"] = condition_name(t.order[p]);
    j[std::string(presentation_name(kPresentations[p]))] = presentation;
  }
  return j;
}

json assessment_json(const AssessmentRecord& a, const std::vector<ExportRecord>& exports) {
  const Disclosure shown = disclosure(a);
  const bool revealed = !a.revealed_utc.empty();
  const bool abandoned = !a.abandoned_utc.empty();
  json trials = json::array();
  for (const TrialRecord& t : a.trials) trials.push_back(trial_json(t, shown, exports, a.id));
  json j{{"id", a.id},
         {"profile_a", a.profile_a},
         {"profile_b", a.profile_b},
         {"trials", trials},
         {"created_utc", a.created_utc},
         {"revealed", revealed},
         {"revealed_utc", revealed ? json(a.revealed_utc) : json(nullptr)},
         {"abandoned", abandoned},
         {"abandoned_utc", abandoned ? json(a.abandoned_utc) : json(nullptr)}};
  if (shown.conditions) j["summary"] = summary_json(a);
  return j;
}

Id assessment_id(const httplib::Request& req) {
  return path_integer(req, 2, "assessment_id");
}

template <class Body>
TrialRequest<Body> trial_request(const httplib::Request& req, std::function<Body()> read_body) {
  return {assessment_id(req), [&req] { return path_integer(req, 3, "trial"); },
          std::move(read_body)};
}

json create(ApiContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"profile_a", "profile_b", "trials"});
  const std::string a = *text_field(body, kProfileNameRule, true, "", "profile_a");
  const std::string b = *text_field(body, kProfileNameRule, true, "", "profile_b");
  const long long trials = *integer_field(body, "trials", true);
  require_in_range("trials", static_cast<double>(trials), 1, kMaxTrials);
  res.status = 201;
  return assessment_json(create_assessment(ctx, patient.id, a, b, static_cast<int>(trials)), {});
}

Presentation presentation_field(const httplib::Request& req) {
  const json body = parse_body(req.body);
  require_known_keys(body, {"presentation"});
  const std::string p = *word_field(body, "presentation", true, 10);
  if (const auto presentation = presentation_of(p)) return *presentation;
  throw_bad_request("presentation", "presentation must be first or second");
}

json export_route(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  const TrialExport e = export_trial(
      ctx, patient, trial_request<Presentation>(req, [&req] { return presentation_field(req); }));
  return {{"name", e.name}, {"path", e.record.path}, {"created_utc", e.record.created_utc}};
}

json measures_from(const json& body, std::string_view key) {
  const auto it = body.find(std::string(key));
  if (it == body.end() || it->is_null()) return json::object();
  const std::string prefix = std::string(key) + ".";
  if (!it->is_object()) throw_bad_request(key, std::string(key) + " must be an object");
  require_known_keys(*it, {"sit_to_stand_s", "walk_s", "observations"}, prefix);
  json m = json::object();
  for (const char* field : {"sit_to_stand_s", "walk_s"}) {
    if (const auto v = number_field(*it, field, false, prefix)) {
      require_in_range(prefix + field, *v, 0.0, kMaxOutcomeSeconds);
      m[field] = *v;
    }
  }
  m["observations"] = text_field(*it, kObservationsRule, false, prefix).value_or("");
  return m;
}

TrialEntry trial_entry(const httplib::Request& req) {
  const json body = parse_body(req.body);
  require_known_keys(body, {"preference", "first", "second", "replace"});
  const std::string preference = *word_field(body, "preference", true, 10);
  const auto presentation = presentation_of(preference);
  if (!presentation && preference != "none")
    throw_bad_request("preference", "preference must be first, second or none");
  TrialEntry entry{
      presentation,
      {{"first", measures_from(body, "first")}, {"second", measures_from(body, "second")}},
      false};
  entry.replace = bool_field(body, "replace").value_or(false);
  return entry;
}

json record_route(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  const RecordedTrial r = record_trial(
      ctx, patient.id, trial_request<TrialEntry>(req, [&req] { return trial_entry(req); }));
  return trial_json(r.trial, disclosure(r.assessment), r.exports, r.assessment.id);
}

/// Abandon and reveal: the body (`{}`) is read and checked before anything changes (a malformed
/// request must not end the blinding).
template <class Close>
json close_route(ApiContext& ctx, const httplib::Request& req, Close close) {
  const PatientRecord patient = require_patient(ctx, req);
  require_known_keys(parse_body(req.body), {});
  const AssessmentRecord a = close(ctx, patient.id, assessment_id(req));
  return assessment_json(a, ctx.db.exports(patient.id));
}

}  // namespace

json assessments_json(ApiContext& ctx, Id patient) {
  const auto exports = ctx.db.exports(patient);
  json list = json::array();
  for (const AssessmentRecord& a : ctx.db.assessments(patient))
    list.push_back(assessment_json(a, exports));
  return list;
}

void register_assessment_routes(httplib::Server& http, ApiContext& ctx) {
  const std::string base = R"(/api/patients/([^/]+)/assessments)";
  post_json(http, base, [&ctx](const auto& req, auto& res) { return create(ctx, req, res); });
  get_json(http, base, [&ctx](const auto& req, auto&) {
    return json{{"assessments", assessments_json(ctx, require_patient(ctx, req).id)}};
  });
  get_json(http, base + "/([^/]+)", [&ctx](const auto& req, auto&) {
    const Id patient = require_patient(ctx, req).id;
    return assessment_json(require_assessment(ctx, patient, assessment_id(req)),
                           ctx.db.exports(patient));
  });
  post_json(http, base + "/([^/]+)/trials/([^/]+)/export",
            [&ctx](const auto& req, auto&) { return export_route(ctx, req); });
  post_json(http, base + "/([^/]+)/trials/([^/]+)",
            [&ctx](const auto& req, auto&) { return record_route(ctx, req); });
  post_json(http, base + "/([^/]+)/abandon",
            [&ctx](const auto& req, auto&) { return close_route(ctx, req, abandon_assessment); });
  post_json(http, base + "/([^/]+)/reveal",
            [&ctx](const auto& req, auto&) { return close_route(ctx, req, reveal_assessment); });
}

}  // namespace legtune::server
