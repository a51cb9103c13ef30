#include "routes/clinic_error.hpp"

#include "clinic/records_json.hpp"
#include "legtune/tuning/parameters.hpp"

namespace legtune::server {

using nlohmann::json;

namespace {

int status_of(ClinicErrorKind kind) {
  switch (kind) {
    case ClinicErrorKind::kBadRequest:
      return 400;
    case ClinicErrorKind::kNotFound:
      return 404;
    case ClinicErrorKind::kConflict:
      return 409;
    case ClinicErrorKind::kUnprocessable:
      return 422;
    case ClinicErrorKind::kUnavailable:
      break;
  }
  return 503;
}

/// What was recorded since the client's revision: the iterations, each parameter that changed
/// (from its value at the client's revision to the recorded one) and the recorded state.
void add_facts(json& body, const StaleRevision& stale) {
  json changes = json::array();
  for (const IterationRecord& r : stale.since) changes.push_back(iteration_json(r));
  json changed = json::object();
  for (const auto& info : tuning::kParameters) {
    const double from = tuning::value_of(stale.seen, info),
                 to = tuning::value_of(stale.recorded.parameters, info);
    if (from != to) changed[std::string(info.key)] = {{"from", from}, {"to", to}};
  }
  body["value"] = stale.sent;
  body["current_revision"] = stale.current;
  body["changes"] = changes;
  body["changed"] = changed;
  body["parameters"] = parameter_values_json(stale.recorded.parameters);
  body["split_sit_stand"] = stale.recorded.advanced.split_sit_stand;
}

void add_facts(json&, std::monostate) {}
void add_facts(json& body, const Violation& v) {
  body["value"] = v.value;
  body["lower"] = v.lower;
  body["upper"] = v.upper;
}
void add_facts(json& body, const RefusedValue& r) {
  body["value"] = r.value;
}
void add_facts(json& body, const MissingPresentation& m) {
  body["missing"] = m.name;
}
void add_facts(json& body, const AlreadyRecorded& a) {
  body["recorded_utc"] = a.recorded_utc;
}
void add_facts(json& body, const NotReady& n) {
  body["state"] = n.state;
  body["progress"] = n.progress;
}

}  // namespace

HttpError http_error_of(const ClinicError& refusal) {
  json body{{"error", refusal.message()}};
  if (!refusal.field().empty()) body["field"] = refusal.field();
  std::visit([&body](const auto& facts) { add_facts(body, facts); }, refusal.facts());
  return {status_of(refusal.kind()), std::move(body)};
}

}  // namespace legtune::server
