#include "legtune/io/builtin_device_settings.hpp"

#include "legtune/io/device_settings_file.hpp"
#include "legtune/io/json_input.hpp"

namespace legtune::io {

namespace detail {
const char* builtin_osl_device_settings_json();  // generated from the file by CMake
}  // namespace detail

const control::DeviceSettings& open_source_leg_device_settings() {
  static const control::DeviceSettings settings = device_settings_from_json(
      parse_json(detail::builtin_osl_device_settings_json(), kOpenSourceLegSettingsFile),
      kOpenSourceLegSettingsFile);
  return settings;
}

}  // namespace legtune::io
