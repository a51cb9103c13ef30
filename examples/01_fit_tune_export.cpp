// Example 01, the clinic's side: fit a controller model from gait data, tune it with a clinical
// profile, and export the package the leg loads. Everything goes through the legtune library.
//
//   example_01_fit_tune_export OUT_DIR
//
// writes OUT_DIR/baseline.json and OUT_DIR/tuned.json (model files), OUT_DIR/baseline and
// OUT_DIR/tuned (controller packages), and OUT_DIR/walk_osl_log.csv: one recorded walking trial
// in the Open-Source Leg's units, standing in for a log from the leg (example 02 replays it).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "legtune/assess/controller_replay.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/load.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/tuning/presets.hpp"
#include "legtune/tuning/session.hpp"

using namespace legtune;

namespace {

/// A model file and a package for the leg from a tuning session's current model.
void save_and_export(const tuning::TuningSession& session, const tuning::Profile& profile,
                     const std::filesystem::path& dir, const char* name, double mass_kg) {
  io::ModelFile file;
  file.model = session.model();
  file.profile = io::profile_to_json(profile);
  file.dataset = "synthetic";
  file.created_utc = io::utc_now_iso8601();
  io::save_model_file(dir / (std::string(name) + ".json"), file);  // validated, written atomically

  // Compiling validates again with the user's mass and the device settings (limits, thresholds):
  // the leg never receives a model that failed validation. These are the Open-Source Leg's
  // (devices/open_source_leg.json); for other hardware, package::load_device_settings(your file).
  const control::DeviceSettings& device = package::open_source_leg_device_settings();
  auto compiled = std::make_unique<control::ControllerModel>(
      control::compile_controller_model(file.model, mass_kg, device));
  package::PackageInfo info;
  info.profile = profile.name;
  const package::PackageSummary s =
      package::write_controller_package(dir / name, *compiled, info, /*with_c_source=*/false);
  std::printf("exported %s: %zu bytes, CRC-32 %s\n", s.dir.c_str(), s.model_bytes,
              package::crc32_hex(s.model_crc32).c_str());
}

/// One walking trial as the leg's logger would record it at 200 Hz, in the Open-Source Leg's
/// units: radians, and the load cell's axial force Fz, which reads NEGATIVE when the leg is loaded
/// (legtune's load is positive when loaded; example 02 converts).
void write_osl_log(const data::Dataset& data, const std::filesystem::path& path) {
  const std::size_t subject = 0;
  const data::Trial* trial = data.find(subject, walking_task(1.0, 0.0));
  const auto ticks = assess::resample_trial(*trial, data.subjects()[subject].mass_kg);
  std::string csv =
      "time_s,knee_angle_rad,knee_velocity_rad_s,ankle_angle_rad,ankle_velocity_rad_s,"
      "thigh_angle_rad,thigh_velocity_rad_s,loadcell_fz_N\n";
  char line[256];
  for (const assess::ReplayTick& t : ticks) {
    std::snprintf(line, sizeof line, "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t.time_s,
                  deg_to_rad(t.knee_angle_deg), deg_to_rad(t.knee_velocity_deg_s),
                  deg_to_rad(t.ankle_angle_deg), deg_to_rad(t.ankle_velocity_deg_s),
                  deg_to_rad(t.thigh_angle_deg), deg_to_rad(t.thigh_velocity_deg_s), -t.load_N);
    csv += line;
  }
  write_file_atomically(path, csv);
  std::printf("wrote %s: %zu ticks of %s walking at 1.0 m/s, level\n", path.c_str(), ticks.size(),
              data.subjects()[subject].id.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  try {
    // 1. Data: the embedded synthetic population (or a path to a Reznick et al. .mat or a CSV).
    const data::Dataset data = data::load_dataset("synthetic");

    // 2. A tuning session fits the untuned (normative) model once and keeps every fit's cache.
    tuning::TuningSession session(data);
    const fit::FitReport report = session.report();
    std::printf("baseline fit: stance VAF knee %.3f, ankle %.3f\n", report.stance_vaf[0],
                report.stance_vaf[1]);
    tuning::Profile normative;
    normative.name = "normative";
    save_and_export(session, normative, out, "baseline", 75.0);

    // 3. A clinical profile (here a built-in preset: more push-off); applying it re-solves only
    //    the model pieces the changed parameters dirty (tuning::kParameters names them).
    const tuning::Profile profile = tuning::profile_from_preset(*tuning::find_preset("push-off-high"));
    const tuning::Regeneration regen = session.apply(profile.parameters);
    for (const std::string& piece : regen.regenerated()) {
      std::printf("regenerated %s\n", piece.c_str());
    }
    std::printf("regeneration took %.1f ms\n", regen.total_ms);
    save_and_export(session, profile, out, "tuned", 75.0);

    // 4. A recorded walk for example 02.
    write_osl_log(data, out / "walk_osl_log.csv");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
