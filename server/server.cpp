#include "server.hpp"

#include "http.hpp"

#include <random>

#include "legtune/core/error.hpp"
#include "routes.hpp"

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

/// Compares without an early exit, so the time taken does not tell how much of a guess was right.
bool same_secret(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  return diff == 0;
}

bool is_event_stream(const std::string& path) {
  return path.size() >= 7 && path.compare(path.size() - 7, 7, "/events") == 0;
}

bool authorized(const httplib::Request& req, const std::string& token) {
  const std::string header = req.get_header_value("Authorization");
  if (header.rfind("Bearer ", 0) == 0 && same_secret(header.substr(7), token)) return true;
  // EventSource cannot send headers: event streams take the token as a query parameter.
  return is_event_stream(req.path) && req.has_param("token") &&
         same_secret(req.get_param_value("token"), token);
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
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string generate_token() {
  std::random_device random;
  std::string token;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) token += hex[random() % 16];
  return token;
}

struct Server::Impl {
  ServerOptions options;
  ClinicDb db;
  Baseline baseline;
  PatientSessions sessions;
  EventHub hub;
  ApiContext ctx;
  httplib::Server http;

  explicit Impl(ServerOptions o)
      : options(with_token(std::move(o))),
        db(resolved_db(options)),
        sessions(db, baseline),
        ctx{options, db, baseline, sessions, hub, resolved_export_dir(options, db.path())} {
    configure();
  }

  void configure() {
    const int threads = options.threads;
    http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    http.set_payload_max_length(options.max_body_bytes);
    http.set_keep_alive_max_count(1000);
    // Without it, Nagle and delayed ACKs stall every multi-segment reply by ~40 ms.
    http.set_tcp_nodelay(true);
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (options.token.empty() || req.path.rfind("/api/", 0) != 0 ||
          authorized(req, options.token)) {
        return httplib::Server::HandlerResponse::Unhandled;
      }
      send_json(res, 401, {{"error", "missing or wrong token: send Authorization: Bearer TOKEN"}});
      return httplib::Server::HandlerResponse::Handled;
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
    port_ = impl_->http.bind_to_any_port(o.host);
  } else {
    port_ = impl_->http.bind_to_port(o.host, o.port) ? o.port : -1;
  }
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

std::string Server::url() const {
  const std::string& host = impl_->options.host;
  const std::string shown = host == "0.0.0.0" || host == "::" ? "127.0.0.1" : host;
  std::string url = "http://" + shown + ":" + std::to_string(port_) + "/";
  if (!token().empty()) url += "#token=" + token();
  return url;
}

}  // namespace legtune::server
