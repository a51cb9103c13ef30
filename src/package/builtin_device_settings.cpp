#include "legtune/package/builtin_device_settings.hpp"

#include "legtune/package/device_settings_file.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::package {

namespace detail {
const char* builtin_osl_device_settings_json();  // generated from the file by CMake
}  // namespace detail

const control::DeviceSettings& open_source_leg_device_settings() {
  static const control::DeviceSettings settings = device_settings_from_json(
      parse_json(detail::builtin_osl_device_settings_json(), kOpenSourceLegSettingsFile),
      kOpenSourceLegSettingsFile);
  return settings;
}

}  // namespace legtune::package
