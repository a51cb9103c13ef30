#include "legtune/tuning/presets.hpp"

#include <string>
#include <vector>

namespace legtune::tuning {

namespace {

// Names and descriptions need stable storage: Preset holds string_views into these strings. The
// vectors are reserved up front and only ever moved as a whole (which keeps their buffers), so
// the views stay valid.
struct PresetTable {
  std::vector<std::string> names;
  std::vector<std::string> descriptions;
  std::vector<std::string> labels;
  std::vector<Preset> presets;
};

PresetTable build_presets() {
  PresetTable t;
  constexpr std::size_t kCount = 2 * kParameters.size() + 2;
  t.names.reserve(kCount);
  t.descriptions.reserve(kCount);
  t.labels.reserve(kCount);
  auto add = [&t](std::string name, std::string description, std::string label,
                  ClinicalParameters values, std::string_view key = {},
                  PresetLevel level = PresetLevel::kNone) {
    t.names.push_back(std::move(name));
    t.descriptions.push_back(std::move(description));
    t.labels.push_back(std::move(label));
    // Sit-stand values that differ need the two directions split (profile.hpp's rule).
    const AdvancedSettings advanced{.split_sit_stand =
                                        values.sit_to_stand_pct != values.stand_to_sit_pct};
    t.presets.push_back(
        {t.names.back(), t.descriptions.back(), values, advanced, t.labels.back(), key, level});
  };
  add("baseline", "all parameters zero: the untuned, normative controller", "Baseline", {});
  for (const auto& info : kParameters) {
    for (const bool high : {true, false}) {
      ClinicalParameters values;
      const double bound = high ? info.upper : info.lower;
      value_of(values, info) = kPresetFractionOfRange * bound;
      add(std::string(info.preset_stem) + (high ? "-high" : "-low"),
          std::string(info.label) + (high ? " HIGH" : " LOW") + ": " + std::string(info.key) +
              " at 80 % of its " + (high ? "upper" : "lower") + " bound, the others zero",
          std::string(info.label) + (high ? " HIGH" : " LOW"), values, info.key,
          high ? PresetLevel::kHigh : PresetLevel::kLow);
    }
  }
  // Reznick, Best, Gregg: the final tuning of the transfemoral participant (their Fig. 5/6):
  // push-off +50 %, stance flexion resistance +25 %, sit-to-stand +20 %, the others unchanged.
  add("case-study-TF01",
      "the paper's final tuning for its participant: push-off +50 %, stance flexion resistance "
      "+25 %, sit-to-stand +20 %, the others zero",
      "Case study TF01 (the paper's)",
      {.stance_flexion_resistance_pct = 25.0,
       .swing_knee_flexion_deg = 0.0,
       .push_off_pct = 50.0,
       .sit_to_stand_pct = 20.0,
       .stand_to_sit_pct = 0.0});
  return t;
}

}  // namespace

std::string_view to_string(PresetLevel level) {
  switch (level) {
    case PresetLevel::kHigh:
      return "high";
    case PresetLevel::kLow:
      return "low";
    case PresetLevel::kNone:
      break;
  }
  return "";
}

std::span<const Preset> builtin_presets() {
  static const PresetTable table = build_presets();  // immutable after construction
  return table.presets;
}

const Preset* find_preset(std::string_view name) {
  for (const auto& preset : builtin_presets())
    if (preset.name == name) return &preset;
  return nullptr;
}

Profile profile_from_preset(const Preset& preset) {
  return Profile{.name = std::string(preset.name),
                 .parameters = preset.parameters,
                 .notes = std::string(preset.description),
                 .advanced = preset.advanced};
}

}  // namespace legtune::tuning
