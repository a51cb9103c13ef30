#include "legtune/io/profile_file.hpp"

#include <array>
#include <cstdint>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::io {

namespace {

using nlohmann::json;
using package::FieldReader;
using package::load_json_file;
using tuning::kParameters;
using tuning::Profile;

std::string expected_format() {
  std::string s = "\"";
  s.append(kProfileFormat);
  s.push_back('"');
  return s;
}

void check_header(const FieldReader& r, std::string_view where) {
  const json& format = r.value("format", expected_format());
  if (!format.is_string() || format.get<std::string>() != kProfileFormat)
    r.refuse("format", expected_format(), format);
  const json& version = r.value("version", "the integer 1");
  if (!version.is_number_integer()) r.refuse("version", "the integer 1", version);
  // An unsigned value beyond long long (18446744073709551615) must not wrap to a negative one.
  const bool huge = version.is_number_unsigned() &&
                    version.get<std::uint64_t>() > std::uint64_t{kProfileVersion};
  const auto v = huge ? std::int64_t{kProfileVersion} + 1 : version.get<std::int64_t>();
  if (v > kProfileVersion) {
    throw Error(std::string(where) + ": version = " + version.dump() +
                " is newer than this program reads (at most " + std::to_string(kProfileVersion) +
                "): update legtune");
  }
  if (v < 1) throw_out_of_bounds(where, "version", double(v), 1, kProfileVersion);
}

tuning::ClinicalParameters read_parameters(const FieldReader& r) {
  static const auto keys = [] {
    std::array<std::string_view, kParameters.size()> k{};
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = kParameters[i].key;
    return k;
  }();
  r.known_keys(keys);
  tuning::ClinicalParameters p;
  for (const auto& info : kParameters) tuning::value_of(p, info) = r.number(info.key);
  return p;
}

tuning::AdvancedSettings read_advanced(const FieldReader& r) {
  r.known_keys({"split_sit_stand"});
  tuning::AdvancedSettings a;
  if (const auto split = r.optional_boolean("split_sit_stand")) a.split_sit_stand = *split;
  return a;
}

}  // namespace

nlohmann::ordered_json profile_to_json(const Profile& profile) {
  nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
  for (const auto& info : kParameters)
    parameters[std::string(info.key)] = tuning::value_of(profile.parameters, info);
  return nlohmann::ordered_json{
      {"format", kProfileFormat},
      {"version", kProfileVersion},
      {"name", profile.name},
      {"parameters", parameters},
      {"notes", profile.notes},
      {"advanced", {{"split_sit_stand", profile.advanced.split_sit_stand}}}};
}

Profile profile_from_json(const json& j, std::string_view where) {
  const FieldReader r(j, where);
  check_header(r, where);  // format and version first: a future file's keys may differ
  r.known_keys({"format", "version", "name", "parameters", "notes", "advanced"});
  Profile profile;
  profile.name = r.string("name");
  profile.parameters = read_parameters(r.object("parameters"));
  if (r.find("notes") != nullptr) profile.notes = r.string("notes");
  if (r.find("advanced") != nullptr) profile.advanced = read_advanced(r.object("advanced"));
  tuning::validate(profile, where);
  return profile;
}

void save_profile(const std::filesystem::path& path, const Profile& profile) {
  tuning::validate(profile, path.string());
  write_file_atomically(path, profile_to_json(profile).dump(2) + "\n");
}

Profile load_profile(const std::filesystem::path& path) {
  // Duplicate keys, nesting and unrepresentable numbers are refused by parse_json.
  return profile_from_json(load_json_file(path, kProfileFileKind), path.string());
}

}  // namespace legtune::io
