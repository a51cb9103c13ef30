#pragma once
#include <optional>
#include <string>
#include <string_view>

#include "http/http.hpp"

// Who may ask the service to do what, decided before a request reaches a route (docs/safety.md,
// "Threat model"). Any web page open in the clinician's browser can send requests to a loopback
// port, and a name of the attacker's can be made to resolve to 127.0.0.1 (DNS rebinding), so:
// - Host must name the service itself: the bound address or a loopback name, with the bound port
//   (any host when bound to a wildcard address, where the token is always in force);
// - an Origin, when sent, must be the service's own (the origin the request was addressed to);
// - a request that changes state must carry the bearer token or that Origin (browsers send it on
//   every POST/PUT/DELETE), and a body must be declared JSON (a cross-origin JSON request needs a
//   CORS preflight, which is refused);
// - with a token in force every /api request carries it (the header, or ?token= on an event
// stream). No CORS access is granted to any other origin: OPTIONS answers without
// Access-Control-Allow-*.

namespace legtune::server {

struct Authority {
  std::string host;  ///< without brackets for IPv6 literals
  int port = 0;
};

/// "host[:port]" or "[v6]:port" (the Host header's form); nullopt when malformed. `default_port`
/// when no port is written.
std::optional<Authority> parse_authority(std::string_view text, int default_port);

/// An address literal in 127.0.0.0/8, ::1 or ::ffff:127.0.0.0/104, or the name "localhost"
/// (RFC 6761 reserves it for loopback). Decided by parsing the address, never by a name's prefix.
bool is_loopback_address(std::string_view host);

/// The unspecified address, 0.0.0.0 or :: in any of its spellings ([::], ::0, 0:0:0:0:0:0:0:0),
/// bracketed or not: a service bound to it listens on every interface, so it is never loopback
/// (a token is in force) and any Host naming its port is its own. Decided by parsing the address.
bool is_wildcard_address(std::string_view host);

/// `host` without the brackets of an IPv6 literal ("[::1]" → "::1"), lower-cased.
std::string unbracketed(std::string_view host);

/// Constant-time comparison of a presented token with the real one (false for an empty one).
bool same_secret(std::string_view presented, std::string_view secret);

struct Refusal {
  int status;
  std::string error;
};

class RequestPolicy {
 public:
  /// `bound_host` as given to --host, `token` empty when none is in force.
  RequestPolicy(std::string bound_host, std::string token);
  void set_port(int port) { port_ = port; }

  /// nullopt when the request may proceed; else the answer to send.
  std::optional<Refusal> check(const httplib::Request& req) const;
  /// The security headers of every answer (CSP with frame-ancestors, nosniff, no referrer).
  static httplib::Headers security_headers();

 private:
  bool host_allowed(const Authority& host) const;
  bool token_presented(const httplib::Request& req) const;

  std::string bound_host_;
  std::string token_;
  bool wildcard_;
  int port_ = 0;
};

}  // namespace legtune::server
