#include <array>
#include <mutex>
#include <optional>
#include <random>
#include <vector>

#include "clinic/tuning_json.hpp"
#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "legtune/assess/blinded_trials.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/package/json_input.hpp"
#include "routes/routes.hpp"

// The blinded A/B assessment: create (orders drawn and hidden), export a trial's presentation
// under a neutral name, record the preference and outcome measures, reveal with the summary.

namespace legtune::server {

using nlohmann::json;

namespace {

constexpr int kMaxTrials = 20;
constexpr double kMaxOutcomeSeconds = 3600.0;
constexpr const char* kPresentations[] = {"first", "second"};

/// Recording a trial and revealing read the assessment, check it, then write: one at a time, so a
/// trial is never stored after the reveal that summarised the assessment without it.
std::mutex& assessment_writes() {
  static std::mutex mutex;
  return mutex;
}

std::string trial_name(int index, std::size_t presentation) {
  return "trial-" + std::to_string(index) + "-" + kPresentations[presentation];
}

std::string order_text(const assess::TrialOrder& order) {
  return order[0] == assess::Condition::kA ? "AB" : "BA";
}

assess::TrialOrder order_of(const std::string& text) {
  using assess::Condition;
  return text == "AB" ? assess::TrialOrder{Condition::kA, Condition::kB}
                      : assess::TrialOrder{Condition::kB, Condition::kA};
}

json measures_of(const TrialRecord& t) {
  return package::parse_json(t.measures_json, "clinic records");
}

assess::OutcomeMeasures outcome_of(const json& m) {
  assess::OutcomeMeasures out;
  if (m.contains("sit_to_stand_s") && m["sit_to_stand_s"].is_number())
    out.sit_to_stand_s = m["sit_to_stand_s"].get<double>();
  if (m.contains("walk_s") && m["walk_s"].is_number()) out.walk_s = m["walk_s"].get<double>();
  if (m.contains("observations")) out.observations = m["observations"].get<std::string>();
  return out;
}

assess::TrialOutcome outcome_of(const TrialRecord& t) {
  assess::TrialOutcome out;
  out.order = order_of(t.order);
  out.recorded = !t.recorded_utc.empty();
  if (t.preference == "first") out.preference = assess::Presentation::kFirst;
  if (t.preference == "second") out.preference = assess::Presentation::kSecond;
  const json m = measures_of(t);
  for (std::size_t p = 0; p < 2; ++p)
    if (m.contains(kPresentations[p])) out.measures[p] = outcome_of(m[kPresentations[p]]);
  return out;
}

json measure_json(const assess::MeasureSummary& s) {
  return {{"n", s.n},
          {"mean", s.mean ? json(*s.mean) : json(nullptr)},
          {"sd", s.sd ? json(*s.sd) : json(nullptr)}};
}

json summary_json(const AssessmentRecord& a) {
  std::vector<assess::TrialOutcome> outcomes;
  for (const TrialRecord& t : a.trials) outcomes.push_back(outcome_of(t));
  const assess::BlindedSummary s = assess::summarize(outcomes);
  json j{{"no_preference", s.no_preference}, {"trials_recorded", s.trials_recorded}};
  const char* names[] = {"A", "B"};
  for (std::size_t c = 0; c < 2; ++c) {
    const auto& cs = s.conditions[c];
    j[names[c]] = {{"profile", c == 0 ? a.profile_a : a.profile_b},
                   {"preferred", cs.preferred},
                   {"sit_to_stand_s", measure_json(cs.sit_to_stand_s)},
                   {"walk_s", measure_json(cs.walk_s)},
                   {"observations", cs.observations}};
  }
  return j;
}

/// When each presentation of trial `index` of assessment `id` was last put on the leg, if ever.
std::array<std::optional<std::string>, 2> presentation_exports(
    const std::vector<ExportRecord>& exports, Id id, int index) {
  std::array<std::optional<std::string>, 2> out;
  for (const ExportRecord& r : exports) {
    if (r.kind != "trial" || r.assessment_id != id) continue;
    for (std::size_t p = 0; p < 2; ++p)
      if (r.name == trial_name(index, p)) out[p] = r.created_utc;
  }
  return out;
}

json trial_json(const TrialRecord& t, bool revealed, const std::vector<ExportRecord>& exports,
                Id assessment_id) {
  json j{{"index", t.index},
         {"preference", t.preference.empty() ? json(nullptr) : json(t.preference)},
         {"recorded_utc", t.recorded_utc.empty() ? json(nullptr) : json(t.recorded_utc)},
         {"measures", measures_of(t)},
         {"corrections", package::parse_json(t.corrections_json, "clinic records")}};
  const auto exported = presentation_exports(exports, assessment_id, t.index);
  for (std::size_t p = 0; p < 2; ++p) {
    json presentation{{"name", trial_name(t.index, p)},
                      {"exported_utc", exported[p] ? json(*exported[p]) : json(nullptr)}};
    if (revealed) presentation["condition"] = std::string(1, t.order[p]);
    j[kPresentations[p]] = presentation;
  }
  return j;
}

json assessment_json(const AssessmentRecord& a, const std::vector<ExportRecord>& exports) {
  const bool revealed = !a.revealed_utc.empty();
  const bool abandoned = !a.abandoned_utc.empty();
  json trials = json::array();
  for (const TrialRecord& t : a.trials) trials.push_back(trial_json(t, revealed, exports, a.id));
  json j{{"id", a.id},
         {"profile_a", a.profile_a},
         {"profile_b", a.profile_b},
         {"trials", trials},
         {"created_utc", a.created_utc},
         {"revealed", revealed},
         {"revealed_utc", revealed ? json(a.revealed_utc) : json(nullptr)},
         {"abandoned", abandoned},
         {"abandoned_utc", abandoned ? json(a.abandoned_utc) : json(nullptr)}};
  if (revealed) j["summary"] = summary_json(a);
  return j;
}

AssessmentRecord require_assessment(ApiContext& ctx, const httplib::Request& req, Id patient) {
  const long long id = path_integer(req, 2, "assessment_id");
  auto a = ctx.db.assessment(patient, id);
  if (!a) throw_not_found("assessment_id", "no assessment " + std::to_string(id));
  return *a;
}

TrialRecord& require_trial(AssessmentRecord& a, const httplib::Request& req) {
  const long long n = path_integer(req, 3, "trial");
  for (TrialRecord& t : a.trials)
    if (t.index == n) return t;
  throw_not_found("trial",
                  "assessment " + std::to_string(a.id) + " has no trial " + std::to_string(n));
}

/// 409 once the assessment is revealed or abandoned: its trials are closed.
void require_open(const AssessmentRecord& a) {
  if (!a.revealed_utc.empty())
    throw_conflict({{"error", "The assessment has been revealed: its trials are closed."},
                    {"field", "assessment_id"}});
  if (!a.abandoned_utc.empty())
    throw_conflict({{"error", "The assessment was abandoned: its trials are closed."},
                    {"field", "assessment_id"}});
}

std::size_t presentation_field(const json& body) {
  const std::string p = *word_field(body, "presentation", true, 10);
  for (std::size_t i = 0; i < 2; ++i)
    if (p == kPresentations[i]) return i;
  throw_bad_request("presentation", "presentation must be first or second");
}

json create(ApiContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"profile_a", "profile_b", "trials"});
  AssessmentRecord a;
  a.patient_id = patient.id;
  a.profile_a = *text_field(body, kProfileNameRule, true, "", "profile_a");
  a.profile_b = *text_field(body, kProfileNameRule, true, "", "profile_b");
  const long long trials = *integer_field(body, "trials", true);
  require_in_range("trials", static_cast<double>(trials), 1, kMaxTrials);
  a.a = resolve_profile(ctx, patient.id, a.profile_a, "profile_a");
  a.b = resolve_profile(ctx, patient.id, a.profile_b, "profile_b");
  // A profile the data cannot realise (a sit-stand preset on walking-only data) would fail at its
  // trial's export, in front of the patient, and so unblind the assessment: refused now.
  ctx.baseline.require_ready();
  for (const auto& [profile, field] :
       {std::pair{&a.a, "profile_a."}, std::pair{&a.b, "profile_b."}}) {
    if (const auto unfitted = ctx.baseline.session().find_unfitted(profile->parameters))
      throw_violation(*unfitted, field);
  }
  const auto orders =
      assess::blinded_orders(static_cast<std::size_t>(trials), std::random_device{}());
  for (std::size_t i = 0; i < orders.size(); ++i)
    a.trials.push_back({static_cast<int>(i + 1), order_text(orders[i]), "", "", "{}"});
  a = ctx.db.add_assessment(a);
  ctx.hub.publish(patient_topic(patient.id), "assessment", {{"id", a.id}, {"event", "created"}});
  res.status = 201;
  return assessment_json(a, {});
}

