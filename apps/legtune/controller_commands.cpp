#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "legtune/assess/controller_replay.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/load.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/package/device_settings_file.hpp"

namespace legtune::cli {

using data::Dataset;
using data::kSyntheticLabel;
using data::load_dataset;
using data::Trial;

/// "1.0,5" → walking task (1.0 m/s, +5 deg). Exactly two finite numbers: "1.0,0,5" is an error.
Task parse_task_option(std::string_view option, const std::string& text) {
  const auto fail = [&] {
    throw_unexpected(option, "value", "SPEED_MPS,INCLINE_DEG (e.g. 1.0,0)",
                     "'" + text + "'");
  };
  const auto comma = text.find(',');
  if (comma == std::string::npos) fail();
  double values[2] = {0.0, 0.0};
  const std::string_view parts[2] = {std::string_view(text).substr(0, comma),
                                     std::string_view(text).substr(comma + 1)};
  for (int i = 0; i < 2; ++i) {
    const std::string_view p = parts[i];
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), values[i]);
    if (p.empty() || ec != std::errc{} || end != p.data() + p.size() || !std::isfinite(values[i]))
      fail();
  }
  return walking_task(values[0], values[1]);
}

namespace {

void register_check(CLI::App* controller) {
  struct Options {
    std::string dir;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* check =
      controller->add_subcommand("check", "validate a controller package and describe it");
  check->add_option("DIR", o->dir, "package directory")->required();
  check->add_flag("--json", o->json, "print the manifest as JSON");
  check->callback([o] {
    const package::LoadedPackage p = package::read_controller_package(o->dir);
    if (o->json) {
      nlohmann::json j = p.summary.manifest;
      j["check"] = "ok";
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << package::describe_package(p);
    }
  });
}

/// The profile's name from the model file (its profile JSON is opaque to the model file).
std::string profile_name(const io::ModelFile& file) {
  if (file.profile.is_null()) return "normative (no profile)";
  if (file.profile.is_object() && file.profile.contains("name") &&
      file.profile["name"].is_string()) {
    return file.profile["name"].get<std::string>();
  }
  return "unnamed profile";
}

void register_export(CLI::App& app) {
  struct Options {
    std::string model, out, device;
    double mass_kg = 75.0;
    bool c_source = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "export", "write the leg's controller package (binary model, manifest, optional C source)");
  cmd->add_option("--model", o->model, "model file (legtune-model JSON)")->required();
  cmd->add_option("--out", o->out, "package directory")->required();
  cmd->add_option("--mass", o->mass_kg,
                  "the user's mass in kg (scales the per-kg model; default 75)");
  cmd->add_flag("--c-source", o->c_source, "also write legtune_model.c with the model baked in");
  cmd->add_option("--device", o->device,
                  "device settings JSON (limits, timing, thresholds; units in the keys; keys not "
                  "given keep the Open-Source Leg's, devices/open_source_leg.json; see "
                  "docs/controller.md)");
  cmd->callback([o] {
    const io::ModelFile file = io::load_model_file(o->model);
    const control::DeviceSettings& osl = package::open_source_leg_device_settings();
    const control::DeviceSettings device =
        o->device.empty() ? osl : package::load_device_settings(o->device, osl);
    // Validates: sizes within the controller's fixed maxima, values, device settings, mass.
    const auto compiled = std::make_unique<control::ControllerModel>(
        control::compile_controller_model(file.model, o->mass_kg, device));
    package::PackageInfo info;
    info.profile = profile_name(file);
    info.source_model = o->model;
    const package::PackageSummary s =
        package::write_controller_package(o->out, *compiled, info, o->c_source);
    std::cout << "wrote " << s.dir.string() << ": " << package::kPackageModelFile << " ("
              << s.model_bytes << " bytes, CRC-32 " << package::crc32_hex(s.model_crc32) << "), "
              << package::kPackageManifestFile
              << (o->c_source ? std::string(", ") + package::kPackageCSourceFile : std::string())
              << "\n";
  });
}

struct ReplayOptions {
  std::string package, data = "synthetic", subject, trace_out, trace_task = "1.0,0";
  double rate_hz = 200.0;
  std::size_t warmup = 3;
  bool json = false;
};

std::optional<std::size_t> replay_subject(const Dataset& data, const std::string& id) {
  if (id.empty()) return std::nullopt;
  const auto subject = data.subject_index(id);
  if (!subject) throw_unexpected("replay", "--subject", "a subject of the data set", id);
  return subject;
}

/// Runs one trial again, tick by tick, and writes its trace CSV; returns what the report says of
/// it.
nlohmann::json write_replay_trace(control::Controller& controller, const Dataset& data,
                                  std::size_t subject, const Task& task,
                                  const assess::ReplaySettings& settings, const std::string& out) {
  const Trial* trial = data.find(subject, task);
  if (!trial)
    throw_unexpected("replay", "--trace-task", "a task the subject walked", describe(task));
  const assess::ReplayTrace trace =
      assess::run_trial(controller, *trial, data.subjects()[subject].mass_kg, settings);
  write_file_atomically(out, assess::trace_csv(trace));
  return {{"file", out},
          {"subject", data.subjects()[subject].id},
          {"task", describe(task)},
          {"ticks", trace.ticks.size()}};
}

void print_replay_report(const assess::ReplayReport& report, const std::string& package,
                         const Dataset& data) {
  std::printf("replay of %zu trials (%zu scored strides, %.0f Hz) through %s\n", report.trials,
              report.strides, report.rate_hz, package.c_str());
  std::printf("  phase estimate RMSE: %.2f %% of the cycle (worst trial %.2f %%)\n",
              report.phase_rmse_pct, report.worst_trial_phase_rmse_pct);
  std::printf("  heel strike timing: mean %.1f ms, max %.1f ms, %zu missed\n",
              report.heel_strike.mean_abs_ms, report.heel_strike.max_abs_ms,
              report.heel_strike.missed);
  std::printf("  toe-off timing:     mean %.1f ms, max %.1f ms, %zu missed\n",
              report.toe_off.mean_abs_ms, report.toe_off.max_abs_ms, report.toe_off.missed);
  std::printf("  safety events: %zu (%zu ticks with a fault flag)\n", report.safety_events,
              report.fault_ticks);
  std::printf("  commanded torque RMSE vs the able-bodied reference (N*m/kg):\n");
  for (const assess::TaskJointTorqueError& e : report.torque) {
    std::printf("    %-24s %-5s %.3f (reference RMS %.3f)\n", describe(e.task).c_str(),
                std::string(to_string(e.joint)).c_str(), e.rmse_Nm_per_kg,
                e.reference_rms_Nm_per_kg);
  }
  if (data.synthetic()) std::printf("  data: %s\n", kSyntheticLabel);
}

void run_replay(const ReplayOptions& o) {
  const Task trace_task = parse_task_option("--trace-task", o.trace_task);  // checked before anything runs
  const package::LoadedPackage p = package::read_controller_package(o.package);
  if (!p.model->activities.walking) {
    throw Error("replay: " + o.package +
                " has no walking model (activities.walking = false: "
                "it was fitted without walking trials); replay walks only, so export a model "
                "fitted with walking trials");
  }
  const Dataset data = load_dataset(o.data);
  const std::optional<std::size_t> subject = replay_subject(data, o.subject);
  assess::ReplaySettings settings;
  settings.rate_hz = o.rate_hz;
  settings.warmup_strides = o.warmup;
  auto controller = std::make_unique<control::Controller>(*p.model);
  const assess::ReplayReport report = assess::replay_dataset(*controller, data, subject, settings);
  nlohmann::json j = assess::to_json(report);
  j["package"] = o.package;
  j["model_crc32"] = package::crc32_hex(p.summary.model_crc32);
  j["data"] = data.source();
  if (data.synthetic()) j["data_label"] = kSyntheticLabel;
  if (!o.trace_out.empty()) {
    j["trace"] = write_replay_trace(*controller, data, subject.value_or(0), trace_task, settings,
                                    o.trace_out);
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_replay_report(report, o.package, data);
  }
}

void register_replay(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  auto* replay = app.add_subcommand(
      "replay", "run recorded walking trials through the exported controller tick by tick");
  replay->add_option("--package", o->package, "controller package directory")->required();
  add_data_option(replay, o->data);
  replay->add_option("--subject", o->subject, "only this subject (e.g. AB01)");
  replay->add_option("--rate-hz", o->rate_hz, "control rate (default 200 Hz)");
  replay->add_option("--warmup-strides", o->warmup, "strides per trial left out of the metrics");
  replay->add_option("--trace-out", o->trace_out,
                     "write the tick-by-tick inputs and outputs of one trial as CSV");
  replay->add_option("--trace-task", o->trace_task,
                     "the trial traced: SPEED_MPS,INCLINE_DEG of the (first) subject");
  replay->add_flag("--json", o->json, "print JSON");
  replay->callback([o] { run_replay(*o); });
}

}  // namespace

void register_controller_commands(CLI::App& app) {
  auto* controller = app.add_subcommand("controller", "inspect exported controller packages");
  controller->require_subcommand(1);
  register_check(controller);
  register_replay(app);
  register_export(app);
}

}  // namespace legtune::cli
