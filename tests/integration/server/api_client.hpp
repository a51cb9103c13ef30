#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "http/http.hpp"
#include "server.hpp"

// A real server on an ephemeral loopback port (in-process, its own thread) with its records and
// exports in a temporary directory, and a JSON client for it.

namespace legtune::test {

using nlohmann::json;
using Id = long long;

struct Reply {
  int status = 0;
  json body;
};

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("legtune-server-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Sends what the service's own page sends: its Origin, and the token when one is in force.
class Client {
 public:
  Client(int port, std::string token = "")
      : http_("127.0.0.1", port),
        token_(std::move(token)),
        origin_("http://127.0.0.1:" + std::to_string(port)) {
    http_.set_read_timeout(30, 0);
    http_.set_connection_timeout(5, 0);
  }
  Reply get(const std::string& path) { return reply(http_.Get(path.c_str(), headers())); }
  Reply post(const std::string& path, const json& body) { return post_text(path, body.dump()); }
  Reply post_text(const std::string& path, const std::string& text) {
    return reply(http_.Post(path.c_str(), headers(), text, "application/json"));
  }
  Reply patch(const std::string& path, const json& body) {
    return reply(http_.Patch(path.c_str(), headers(), body.dump(), "application/json"));
  }
  httplib::Client& raw() { return http_; }

 private:
  httplib::Headers headers() const {
    httplib::Headers h{{"Origin", origin_}};
    if (!token_.empty()) h.emplace("Authorization", "Bearer " + token_);
    return h;
  }
  static Reply reply(const httplib::Result& r) {
    if (!r) return {-1, json{{"error", httplib::to_string(r.error())}}};
    Reply out{r->status, json()};
    if (!r->body.empty()) out.body = json::parse(r->body, nullptr, false);
    return out;
  }
  httplib::Client http_;
  std::string token_;
  std::string origin_;
};

/// A running server; waits (bounded) until the baseline is ready unless told not to.
class RunningServer {
 public:
  explicit RunningServer(server::ServerOptions options, bool wait_ready = true) {
    options.port = 0;
    options.host = options.host.empty() ? "127.0.0.1" : options.host;
    server_ = std::make_unique<server::Server>(options);
    port_ = server_->start_in_background();
    if (wait_ready) wait_until_ready();
  }
  ~RunningServer() { server_->stop(); }
  int port() const { return port_; }
  server::Server& server() { return *server_; }
  Client client() const { return Client(port_, server_->token()); }

  void wait_until_ready() {
    Client c = client();
    for (int i = 0; i < 1200; ++i) {  // at most 120 s on a loaded machine
      const Reply r = c.get("/api/status");
      if (r.status == 200 && r.body["state"] != "loading" && r.body["state"] != "fitting") {
        ASSERT_EQ(r.body["state"], "ready") << r.body.dump();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    FAIL() << "the baseline was not ready within 120 s";
  }

 private:
  std::unique_ptr<server::Server> server_;
  int port_ = 0;
};

inline server::ServerOptions options_in(const std::filesystem::path& dir) {
  server::ServerOptions o;
  o.db = dir / "clinic.db";
  o.export_dir = dir / "exports";
  return o;
}

}  // namespace legtune::test
