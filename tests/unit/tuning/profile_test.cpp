#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <variant>
#include <vector>

#include "legtune/core/atomic_file.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/tuning/profile.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

namespace legtune::tuning {
namespace {

using legtune::test::expect_error;
using legtune::test::TempDir;
using nlohmann::json;

Profile sample_profile() {
  Profile p;
  p.name = "TF01 — session 3";
  p.notes = "prefers more push-off\nsecond line, \"quoted\", ünïcode";
  p.parameters = {.stance_flexion_resistance_pct = 25.0,
                  .swing_knee_flexion_deg = -7.25,
                  .push_off_pct = 50.0,
                  .sit_to_stand_pct = 20.0,
                  .stand_to_sit_pct = -0.1};
  p.advanced.split_sit_stand = true;
  return p;
}

json sample_json() {
  return json(io::profile_to_json(sample_profile()));
}

/// The profile apply_changes returns, or a failure naming its violation.
Profile applied(const std::variant<Profile, Violation>& result) {
  if (const auto* v = std::get_if<Violation>(&result)) {
    ADD_FAILURE() << v->message;
    return {};
  }
  return std::get<Profile>(result);
}

TEST(Profile, ApplyChangesLinksSitStandWhileSplitIsOff) {
  Profile p;  // split off, every value 0
  Profile r = applied(apply_changes(p, {{"sit_to_stand_pct", 10.0}, {"push_off_pct", 5.0}}));
  EXPECT_EQ(r.parameters.sit_to_stand_pct, 10.0);
  EXPECT_EQ(r.parameters.stand_to_sit_pct, 10.0);  // follows
  EXPECT_EQ(r.parameters.push_off_pct, 5.0);
  EXPECT_EQ(p.parameters.sit_to_stand_pct, 0.0);  // the input is left as it was
  // Split on (given with the changes, applied first): each direction is its own.
  r = applied(apply_changes(p, {{"stand_to_sit_pct", 20.0}}, true));
  EXPECT_TRUE(r.advanced.split_sit_stand);
  EXPECT_EQ(r.parameters.stand_to_sit_pct, 20.0);
  EXPECT_EQ(r.parameters.sit_to_stand_pct, 0.0);
  // Turning split off links stand-to-sit to sit-to-stand again.
  r = applied(apply_changes(r, {}, false));
  EXPECT_EQ(r.parameters.stand_to_sit_pct, 0.0);
}

TEST(Profile, ApplyChangesReturnsTheFirstRuleBroken) {
  const Profile p;
  auto v = std::get<Violation>(apply_changes(p, {{"kick", 1.0}}));
  EXPECT_FALSE(v.bounded);
  EXPECT_EQ(v.field, "kick");
  EXPECT_EQ(v.message.rfind("unknown parameter kick (known: ", 0), 0u) << v.message;
  v = std::get<Violation>(apply_changes(p, {{"push_off_pct", 61.0}}));
  EXPECT_TRUE(v.bounded);
  EXPECT_EQ(v.message, "push_off_pct = 61 is outside [-50, 60]");
  // Split off: both directions sent and different is the split rule, whose interval is the one
  // value sit_to_stand_pct allows.
  v = std::get<Violation>(apply_changes(p, {{"sit_to_stand_pct", 10.0}, {"stand_to_sit_pct", 20.0}}));
  EXPECT_EQ(v.field, "stand_to_sit_pct");
  EXPECT_EQ(v.lower, 10.0);
  EXPECT_EQ(v.upper, 10.0);
}

TEST(Profile, SplitRuleViolationIsTheOneAllowedValue) {
  Profile p;
  EXPECT_FALSE(find_violation(p).has_value());
  p.parameters.sit_to_stand_pct = 10.0;
  p.parameters.stand_to_sit_pct = 5.0;  // split off: must equal 10
  auto v = find_violation(p);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->field, "stand_to_sit_pct");
  EXPECT_EQ(v->value, 5.0);
  EXPECT_EQ(v->lower, 10.0);
  EXPECT_EQ(v->upper, 10.0);
  p.advanced.split_sit_stand = true;
  EXPECT_FALSE(find_violation(p).has_value());
  p.parameters.push_off_pct = -51.0;  // the table's bounds come first
  v = find_violation(p);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->field, "push_off_pct");
}

