#include "legtune/package/device_settings_file.hpp"

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::package {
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

constexpr auto kJointLimitFields = [](auto&& f, auto& l) {
  control::visit_joint_limit_fields(f, l);
};
constexpr auto kDeviceFields = [](auto&& f, auto& d) { control::visit_device_fields(f, d); };

/// The file keys of the fields `visit` walks, then `extra`.
template <class Visit, class Target>
std::vector<std::string_view> keys_of(Visit visit, Target target,
                                      std::initializer_list<std::string_view> extra = {}) {
  std::vector<std::string_view> keys;
  visit([&](const control::DeviceFieldInfo& f, double&) { keys.push_back(f.file_key); }, target);
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

/// Every field of `target` that `r` holds, converted from its file unit.
template <class Visit, class Target>
void read_fields(const FieldReader& r, Visit visit, Target& target) {
  visit(
      [&](const control::DeviceFieldInfo& f, double& v) {
        if (const auto x = r.optional_number(f.file_key)) v = from_file(*x, f.unit);
      },
      target);
}

}  // namespace

DeviceSettings device_settings_from_json(const nlohmann::json& j, std::string_view where,
                                         const DeviceSettings& base) {
  static const std::vector<std::string_view> device_keys =
      keys_of(kDeviceFields, DeviceSettings{}, {kJointKeys[0], kJointKeys[1]});
  static const std::vector<std::string_view> joint_keys = keys_of(kJointLimitFields, JointLimits{});
  const FieldReader r(j, where);
  r.known_keys(device_keys);
  DeviceSettings d = base;
  read_fields(r, kDeviceFields, d);
  for (std::size_t i = 0; i < 2; ++i) {
    if (r.find(kJointKeys[i]) == nullptr) continue;
    read_fields(r.object(kJointKeys[i]).known_keys(joint_keys), kJointLimitFields, d.joints[i]);
  }
  return d;
}

DeviceSettings load_device_settings(const std::filesystem::path& path, const DeviceSettings& base) {
  return device_settings_from_json(load_json_file(path, kDeviceSettingsFileKind), path.string(),
                                   base);
}

}  // namespace legtune::package
