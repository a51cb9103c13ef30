#pragma once
#include <nlohmann/json.hpp>

#include "legtune/tuning/profile.hpp"

// Reading a request's parameters into a profile (generate, preview, saving a profile).

namespace legtune::server {

/// A new candidate profile: `current` with the request's "parameters" and "split_sit_stand"
/// applied by tuning::apply_changes, the library's rules (400 for non-numbers and unknown keys,
/// 422 for any rule broken, each naming the field): this adapter only reads the body and maps the
/// Violation.
tuning::Profile candidate_profile(const tuning::Profile& current, const nlohmann::json& body);

}  // namespace legtune::server
