// End to end: the built `legtune` program in a temporary folder.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "legtune/core/atomic_file.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/tuning/presets.hpp"
#include "support/cli.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

namespace legtune {
namespace {

using nlohmann::json;
using test::run_cli;
using test::shell_quoted;
using test::TempDir;

TEST(ProfileCli, NewFromPresetShowAndValidate) {
  TempDir dir;
  const auto file = dir / "tf01.json";
  const auto made =
      run_cli("profile new " + shell_quoted(file.string()) + " --preset case-study-TF01", true);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const tuning::Profile p = io::load_profile(file);
  EXPECT_EQ(p.parameters, tuning::find_preset("case-study-TF01")->parameters);

  const auto shown = run_cli("profile show " + shell_quoted(file.string()) + " --json", true);
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  EXPECT_EQ(io::profile_from_json(json::parse(shown.output), "stdout"), p);

  const auto text = run_cli("profile show " + shell_quoted(file.string()), true);
  ASSERT_EQ(text.exit_code, 0) << text.output;
  // Each parameter's own line carries its value (the bounds "[-50, 60]" are on every line, so
  // looking for "50" anywhere would always pass).
  auto value_on_line = [&](const std::string& key) {
    std::istringstream lines(text.output);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream fields(line);
      std::string first, value;
      if (fields >> first >> value && first == key) return value;
    }
    return std::string("(no line for ") + key + ")";
  };
  EXPECT_EQ(value_on_line("push_off_pct"), "50");
  EXPECT_EQ(value_on_line("stance_flexion_resistance_pct"), "25");
  EXPECT_EQ(value_on_line("sit_to_stand_pct"), "20");
  EXPECT_EQ(value_on_line("stand_to_sit_pct"), "0");
  EXPECT_EQ(value_on_line("swing_knee_flexion_deg"), "0");

  const auto valid = run_cli("profile validate " + shell_quoted(file.string()), true);
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  EXPECT_NE(valid.output.find("valid"), std::string::npos);
}

TEST(ProfileCli, NewDefaultsToBaselineAndRefusesToOverwrite) {
  TempDir dir;
  const auto file = dir / "p.json";
  ASSERT_EQ(
      run_cli("profile new " + shell_quoted(file.string()) + " --name 'Jo D'", true).exit_code, 0);
  const tuning::Profile p = io::load_profile(file);
  EXPECT_EQ(p.parameters, tuning::ClinicalParameters{});
  EXPECT_EQ(p.name, "Jo D");
  const std::string before = read_file(file);
  const auto again =
      run_cli("profile new " + shell_quoted(file.string()) + " --preset push-off-high", true);
  EXPECT_NE(again.exit_code, 0);
  EXPECT_NE(again.output.find("exists"), std::string::npos) << again.output;
  EXPECT_EQ(read_file(file), before);
  EXPECT_EQ(
      run_cli("profile new " + shell_quoted(file.string()) + " --preset push-off-high --force",
              true)
          .exit_code,
      0);
  EXPECT_EQ(io::load_profile(file).parameters.push_off_pct, 48.0);
  const auto unknown =
      run_cli("profile new " + shell_quoted((dir / "q.json").string()) + " --preset turbo", true);
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.output.find("turbo"), std::string::npos) << unknown.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "q.json"));
}

TEST(ProfileCli, SetChangesValuesAndLinksSitStand) {
  TempDir dir;
  const auto file = dir / "p.json";
  ASSERT_EQ(run_cli("profile new " + shell_quoted(file.string()), true).exit_code, 0);
  const auto set = run_cli("profile set " + shell_quoted(file.string()) +
                               " push_off_pct=12.5 sit_to_stand_pct=10 'notes=likes it firm'",
                           true);
  ASSERT_EQ(set.exit_code, 0) << set.output;
  tuning::Profile p = io::load_profile(file);
  EXPECT_EQ(p.parameters.push_off_pct, 12.5);
  EXPECT_EQ(p.parameters.sit_to_stand_pct, 10.0);
  EXPECT_EQ(p.parameters.stand_to_sit_pct, 10.0);  // split off: follows
  EXPECT_EQ(p.notes, "likes it firm");
  const auto split = run_cli(
      "profile set " + shell_quoted(file.string()) + " split_sit_stand=on stand_to_sit_pct=-20",
      true);
  ASSERT_EQ(split.exit_code, 0) << split.output;
  p = io::load_profile(file);
  EXPECT_TRUE(p.advanced.split_sit_stand);
  EXPECT_EQ(p.parameters.stand_to_sit_pct, -20.0);
}

