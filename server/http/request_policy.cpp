#include "http/request_policy.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "legtune/core/error.hpp"

namespace legtune::server {

namespace {

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool is_host_character(unsigned char c) {
  return std::isalnum(c) != 0 || c == '-' || c == '.' || c == '_' || c == ':';
}

std::optional<int> parse_port(std::string_view text) {
  int port = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), port);
  if (ec != std::errc() || end != text.data() + text.size() || port < 1 || port > 65535)
    return std::nullopt;
  return port;
}

bool changes_state(const std::string& method) {
  return method != "GET" && method != "HEAD" && method != "OPTIONS";
}

bool has_body(const httplib::Request& req) {
  if (req.get_header_value("Transfer-Encoding").empty()) {
    const std::string length = req.get_header_value("Content-Length");
    return !length.empty() && length != "0";
  }
  return true;
}

bool is_json_media_type(const std::string& content_type) {
  const std::string type = lowercase(content_type.substr(0, content_type.find(';')));
  const auto first = type.find_first_not_of(' ');
  const auto last = type.find_last_not_of(' ');
  return first != std::string::npos && type.substr(first, last - first + 1) == "application/json";
}

bool is_event_stream(const httplib::Request& req) {
  constexpr std::string_view kSuffix = "/events";
  return req.method == "GET" && req.path.size() >= kSuffix.size() &&
         req.path.compare(req.path.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0;
}

}  // namespace

std::optional<Authority> parse_authority(std::string_view text, int default_port) {
  Authority out;
  std::string_view rest;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    out.host = lowercase(text.substr(1, close - 1));
    rest = text.substr(close + 1);
    in6_addr address{};
    if (inet_pton(AF_INET6, out.host.c_str(), &address) != 1) return std::nullopt;
  } else {
    const auto colon = text.find(':');
    if (colon != std::string_view::npos && text.find(':', colon + 1) != std::string_view::npos)
      return std::nullopt;  // an IPv6 literal must be bracketed
    out.host = lowercase(text.substr(0, colon));
    rest = colon == std::string_view::npos ? std::string_view() : text.substr(colon);
    if (std::any_of(out.host.begin(), out.host.end(),
                    [](unsigned char c) { return !is_host_character(c) || c == ':'; }))
      return std::nullopt;
  }
  if (out.host.empty()) return std::nullopt;
  if (rest.empty()) {
    out.port = default_port;
    return out;
  }
  if (rest.front() != ':') return std::nullopt;
  const auto port = parse_port(rest.substr(1));
  if (!port) return std::nullopt;
  out.port = *port;
  return out;
}

bool is_loopback_address(std::string_view host) {
  const std::string name = lowercase(host);
  if (name == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, name.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, name.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;
}

std::string unbracketed(std::string_view host) {
  const bool bracketed = host.size() >= 2 && host.front() == '[' && host.back() == ']';
  return lowercase(bracketed ? host.substr(1, host.size() - 2) : host);
}

bool is_wildcard_address(std::string_view host) {
  const std::string name = unbracketed(host);
  in_addr v4{};
  if (inet_pton(AF_INET, name.c_str(), &v4) == 1) return v4.s_addr == htonl(INADDR_ANY);
  in6_addr v6{};
  return inet_pton(AF_INET6, name.c_str(), &v6) == 1 && IN6_IS_ADDR_UNSPECIFIED(&v6);
}

bool same_secret(std::string_view presented, std::string_view secret) {
  // No early exit, so the time taken does not tell how much of a guess was right.
  unsigned char diff = presented.size() == secret.size() && !secret.empty() ? 0 : 1;
  for (std::size_t i = 0; i < presented.size(); ++i)
    diff |= static_cast<unsigned char>(presented[i] ^ (i < secret.size() ? secret[i] : 0));
  return diff == 0;
}

RequestPolicy::RequestPolicy(std::string bound_host, std::string token)
    : bound_host_(unbracketed(bound_host)),
      token_(std::move(token)),
      wildcard_(is_wildcard_address(bound_host_)) {}

bool RequestPolicy::host_allowed(const Authority& host) const {
  if (host.port != port_) return false;
  if (wildcard_) return true;
  if (host.host == bound_host_) return true;
  return is_loopback_address(bound_host_) && is_loopback_address(host.host);
}

bool RequestPolicy::token_presented(const httplib::Request& req) const {
  if (token_.empty()) return false;
  const std::string header = req.get_header_value("Authorization");
  if (header.rfind("Bearer ", 0) == 0 && same_secret(header.substr(7), token_)) return true;
  // EventSource cannot send headers: event streams (only they) take the token as ?token=.
  return is_event_stream(req) && req.has_param("token") &&
         same_secret(req.get_param_value("token"), token_);
}

std::optional<Refusal> RequestPolicy::check(const httplib::Request& req) const {
  const std::string host_header = req.get_header_value("Host");
  const auto host = parse_authority(host_header, 80);
  if (!host) return Refusal{400, "the Host header is missing or malformed"};
  if (!host_allowed(*host)) {
    return Refusal{403, "Host " + quoted_text(host_header, 100) +
                            " is not this service's address (requests addressed to another "
                            "name are refused)"};
  }
  const bool api = req.path.rfind("/api/", 0) == 0;
  const bool token = token_presented(req);
  if (!token_.empty() && api && !token)
    return Refusal{401, "missing or wrong token: send Authorization: Bearer TOKEN"};
  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    const auto from =
        origin.rfind("http://", 0) == 0 ? parse_authority(origin.substr(7), 80) : std::nullopt;
    if (!from || from->host != host->host || from->port != host->port) {
      return Refusal{403, "Origin " + quoted_text(origin, 100) +
                              " is not this service's own: requests from other pages are refused"};
    }
  } else if (changes_state(req.method) && !token) {
    return Refusal{403,
                   "a request that changes state must carry this service's Origin (as its page "
                   "sends) or Authorization: Bearer TOKEN"};
  }
  if (api && changes_state(req.method) && has_body(req) &&
      !is_json_media_type(req.get_header_value("Content-Type"))) {
    return Refusal{415, "the body must be sent as Content-Type: application/json"};
  }
  return std::nullopt;
}

httplib::Headers RequestPolicy::security_headers() {
  return {{"Content-Security-Policy",
           "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
           "img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; base-uri 'none'; "
           "form-action 'self'; frame-ancestors 'none'"},
          {"X-Frame-Options", "DENY"},
          {"X-Content-Type-Options", "nosniff"},
          {"Referrer-Policy", "no-referrer"},
          {"Cross-Origin-Resource-Policy", "same-origin"}};
}

}  // namespace legtune::server
