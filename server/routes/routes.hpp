#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "clinic/clinic.hpp"
#include "clinic/clinic_error.hpp"
#include "http/event_hub.hpp"
#include "http/http.hpp"
#include "legtune/tuning/profile.hpp"
#include "server.hpp"

// What the route handlers share, and the registration of each group of routes (one file each).
// A handler reads its request (http/request_json), calls the clinic's services (clinic/) and
// writes the answer's JSON; it holds no commit, revert, export or trial logic of its own.

namespace legtune::server {

/// The clinic the services work on, and the server's options.
struct ApiContext : Clinic {
  EventHub& hub;  ///< the event streams (the clinic's notifier publishes on it too)
  const ServerOptions& options;
};

/// A handler that returns the response body; it may set res.status (default 200). An HttpError
/// or a clinic ClinicError (mapped by http_error_of) becomes its status and body; any other
/// exception a 500 with its message.
using JsonHandler = std::function<nlohmann::json(const httplib::Request&, httplib::Response&)>;
void get_json(httplib::Server& http, const std::string& pattern, JsonHandler handler);
void post_json(httplib::Server& http, const std::string& pattern, JsonHandler handler);
void patch_json(httplib::Server& http, const std::string& pattern, JsonHandler handler);
void send_json(httplib::Response& res, int status, const nlohmann::json& body);
/// The API's error for a clinic refusal (routes/clinic_error.hpp's one mapping), sent.
void send_clinic_error(httplib::Response& res, const ClinicError& refusal);

/// With the charset parameter on purpose: cpp-httplib 0.11 compresses every `text/*` and exact
/// `application/json` response on the fly, with brotli at its slowest quality when the browser
/// accepts it (0.4 s per 44 KB preview on a loaded 2-core machine, against 0.03 s uncompressed);
/// on a loopback connection that only delays the live preview. Its test matches the type exactly.
inline constexpr const char* kJsonContentType = "application/json; charset=utf-8";

/// The integer of a path pattern's capture group (1-based); 404 naming `field` when it is not
/// one.
long long path_integer(const httplib::Request& req, int group, std::string_view field);
/// The patient of capture group 1, or 404.
PatientRecord require_patient(ApiContext& ctx, const httplib::Request& req);

/// The patient's exports, oldest first (a trial's checksum withheld: clinic/blinding.hpp).
nlohmann::json exports_json(ApiContext& ctx, Id patient);

/// Every assessment of the patient, hidden until revealed (with the summary once revealed).
nlohmann::json assessments_json(ApiContext& ctx, Id patient);

/// Streams the events of `topic` to the client as Server-Sent Events, starting with `first`.
void stream_events(ApiContext& ctx, httplib::Response& res, const std::string& topic,
                   std::string first);

/// The patient's last generated model and the baseline on the virtual leg (virtual_leg.cpp):
/// both reports, the clinical sentences, the level swing curves. Takes the patient's lock.
nlohmann::json virtual_leg_json(ApiContext& ctx, const PatientRecord& patient, bool all_tasks);

/// The /api/status object.
nlohmann::json status_json(const ApiContext& ctx);

void register_service_routes(httplib::Server& http, ApiContext& ctx);
void register_static_routes(httplib::Server& http);
void register_patient_routes(httplib::Server& http, ApiContext& ctx);
void register_tuning_routes(httplib::Server& http, ApiContext& ctx);
void register_export_routes(httplib::Server& http, ApiContext& ctx);
void register_assessment_routes(httplib::Server& http, ApiContext& ctx);
void register_virtual_leg_routes(httplib::Server& http, ApiContext& ctx);

}  // namespace legtune::server
