#include <charconv>

#include "http/guarded_server.hpp"
#include "http/http_error.hpp"
#include "routes/clinic_error.hpp"
#include "routes/routes.hpp"

namespace legtune::server {

using nlohmann::json;

namespace {

void run(const JsonHandler& handler, const httplib::Request& req, httplib::Response& res) {
  try {
    res.status = 200;
    const json body = handler(req, res);
    send_json(res, res.status, body);
  } catch (const HttpError& e) {
    send_json(res, e.status, e.body);
  } catch (const ClinicError& r) {
    send_clinic_error(res, r);
  } catch (const std::exception& e) {
    send_json(res, 500, {{"error", e.what()}});
  }
}

}  // namespace

void send_clinic_error(httplib::Response& res, const ClinicError& refusal) {
  const HttpError e = http_error_of(refusal);
  send_json(res, e.status, e.body);
}

namespace {

httplib::Server::Handler wrap(JsonHandler handler) {
  return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    run(handler, req, res);
  };
}

/// Reads the body itself (cpp-httplib's own reading limits only a declared Content-Length: a
/// chunked body was read whole, and a compressed one limited before it was inflated), then runs
/// the handler on a request holding it.
httplib::Server::HandlerWithContentReader wrap_with_body(JsonHandler handler,
                                                         std::size_t max_bytes) {
  return
      [handler = std::move(handler), max_bytes](const httplib::Request& req, httplib::Response& res,
                                                const httplib::ContentReader& reader) {
        std::string body;
        const BodyRead read = read_body_bounded(reader, max_bytes, body);
        if (read != BodyRead::kComplete) {
          // The rest of the body is unread: the connection cannot carry another request.
          res.set_header("Connection", "close");
          if (read == BodyRead::kTooLarge || res.status == 413) {
            send_json(res, 413, {{"error", "request body too large"}, {"limit_bytes", max_bytes}});
          } else {
            send_json(res, 400,
                      {{"error",
                        "the request body could not be read (malformed chunks, "
                        "compression or a connection that stalled)"}});
          }
          return;
        }
        httplib::Request with_body = req;  // its matches point into req.path, which outlives it
        with_body.body = std::move(body);
        run(handler, with_body, res);
      };
}

}  // namespace

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), kJsonContentType);
}

void get_json(httplib::Server& http, const std::string& pattern, JsonHandler handler) {
  http.Get(pattern, wrap(std::move(handler)));
}

namespace {

std::size_t body_limit(const httplib::Server& http) {
  const auto* guarded = dynamic_cast<const GuardedServer*>(&http);
  return guarded != nullptr ? guarded->max_body_bytes() : ServerOptions{}.max_body_bytes;
}

}  // namespace

void post_json(httplib::Server& http, const std::string& pattern, JsonHandler handler) {
  http.Post(pattern, wrap_with_body(std::move(handler), body_limit(http)));
}

void patch_json(httplib::Server& http, const std::string& pattern, JsonHandler handler) {
  http.Patch(pattern, wrap_with_body(std::move(handler), body_limit(http)));
}

long long path_integer(const httplib::Request& req, int group, std::string_view field) {
  const std::string text = req.matches[group].str();
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size())
    throw_not_found(field, std::string(field) + " '" + text + "' is not an id");
  return value;
}

PatientRecord require_patient(ApiContext& ctx, const httplib::Request& req) {
  const long long id = path_integer(req, 1, "patient_id");
  auto patient = ctx.db.patient(id);
  if (!patient) throw_not_found("patient_id", "no patient " + std::to_string(id));
  return *patient;
}

void stream_events(ApiContext& ctx, httplib::Response& res, const std::string& topic,
                   std::string first) {
  auto subscriber = ctx.hub.try_subscribe(topic, ctx.options.max_event_streams);
  if (!subscriber) {
    res.set_header("Retry-After", "5");
    send_json(res, 503,
              {{"error", "too many event streams open (limit " +
                             std::to_string(ctx.options.max_event_streams) +
                             "): close other tabs of the page"},
               {"limit", ctx.options.max_event_streams}});
    return;
  }
  auto pending = std::make_shared<std::string>(std::move(first));
  res.set_header("Cache-Control", "no-cache");
  res.set_chunked_content_provider(
      "text/event-stream",
      [subscriber, pending](std::size_t, httplib::DataSink& sink) {
        if (!pending->empty()) {
          const bool ok = sink.write(pending->data(), pending->size());
          pending->clear();
          return ok;
        }
        const auto next = subscriber->next(std::chrono::seconds(15));
        if (!next) {  // the server is stopping
          sink.done();
          return true;
        }
        // A comment line keeps the connection open and notices a client that left.
        const std::string text = next->empty() ? std::string(": keep-alive\n\n") : *next;
        return sink.write(text.data(), text.size());
      },
      [&hub = ctx.hub, subscriber](bool) { hub.unsubscribe(subscriber); });
}

}  // namespace legtune::server
