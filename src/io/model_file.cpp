#include "legtune/io/model_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/json_input.hpp"

namespace legtune::io {
namespace {

using nlohmann::json;
constexpr const char* kChecksumKey = "checksum_fnv1a64";

/// A member of an object, or an Error naming the path of the missing field.
const json& member(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": missing field '" + key + "'");
  return j.at(key);
}

double number(const json& j, const std::string& key, const std::string& where) {
  const json& v = member(j, key, where);
  if (!v.is_number()) throw_unexpected(where, key, "a number", json_excerpt(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw_unexpected(where, key, "a finite number", json_excerpt(v));
  return x;
}

int integer(const json& j, const std::string& key, const std::string& where, int lo, int hi) {
  const json& v = member(j, key, where);
  if (!v.is_number_integer()) throw_unexpected(where, key, "an integer", json_excerpt(v));
  const auto x = v.get<long long>();
  if (x < lo || x > hi) throw_out_of_bounds(where, key, static_cast<double>(x), lo, hi);
  return static_cast<int>(x);
}

std::vector<double> numbers(const json& j, const std::string& key, const std::string& where,
                            std::size_t expected_size) {
  const json& v = member(j, key, where);
  if (!v.is_array()) throw_unexpected(where, key, "an array of numbers", v.type_name());
  if (expected_size != 0 && v.size() != expected_size) {
    throw_unexpected(where, key, std::to_string(expected_size) + " values",
                     std::to_string(v.size()));
  }
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      throw_unexpected(where, key, "finite numbers", json_excerpt(x));
    }
    out.push_back(x.get<double>());
  }
  return out;
}

void require_basis(const json& j, std::string_view basis, const std::string& where) {
  const json& b = member(j, "basis", where);
  if (!b.is_string() || b.get<std::string>() != basis) {
    throw_unexpected(where, "basis", std::string(basis), json_excerpt(b));
  }
}

Joint joint_of(const json& j, const std::string& where, Joint expected) {
  const json& v = member(j, "joint", where);
  if (!v.is_string() || parse_joint(v.get<std::string>()) != expected) {
    throw_unexpected(where, "joint", std::string(to_string(expected)), json_excerpt(v));
  }
  return expected;
}

json stance_json(const StanceJointModel& m) {
  return {{"joint", to_string(m.joint)},
          {"basis", kStanceBasis},
          {"order", m.order},
          {"speeds_mps", m.speeds_mps},
          {"inclines_deg", m.inclines_deg},
          {"toe_off_phase", m.toe_off_phase},
          {"stiffness_Nm_per_rad_kg", m.stiffness},
          {"equilibrium_torque_Nm_per_kg", m.equilibrium_torque},
          {"damping_Nms_per_rad_kg", m.damping},
          {"stiffness_min_Nm_per_rad_kg", m.stiffness_min},
          {"damping_min_Nms_per_rad_kg", m.damping_min},
          {"damping_max_Nms_per_rad_kg", m.damping_max}};
}

void require_ascending(const std::vector<double>& v, const std::string& where, const char* key) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1]))
      throw_unexpected(where, key, "strictly ascending values", format_number(v[i]));
  }
}

StanceJointModel stance_from(const json& j, Joint joint) {
  const std::string where = "model file: stance." + std::string(to_string(joint));
  require_basis(j, kStanceBasis, where);
  StanceJointModel m;
  m.joint = joint_of(j, where, joint);
  m.order = integer(j, "order", where, 0, kMaxPolynomialOrder);
  m.speeds_mps = numbers(j, "speeds_mps", where, 0);
  m.inclines_deg = numbers(j, "inclines_deg", where, 0);
  if (m.speeds_mps.empty() || m.inclines_deg.empty()) throw Error(where + ": empty task grid");
  require_ascending(m.speeds_mps, where, "speeds_mps");
  require_ascending(m.inclines_deg, where, "inclines_deg");
  const std::size_t nodes = m.speeds_mps.size() * m.inclines_deg.size();
  const std::size_t coeffs = nodes * static_cast<std::size_t>(m.order + 1);
  m.toe_off_phase = numbers(j, "toe_off_phase", where, nodes);
  for (double t : m.toe_off_phase) {
    if (!(t > 0.0 && t < 1.0)) throw_out_of_bounds(where, "toe_off_phase", t, 0.0, 1.0);
  }
  m.stiffness = numbers(j, "stiffness_Nm_per_rad_kg", where, coeffs);
  m.equilibrium_torque = numbers(j, "equilibrium_torque_Nm_per_kg", where, coeffs);
  m.damping = numbers(j, "damping_Nms_per_rad_kg", where, coeffs);
  m.stiffness_min = numbers(j, "stiffness_min_Nm_per_rad_kg", where, 0);
  m.damping_min = numbers(j, "damping_min_Nms_per_rad_kg", where, m.stiffness_min.size());
  m.damping_max = numbers(j, "damping_max_Nms_per_rad_kg", where, m.stiffness_min.size());
  return m;
}

