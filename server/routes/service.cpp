#include "http/embedded_files.hpp"
#include "http/http_error.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/core/text_rules.hpp"
#include "legtune/tuning/presets.hpp"
#include "routes/routes.hpp"

// Health, status and its event stream, the parameter table with presets, the baseline plots.

namespace legtune::server {

using nlohmann::json;

namespace {

/// The library's text rules by id, for the page's inputs (core/text_rules.hpp).
json text_rules_json() {
  json rules = json::object();
  for (const TextRule& r : kTextRules) {
    rules[std::string(r.id)] = {{"field", r.field},
                                {"min_chars", r.min_chars},
                                {"max_chars", r.max_chars},
                                {"max_bytes", r.max_bytes()},
                                {"free_text", r.free_text}};
  }
  return rules;
}

/// The key of the parameter `info` is linked to, null when it is not linked.
json linked_key(const tuning::ParameterInfo& info) {
  const tuning::ParameterInfo* leader = tuning::linked_parameter(info);
  return leader ? json(leader->key) : json(nullptr);
}

json parameters_table() {
  json parameters = json::array();
  for (const auto& info : tuning::kParameters) {
    parameters.push_back({{"key", info.key},
                          {"label", info.label},
                          {"unit", info.unit},
                          {"lower", info.lower},
                          {"upper", info.upper},
                          {"normative", info.default_value},
                          {"step", info.step},
                          {"help", info.help},
                          {"group", activity_key(tuning::parameter_activity(info))},
                          {"linked_to", linked_key(info)},
                          {"dirties", fit::piece_names(info.dirties)}});
  }
  json presets = json::array();
  for (const auto& preset : tuning::builtin_presets()) {
    json values = json::object();
    for (const auto& info : tuning::kParameters)
      values[std::string(info.key)] = tuning::value_of(preset.parameters, info);
    presets.push_back({{"name", preset.name},
                       {"label", preset.label},
                       {"parameter", preset.parameter_key.empty() ? json(nullptr)
                                                                  : json(preset.parameter_key)},
                       {"level", preset.level == tuning::PresetLevel::kNone
                                     ? json(nullptr)
                                     : json(tuning::to_string(preset.level))},
                       {"description", preset.description},
                       {"values", values},
                       {"split_sit_stand", preset.advanced.split_sit_stand}});
  }
  return {
      {"parameters", parameters},
      {"presets", presets},
      {"max_sit_stand_separation_pct", tuning::kMaxSitStandSeparationPct},
      {"patient_mass_kg", {{"lower", control::kMinUserMassKg}, {"upper", control::kMaxUserMassKg}}},
      {"text_rules", text_rules_json()}};
}

}  // namespace

json status_json(const ApiContext& ctx) {
  json s = ctx.baseline.status_json();
  s["version"] = LEGTUNE_VERSION;
  s["auth"] = !ctx.options.token.empty();
  return s;
}

void register_service_routes(httplib::Server& http, ApiContext& ctx) {
  get_json(http, "/api/health", [](const auto&, auto&) { return json{{"status", "ok"}}; });
  get_json(http, "/api/status", [&ctx](const auto&, auto&) { return status_json(ctx); });
  get_json(http, "/api/parameters", [](const auto&, auto&) {
    static const json table = parameters_table();
    return table;
  });
  http.Get("/api/events", [&ctx](const httplib::Request&, httplib::Response& res) {
    stream_events(ctx, res, "status", EventHub::format("status", status_json(ctx)));
  });
  http.Get("/api/plots/baseline", [&ctx](const httplib::Request& req, httplib::Response& res) {
    try {
      ctx.baseline.require_ready();
    } catch (const ClinicError& r) {
      send_clinic_error(res, r);
      return;
    }
    res.set_header("ETag", ctx.baseline.plots_etag());
    if (req.get_header_value("If-None-Match") == ctx.baseline.plots_etag()) {
      res.status = 304;
      return;
    }
    res.set_content(ctx.baseline.plots_text(), kJsonContentType);
  });
}

void register_static_routes(httplib::Server& http) {
  http.Get("/.*", [](const httplib::Request& req, httplib::Response& res) {
    const EmbeddedFile* file = find_embedded_file(req.path);
    if (file == nullptr) {
      send_json(res, 404, {{"error", "no such page: " + req.path}});
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_content(reinterpret_cast<const char*>(file->bytes.data()), file->bytes.size(),
                    std::string(file->content_type));
  });
}

}  // namespace legtune::server
