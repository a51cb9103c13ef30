#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "legtune/data/dataset.hpp"

namespace legtune::data {

/// What `legtune data info` prints: source (and whether synthetic), subjects with masses, tasks
/// with strides per subject, missing channels and loader notes.
nlohmann::json dataset_summary_json(const Dataset& data);
std::string dataset_summary_text(const Dataset& data);

}  // namespace legtune::data
