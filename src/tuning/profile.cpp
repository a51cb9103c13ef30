#include "legtune/tuning/profile.hpp"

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

/// The split rule's link: with split off, stand_to_sit_pct follows sit_to_stand_pct.
void link_stand_to_sit(Profile& profile) {
  profile.parameters.stand_to_sit_pct = profile.parameters.sit_to_stand_pct;
}

}  // namespace

std::optional<Violation> find_violation(const Profile& profile) {
  if (auto violation = find_violation(profile.parameters)) return violation;
  const auto& p = profile.parameters;
  if (!profile.advanced.split_sit_stand && p.stand_to_sit_pct != p.sit_to_stand_pct) {
    return Violation{std::string(parameter_info(ParameterId::kStandToSit).key),
                     "stand_to_sit_pct = " + format_number(p.stand_to_sit_pct) +
                         " differs from sit_to_stand_pct = " + format_number(p.sit_to_stand_pct) +
                         " while split_sit_stand is off (it must then equal sit_to_stand_pct)",
                     true,
                     p.stand_to_sit_pct,
                     p.sit_to_stand_pct,
                     p.sit_to_stand_pct};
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
  bool sit = false, stand = false;
  for (const auto& [key, value] : changes) {
    const ParameterInfo* info = find_parameter(key);
    if (info == nullptr) return unknown_parameter(key, key);
    value_of(p.parameters, *info) = snap_to_step(*info, value);
    sit = sit || info->id == ParameterId::kSitToStand;
    stand = stand || info->id == ParameterId::kStandToSit;
  }
  if (sit && !stand && !p.advanced.split_sit_stand) link_stand_to_sit(p);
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
  auto& p = profile.parameters;
  if (!profile.advanced.split_sit_stand) {
    if (info.id == ParameterId::kStandToSit && value != p.sit_to_stand_pct) {
      throw Error("set: stand_to_sit_pct = " + format_number(value) +
                  " differs from sit_to_stand_pct = " + format_number(p.sit_to_stand_pct) +
                  " while split_sit_stand is off: set split_sit_stand=on first");
    }
    if (info.id == ParameterId::kSitToStand) {
      const bool changes_other = p.stand_to_sit_pct != value;
      p.sit_to_stand_pct = value;
      link_stand_to_sit(profile);
      return changes_other ? SetEffect::kSetAndLinked : SetEffect::kSet;
    }
  }
  value_of(p, info) = value;
  return SetEffect::kSet;
}

SetEffect set_split_sit_stand(Profile& profile, bool split) {
  profile.advanced.split_sit_stand = split;
  auto& p = profile.parameters;
  if (split || p.stand_to_sit_pct == p.sit_to_stand_pct) return SetEffect::kSet;
  link_stand_to_sit(profile);
  return SetEffect::kSetAndLinked;
}

}  // namespace legtune::tuning
