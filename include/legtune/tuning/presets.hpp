#pragma once
#include <span>
#include <string_view>

#include "legtune/tuning/profile.hpp"

// Built-in presets: baseline, HIGH and LOW of each parameter, and the paper's case study.

namespace legtune::tuning {

/// HIGH and LOW presets put one parameter at this fraction of its bound (HIGH of [−50, +60] is +48,
/// LOW is −40).
inline constexpr double kPresetFractionOfRange = 0.8;

/// Which end of its parameter's range a calibration preset shows (the paper's HIGH and LOW).
enum class PresetLevel { kNone, kHigh, kLow };
std::string_view to_string(PresetLevel level);  ///< "high", "low" or ""

struct Preset {
  std::string_view name;  ///< e.g. "push-off-high"
  std::string_view description;
  ClinicalParameters parameters;
  AdvancedSettings advanced;
  std::string_view label;          ///< the clinical name, e.g. "Push-off HIGH"
  std::string_view parameter_key;  ///< the parameter a HIGH/LOW preset calibrates ("" for others)
  PresetLevel level = PresetLevel::kNone;
};

/// All built-in presets, baseline first. Built once from the parameters table.
std::span<const Preset> builtin_presets();
/// nullptr when there is no preset of that name.
const Preset* find_preset(std::string_view name);
/// A profile holding the preset (name = preset name, notes = its description).
Profile profile_from_preset(const Preset& preset);

}  // namespace legtune::tuning