json swing_json(const SwingJointModel& m) {
  return {{"joint", to_string(m.joint)},
          {"basis", kSwingBasis},
          {"speed_degree", m.speed_degree},
          {"incline_degree", m.incline_degree},
          {"speed_min_mps", m.speed_min_mps},
          {"speed_max_mps", m.speed_max_mps},
          {"incline_min_deg", m.incline_min_deg},
          {"incline_max_deg", m.incline_max_deg},
          {"weights_rad", m.weights}};
}

SwingJointModel swing_from(const json& j, Joint joint) {
  const std::string where = "model file: swing." + std::string(to_string(joint));
  require_basis(j, kSwingBasis, where);
  SwingJointModel m;
  m.joint = joint_of(j, where, joint);
  m.speed_degree = integer(j, "speed_degree", where, 0, kMaxBernsteinDegree);
  m.incline_degree = integer(j, "incline_degree", where, 0, kMaxBernsteinDegree);
  m.speed_min_mps = number(j, "speed_min_mps", where);
  m.speed_max_mps = number(j, "speed_max_mps", where);
  m.incline_min_deg = number(j, "incline_min_deg", where);
  m.incline_max_deg = number(j, "incline_max_deg", where);
  m.weights = numbers(
      j, "weights_rad", where,
      static_cast<std::size_t>(kFourierFunctions * (m.speed_degree + 1) * (m.incline_degree + 1)));
  return m;
}

json sit_stand_json(const SitStandJointModel& m) {
  return {{"joint", to_string(m.joint)},
          {"basis", kSitStandBasis},
          {"order", m.order},
          {"stiffness_Nm_per_rad_kg", m.stiffness},
          {"damping_Nms_per_rad_kg", m.damping},
          {"equilibrium_torque_1_Nm_per_kg", m.equilibrium_torque_1},
          {"equilibrium_torque_2_Nm_per_kg", m.equilibrium_torque_2},
          {"saturation_velocity_rad_s", m.saturation_velocity_rad_s},
          {"velocity_direction", m.velocity_direction},
          {"velocity_dependent", m.velocity_dependent},
          {"stiffness_min_Nm_per_rad_kg", m.stiffness_min},
          {"damping_min_Nms_per_rad_kg", m.damping_min},
          {"damping_max_Nms_per_rad_kg", m.damping_max}};
}

SitStandJointModel sit_stand_from(const json& j, Joint joint) {
  const std::string where = "model file: sit_stand." + std::string(to_string(joint));
  require_basis(j, kSitStandBasis, where);
  SitStandJointModel m;
  m.joint = joint_of(j, where, joint);
  m.order = integer(j, "order", where, 0, kMaxPolynomialOrder);
  const auto n = static_cast<std::size_t>(m.order + 1);
  m.stiffness = numbers(j, "stiffness_Nm_per_rad_kg", where, n);
  m.damping = numbers(j, "damping_Nms_per_rad_kg", where, n);
  m.equilibrium_torque_1 = numbers(j, "equilibrium_torque_1_Nm_per_kg", where, n);
  m.equilibrium_torque_2 = numbers(j, "equilibrium_torque_2_Nm_per_kg", where, n);
  m.saturation_velocity_rad_s = number(j, "saturation_velocity_rad_s", where);
  if (!(m.saturation_velocity_rad_s > 0.0)) {
    throw_out_of_bounds(where, "saturation_velocity_rad_s", m.saturation_velocity_rad_s, 1e-9,
                        INFINITY);
  }
  m.velocity_direction = number(j, "velocity_direction", where);
  const json& vd = member(j, "velocity_dependent", where);
  if (!vd.is_boolean()) throw_unexpected(where, "velocity_dependent", "true or false", json_excerpt(vd));
  m.velocity_dependent = vd.get<bool>();
  m.stiffness_min = number(j, "stiffness_min_Nm_per_rad_kg", where);
  m.damping_min = number(j, "damping_min_Nms_per_rad_kg", where);
  m.damping_max = number(j, "damping_max_Nms_per_rad_kg", where);
  return m;
}

