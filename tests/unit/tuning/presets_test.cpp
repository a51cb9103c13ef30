#include <gtest/gtest.h>

#include <set>

#include "legtune/tuning/presets.hpp"

namespace legtune::tuning {
namespace {

TEST(Presets, BaselineIsAllZero) {
  const Preset* baseline = find_preset("baseline");
  ASSERT_NE(baseline, nullptr);
  EXPECT_EQ(baseline->parameters, ClinicalParameters{});
  EXPECT_FALSE(baseline->advanced.split_sit_stand);
  EXPECT_EQ(builtin_presets().front().name, "baseline");
}

TEST(Presets, HighAndLowAreEightyPercentOfEachBound) {
  struct Expected {
    std::string_view name;
    double ClinicalParameters::*member;
    double value;
  };
  const Expected expected[] = {
      {"stance-flexion-resistance-high", &ClinicalParameters::stance_flexion_resistance_pct, 48},
      {"stance-flexion-resistance-low", &ClinicalParameters::stance_flexion_resistance_pct, -40},
      {"swing-knee-flexion-high", &ClinicalParameters::swing_knee_flexion_deg, 24},
      {"swing-knee-flexion-low", &ClinicalParameters::swing_knee_flexion_deg, -8},
      {"push-off-high", &ClinicalParameters::push_off_pct, 48},
      {"push-off-low", &ClinicalParameters::push_off_pct, -40},
      {"sit-to-stand-high", &ClinicalParameters::sit_to_stand_pct, 48},
      {"sit-to-stand-low", &ClinicalParameters::sit_to_stand_pct, -40},
      {"stand-to-sit-high", &ClinicalParameters::stand_to_sit_pct, 48},
      {"stand-to-sit-low", &ClinicalParameters::stand_to_sit_pct, -40},
  };
  for (const auto& e : expected) {
    const Preset* preset = find_preset(e.name);
    ASSERT_NE(preset, nullptr) << e.name;
    ClinicalParameters values;
    values.*(e.member) = e.value;
    EXPECT_EQ(preset->parameters, values) << e.name;  // the others zero
    // Differing sit-stand values need split on; equal ones do not.
    EXPECT_EQ(preset->advanced.split_sit_stand, values.sit_to_stand_pct != values.stand_to_sit_pct)
        << e.name;
  }
}

TEST(Presets, CaseStudyTF01IsThePapersFinalTuning) {
  const Preset* tf01 = find_preset("case-study-TF01");
  ASSERT_NE(tf01, nullptr);
  const ClinicalParameters expected{.stance_flexion_resistance_pct = 25,
                                    .swing_knee_flexion_deg = 0,
                                    .push_off_pct = 50,
                                    .sit_to_stand_pct = 20,
                                    .stand_to_sit_pct = 0};
  EXPECT_EQ(tf01->parameters, expected);
  EXPECT_TRUE(tf01->advanced.split_sit_stand);
}

TEST(Presets, CalibrationPresetsNameTheParameterAndTheEndTheyShow) {
  const std::pair<std::string_view, std::string_view> expected[] = {
      {"stance-flexion-resistance", "stance_flexion_resistance_pct"},
      {"swing-knee-flexion", "swing_knee_flexion_deg"},
      {"push-off", "push_off_pct"},
      {"sit-to-stand", "sit_to_stand_pct"},
      {"stand-to-sit", "stand_to_sit_pct"}};
  for (const auto& [stem, key] : expected) {
    for (const bool high : {true, false}) {
      const std::string name = std::string(stem) + (high ? "-high" : "-low");
      const Preset* preset = find_preset(name);
      ASSERT_NE(preset, nullptr) << name;
      EXPECT_EQ(preset->parameter_key, key) << name;
      EXPECT_EQ(preset->level, high ? PresetLevel::kHigh : PresetLevel::kLow) << name;
      const std::string_view suffix = high ? " HIGH" : " LOW";
      ASSERT_GT(preset->label.size(), suffix.size()) << name;
      EXPECT_EQ(preset->label.substr(preset->label.size() - suffix.size()), suffix) << name;
    }
  }
  for (const std::string_view whole : {"baseline", "case-study-TF01"}) {
    const Preset* preset = find_preset(whole);
    ASSERT_NE(preset, nullptr);
    EXPECT_TRUE(preset->parameter_key.empty()) << whole;
    EXPECT_EQ(preset->level, PresetLevel::kNone) << whole;
    EXPECT_FALSE(preset->label.empty()) << whole;
  }
}

TEST(Presets, AllValidUniqueAndConvertible) {
  std::set<std::string_view> names;
  for (const auto& preset : builtin_presets()) {
    names.insert(preset.name);
    const Profile p = profile_from_preset(preset);
    EXPECT_NO_THROW(validate(p, preset.name)) << preset.name;  // bounds and separation rule
    EXPECT_EQ(p.name, preset.name);
    EXPECT_FALSE(p.notes.empty());
  }
  EXPECT_EQ(names.size(), builtin_presets().size());
  EXPECT_EQ(builtin_presets().size(), 12u);
  EXPECT_EQ(find_preset("no-such-preset"), nullptr);
}

}  // namespace
}  // namespace legtune::tuning
