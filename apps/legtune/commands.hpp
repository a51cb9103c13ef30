#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "legtune/core/task.hpp"
#include "legtune/data/load_settings.hpp"

// Each subcommand family lives in its own file and registers itself on the root app here.
// Commands are thin shells: parse options, call the library, print.

namespace legtune::cli {

void register_data_commands(CLI::App& app);
void register_demo_command(CLI::App& app);
void register_ikc_command(CLI::App& app);
void register_profile_commands(CLI::App& app);  // profile new|set|show|validate, presets
void register_assess_command(CLI::App& app);
void register_fit_commands(CLI::App& app);
/// `export`, `controller check` and `replay` (apps/legtune/controller_commands.cpp).
void register_controller_commands(CLI::App& app);

/// Checks every numeric option of `app` and its subcommands by declared type before conversion:
/// floating-point options take finite numbers only ("", "nan", "1e-400" are errors), unsigned
/// counts only digits (so "-1" does not wrap), integers only integers.
void check_numeric_options(CLI::App& app);
/// `serve`: the tuning interface (apps/legtune/serve_command.cpp).
void register_serve_command(CLI::App& app);

/// `legtune simulate` (apps/legtune/simulate_command.cpp): the virtual leg.
void register_simulate_command(CLI::App& app);
/// "1.0,5" → walking task (1.0 m/s, +5 deg): exactly two finite numbers, else an error naming
/// `option`.
Task parse_task_option(std::string_view option, const std::string& text);

/// Adds `--data PATH` ("synthetic" or omitted selects the embedded synthetic population).
CLI::Option* add_data_option(CLI::App* cmd, std::string& spec);
/// Adds the file-loader settings (--mat-signs, --default-mass-kg, --drop-non-finite-strides).
void add_load_options(CLI::App* cmd, data::LoadSettings& settings);

}  // namespace legtune::cli