TEST(Profile, SetValueWithSplitOnChangesOnlyThatValue) {
  Profile p;
  p.advanced.split_sit_stand = true;
  EXPECT_EQ(set_value(p, "stand_to_sit_pct", 10.0), SetEffect::kSet);
  EXPECT_EQ(set_value(p, "sit_to_stand_pct", -5.0), SetEffect::kSet);
  EXPECT_EQ(p.parameters.stand_to_sit_pct, 10.0);
  EXPECT_EQ(p.parameters.sit_to_stand_pct, -5.0);
}

TEST(Profile, WithSplitOffStandToSitFollowsSitToStand) {
  Profile p;
  p.name = "linked";  // a profile needs a name to be valid
  EXPECT_FALSE(p.advanced.split_sit_stand);
  EXPECT_EQ(set_value(p, "sit_to_stand_pct", 30.0), SetEffect::kSetAndLinked);
  EXPECT_EQ(p.parameters.stand_to_sit_pct, 30.0);
  EXPECT_EQ(set_value(p, "stand_to_sit_pct", 30.0), SetEffect::kSet);  // equal: allowed
  expect_error([&] { set_value(p, "stand_to_sit_pct", 10.0); },
               {"stand_to_sit_pct = 10", "split_sit_stand"});
  EXPECT_EQ(p.parameters.stand_to_sit_pct, 30.0);
  EXPECT_NO_THROW(validate(p, "test"));
}

TEST(Profile, TurningSplitOffLinksTheValues) {
  Profile p;
  set_split_sit_stand(p, true);
  set_value(p, "sit_to_stand_pct", 20.0);
  set_value(p, "stand_to_sit_pct", -10.0);
  EXPECT_EQ(set_split_sit_stand(p, false), SetEffect::kSetAndLinked);
  EXPECT_EQ(p.parameters.stand_to_sit_pct, 20.0);
  EXPECT_EQ(set_split_sit_stand(p, false), SetEffect::kSet);
}

TEST(Profile, SetValueRejectsUnknownKeysAndOutOfBounds) {
  Profile p;
  expect_error([&] { set_value(p, "push_off", 1.0); }, {"unknown", "push_off", "push_off_pct"});
  expect_error([&] { set_value(p, "swing_knee_flexion_deg", 30.5); },
               {"swing_knee_flexion_deg", "30.5", "-10", "30"});
  EXPECT_EQ(p, Profile{});
}

// Every parameter's step is 0.5 of its unit: set values are recorded at that resolution, the
// nearest multiple, halves away from zero (hand-rounded expectations).
TEST(Profile, SetValueRecordsTheNearestStep) {
  Profile p;
  p.advanced.split_sit_stand = true;
  const std::vector<std::pair<double, double>> entered_recorded{
      {2.25, 2.5},  {2.24, 2.0},  {-2.25, -2.5}, {12.5, 12.5},
      {12.3, 12.5}, {59.9, 60.0}, {-49.8, -50.0}};
  for (const auto& [entered, recorded] : entered_recorded) {
    set_value(p, "swing_knee_flexion_deg", std::clamp(entered, -10.0, 30.0));
    set_value(p, "push_off_pct", entered);
    EXPECT_EQ(p.parameters.swing_knee_flexion_deg, std::clamp(recorded, -10.0, 30.0)) << entered;
    EXPECT_EQ(p.parameters.push_off_pct, recorded) << entered;
  }
  // A value outside the bounds is refused as entered, not as the step it would round to.
  expect_error([&] { set_value(p, "push_off_pct", 60.2); }, {"push_off_pct", "60.2", "60"});
}

