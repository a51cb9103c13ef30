#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/tuning/presets.hpp"

// `legtune profile new|set|show|validate` and `legtune presets`. Every command that writes
// validates the whole profile first and writes atomically, so an error leaves the file as it was.

namespace legtune::cli {

namespace {

using tuning::Profile;

double parse_number(std::string_view key, std::string_view text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty())
    throw_unexpected("set", key, "a number", "'" + std::string(text) + "'");
  return value;
}

bool parse_switch(std::string_view key, std::string_view text) {
  if (text == "on" || text == "true") return true;
  if (text == "off" || text == "false") return false;
  throw_unexpected("set", key, "on, off, true or false", "'" + std::string(text) + "'");
}

std::string preset_names() {
  std::string names;
  for (const auto& preset : tuning::builtin_presets())
    names += (names.empty() ? "" : ", ") + std::string(preset.name);
  return names;
}

// Applies one KEY=VALUE; returns a line describing the change.
std::string apply_assignment(Profile& profile, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw_unexpected("set", "argument", "KEY=VALUE", "'" + std::string(assignment) + "'");
  const std::string_view key = assignment.substr(0, eq);
  const std::string_view text = assignment.substr(eq + 1);
  if (key == "name") {
    profile.name = std::string(text);
    return fmt::format("name = {}", text);
  }
  if (key == "notes") {
    profile.notes = std::string(text);
    return "notes updated";
  }
  if (key == "split_sit_stand") {
    const bool split = parse_switch(key, text);
    const auto effect = tuning::set_split_sit_stand(profile, split);
    std::string line = fmt::format("split_sit_stand = {}", split ? "on" : "off");
    if (effect != tuning::SetEffect::kSetAndLinked) return line;
    for (const auto& [follower, leader] : tuning::parameter_links())
      line += fmt::format(" ({} now follows {} = {})", follower.key, leader.key,
                          format_number(tuning::value_of(profile.parameters, leader)));
    return line;
  }
  if (tuning::find_parameter(key) == nullptr) {
    throw Error("set: unknown key '" + std::string(key) + "' (known: " +
                std::string(tuning::parameter_keys_text()) + ", name, notes, split_sit_stand)");
  }
  const double value = parse_number(key, text);
  const auto effect = tuning::set_value(profile, key, value);
  std::string line = fmt::format("{} = {}", key, format_number(value));
  if (effect != tuning::SetEffect::kSetAndLinked) return line;
  for (const auto& [follower, leader] : tuning::parameter_links())  // linked to the one set
    if (leader.key == key)
      line += fmt::format(" ({} follows it: split_sit_stand is off)", follower.key);
  return line;
}

std::string profile_text(const Profile& profile) {
  std::string out = fmt::format("profile: {}\n", profile.name);
  if (!profile.notes.empty()) out += fmt::format("notes: {}\n", profile.notes);
  out += fmt::format("split sit-stand: {}\n", profile.advanced.split_sit_stand ? "on" : "off");
  for (const auto& info : tuning::kParameters) {
    out += fmt::format("  {:<31} {:>6} {:<3}  [{}, {}]  {}\n", info.key,
                       format_number(tuning::value_of(profile.parameters, info)), info.unit,
                       format_number(info.lower), format_number(info.upper), info.label);
  }
  return out;
}

void register_profile_new(CLI::App* profile) {
  struct Options {
    std::string file;
    std::string preset = "baseline";
    std::string name;
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = profile->add_subcommand("new", "write a new profile (baseline or a preset)");
  cmd->add_option("FILE", opts->file, "profile file to create")->required();
  cmd->add_option("--preset", opts->preset, "built-in preset (see `legtune presets`)")
      ->capture_default_str();
  cmd->add_option("--name", opts->name, "profile name (default: the preset's name)");
  cmd->add_flag("--force", opts->force, "overwrite an existing file");
  cmd->callback([opts] {
    const tuning::Preset* preset = tuning::find_preset(opts->preset);
    if (preset == nullptr)
      throw Error("profile new: unknown preset '" + opts->preset + "' (known: " + preset_names() +
                  ")");
    if (!opts->force && std::filesystem::exists(opts->file))
      throw Error("profile new: " + opts->file + " exists (use --force to overwrite it)");
    Profile p = tuning::profile_from_preset(*preset);
    if (!opts->name.empty()) p.name = opts->name;
    io::save_profile(opts->file, p);
    std::cout << "wrote " << opts->file << " (preset " << preset->name << ")\n";
  });
}

void register_profile_set(CLI::App* profile) {
  struct Options {
    std::string file;
    std::vector<std::string> assignments;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = profile->add_subcommand(
      "set", "change values: KEY=VALUE with KEY a parameter key, name, notes or split_sit_stand");
  cmd->add_option("FILE", opts->file, "profile file")->required();
  cmd->add_option("ASSIGNMENTS", opts->assignments, "KEY=VALUE ...")->required();
  cmd->callback([opts] {
    Profile p = io::load_profile(opts->file);
    std::vector<std::string> lines;
    try {
      for (const auto& a : opts->assignments) lines.push_back(apply_assignment(p, a));
    } catch (const Error& e) {
      throw Error(opts->file + ": " + e.what() + " (file left unchanged)");
    }
    io::save_profile(opts->file, p);  // validates the whole profile first
    for (const auto& line : lines) std::cout << line << "\n";
    std::cout << "wrote " << opts->file << "\n";
  });
}

void register_profile_show(CLI::App* profile) {
  struct Options {
    std::string file;
    bool json = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = profile->add_subcommand("show", "print a profile");
  cmd->add_option("FILE", opts->file, "profile file")->required();
  cmd->add_flag("--json", opts->json, "print JSON");
  cmd->callback([opts] {
    const Profile p = io::load_profile(opts->file);
    if (opts->json) {
      std::cout << io::profile_to_json(p).dump(2) << "\n";
    } else {
      std::cout << profile_text(p);
    }
  });
}

void register_profile_validate(CLI::App* profile) {
  auto file = std::make_shared<std::string>();
  auto* cmd = profile->add_subcommand("validate", "check a profile file; non-zero exit if invalid");
  cmd->add_option("FILE", *file, "profile file")->required();
  cmd->callback([file] {
    const Profile p = io::load_profile(*file);
    std::cout << *file << ": valid profile '" << p.name << "'\n";
  });
}

void register_presets(CLI::App& app) {
  auto json_flag = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("presets", "list the built-in presets and their values");
  cmd->add_flag("--json", *json_flag, "print JSON");
  cmd->callback([json_flag] {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    std::string text;
    for (const auto& preset : tuning::builtin_presets()) {
      const Profile p = tuning::profile_from_preset(preset);
      const auto row = io::profile_to_json(p);
      all.push_back({{"name", preset.name},
                     {"description", preset.description},
                     {"parameters", row["parameters"]},
                     {"advanced", row["advanced"]}});
      std::string values;
      for (const auto& info : tuning::kParameters) {
        const double v = tuning::value_of(preset.parameters, info);
        if (v != 0.0) values += fmt::format(" {}={}", info.key, format_number(v));
      }
      text += fmt::format("{:<32}{}\n", preset.name, values.empty() ? " (all zero)" : values);
    }
    std::cout << (*json_flag ? all.dump(2) + "\n" : text);
  });
}

}  // namespace

void register_profile_commands(CLI::App& app) {
  auto* profile = app.add_subcommand("profile", "create, change, show and check tuning profiles");
  profile->require_subcommand(1);
  register_profile_new(profile);
  register_profile_set(profile);
  register_profile_show(profile);
  register_profile_validate(profile);
  register_presets(app);
}

}  // namespace legtune::cli
