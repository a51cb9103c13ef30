#include "http/http_error.hpp"

namespace legtune::server {

using nlohmann::json;

void throw_bad_request(std::string_view field, const std::string& message) {
  throw HttpError(400, {{"error", message}, {"field", field}});
}

void throw_not_found(std::string_view field, const std::string& message) {
  json body{{"error", message}};
  if (!field.empty()) body["field"] = field;
  throw HttpError(404, body);
}

void throw_conflict(json body) {
  throw HttpError(409, std::move(body));
}

void throw_out_of_range(std::string_view field, double value, double lower, double upper,
                        const std::string& message) {
  throw HttpError(
      422,
      {{"error", message}, {"field", field}, {"value", value}, {"lower", lower}, {"upper", upper}});
}

void throw_violation(const Violation& v, std::string_view prefix) {
  const std::string field = std::string(prefix) + v.field;
  if (!v.bounded) throw_bad_request(field, v.message);
  throw_out_of_range(field, v.value, v.lower, v.upper, v.message);
}

void throw_unavailable(std::string_view state, double progress, const std::string& message) {
  throw HttpError(503, {{"error", message}, {"state", state}, {"progress", progress}});
}

}  // namespace legtune::server