json export_trial(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  std::lock_guard writes(assessment_writes());  // not between an abandon's check and write
  AssessmentRecord a = require_assessment(ctx, req, patient.id);
  const TrialRecord& trial = require_trial(a, req);
  require_open(a);
  const json body = parse_body(req.body);
  require_known_keys(body, {"presentation"});
  const std::size_t p = presentation_field(body);
  const tuning::Profile& profile = trial.order[p] == 'A' ? a.a : a.b;
  ctx.baseline.require_ready();
  auto tuning = ctx.sessions.get(patient.id);
  std::lock_guard lock(tuning->mutex);
  tuning->session.apply(profile.parameters);
  const std::string name = trial_name(trial.index, p);
  const ExportRecord r =
      write_patient_package(ctx, patient, tuning->session, tuning->revision, name, "trial", a.id);
  ctx.hub.publish(patient_topic(patient.id), "export", {{"name", name}});
  return {{"name", name}, {"path", r.path}, {"created_utc", r.created_utc}};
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

/// 409 unless both presentations of the trial were put on the leg (a preference between two
/// conditions the patient did not both walk on records nothing real).
void require_both_presented(const std::vector<ExportRecord>& exports, const AssessmentRecord& a,
                            const TrialRecord& trial) {
  const auto exported = presentation_exports(exports, a.id, trial.index);
  for (std::size_t p = 0; p < 2; ++p) {
    if (exported[p]) continue;
    throw_conflict({{"error", "Trial " + std::to_string(trial.index) + "'s " + kPresentations[p] +
                                  " condition has not been put on the leg yet: put it on the "
                                  "leg and let the patient try it before recording the trial."},
                    {"field", kPresentations[p]},
                    {"missing", kPresentations[p]}});
  }
}

/// A recorded trial is corrected only on purpose (`replace`); what it held is kept.
void keep_correction(TrialRecord& trial, bool replace) {
  if (trial.recorded_utc.empty()) return;
  if (!replace) {
    throw_conflict({{"error", "Trial " + std::to_string(trial.index) +
                                  " is already recorded. To correct it, send the corrected "
                                  "values with replace: true; the earlier record is kept."},
                    {"field", "replace"},
                    {"recorded_utc", trial.recorded_utc}});
  }
  json corrections = package::parse_json(trial.corrections_json, "clinic records");
  corrections.push_back({{"preference", trial.preference},
                         {"measures", measures_of(trial)},
                         {"recorded_utc", trial.recorded_utc},
                         {"corrected_utc", utc_now_iso8601()}});
  trial.corrections_json = corrections.dump();
}

json record_trial(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  std::lock_guard lock(assessment_writes());
  AssessmentRecord a = require_assessment(ctx, req, patient.id);
  TrialRecord& trial = require_trial(a, req);
  require_open(a);
  const json body = parse_body(req.body);
  require_known_keys(body, {"preference", "first", "second", "replace"});
  const std::string preference = *word_field(body, "preference", true, 10);
  if (preference != "first" && preference != "second" && preference != "none")
    throw_bad_request("preference", "preference must be first, second or none");
  // The whole body is read and checked before the trial's state is.
  const json measures{{"first", measures_from(body, "first")},
                      {"second", measures_from(body, "second")}};
  const bool replace = bool_field(body, "replace").value_or(false);
  const auto exports = ctx.db.exports(patient.id);
  require_both_presented(exports, a, trial);
  keep_correction(trial, replace);
  trial.preference = preference;
  trial.measures_json = measures.dump();
  trial.recorded_utc = utc_now_iso8601();
  ctx.db.record_trial(a.id, trial);
  ctx.hub.publish(patient_topic(patient.id), "assessment",
                  {{"id", a.id}, {"event", "trial"}, {"trial", trial.index}});
  return trial_json(trial, false, exports, a.id);
}

json abandon(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  require_known_keys(parse_body(req.body), {});
  std::lock_guard lock(assessment_writes());
  AssessmentRecord a = require_assessment(ctx, req, patient.id);
  if (!a.revealed_utc.empty())
    throw_conflict(
        {{"error", "The assessment has been revealed: it is complete and stays as it is."},
         {"field", "assessment_id"}});
  if (a.abandoned_utc.empty()) {
    a.abandoned_utc = utc_now_iso8601();
    ctx.db.abandon(a.id, a.abandoned_utc);
    ctx.hub.publish(patient_topic(patient.id), "assessment",
                    {{"id", a.id}, {"event", "abandoned"}});
  }
  return assessment_json(a, ctx.db.exports(patient.id));
}

json reveal(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  // Read and checked before anything is revealed: a malformed request must not end the blinding.
  require_known_keys(parse_body(req.body), {});
  std::lock_guard lock(assessment_writes());
  AssessmentRecord a = require_assessment(ctx, req, patient.id);
  if (!a.abandoned_utc.empty())
    throw_conflict({{"error", "The assessment was abandoned: it cannot be revealed."},
                    {"field", "assessment_id"}});
  if (a.revealed_utc.empty()) {
    a.revealed_utc = utc_now_iso8601();
    ctx.db.reveal(a.id, a.revealed_utc);
    ctx.hub.publish(patient_topic(patient.id), "assessment", {{"id", a.id}, {"event", "revealed"}});
  }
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

bool trial_export_revealed(ApiContext& ctx, Id patient, const ExportRecord& record) {
  if (!record.assessment_id) return false;
  const auto a = ctx.db.assessment(patient, *record.assessment_id);
  return a && !a->revealed_utc.empty();
}

void register_assessment_routes(httplib::Server& http, ApiContext& ctx) {
  const std::string base = R"(/api/patients/([^/]+)/assessments)";
  post_json(http, base, [&ctx](const auto& req, auto& res) { return create(ctx, req, res); });
  get_json(http, base, [&ctx](const auto& req, auto&) {
    return json{{"assessments", assessments_json(ctx, require_patient(ctx, req).id)}};
  });
  get_json(http, base + "/([^/]+)", [&ctx](const auto& req, auto&) {
    const Id patient = require_patient(ctx, req).id;
    return assessment_json(require_assessment(ctx, req, patient), ctx.db.exports(patient));
  });
  post_json(http, base + "/([^/]+)/trials/([^/]+)/export",
            [&ctx](const auto& req, auto&) { return export_trial(ctx, req); });
  post_json(http, base + "/([^/]+)/trials/([^/]+)",
            [&ctx](const auto& req, auto&) { return record_trial(ctx, req); });
  post_json(http, base + "/([^/]+)/abandon",
            [&ctx](const auto& req, auto&) { return abandon(ctx, req); });
  post_json(http, base + "/([^/]+)/reveal",
            [&ctx](const auto& req, auto&) { return reveal(ctx, req); });
}

}  // namespace legtune::server
