#include "legtune/tuning/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "legtune/core/error.hpp"

namespace legtune::tuning {

ModelActivity parameter_activity(const ParameterInfo& info) {
  for (const fit::ModelPiece piece : fit::kModelPieces)
    if (info.dirties.contains(piece) && fit::piece_activity(piece) == ModelActivity::kSitStand)
      return ModelActivity::kSitStand;
  return ModelActivity::kWalking;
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

const ParameterInfo* linked_parameter(const ParameterInfo& info) {
  return info.linked_to ? &parameter_info(*info.linked_to) : nullptr;
}

std::span<const ParameterLink> parameter_links() {
  static const std::vector<ParameterLink> links = [] {
    std::vector<ParameterLink> out;
    for (const auto& info : kParameters)
      if (const ParameterInfo* leader = linked_parameter(info)) out.push_back({info, *leader});
    return out;
  }();
  return links;
}

namespace {

/// A linked parameter more than kMaxSitStandSeparationPct from its leader, as the Violation the
/// interface can show: the follower's value and the interval around the leader it must lie in.
std::optional<Violation> find_separation_violation(const ParameterInfo& follower,
                                                   const ParameterInfo& leader,
                                                   const ClinicalParameters& parameters) {
  const double lead = value_of(parameters, leader), value = value_of(parameters, follower);
  const double separation = std::abs(lead - value);
  if (separation <= kMaxSitStandSeparationPct) return std::nullopt;
  const std::string f(follower.key), l(leader.key);
  return Violation{f,
                   f + " = " + format_number(value) + " is " + format_number(separation) +
                       " points from " + l + " = " + format_number(lead) + ": |" + l + " - " + f +
                       "| must be at most " + format_number(kMaxSitStandSeparationPct),
                   true,
                   value,
                   std::max(follower.lower, lead - kMaxSitStandSeparationPct),
                   std::min(follower.upper, lead + kMaxSitStandSeparationPct)};
}

}  // namespace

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
  for (const auto& [follower, leader] : parameter_links())
    if (auto violation = find_separation_violation(follower, leader, parameters)) return violation;
  return std::nullopt;
}

void validate(const ClinicalParameters& parameters, std::string_view where) {
  if (auto violation = find_violation(parameters))
    throw ViolationError(where, std::move(*violation));
}

}  // namespace legtune::tuning
