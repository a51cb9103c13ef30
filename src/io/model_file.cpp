#include "legtune/io/model_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/model_check.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::io {
namespace {

using nlohmann::json;
using package::FieldReader;
using package::json_excerpt;
using package::parse_json;
constexpr const char* kChecksumKey = "checksum_fnv1a64";

/// A string member that must be `expected`.
void require_word(const FieldReader& r, std::string_view key, std::string_view expected) {
  const json& v = r.value(key, expected);
  if (!v.is_string() || v.get<std::string>() != expected) r.refuse(key, expected, v);
}

/// A model field from its JSON value: type checked here; sizes and ranges are the validator's
/// (core/model_check.hpp), after the whole model is read.
struct ReadField {
  const FieldReader& r;
  void operator()(const FieldInfo& f, int& x) const {
    // Any int: the range is the validator's, so every loader reports it the same way.
    x = static_cast<int>(
        r.integer(f.key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  }
  void operator()(const FieldInfo& f, double& x) const { x = r.number(f.key); }
  void operator()(const FieldInfo& f, bool& x) const { x = r.boolean(f.key); }
  void operator()(const FieldInfo& f, std::vector<double>& x) const {
    const json& v = r.value(f.key, "an array of numbers");
    if (!v.is_array()) r.refuse(f.key, "an array of numbers", v);
    x.clear();
    for (const json& e : v) {
      if (!e.is_number() || !std::isfinite(e.get<double>())) r.refuse(f.key, "finite numbers", e);
      x.push_back(e.get<double>());
    }
  }
};

/// A model field as its JSON value.
struct WriteField {
  json& j;
  template <class T>
  void operator()(const FieldInfo& f, const T& x) const {
    j[std::string(f.key)] = x;
  }
};

/// One piece as JSON: the joint, the basis its coefficients are in, then its fields.
template <class Piece, class Visit>
json piece_json(const Piece& m, std::string_view basis, Visit visit) {
  json j = {{"joint", to_string(m.joint)}, {"basis", basis}};
  visit(WriteField{j}, m);
  return j;
}

template <class Piece, class Visit>
Piece piece_from(const FieldReader& r, std::string_view basis, Joint joint, Visit visit) {
  require_word(r, "basis", basis);
  require_word(r, "joint", to_string(joint));
  Piece m;
  m.joint = joint;
  visit(ReadField{r}, m);
  return m;
}

constexpr auto kStanceFields = [](auto&& f, auto& m) { visit_stance_fields(f, m); };
constexpr auto kSwingFields = [](auto&& f, auto& m) { visit_swing_fields(f, m); };
constexpr auto kSitStandFields = [](auto&& f, auto& m) { visit_sit_stand_fields(f, m); };

std::string checksum_of(json j) {
  j.erase(kChecksumKey);
  return fmt::format("{:016x}", fnv1a64(j.dump()));
}

}  // namespace

json to_json(const GaitModel& m) {
  json j;
  visit_activity_fields(WriteField{j["activities"]}, m.activities);
  // Only the pieces of the activities the model holds.
  for (Joint joint : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(joint));
    const std::string name(to_string(joint));
    if (m.activities.walking) {
      j["stance"][name] = piece_json(m.stance[i], kStanceBasis, kStanceFields);
      j["swing"][name] = piece_json(m.swing[i], kSwingBasis, kSwingFields);
    }
    if (m.activities.sit_stand) {
      j["sit_stand"][name] = piece_json(m.sit_stand[i], kSitStandBasis, kSitStandFields);
    }
  }
  if (m.activities.sit_stand) {
    visit_phase_map_fields(WriteField{j["sit_stand_phase"]}, m.sit_stand_phase);
  }
  return j;
}

GaitModel gait_model_from_json(const json& j, std::string_view source) {
  GaitModel m;
  const FieldReader model(j, source, "model");
  // Version 1 files have no "activities": they hold every piece.
  if (model.find("activities") != nullptr)
    visit_activity_fields(ReadField{model.object("activities")}, m.activities);
  for (Joint joint : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(joint));
    const std::string name(to_string(joint));
    auto piece = [&](const char* kind) { return model.object(kind).object(name); };
    if (m.activities.walking) {
      m.stance[i] =
          piece_from<StanceJointModel>(piece("stance"), kStanceBasis, joint, kStanceFields);
      m.swing[i] = piece_from<SwingJointModel>(piece("swing"), kSwingBasis, joint, kSwingFields);
    }
    if (m.activities.sit_stand) {
      m.sit_stand[i] = piece_from<SitStandJointModel>(piece("sit_stand"), kSitStandBasis, joint,
                                                      kSitStandFields);
    }
  }
  if (m.activities.sit_stand)
    visit_phase_map_fields(ReadField{model.object("sit_stand_phase")}, m.sit_stand_phase);
  require_valid(validate(m), source);
  return m;
}

std::string model_file_text(const ModelFile& f) {
  require_valid(validate(f.model), "model file");  // never write what a reader refuses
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
  const FieldReader r(j, where);
  require_word(r, "format", kModelFormat);
  const json& version = r.value("version", "an integer");
  if (!version.is_number_integer()) r.refuse("version", "an integer", version);
  const bool huge = version.is_number_unsigned() &&
                    version.get<std::uint64_t>() > std::uint64_t{kModelFormatVersion};
  if (huge || version.get<std::int64_t>() > kModelFormatVersion ||
      version.get<std::int64_t>() < 1) {
    throw Error(where + ": version = " + version.dump() + " is not supported (this legtune reads " +
                "versions 1 to " + std::to_string(kModelFormatVersion) +
                "; a newer file needs a newer legtune)");
  }
  const json& stored = r.value(kChecksumKey, "a string");
  const std::string actual = checksum_of(j);
  if (!stored.is_string() || stored.get<std::string>() != actual) {
    throw Error(where + ": checksum mismatch (" + kChecksumKey + " = " + json_excerpt(stored) +
                ", content hashes to \"" + actual + "\"): the file was altered or is corrupt");
  }
  ModelFile f;
  f.model = gait_model_from_json(r.value("model", "an object"), where);
  f.settings = r.value("settings", "an object");
  f.profile = r.value("profile", "an object");
  f.fit_summary = r.value("fit_summary", "an object");
  f.created_utc = r.string("created_utc");
  if (const json* dataset = r.find("dataset"); dataset != nullptr && dataset->is_string())
    f.dataset = dataset->get<std::string>();
  return f;
}

void save_model_file(const std::filesystem::path& path, const ModelFile& file) {
  write_file_atomically(path, model_file_text(file));
}

ModelFile load_model_file(const std::filesystem::path& path) {
  return parse_model_file(read_file(path, kModelFileKind), path.string());
}

}  // namespace legtune::io