// The three refusals of the sit-stand link, word for word as the command line and the service
// print them (the texts before the rule was read from the table's linked_to).
TEST(Profile, TheLinkRefusalsReadAsBefore) {
  Profile p;
  p.parameters.stand_to_sit_pct = 5.0;
  EXPECT_EQ(find_violation(p)->message,
            "stand_to_sit_pct = 5 differs from sit_to_stand_pct = 0 while split_sit_stand is off "
            "(it must then equal sit_to_stand_pct)");
  p.parameters.stand_to_sit_pct = 0.0;
  expect_error([&] { set_value(p, "stand_to_sit_pct", 7.5); },
               {"set: stand_to_sit_pct = 7.5 differs from sit_to_stand_pct = 0 while "
                "split_sit_stand is off: set split_sit_stand=on first"});
  p.parameters = {.sit_to_stand_pct = 40.0, .stand_to_sit_pct = -25.0};
  const auto far = find_violation(p.parameters);
  ASSERT_TRUE(far.has_value());
  EXPECT_EQ(far->message,
            "stand_to_sit_pct = -25 is 65 points from sit_to_stand_pct = 40: "
            "|sit_to_stand_pct - stand_to_sit_pct| must be at most 60");
  EXPECT_EQ(far->lower, -20.0);  // 40 − 60
  EXPECT_EQ(far->upper, 60.0);   // min(60, 40 + 60)
}

// A batch of changes: a leader sent alone carries its follower; both sent are checked as sent.
TEST(Profile, ApplyChangesCarriesTheFollowerOnlyWhenItIsNotSent) {
  const Profile base;
  const auto alone = apply_changes(base, {{"sit_to_stand_pct", 12.0}}, std::nullopt);
  ASSERT_TRUE(std::holds_alternative<Profile>(alone));
  EXPECT_EQ(std::get<Profile>(alone).parameters.stand_to_sit_pct, 12.0);
  const auto both =
      apply_changes(base, {{"sit_to_stand_pct", 12.0}, {"stand_to_sit_pct", 3.0}}, std::nullopt);
  ASSERT_TRUE(std::holds_alternative<Violation>(both));
  EXPECT_EQ(std::get<Violation>(both).field, "stand_to_sit_pct");
  const auto split =
      apply_changes(base, {{"sit_to_stand_pct", 12.0}, {"stand_to_sit_pct", 3.0}}, true);
  ASSERT_TRUE(std::holds_alternative<Profile>(split));
  EXPECT_EQ(std::get<Profile>(split).parameters.stand_to_sit_pct, 3.0);
}

TEST(Profile, ValidateRejectsUnlinkedValuesWithSplitOff) {
  Profile p;
  p.parameters.stand_to_sit_pct = 5.0;
  expect_error([&] { validate(p, "file.json"); },
               {"file.json", "stand_to_sit_pct = 5", "sit_to_stand_pct = 0", "split_sit_stand"});
}

TEST(ProfileFile, RoundTripThroughDisk) {
  TempDir dir;
  const auto path = dir / "p.json";
  io::save_profile(path, sample_profile());
  EXPECT_EQ(io::load_profile(path), sample_profile());
  const json on_disk = json::parse(read_file(path));
  EXPECT_EQ(on_disk["format"], "legtune-profile");
  EXPECT_EQ(on_disk["version"], 1);
  EXPECT_EQ(on_disk["parameters"]["push_off_pct"], 50.0);
}

TEST(ProfileFile, NotesAndAdvancedAreOptional) {
  json j = sample_json();
  j.erase("notes");
  j.erase("advanced");
  j["parameters"]["stand_to_sit_pct"] = 20.0;  // split defaults to off: values must be linked
  const Profile p = io::profile_from_json(j, "test");
  EXPECT_EQ(p.notes, "");
  EXPECT_FALSE(p.advanced.split_sit_stand);
}

void expect_load_error(const json& j, std::initializer_list<std::string_view> parts) {
  expect_error([&] { io::profile_from_json(j, "p.json"); }, parts);
}

