#pragma once
#include <string_view>

#include "legtune/control/device_settings.hpp"

// The device settings of the default leg, the Open-Source Leg: devices/open_source_leg.json (the
// format of io/device_settings_file.hpp, every key set), built into the program. What
// `legtune export`, `legtune assess` and the tuning interface compile a package with unless a
// device settings file is given; its knee swing gains were chosen with the virtual leg
// (docs/simulation.md). control::DeviceSettings{} holds generic starting values, not a device's.

namespace legtune::package {

/// Where the built-in settings come from (for messages and manifests).
inline constexpr std::string_view kOpenSourceLegSettingsFile = "devices/open_source_leg.json";

/// The Open-Source Leg's device settings, read from the built-in file once.
const control::DeviceSettings& open_source_leg_device_settings();

}  // namespace legtune::package
