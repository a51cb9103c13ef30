#include "legtune/tuning/profile.hpp"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "legtune/core/error.hpp"

namespace legtune::tuning {

namespace {

const ParameterInfo& known_parameter(std::string_view key) {
  const ParameterInfo* info = find_parameter(key);
  if (info == nullptr) {
    throw Error("unknown parameter key '" + std::string(key) +
                "' (known: " + std::string(parameter_keys_text()) + ")");
  }
  return *info;
}

/// The split rule's link: with split off, every linked parameter takes its leader's value.
/// Whether a value changed.
bool link_parameters(Profile& profile) {
  bool changed = false;
  for (const auto& [follower, leader] : parameter_links()) {
    double& value = value_of(profile.parameters, follower);
    changed = changed || value != value_of(profile.parameters, leader);
    value = value_of(profile.parameters, leader);
  }
  return changed;
}

/// "<follower> = v differs from <leader> = w while split_sit_stand is off", the start of both
/// refusals of an unlinked value.
std::string differs_text(const ParameterInfo& follower, const ParameterInfo& leader,
                         const ClinicalParameters& p) {
  return std::string(follower.key) + " = " + format_number(value_of(p, follower)) +
         " differs from " + std::string(leader.key) + " = " + format_number(value_of(p, leader)) +
         " while split_sit_stand is off";
}

}  // namespace

std::optional<Violation> find_violation(const Profile& profile) {
  if (auto violation = find_violation(profile.parameters)) return violation;
  if (profile.advanced.split_sit_stand) return std::nullopt;
  const auto& p = profile.parameters;
  for (const auto& [follower, leader] : parameter_links()) {
    if (value_of(p, follower) == value_of(p, leader)) continue;
    return Violation{
        std::string(follower.key),
        differs_text(follower, leader, p) + " (it must then equal " + std::string(leader.key) + ")",
        true,
        value_of(p, follower),
        value_of(p, leader),
        value_of(p, leader)};
  }
  return std::nullopt;
}

void validate(const Profile& profile, std::string_view where) {
  if (auto violation = find_violation(profile)) throw ViolationError(where, std::move(*violation));
  if (auto bad = find_text_violation(profile)) throw ViolationError(where, std::move(*bad));
}

std::variant<Profile, Violation> apply_changes(const Profile& profile,
                                               const ParameterChanges& changes,
                                               std::optional<bool> split) {
  Profile p = profile;
  if (split) set_split_sit_stand(p, *split);
  std::array<bool, kParameters.size()> sent{};
  for (const auto& [key, value] : changes) {
    const ParameterInfo* info = find_parameter(key);
    if (info == nullptr) return unknown_parameter(key, key);
    value_of(p.parameters, *info) = snap_to_step(*info, value);
    sent[static_cast<std::size_t>(info->id)] = true;
  }
  // A leader sent alone carries its followers along; a follower sent too is checked as sent.
  for (const auto& [follower, leader] : parameter_links()) {
    if (!p.advanced.split_sit_stand && sent[static_cast<std::size_t>(leader.id)] &&
        !sent[static_cast<std::size_t>(follower.id)])
      value_of(p.parameters, follower) = value_of(p.parameters, leader);
  }
  if (auto violation = find_violation(p)) return std::move(*violation);
  return p;
}

std::optional<Violation> find_text_violation(const Profile& profile) {
  if (auto bad = legtune::find_text_violation(kProfileNameRule, profile.name)) return bad;
  return legtune::find_text_violation(kProfileNotesRule, profile.notes);
}

SetEffect set_value(Profile& profile, std::string_view key, double entered) {
  const ParameterInfo& info = known_parameter(key);
  if (!std::isfinite(entered) || entered < info.lower || entered > info.upper)
    throw_out_of_bounds("set", info.key, entered, info.lower, info.upper);
  const double value = snap_to_step(info, entered);
  if (profile.advanced.split_sit_stand) {
    value_of(profile.parameters, info) = value;
    return SetEffect::kSet;
  }
  if (const ParameterInfo* leader = linked_parameter(info)) {
    ClinicalParameters wanted = profile.parameters;
    value_of(wanted, info) = value;
    if (value != value_of(wanted, *leader))
      throw Error("set: " + differs_text(info, *leader, wanted) + ": set split_sit_stand=on first");
  }
  value_of(profile.parameters, info) = value;
  return link_parameters(profile) ? SetEffect::kSetAndLinked : SetEffect::kSet;
}

SetEffect set_split_sit_stand(Profile& profile, bool split) {
  profile.advanced.split_sit_stand = split;
  if (split) return SetEffect::kSet;
  return link_parameters(profile) ? SetEffect::kSetAndLinked : SetEffect::kSet;
}

}  // namespace legtune::tuning
