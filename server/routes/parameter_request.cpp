#include "routes/parameter_request.hpp"

#include "http/http_error.hpp"
#include "http/request_json.hpp"

namespace legtune::server {

using nlohmann::json;

tuning::Profile candidate_profile(const tuning::Profile& current, const json& body) {
  tuning::ParameterChanges changes;
  const auto it = body.find("parameters");
  if (it != body.end() && !it->is_null()) {
    if (!it->is_object()) throw_bad_request("parameters", "parameters must be an object");
    for (const auto& [key, value] : it->items())
      changes.emplace_back(key, *number_field(*it, key, true, "parameters."));
  }
  auto candidate = tuning::apply_changes(current, changes, bool_field(body, "split_sit_stand"));
  if (const auto* violation = std::get_if<Violation>(&candidate))
    throw_violation(*violation, "parameters.");
  return std::get<tuning::Profile>(std::move(candidate));
}

}  // namespace legtune::server
