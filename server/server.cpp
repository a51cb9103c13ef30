#include "server.hpp"

#include <random>

#include "http/guarded_server.hpp"
#include "http/http.hpp"
#include "http/request_policy.hpp"
#include "legtune/core/error.hpp"
#include "routes/routes.hpp"

namespace legtune::server {

using nlohmann::json;

namespace {

std::filesystem::path resolved_db(const ServerOptions& o) {
  return o.db.empty() ? default_clinic_db_path() : o.db;
}

std::filesystem::path resolved_export_dir(const ServerOptions& o, const std::filesystem::path& db) {
  if (!o.export_dir.empty()) return o.export_dir;
  return db.has_parent_path() ? db.parent_path() / "exports" : std::filesystem::path("exports");
}

ServerOptions with_token(ServerOptions o) {
  if (o.token.empty() && !is_loopback_host(o.host)) o.token = generate_token();
  return o;
}

ConnectionLimits limits_of(const ServerOptions& o) {
  return {o.max_connections, std::chrono::milliseconds(o.header_deadline_ms),
          std::chrono::milliseconds(o.body_deadline_ms), std::chrono::milliseconds(o.idle_ms)};
}

std::string default_error_text(int status) {
  switch (status) {
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 413:
      return "request body too large";
    case 414:
      return "request URI too long";
    default:
      return "request failed";
  }
}

}  // namespace

bool is_loopback_host(const std::string& host) {
  return is_loopback_address(unbracketed(host));
}

std::string generate_token() {
  std::random_device random;
  std::string token;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) token += hex[random() % 16];
  return token;
}

/// The clinic's notifier: a patient's events go to the patient's topic of the event hub.
class HubNotifier final : public Notifier {
 public:
  explicit HubNotifier(EventHub& hub) : hub_(hub) {}
  void tell(Id patient, const std::string& event, const nlohmann::json& data) override {
    hub_.publish(patient_topic(patient), event, data);
  }

 private:
  EventHub& hub_;
};

struct Server::Impl {
  ServerOptions options;
  ClinicDb db;
  Baseline baseline;
  PatientSessions sessions;
  EventHub hub;
  HubNotifier notifier{hub};
  RequestPolicy policy;
  ApiContext ctx;
  GuardedServer http;

  explicit Impl(ServerOptions o)
      : options(with_token(std::move(o))),
        db(resolved_db(options)),
        sessions(db, baseline, options.max_patient_sessions),
        policy(options.host, options.token),
        ctx{{db, baseline, sessions, notifier, resolved_export_dir(options, db.path())},
            hub,
            options},
        http(limits_of(options), options.max_body_bytes) {
    configure();
  }

  void configure() {
    http.set_keep_alive_max_count(1000);
    // Without it, Nagle and delayed ACKs stall every multi-segment reply by ~40 ms.
    http.set_tcp_nodelay(true);
    http.set_default_headers(RequestPolicy::security_headers());
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      const auto refusal = policy.check(req);
      if (!refusal) return httplib::Server::HandlerResponse::Unhandled;
      send_json(res, refusal->status, {{"error", refusal->error}});
      return httplib::Server::HandlerResponse::Handled;
    });
    // No Access-Control-Allow-* for anyone: a preflight from another origin is refused by the
    // policy above; the service's own page never needs one.
    http.Options(".*", [](const httplib::Request&, httplib::Response& res) {
      res.status = 204;
      res.set_header("Allow", "GET, POST, PUT, DELETE, OPTIONS");
    });
    http.set_error_handler(httplib::Server::HandlerWithResponse(
        [this](const httplib::Request&, httplib::Response& res) {
          if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
          json body{{"error", default_error_text(res.status)}};
          if (res.status == 413) body["limit_bytes"] = options.max_body_bytes;
          send_json(res, res.status, body);
          return httplib::Server::HandlerResponse::Handled;
        }));
    register_service_routes(http, ctx);
    register_patient_routes(http, ctx);
    register_tuning_routes(http, ctx);
    register_export_routes(http, ctx);
    register_virtual_leg_routes(http, ctx);
    register_assessment_routes(http, ctx);
    register_static_routes(http);
  }
};

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Server::~Server() {
  stop();
}

int Server::bind() {
  const auto& o = impl_->options;
  if (o.port == 0) {
    port_ = impl_->http.bind_to_any_port(unbracketed(o.host));
  } else {
    port_ = impl_->http.bind_to_port(unbracketed(o.host), o.port) ? o.port : -1;
  }
  impl_->policy.set_port(port_);
  if (port_ <= 0) {
    throw Error("serve: cannot listen on " + o.host + ":" + std::to_string(o.port) +
                " (address in use or not available)");
  }
  return port_;
}

void Server::start_baseline() {
  Impl& impl = *impl_;
  impl.baseline.start(impl.options.data,
                      [&impl] { impl.hub.publish("status", "status", status_json(impl.ctx)); });
}

void Server::listen() {
  impl_->http.listen_after_bind();
}

int Server::start_in_background() {
  const int port = bind();
  start_baseline();
  thread_ = std::thread([this] { listen(); });
  // This httplib has no wait_until_ready: poll briefly (the socket is bound already, so clients
  // connecting meanwhile are queued, not refused).
  for (int i = 0; i < 500 && !impl_->http.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return port;
}

void Server::stop() {
  if (!impl_) return;
  impl_->hub.close_all();
  impl_->http.stop();
  if (thread_.joinable()) thread_.join();
  impl_->baseline.join();
}

const std::string& Server::token() const {
  return impl_->options.token;
}
const std::filesystem::path& Server::db_path() const {
  return impl_->db.path();
}
const std::filesystem::path& Server::export_dir() const {
  return impl_->ctx.export_dir;
}

std::size_t Server::patient_sessions_in_memory() const {
  return impl_->sessions.size();
}

std::string Server::url() const {
  const std::string host = unbracketed(impl_->options.host);
  const std::string shown = is_wildcard_address(host)             ? "127.0.0.1"
                            : host.find(':') != std::string::npos ? "[" + host + "]"
                                                                  : host;
  std::string url = "http://" + shown + ":" + std::to_string(port_) + "/";
  if (!token().empty()) url += "#token=" + token();
  return url;
}

}  // namespace legtune::server