std::string checksum_of(json j) {
  j.erase(kChecksumKey);
  return fmt::format("{:016x}", fnv1a64(j.dump()));
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

json to_json(const GaitModel& m) {
  json j;
  for (Joint joint : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(joint));
    const std::string name(to_string(joint));
    j["stance"][name] = stance_json(m.stance[i]);
    j["swing"][name] = swing_json(m.swing[i]);
    j["sit_stand"][name] = sit_stand_json(m.sit_stand[i]);
  }
  j["sit_stand_phase"] = {{"thigh_seated_rad", m.sit_stand_phase.thigh_seated_rad},
                          {"thigh_standing_rad", m.sit_stand_phase.thigh_standing_rad}};
  return j;
}

GaitModel gait_model_from_json(const json& j) {
  GaitModel m;
  const std::string where = "model file: model";
  for (Joint joint : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(joint));
    const std::string name(to_string(joint));
    m.stance[i] = stance_from(member(member(j, "stance", where), name, where + ".stance"), joint);
    m.swing[i] = swing_from(member(member(j, "swing", where), name, where + ".swing"), joint);
    m.sit_stand[i] =
        sit_stand_from(member(member(j, "sit_stand", where), name, where + ".sit_stand"), joint);
  }
  const json& p = member(j, "sit_stand_phase", where);
  m.sit_stand_phase.thigh_seated_rad = number(p, "thigh_seated_rad", where + ".sit_stand_phase");
  m.sit_stand_phase.thigh_standing_rad =
      number(p, "thigh_standing_rad", where + ".sit_stand_phase");
  return m;
}

std::string model_file_text(const ModelFile& f) {
  json j = {{"format", kModelFormat},       {"version", kModelFormatVersion},
            {"created_utc", f.created_utc}, {"dataset", f.dataset},
            {"model", to_json(f.model)},    {"settings", f.settings},
            {"profile", f.profile},         {"fit_summary", f.fit_summary}};
  j[kChecksumKey] = checksum_of(j);
  return j.dump(2) + "\n";
}

ModelFile parse_model_file(std::string_view text, std::string_view where_) {
  const std::string where(where_);
  const json j = parse_json(text, where);
  if (!j.is_object()) throw_unexpected(where, "top level", "a JSON object", j.type_name());
  const json& format = member(j, "format", where);
  if (!format.is_string() || format.get<std::string>() != kModelFormat) {
    throw_unexpected(where, "format", std::string(kModelFormat), json_excerpt(format));
  }
  const json& version = member(j, "version", where);
  if (!version.is_number_integer())
    throw_unexpected(where, "version", "an integer", version.dump());
  const bool huge = version.is_number_unsigned() &&
                    version.get<std::uint64_t>() > std::uint64_t{kModelFormatVersion};
  if (huge || version.get<std::int64_t>() > kModelFormatVersion ||
      version.get<std::int64_t>() < 1) {
    throw Error(where + ": version = " + version.dump() + " is not supported (this legtune reads " +
                "versions 1 to " + std::to_string(kModelFormatVersion) +
                "; a newer file needs a newer legtune)");
  }
  const json& stored = member(j, kChecksumKey, where);
  const std::string actual = checksum_of(j);
  if (!stored.is_string() || stored.get<std::string>() != actual) {
    throw Error(where + ": checksum mismatch (" + kChecksumKey + " = " + json_excerpt(stored) +
                ", content hashes to \"" + actual + "\"): the file was altered or is corrupt");
  }
  ModelFile f;
  f.model = gait_model_from_json(member(j, "model", where));
  f.settings = member(j, "settings", where);
  f.profile = member(j, "profile", where);
  f.fit_summary = member(j, "fit_summary", where);
  const json& created = member(j, "created_utc", where);
  if (!created.is_string()) throw_unexpected(where, "created_utc", "a string", json_excerpt(created));
  f.created_utc = created.get<std::string>();
  if (j.contains("dataset") && j["dataset"].is_string())
    f.dataset = j["dataset"].get<std::string>();
  return f;
}

void save_model_file(const std::filesystem::path& path, const ModelFile& file) {
  write_file_atomically(path, model_file_text(file));
}

ModelFile load_model_file(const std::filesystem::path& path) {
  return parse_model_file(read_file(path, kModelFileKind), path.string());
}

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace legtune::io