TEST(ProfileFile, EveryValidationErrorNamesWhatIsWrong) {
  {
    json j = sample_json();
    j["format"] = "legtune-model";
    expect_load_error(j, {"p.json", "format", "legtune-profile", "legtune-model"});
  }
  {
    json j = sample_json();
    j.erase("format");
    expect_load_error(j, {"format", "missing"});
  }
  {
    json j = sample_json();
    j["version"] = 2;
    expect_load_error(j, {"version = 2", "at most 1"});
  }
  {
    json j = sample_json();
    j["version"] = 0;
    expect_load_error(j, {"version", "0"});
  }
  {
    json j = sample_json();
    j["version"] = "1";
    expect_load_error(j, {"version", "integer"});
  }
  {
    json j = sample_json();
    j.erase("version");
    expect_load_error(j, {"version", "missing"});
  }
  {
    json j = sample_json();
    j["colour"] = "red";
    expect_load_error(j, {"unknown key 'colour'"});
  }
  {
    json j = sample_json();
    j["parameters"]["push_off"] = 10;
    expect_load_error(j, {"parameters", "unknown key 'push_off'", "push_off_pct"});
  }
  {
    json j = sample_json();
    j["parameters"].erase("swing_knee_flexion_deg");
    expect_load_error(j, {"swing_knee_flexion_deg", "missing"});
  }
  {
    json j = sample_json();
    j["parameters"]["push_off_pct"] = "50";
    expect_load_error(j, {"push_off_pct", "a number", "got \"50\""});  // quoted: a string
  }
  {
    json j = sample_json();
    j["parameters"]["push_off_pct"] = 60.01;
    expect_load_error(j, {"push_off_pct = 60.01", "[-50, 60]"});
  }
  {
    json j = sample_json();
    j["parameters"]["swing_knee_flexion_deg"] = -11;
    expect_load_error(j, {"swing_knee_flexion_deg = -11", "[-10, 30]"});
  }
  {
    json j = sample_json();
    j["parameters"]["sit_to_stand_pct"] = 50.0;
    j["parameters"]["stand_to_sit_pct"] = -20.0;
    expect_load_error(j, {"stand_to_sit_pct = -20", "70", "at most 60"});
  }
  {
    json j = sample_json();
    j["advanced"]["split_sit_stand"] = false;
    expect_load_error(j, {"stand_to_sit_pct", "split_sit_stand is off"});
  }
  {
    json j = sample_json();
    j["advanced"]["split_sit_stand"] = 1;
    expect_load_error(j, {"split_sit_stand", "true or false"});
  }
  {
    json j = sample_json();
    j["advanced"]["fast_mode"] = true;
    expect_load_error(j, {"advanced", "unknown key 'fast_mode'"});
  }
  {
    json j = sample_json();
    j["name"] = 3;
    expect_load_error(j, {"name", "a string"});
  }
  {
    json j = sample_json();
    j.erase("name");
    expect_load_error(j, {"name", "missing"});
  }
  expect_load_error(json::array(), {"a JSON object"});
}

TEST(ProfileFile, BadFilesAreErrorsNamingThePath) {
  TempDir dir;
  const auto missing = dir / "missing.json";
  expect_error([&] { io::load_profile(missing); }, {missing.string()});
  const auto corrupt = dir / "corrupt.json";
  write_file_atomically(corrupt, "{\"format\": \"legtune-profile\", ");
  expect_error([&] { io::load_profile(corrupt); }, {corrupt.string(), "not valid JSON"});
  const auto duplicated = dir / "dup.json";
  std::string text = io::profile_to_json(sample_profile()).dump(2);
  text.insert(text.find("\"push_off_pct\""), "\"push_off_pct\": 10.0,\n");
  write_file_atomically(duplicated, text);
  expect_error([&] { io::load_profile(duplicated); }, {"push_off_pct", "twice"});
}

TEST(ProfileFile, SavingAnInvalidProfileLeavesTheFileUnchanged) {
  TempDir dir;
  const auto path = dir / "p.json";
  io::save_profile(path, sample_profile());
  const std::string before = read_file(path);
  Profile bad = sample_profile();
  bad.parameters.push_off_pct = 99.0;
  expect_error([&] { io::save_profile(path, bad); }, {"push_off_pct = 99"});
  EXPECT_EQ(read_file(path), before);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator{}),
            1);  // no temporary left behind
}

}  // namespace
}  // namespace legtune::tuning
