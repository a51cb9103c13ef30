#pragma once
#include <atomic>
#include <chrono>
#include <cstddef>

#include "http/http.hpp"

// cpp-httplib's server with limits no client can wear out (docs/safety.md, H12):
// - a thread per connection, grown on demand up to a cap, instead of a fixed pool where every
//   open event stream or slow client held one of 48 threads until the service stopped answering;
// - at most `max_connections` open at once: the next one gets a 503 naming the limit and is closed;
// - a deadline on each request's header (slowloris: one byte a second resets a per-read timeout
//   forever, never a whole-request one) and on its body; an idle keep-alive connection is closed;
// - the bytes of a body counted as read, chunked or not, inflated or not (read_body_bounded).

namespace legtune::server {

struct ConnectionLimits {
  std::size_t max_connections = 256;
  std::chrono::milliseconds header_deadline{
      10000};                                      ///< request line and headers, from the 1st byte
  std::chrono::milliseconds body_deadline{30000};  ///< the body, after the headers
  std::chrono::milliseconds idle_timeout{5000};    ///< a keep-alive connection between requests
};

class GuardedServer : public httplib::Server {
 public:
  GuardedServer(ConnectionLimits limits, std::size_t max_body_bytes);
  std::size_t max_body_bytes() const { return max_body_bytes_; }
  std::size_t open_connections() const { return open_.load(); }
  const ConnectionLimits& limits() const { return limits_; }

 private:
  bool process_and_close_socket(socket_t sock) override;
  void serve_connection(socket_t sock);

  ConnectionLimits limits_;
  std::size_t max_body_bytes_;
  std::atomic<std::size_t> open_{0};
};

/// What read_body_bounded found.
enum class BodyRead { kComplete, kTooLarge, kBroken };

/// Reads a request body through `reader` into `body`, stopping (and so never buffering more) once
/// more than `max_bytes` arrive, counted after any Content-Encoding is inflated.
BodyRead read_body_bounded(const httplib::ContentReader& reader, std::size_t max_bytes,
                           std::string& body);

}  // namespace legtune::server