TEST(ProfileCli, FailedSetLeavesTheFileByteForByte) {
  TempDir dir;
  const auto file = dir / "p.json";
  ASSERT_EQ(
      run_cli("profile new " + shell_quoted(file.string()) + " --preset case-study-TF01", true)
          .exit_code,
      0);
  const std::string before = read_file(file);
  struct Case {
    std::string arguments;
    std::string expected_in_message;
  };
  const Case cases[] = {
      {"push_off_pct=10 swing_knee_flexion_deg=31", "swing_knee_flexion_deg = 31"},
      {"push_off_pct=abc", "expected a number"},
      {"push_off_pct=", "expected a number"},
      {"push_off_pct=5x", "expected a number"},
      {"kick=3", "unknown key 'kick'"},
      {"push_off_pct", "KEY=VALUE"},
      {"stand_to_sit_pct=-45", "at most 60"},  // 65 from sit-to-stand +20
      {"split_sit_stand=maybe", "on, off"},
      {"push_off_pct=nan", "push_off_pct = nan"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli("profile set " + shell_quoted(file.string()) + " " + c.arguments, true);
    EXPECT_NE(r.exit_code, 0) << c.arguments;
    EXPECT_NE(r.output.find(c.expected_in_message), std::string::npos)
        << c.arguments << ": " << r.output;
    EXPECT_EQ(read_file(file), before) << c.arguments;
  }
  EXPECT_NE(
      run_cli("profile set " + shell_quoted((dir / "none.json").string()) + " push_off_pct=1", true)
          .exit_code,
      0);
  EXPECT_FALSE(std::filesystem::exists(dir / "none.json"));
}

TEST(ProfileCli, ValidateAndShowRejectBadFiles) {
  TempDir dir;
  const auto future = dir / "future.json";
  json j = json(io::profile_to_json(tuning::profile_from_preset(tuning::builtin_presets()[0])));
  j["version"] = 7;
  write_file_atomically(future, j.dump());
  for (const std::string command : {"profile validate ", "profile show "}) {
    const auto r = run_cli(command + shell_quoted(future.string()), true);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("version = 7"), std::string::npos) << r.output;
  }
  const auto out_of_bounds = dir / "oob.json";
  j["version"] = 1;
  j["parameters"]["push_off_pct"] = -60;
  write_file_atomically(out_of_bounds, j.dump());
  const auto r = run_cli("profile validate " + shell_quoted(out_of_bounds.string()), true);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("push_off_pct = -60 is outside [-50, 60]"), std::string::npos)
      << r.output;
  EXPECT_NE(
      run_cli("profile validate " + shell_quoted((dir / "missing.json").string()), true).exit_code,
      0);
}

TEST(ProfileCli, PresetsListsEveryPresetWithValues) {
  const auto r = run_cli("presets --json", true);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json list = json::parse(r.output);
  const auto presets = tuning::builtin_presets();
  ASSERT_EQ(list.size(), presets.size());
  for (size_t i = 0; i < presets.size(); ++i) {
    EXPECT_EQ(list[i]["name"], presets[i].name);
    for (const auto& info : tuning::kParameters)
      EXPECT_EQ(list[i]["parameters"][std::string(info.key)].get<double>(),
                tuning::value_of(presets[i].parameters, info));
  }
  const auto text = run_cli("presets", true);
  ASSERT_EQ(text.exit_code, 0);
  for (const auto& preset : presets)
    EXPECT_NE(text.output.find(preset.name), std::string::npos) << preset.name;
}

}  // namespace
}  // namespace legtune
