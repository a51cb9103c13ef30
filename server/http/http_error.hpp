#pragma once
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "legtune/core/error.hpp"

// An API error: the status and the JSON body the client receives (docs/api.md, "Errors"). Route
// handlers throw it; the server's dispatch turns it into the response.

namespace legtune::server {

struct HttpError : std::exception {
  int status;
  nlohmann::json body;
  HttpError(int status_code, nlohmann::json error_body)
      : status(status_code), body(std::move(error_body)) {}
  const char* what() const noexcept override { return "HTTP error"; }
};

/// 400 {"error","field"}.
[[noreturn]] void throw_bad_request(std::string_view field, const std::string& message);
/// 404 {"error"} (+ "field" when not empty).
[[noreturn]] void throw_not_found(std::string_view field, const std::string& message);
/// 409 with the given body (must hold "error").
[[noreturn]] void throw_conflict(nlohmann::json body);
/// 422 {"error","field","value","lower","upper"}.
[[noreturn]] void throw_out_of_range(std::string_view field, double value, double lower,
                                     double upper, const std::string& message);
/// A rule's violation found by the library: 422 with its bounds when it is bounded, else 400;
/// `prefix` is prepended to its field to name the request field (e.g. "parameters.").
[[noreturn]] void throw_violation(const Violation& violation, std::string_view prefix = "");
/// 503 {"error","state","progress"}.
[[noreturn]] void throw_unavailable(std::string_view state, double progress,
                                    const std::string& message);

}  // namespace legtune::server
