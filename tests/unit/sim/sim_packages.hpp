#pragma once
// Packages for the virtual leg's tests and benchmark: the synthetic population fitted, tuned and
// exported the way `legtune export` does it (compile with the device settings and a mass, write
// the package; the device settings are the Open-Source Leg's file unless given), into a fresh
// temporary directory.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "legtune/control/controller_model.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/tuning/session.hpp"

namespace legtune::test {

inline std::filesystem::path fresh_sim_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("legtune_sim_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path export_sim_package(
    const GaitModel& model, const std::filesystem::path& dir, const std::string& name,
    const control::DeviceSettings& device = package::open_source_leg_device_settings(),
    double mass_kg = 75.0) {
  const auto compiled = std::make_unique<control::ControllerModel>(
      control::compile_controller_model(model, mass_kg, device));
  package::PackageInfo info;
  info.profile = name;
  info.created_utc = "2026-01-01T00:00:00Z";
  package::write_controller_package(dir / name, *compiled, info, false);
  return dir / name;
}

}  // namespace legtune::test
