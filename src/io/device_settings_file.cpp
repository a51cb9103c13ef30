#include "legtune/io/device_settings_file.hpp"

#include <algorithm>
#include <iterator>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/io/json_input.hpp"

namespace legtune::io {
namespace {

using control::DeviceSettings;
using control::JointLimits;

constexpr const char* kJointKeys[2] = {"knee", "ankle"};

double to_file(double v, control::FileUnit u) {
  return u == control::FileUnit::kDegrees ? rad_to_deg(v) : v;
}
double from_file(double v, control::FileUnit u) {
  return u == control::FileUnit::kDegrees ? deg_to_rad(v) : v;
}

double number(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.is_number()) throw_unexpected(where, key, "a number", json_excerpt(j));
  return j.get<double>();
}

}  // namespace

nlohmann::json device_settings_json(const DeviceSettings& d) {
  nlohmann::json out = nlohmann::json::object();
  auto write_to = [](nlohmann::json& j) {
    return [&j](const control::DeviceFieldInfo& f, double v) {
      j[std::string(f.file_key)] = to_file(v, f.unit);
    };
  };
  for (std::size_t i = 0; i < 2; ++i) {
    nlohmann::json& joint = out[kJointKeys[i]] = nlohmann::json::object();
    control::visit_joint_limit_fields(write_to(joint), d.joints[i]);
  }
  control::visit_device_fields(write_to(out), d);
  return out;
}

namespace {

/// Sets the field of `fields` (a visitor over `target`) whose file key is `key`; false if none is.
template <class Visit, class Target>
bool set_field(Visit visit, Target& target, const std::string& key, const nlohmann::json& value,
               const std::string& where, const std::string& path) {
  bool found = false;
  visit(
      [&](const control::DeviceFieldInfo& f, double& v) {
        if (found || f.file_key != key) return;
        v = from_file(number(value, where, path), f.unit);
        found = true;
      },
      target);
  return found;
}

constexpr auto kJointLimitFields = [](auto&& f, auto& l) { control::visit_joint_limit_fields(f, l); };
constexpr auto kDeviceFields = [](auto&& f, auto& d) { control::visit_device_fields(f, d); };

}  // namespace

DeviceSettings device_settings_from_json(const nlohmann::json& j, std::string_view where_view,
                                         const DeviceSettings& base) {
  const std::string where(where_view);
  if (!j.is_object()) throw_unexpected(where, "device settings", "a JSON object", json_excerpt(j));
  DeviceSettings d = base;
  for (const auto& [key, value] : j.items()) {
    const auto joint = std::find(std::begin(kJointKeys), std::end(kJointKeys), key);
    if (joint == std::end(kJointKeys)) {
      if (!set_field(kDeviceFields, d, key, value, where, key))
        throw_unexpected(where, key, "a known device settings key", "unknown key");
      continue;
    }
    if (!value.is_object())
      throw_unexpected(where, key, "an object of joint limits", json_excerpt(value));
    JointLimits& limits = d.joints[static_cast<std::size_t>(joint - std::begin(kJointKeys))];
    for (const auto& [jkey, jvalue] : value.items()) {
      if (!set_field(kJointLimitFields, limits, jkey, jvalue, where, key + "." + jkey))
        throw_unexpected(where, key + "." + jkey, "a known joint limit key", "unknown key");
    }
  }
  return d;
}

DeviceSettings load_device_settings(const std::filesystem::path& path, const DeviceSettings& base) {
  return device_settings_from_json(load_json_file(path, kDeviceSettingsFileKind), path.string(),
                                   base);
}

}  // namespace legtune::io
