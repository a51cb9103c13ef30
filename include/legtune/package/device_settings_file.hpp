#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include "legtune/control/device_settings.hpp"
#include "legtune/core/atomic_file.hpp"

// Device settings as JSON, the units in every key (angles in degrees at this edge):
//   {"knee": {"torque_limit_Nm": 150, "angle_min_deg": -20, ...}, "ankle": {...},
//    "stale_input_timeout_s": 0.05, "load_on_N": 80, ...}
// The same table writes the package manifest's "device_limits" and reads `legtune export
// --device FILE`, so the two always agree. A file may set only some keys (the rest keep their
// defaults); an unknown key or a non-number is an error naming it. Ranges are checked when the
// model is compiled (control::validate), with the field, the value and the bound.

namespace legtune::package {

/// Device settings are a few kilobytes.
inline constexpr FileKind kDeviceSettingsFileKind{"device settings file", std::size_t{1} << 20};

nlohmann::json device_settings_json(const control::DeviceSettings& settings);

control::DeviceSettings device_settings_from_json(const nlohmann::json& j, std::string_view where,
                                                  const control::DeviceSettings& base = {});

/// A device settings file: the keys it sets over `base` (the program passes the Open-Source Leg's,
/// io/builtin_device_settings.hpp).
control::DeviceSettings load_device_settings(const std::filesystem::path& path,
                                             const control::DeviceSettings& base = {});

}  // namespace legtune::package
