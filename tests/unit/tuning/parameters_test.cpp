#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "legtune/tuning/parameters.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

namespace legtune::tuning {
namespace {

using legtune::test::expect_error;

TEST(Parameters, TableMatchesTheIssue) {
  struct Expected {
    std::string_view key;
    std::string_view unit;
    double lower, upper;
  };
  const Expected expected[] = {{"stance_flexion_resistance_pct", "%", -50, 60},
                               {"swing_knee_flexion_deg", "deg", -10, 30},
                               {"push_off_pct", "%", -50, 60},
                               {"sit_to_stand_pct", "%", -50, 60},
                               {"stand_to_sit_pct", "%", -50, 60}};
  ASSERT_EQ(kParameters.size(), std::size(expected));
  for (size_t i = 0; i < kParameters.size(); ++i) {
    EXPECT_EQ(kParameters[i].key, expected[i].key);
    EXPECT_EQ(kParameters[i].unit, expected[i].unit);
    EXPECT_EQ(kParameters[i].lower, expected[i].lower);
    EXPECT_EQ(kParameters[i].upper, expected[i].upper);
    EXPECT_EQ(kParameters[i].default_value, 0.0);
    EXPECT_FALSE(kParameters[i].help.empty());
    EXPECT_FALSE(kParameters[i].effect.empty());
    EXPECT_FALSE(kParameters[i].label.empty());
  }
  EXPECT_EQ(kMaxSitStandSeparationPct, 60.0);
}

TEST(Parameters, KeysMembersAndIdsAreOneToOne) {
  std::set<std::string_view> keys;
  ClinicalParameters p;
  for (size_t i = 0; i < kParameters.size(); ++i) {
    const auto& info = kParameters[i];
    keys.insert(info.key);
    EXPECT_EQ(&parameter_info(info.id), &info);
    EXPECT_EQ(find_parameter(info.key), &info);
    value_of(p, info) = double(i + 1);  // each member written once
  }
  EXPECT_EQ(keys.size(), kParameters.size());
  EXPECT_EQ(p.stance_flexion_resistance_pct, 1.0);
  EXPECT_EQ(p.swing_knee_flexion_deg, 2.0);
  EXPECT_EQ(p.push_off_pct, 3.0);
  EXPECT_EQ(p.sit_to_stand_pct, 4.0);
  EXPECT_EQ(p.stand_to_sit_pct, 5.0);
  EXPECT_EQ(find_parameter("push_off"), nullptr);
}

TEST(Parameters, DefaultsAndBoundsAreValid) {
  EXPECT_NO_THROW(validate(ClinicalParameters{}, "test"));
  for (const auto& info : kParameters) {
    for (double v : {info.lower, info.upper}) {
      ClinicalParameters p;
      value_of(p, info) = v;
      EXPECT_NO_THROW(validate(p, "test")) << info.key << " = " << v;
    }
  }
}

TEST(Parameters, EveryOutOfBoundsValueNamesKeyValueAndBound) {
  for (const auto& info : kParameters) {
    for (double v : {info.lower - 0.5, info.upper + 0.5}) {
      ClinicalParameters p;
      value_of(p, info) = v;
      // Keep the separation rule out of the way for the sit-stand pair.
      if (info.id == ParameterId::kSitToStand) p.stand_to_sit_pct = 0.0;
      expect_error([&] { validate(p, "where"); },
                   {"where", info.key, format_number(v), format_number(info.lower),
                    format_number(info.upper)});
    }
    ClinicalParameters p;
    value_of(p, info) = std::nan("");
    expect_error([&] { validate(p, "where"); }, {info.key, "nan"});
  }
}

TEST(Parameters, SitStandSeparationAtMostSixty) {
  ClinicalParameters p;
  p.sit_to_stand_pct = 40.0;
  p.stand_to_sit_pct = -20.0;  // exactly 60 apart
  EXPECT_NO_THROW(validate(p, "test"));
  p.stand_to_sit_pct = -20.5;
  expect_error([&] { validate(p, "test"); },
               {"stand_to_sit_pct = -20.5", "60.5", "sit_to_stand_pct = 40", "at most 60"});
  p.sit_to_stand_pct = -45.0;
  p.stand_to_sit_pct = 16.0;
  expect_error([&] { validate(p, "test"); }, {"61", "at most 60"});
}

TEST(Parameters, ViolationAsDataNamesKeyValueAndInterval) {
  ClinicalParameters p;
  EXPECT_FALSE(find_violation(p).has_value());
  p.push_off_pct = 61.0;
  auto v = find_violation(p);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->field, "push_off_pct");
  EXPECT_EQ(v->value, 61.0);
  EXPECT_EQ(v->lower, -50.0);
  EXPECT_EQ(v->upper, 60.0);
  EXPECT_EQ(v->message, "push_off_pct = 61 is outside [-50, 60]");
  // Separation: stand_to_sit_pct must lie within 60 points of sit_to_stand_pct = 40, i.e. in
  // [-20, 100] clipped to its own bounds [-50, 60].
  p = {};
  p.sit_to_stand_pct = 40.0;
  p.stand_to_sit_pct = -21.0;
  v = find_violation(p);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->field, "stand_to_sit_pct");
  EXPECT_EQ(v->value, -21.0);
  EXPECT_EQ(v->lower, -20.0);
  EXPECT_EQ(v->upper, 60.0);
}

TEST(Parameters, KeysText) {
  const std::string_view text = parameter_keys_text();
  for (const auto& info : kParameters) EXPECT_NE(text.find(info.key), std::string_view::npos);
}

TEST(Parameters, GroupIsTheActivityTheParameterTunes) {
  const std::pair<std::string_view, std::string_view> expected[] = {
      {"stance_flexion_resistance_pct", "walking"},
      {"swing_knee_flexion_deg", "walking"},
      {"push_off_pct", "walking"},
      {"sit_to_stand_pct", "sit_stand"},
      {"stand_to_sit_pct", "sit_stand"}};
  for (const auto& [key, group] : expected) {
    const ParameterInfo* info = find_parameter(key);
    ASSERT_NE(info, nullptr) << key;
    EXPECT_EQ(activity_key(parameter_activity(*info)), group) << key;
  }
}

// The paper's one link: with split sit-stand off, stand-to-sit takes the sit-to-stand value.
TEST(Parameters, TheOnlyLinkIsStandToSitFollowingSitToStand) {
  const auto links = parameter_links();
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0].follower.key, "stand_to_sit_pct");
  EXPECT_EQ(links[0].leader.key, "sit_to_stand_pct");
}

}  // namespace
}  // namespace legtune::tuning
