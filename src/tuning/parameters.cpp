#include "legtune/tuning/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "legtune/core/error.hpp"

namespace legtune::tuning {

std::string_view parameter_group(const ParameterInfo& info) {
  for (const fit::ModelPiece piece : fit::kModelPieces)
    if (info.dirties.contains(piece) && fit::is_sit_stand_piece(piece)) return "sit_stand";
  return "walking";
}

const ParameterInfo& parameter_info(ParameterId id) {
  for (const auto& info : kParameters)
    if (info.id == id) return info;
  throw Error("parameter_info: unknown parameter id");  // unreachable for a valid enum value
}

double snap_to_step(const ParameterInfo& info, double value) {
  if (!std::isfinite(value) || value < info.lower || value > info.upper) return value;
  return std::round(value / info.step) * info.step;
}

const ParameterInfo* find_parameter(std::string_view key) {
  for (const auto& info : kParameters)
    if (info.key == key) return &info;
  return nullptr;
}

std::string_view parameter_keys_text() {
  static const std::string text = [] {
    std::string s;
    for (const auto& info : kParameters) s += (s.empty() ? "" : ", ") + std::string(info.key);
    return s;
  }();
  return text;
}

Violation unknown_parameter(std::string_view field, std::string_view key) {
  return Violation{std::string(field), "unknown parameter " + std::string(key) +
                                           " (known: " + std::string(parameter_keys_text()) + ")"};
}

std::optional<Violation> find_violation(const ClinicalParameters& parameters) {
  for (const auto& info : kParameters) {
    const double v = value_of(parameters, info);
    if (!std::isfinite(v) || v < info.lower || v > info.upper)
      return out_of_bounds(info.key, v, info.lower, info.upper);
  }
  const double sit = parameters.sit_to_stand_pct, stand = parameters.stand_to_sit_pct;
  const double separation = std::abs(sit - stand);
  if (separation > kMaxSitStandSeparationPct) {
    const auto& info = parameter_info(ParameterId::kStandToSit);
    return Violation{std::string(info.key),
                     "stand_to_sit_pct = " + format_number(stand) + " is " +
                         format_number(separation) +
                         " points from sit_to_stand_pct = " + format_number(sit) +
                         ": |sit_to_stand_pct - stand_to_sit_pct| must be at most " +
                         format_number(kMaxSitStandSeparationPct),
                     true,
                     stand,
                     std::max(info.lower, sit - kMaxSitStandSeparationPct),
                     std::min(info.upper, sit + kMaxSitStandSeparationPct)};
  }
  return std::nullopt;
}

void validate(const ClinicalParameters& parameters, std::string_view where) {
  if (auto violation = find_violation(parameters))
    throw ViolationError(where, std::move(*violation));
}

}  // namespace legtune::tuning
