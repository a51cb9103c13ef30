#include <iostream>
#include <memory>

#include "commands.hpp"
#include "legtune/data/csv_format.hpp"
#include "legtune/data/load.hpp"
#include "legtune/data/reznick_mat.hpp"
#include "legtune/data/summary.hpp"

namespace legtune::cli {

using data::Dataset;
using data::dataset_summary_json;
using data::dataset_summary_text;
using data::load_dataset;
using data::LoadSettings;
using data::MatVersion;
using data::NonFiniteStrides;
using data::parse_mat_sign_convention;
using data::write_csv;
using data::write_reznick_mat;

CLI::Option* add_data_option(CLI::App* cmd, std::string& spec) {
  return cmd->add_option("--data", spec,
                         "data set: a Normalized.mat or CSV file, or 'synthetic' (default: the "
                         "embedded synthetic population)");
}

void add_load_options(CLI::App* cmd, LoadSettings& settings) {
  cmd->add_option_function<std::string>(
         "--mat-signs",
         [&settings](const std::string& name) {
           settings.mat_sign_convention = *parse_mat_sign_convention(name);
         },
         "sign convention of a Normalized.mat file (see docs/data-formats.md); default as-stored")
      ->check(CLI::IsMember({"as-stored", "negate-knee-angle-moment", "negate-hip-knee-moments"}));
  cmd->add_option("--default-mass-kg", settings.default_mass_kg,
                  "body mass assumed for .mat subjects without ParticipantDetails Bodymass")
      ->check(CLI::Range(1.0, 500.0))
      ->capture_default_str();
  cmd->add_flag_callback(
      "--drop-non-finite-strides",
      [&settings] { settings.non_finite_strides = NonFiniteStrides::kDrop; },
      "leave out .mat strides with NaN/Inf samples (default: error)");
}

namespace {

struct DataOptions {
  std::string spec = "synthetic";
  LoadSettings settings;
  bool json = false;
  std::string out;
  std::string mat_version = "7.3";
};

void register_info(CLI::App* data) {
  auto opts = std::make_shared<DataOptions>();
  auto* info = data->add_subcommand("info", "subjects, tasks, strides per task, missing channels");
  add_data_option(info, opts->spec);
  add_load_options(info, opts->settings);
  info->add_flag("--json", opts->json, "print JSON");
  info->callback([opts] {
    const Dataset d = load_dataset(opts->spec, opts->settings);
    if (opts->json) {
      std::cout << dataset_summary_json(d).dump(2) << "\n";
    } else {
      std::cout << dataset_summary_text(d);
    }
  });
}

void register_export_csv(CLI::App* data) {
  auto opts = std::make_shared<DataOptions>();
  auto* cmd = data->add_subcommand(
      "export-csv", "write a data set as long-format CSV (docs/data-formats.md), atomically");
  add_data_option(cmd, opts->spec);
  add_load_options(cmd, opts->settings);
  cmd->add_option("--out", opts->out, "CSV file to write")->required();
  cmd->callback([opts] {
    const Dataset d = load_dataset(opts->spec, opts->settings);
    write_csv(d, opts->out);
    std::cout << "wrote " << opts->out << " (" << d.subjects().size() << " subjects, "
              << d.trials().size() << " trials)\n";
  });
}

void register_export_mat(CLI::App* data) {
  auto opts = std::make_shared<DataOptions>();
  auto* cmd = data->add_subcommand(
      "export-mat", "write a data set in the Reznick 2021 Normalized.mat layout, atomically");
  add_data_option(cmd, opts->spec);
  add_load_options(cmd, opts->settings);
  cmd->add_option("--out", opts->out, "MAT file to write")->required();
  cmd->add_option("--mat-version", opts->mat_version, "MAT file version")
      ->check(CLI::IsMember({"5", "7.3"}))
      ->capture_default_str();
  cmd->callback([opts] {
    const Dataset d = load_dataset(opts->spec, opts->settings);
    const MatVersion v = opts->mat_version == "5" ? MatVersion::kV5 : MatVersion::kV73;
    write_reznick_mat(d, opts->out, v, opts->settings.mat_sign_convention,
                      opts->settings.gravity_mps2);
    std::cout << "wrote " << opts->out << " (MAT " << opts->mat_version << ")\n";
  });
}

}  // namespace

void register_data_commands(CLI::App& app) {
  auto* data = app.add_subcommand("data", "inspect and convert gait data sets");
  data->require_subcommand(1);
  register_info(data);
  register_export_csv(data);
  register_export_mat(data);
}

}  // namespace legtune::cli
