#include "legtune/data/reznick_mat.hpp"

#include <matio.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/sign_check.hpp"
#include "loader_common.hpp"
#include "mat_v5_check.hpp"

namespace legtune::data {
namespace {

constexpr std::size_t kPlanes = 3;
constexpr std::size_t kSagittal = 0;       // plane 1 of angles and moments
constexpr std::size_t kForceVertical = 1;  // column 2 of forceplates.Force

/// Where a stored array goes in the data model.
struct FieldMap {
  const char* group;  ///< jointAngles, jointMoments, forceplates
  const char* name;
  Channel channel;
};
constexpr FieldMap kDirectFields[] = {
    {"jointAngles", "HipAngles", Channel::kHipAngle},
    {"jointAngles", "KneeAngles", Channel::kKneeAngle},
    {"jointAngles", "AnkleAngles", Channel::kAnkleAngle},
    {"jointMoments", "HipMoment", Channel::kHipMoment},
    {"jointMoments", "KneeMoment", Channel::kKneeMoment},
    {"jointMoments", "AnkleMoment", Channel::kAnkleMoment},
    {"forceplates", "Force", Channel::kVerticalGrf},
};
constexpr const char* kPelvisField = "PelvisAngles";  // jointAngles; gives the thigh angle
constexpr const char* kWalkMode = "Walk";
constexpr const char* kSitStandMode = "SitStand";
constexpr const char* kDetailsField = "ParticipantDetails";
constexpr const char* kMassRow = "Bodymass";
constexpr std::pair<const char*, Activity> kSitStandKeys[] = {
    {"sitToStand", Activity::kSitToStand}, {"standToSit", Activity::kStandToSit}};

struct FileCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, FileCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

std::optional<double> parse_key_number(std::string_view digits) {
  std::string text(digits);
  std::replace(text.begin(), text.end(), 'x', '.');
  if (text.empty() || text.front() == '.' || text.back() == '.') return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(v) || v < 0) {
    return std::nullopt;
  }
  return v;
}

std::string key_number(double v) {
  std::string text = format_number(std::abs(v));
  std::replace(text.begin(), text.end(), '.', 'x');
  return text;
}

// ---- Reading ---------------------------------------------------------------------------------

std::vector<std::string> field_names(matvar_t* s) {
  std::vector<std::string> out;
  if (s == nullptr || s->class_type != MAT_C_STRUCT) return out;
  char* const* names = Mat_VarGetStructFieldnames(s);
  for (unsigned i = 0; names != nullptr && i < Mat_VarGetNumberOfFields(s); ++i) {
    out.emplace_back(names[i]);
  }
  return out;
}

matvar_t* field(matvar_t* s, const char* name) {
  if (s == nullptr || s->class_type != MAT_C_STRUCT) return nullptr;
  return Mat_VarGetStructFieldByName(s, name, 0);
}

bool is_empty(const matvar_t* v) {
  for (int d = 0; d < v->rank; ++d) {
    if (v->dims[d] == 0) return true;
  }
  return v->rank == 0;
}

std::string shape_of(const matvar_t* v) {
  std::string s;
  for (int d = 0; d < v->rank; ++d) s += (d ? " x " : "") + std::to_string(v->dims[d]);
  return s;
}

std::size_t element_count(const matvar_t* v) {
  std::size_t n = 1;
  for (int d = 0; d < v->rank; ++d) n *= v->dims[d];
  return n;
}

double element(const matvar_t* v, std::size_t i) {
  switch (v->data_type) {
    case MAT_T_DOUBLE:
      return static_cast<const double*>(v->data)[i];
    case MAT_T_SINGLE:
      return static_cast<const float*>(v->data)[i];
    case MAT_T_INT8:
      return static_cast<const std::int8_t*>(v->data)[i];
    case MAT_T_UINT8:
      return static_cast<const std::uint8_t*>(v->data)[i];
    case MAT_T_INT16:
      return static_cast<const std::int16_t*>(v->data)[i];
    case MAT_T_UINT16:
      return static_cast<const std::uint16_t*>(v->data)[i];
    case MAT_T_INT32:
      return static_cast<const std::int32_t*>(v->data)[i];
    case MAT_T_UINT32:
      return static_cast<const std::uint32_t*>(v->data)[i];
    default:
      return std::nan("");
  }
}

bool is_real_numeric(const matvar_t* v) {
  const bool numeric = v->class_type == MAT_C_DOUBLE || v->class_type == MAT_C_SINGLE ||
                       (v->class_type >= MAT_C_INT8 && v->class_type <= MAT_C_UINT32);
  return numeric && !v->isComplex && v->data != nullptr;
}

std::optional<std::string> char_value(const matvar_t* v) {
  if (v == nullptr || v->class_type != MAT_C_CHAR || v->data == nullptr) return std::nullopt;
  std::string out;
  const std::size_t n = element_count(v);
  for (std::size_t i = 0; i < n; ++i) {
    const bool wide = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16;
    const unsigned c = wide ? static_cast<const std::uint16_t*>(v->data)[i]
                            : static_cast<const unsigned char*>(v->data)[i];
    out += static_cast<char>(c < 128 ? c : '?');
  }
  return out;
}

/// Body mass from ParticipantDetails: a cell array of rows {name, value, unit} (the Reznick
/// files' form); nullopt if there is none or no 'Bodymass' row with a positive number.
std::optional<double> participant_mass_kg(matvar_t* subject) {
  matvar_t* details = field(subject, kDetailsField);
  if (details == nullptr || details->class_type != MAT_C_CELL || details->rank != 2 ||
      details->dims[1] < 2) {
    return std::nullopt;
  }
  const std::size_t rows = details->dims[0];
  for (std::size_t r = 0; r < rows; ++r) {
    const auto name = char_value(Mat_VarGetCell(details, static_cast<int>(r)));
    if (!name || *name != kMassRow) continue;
    const matvar_t* value = Mat_VarGetCell(details, static_cast<int>(r + rows));
    if (value != nullptr && is_real_numeric(value) && element_count(value) == 1) {
      const double m = element(value, 0);
      if (std::isfinite(m) && m > 0) return m;
    }
  }
  return std::nullopt;
}

/// Decides each subject's mass and remembers how, for the notes.
class MassSource {
 public:
  explicit MassSource(const LoadSettings& s) : settings_(s) {}
  double mass_kg(const std::string& id, matvar_t* subject) {
    if (const auto m = participant_mass_kg(subject)) return *m;
    if (const auto it = settings_.subject_mass_kg.find(id); it != settings_.subject_mass_kg.end()) {
      from_settings_.push_back(id);
      return it->second;
    }
    defaulted_.push_back(id);
    return settings_.default_mass_kg;
  }
  std::vector<std::string> notes() const {
    std::vector<std::string> out;
    if (!from_settings_.empty()) {
      out.push_back(
          "body mass from the loader settings (no ParticipantDetails Bodymass in the "
          "file) for " +
          join(from_settings_));
    }
    if (!defaulted_.empty()) {
      out.push_back("no body mass in the file or settings for " + join(defaulted_) + ": assumed " +
                    format_number(settings_.default_mass_kg) +
                    " kg (default_mass_kg); their vertical_grf in body weights is only as right "
                    "as that assumption");
    }
    return out;
  }

 private:
  static std::string join(const std::vector<std::string>& ids) {
    std::string s;
    for (const auto& id : ids) s += (s.empty() ? "" : ", ") + id;
    return s;
  }
  const LoadSettings& settings_;
  std::vector<std::string> from_settings_, defaulted_;
};

/// Tallies of what the file lacked, by field, for one note each.
struct MissingTally {
  std::map<std::string, std::vector<std::string>> trials_by_field;
  void add(const std::string& field, const std::string& trial) {
    trials_by_field[field].push_back(trial);
  }
  std::vector<std::string> notes() const {
    std::vector<std::string> out;
    for (const auto& [f, trials] : trials_by_field) {
      std::string list;
      for (std::size_t i = 0; i < trials.size() && i < 3; ++i) list += (i ? ", " : "") + trials[i];
      if (trials.size() > 3) list += ", ...";
      out.push_back(f + " missing in " + std::to_string(trials.size()) + " trials (" + list + ")");
    }
    return out;
  }
};

struct ReadContext {
  std::string file;
  const LoadSettings& settings;
  MissingTally missing;
  std::size_t dropped_strides = 0;
  std::size_t thigh_derived = 0;
  std::vector<std::string> skipped;
};

/// One stored array's sagittal (or vertical-force) column as 150 × strides, plus where the first
/// non-finite sample is.
struct StoredColumn {
  Eigen::MatrixXd values;
  std::vector<bool> finite_stride;
};

StoredColumn read_column(const matvar_t* v, std::size_t column, const std::string& path,
                         const ReadContext& ctx) {
  const std::string where = ctx.file + ": " + path;
  if (!is_real_numeric(v)) {
    throw_unexpected(where, "class", "a real numeric array [150 x 3 x strides]",
                     v->class_type == MAT_C_STRUCT ? "a struct" : "another MATLAB class");
  }
  if (v->rank < 2 || v->rank > 3 || v->dims[0] != kPhasePoints || v->dims[1] != kPlanes) {
    throw_unexpected(where, "shape", "[150 x 3 x strides] (150 phase points, 3 planes)",
                     "[" + shape_of(v) + "]");
  }
  const std::size_t strides = v->rank == 3 ? v->dims[2] : 1;
  StoredColumn out{
      Eigen::MatrixXd(static_cast<Eigen::Index>(kPhasePoints), static_cast<Eigen::Index>(strides)),
      std::vector<bool>(strides, true)};
  for (std::size_t j = 0; j < strides; ++j) {
    for (std::size_t k = 0; k < kPhasePoints; ++k) {
      const double x = element(v, k + kPhasePoints * (column + kPlanes * j));
      out.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = x;
      if (!std::isfinite(x)) out.finite_stride[j] = false;
    }
    if (!out.finite_stride[j] && ctx.settings.non_finite_strides == NonFiniteStrides::kError) {
      throw_unexpected(where, "stride " + std::to_string(j + 1),
                       "finite samples (or non_finite_strides = drop)", "NaN or Inf");
    }
  }
  return out;
}

void apply_signs(MatSignConvention c, Trial& t) {
  const auto negate = [&t](Channel ch) { t.channels[index_of(ch)] *= -1.0; };
  switch (c) {
    case MatSignConvention::kAsStored:
      break;
    case MatSignConvention::kNegateKneeAngleAndMoment:
      negate(Channel::kKneeAngle);
      negate(Channel::kKneeMoment);
      break;
    case MatSignConvention::kNegateHipAndKneeMoments:
      negate(Channel::kHipMoment);
      negate(Channel::kKneeMoment);
      break;
  }
}

/// Keeps only the strides in `keep` (the NaN-free ones under NonFiniteStrides::kDrop).
void keep_strides(Trial& t, const std::vector<bool>& keep) {
  std::vector<Eigen::Index> cols;
  for (std::size_t j = 0; j < keep.size(); ++j) {
    if (keep[j]) cols.push_back(static_cast<Eigen::Index>(j));
  }
  for (StrideBlock& b : t.channels) {
    if (b.cols() == 0) continue;
    StrideBlock kept(b.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t i = 0; i < cols.size(); ++i)
      kept.col(static_cast<Eigen::Index>(i)) = b.col(cols[i]);
    b = std::move(kept);
  }
}

/// Reads one trial struct (…​.<incline> or SitStand.<direction>); nullopt if it holds no data.
std::optional<Trial> read_trial(matvar_t* node, const std::string& path, std::size_t subject,
                                double mass_kg, const Task& task, const std::string& trial_name,
                                ReadContext& ctx) {
  Trial t;
  t.subject = subject;
  t.task = task;
  std::optional<std::size_t> strides;
  std::string strides_from;
  std::vector<bool> keep;
  const auto take = [&](const char* group, const char* name,
                        std::size_t column) -> std::optional<Eigen::MatrixXd> {
    matvar_t* v = field(field(node, group), name);
    const std::string fpath = path + "." + group + "." + name;
    if (v == nullptr || is_empty(v)) {
      ctx.missing.add(std::string(group) + "." + name, trial_name);
      return std::nullopt;
    }
    StoredColumn col = read_column(v, column, fpath, ctx);
    const auto n = static_cast<std::size_t>(col.values.cols());
    if (!strides) {
      strides = n;
      strides_from = fpath;
      keep.assign(n, true);
    } else if (*strides != n) {
      throw_unexpected(ctx.file + ": " + fpath, "strides",
                       std::to_string(*strides) + " strides as " + strides_from, std::to_string(n));
    }
    for (std::size_t j = 0; j < n; ++j) keep[j] = keep[j] && col.finite_stride[j];
    return std::move(col.values);
  };
  for (const FieldMap& f : kDirectFields) {
    const bool force = f.channel == Channel::kVerticalGrf;
    auto values = take(f.group, f.name, force ? kForceVertical : kSagittal);
    if (!values) continue;
    if (is_angle(f.channel)) *values *= deg_to_rad(1.0);
    // Stored downward-negative in newtons; the model wants upward body weights.
    if (force) *values /= -(mass_kg * ctx.settings.gravity_mps2);
    t.channels[index_of(f.channel)] = std::move(*values);
  }
  if (auto pelvis = take("jointAngles", kPelvisField, kSagittal)) {
    if (t.has(Channel::kHipAngle)) {
      // Global thigh flexion = hip flexion (thigh relative to pelvis) − anterior pelvis tilt.
      t.channels[index_of(Channel::kThighAngle)] =
          t.channels[index_of(Channel::kHipAngle)] - *pelvis * deg_to_rad(1.0);
      ++ctx.thigh_derived;
    }
  }
  if (!strides || *strides == 0) return std::nullopt;
  apply_signs(ctx.settings.mat_sign_convention, t);
  const auto kept = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), true));
  ctx.dropped_strides += *strides - kept;
  if (kept < *strides) keep_strides(t, keep);
  if (kept == 0) return std::nullopt;
  t.stride_duration_s = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(kept),
                                                  detail::estimated_duration_s(task, ctx.settings));
  return t;
}

struct SubjectRead {
  std::string id;
  matvar_t* node;
  std::size_t index;
  double mass_kg;
};

void read_walk(const SubjectRead& s, ReadContext& ctx, std::vector<Trial>& out) {
  matvar_t* walk = field(s.node, kWalkMode);
  if (walk == nullptr) {
    ctx.missing.add(kWalkMode, s.id);
    return;
  }
  for (const std::string& sk : field_names(walk)) {
    const auto speed = parse_speed_key(sk);
    if (!speed) {
      ctx.skipped.push_back("Walk." + sk);
      continue;
    }
    matvar_t* by_speed = field(walk, sk.c_str());
    for (const std::string& ik : field_names(by_speed)) {
      const auto incline = parse_incline_key(ik);
      if (!incline) {
        ctx.skipped.push_back("Walk." + sk + "." + ik);
        continue;
      }
      const Task task = walking_task(*speed, *incline);
      const std::string path = "Normalized." + s.id + ".Walk." + sk + "." + ik;
      if (auto t = read_trial(field(by_speed, ik.c_str()), path, s.index, s.mass_kg, task,
                              s.id + " " + describe(task), ctx)) {
        out.push_back(std::move(*t));
      }
    }
  }
}

void read_sit_stand(const SubjectRead& s, ReadContext& ctx, std::vector<Trial>& out) {
  matvar_t* mode = field(s.node, kSitStandMode);
  if (mode == nullptr) return;  // optional mode: reported once for the whole file
  for (const auto& [key, activity] : kSitStandKeys) {
    const Task task = sit_stand_task(activity);
    const std::string path = "Normalized." + s.id + ".SitStand." + key;
    if (auto t = read_trial(field(mode, key), path, s.index, s.mass_kg, task,
                            s.id + " " + describe(task), ctx)) {
      out.push_back(std::move(*t));
    }
  }
}

MatVar read_normalized(const std::filesystem::path& path) {
  require_regular_file(path, kMatFileKind);
  check_mat_header(path);  // else matio reads the file as MAT v4, trusting its declared sizes
  MatFile mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    throw Error(path.string() +
                ": file: expected a MATLAB MAT file (v5 or v7.3/HDF5), got something matio cannot "
                "open (not a MAT file, or truncated)");
  }
  // matio trusts what a v5 file declares (a truncated file loads its first variables, a damaged
  // element count makes it allocate without bound): check the structure first.
  if (Mat_GetVersion(mat.get()) == MAT_FT_MAT5) check_mat_v5_structure(path, kMatFileKind.max_bytes);
  MatVar root(Mat_VarRead(mat.get(), "Normalized"));
  if (!root) {
    throw Error(path.string() +
                ": Normalized: expected a struct variable 'Normalized' (Reznick 2021 layout), got "
                "none that could be read (missing, or the file is truncated or corrupt)");
  }
  if (root->class_type != MAT_C_STRUCT) {
    throw_unexpected(path.string(), "Normalized", "a struct of subjects", "another MATLAB class");
  }
  return root;
}

// ---- Writing ---------------------------------------------------------------------------------

MatVar new_struct(const char* name) {
  size_t dims[2] = {1, 1};
  const char* const no_fields[] = {nullptr};
  MatVar v(Mat_VarCreateStruct2(name, 2, dims, no_fields));
  if (!v) throw Error("write_reznick_mat: matio could not create struct " + std::string(name));
  return v;
}

/// Adds `child` as field `name` of `parent` (which takes ownership).
void set_field(matvar_t* parent, const char* name, MatVar child) {
  if (Mat_VarAddStructField(parent, name) != 0) {
    throw Error("write_reznick_mat: matio could not add field " + std::string(name));
  }
  Mat_VarSetStructFieldByName(parent, name, 0, child.release());
}

/// The child struct `name` of `parent`, created on first use.
matvar_t* child_struct(matvar_t* parent, const char* name) {
  if (matvar_t* existing = field(parent, name)) return existing;
  set_field(parent, name, new_struct(name));
  return field(parent, name);
}

MatVar numeric(const char* name, std::vector<double> values, std::vector<size_t> dims) {
  MatVar v(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, static_cast<int>(dims.size()),
                         dims.data(), values.data(), 0));
  if (!v) throw Error("write_reznick_mat: matio could not create array " + std::string(name));
  return v;
}

MatVar text(const char* name, const std::string& s) {
  size_t dims[2] = {1, s.size()};
  MatVar v(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0));
  if (!v) throw Error("write_reznick_mat: matio could not create text " + s);
  return v;
}

/// {'Bodymass', mass, 'kg'}: the one ParticipantDetails row legtune needs.
MatVar participant_details(double mass_kg) {
  matvar_t* cells[3] = {text(nullptr, kMassRow).release(),
                        numeric(nullptr, {mass_kg}, {1, 1}).release(),
                        text(nullptr, "kg").release()};
  size_t dims[2] = {1, 3};
  MatVar v(Mat_VarCreate(kDetailsField, MAT_C_CELL, MAT_T_CELL, 2, dims, cells, 0));
  if (!v) throw Error("write_reznick_mat: matio could not create ParticipantDetails");
  return v;
}

/// [150 × 3 × strides] with `block` in `column` and zeros in the other planes.
MatVar stride_array(const char* name, const StrideBlock& block, std::size_t column, double scale) {
  const auto strides = static_cast<std::size_t>(block.cols());
  std::vector<double> values(kPhasePoints * kPlanes * strides, 0.0);
  for (std::size_t j = 0; j < strides; ++j) {
    for (std::size_t k = 0; k < kPhasePoints; ++k) {
      values[k + kPhasePoints * (column + kPlanes * j)] =
          scale * block(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
    }
  }
  return numeric(name, std::move(values), {kPhasePoints, kPlanes, strides});
}

void write_trial(matvar_t* node, const Trial& trial, double mass_kg, MatSignConvention signs,
                 double gravity) {
  Trial t = trial;
  apply_signs(signs, t);  // each convention is its own inverse
  for (const FieldMap& f : kDirectFields) {
    if (!t.has(f.channel)) continue;
    const bool force = f.channel == Channel::kVerticalGrf;
    const double scale = force ? -mass_kg * gravity : is_angle(f.channel) ? rad_to_deg(1.0) : 1.0;
    set_field(child_struct(node, f.group), f.name,
              stride_array(f.name, t.channels[index_of(f.channel)],
                           force ? kForceVertical : kSagittal, scale));
  }
  if (t.has(Channel::kThighAngle) && t.has(Channel::kHipAngle)) {
    const StrideBlock pelvis =
        t.channels[index_of(Channel::kHipAngle)] - t.channels[index_of(Channel::kThighAngle)];
    set_field(child_struct(node, "jointAngles"), kPelvisField,
              stride_array(kPelvisField, pelvis, kSagittal, rad_to_deg(1.0)));
  }
}

MatVar build_normalized(const Dataset& data, MatSignConvention signs, double gravity) {
  MatVar root = new_struct("Normalized");
  for (std::size_t s = 0; s < data.subjects().size(); ++s) {
    const Subject& subject = data.subjects()[s];
    matvar_t* node = child_struct(root.get(), subject.id.c_str());
    set_field(node, kDetailsField, participant_details(subject.mass_kg));
    for (const Task& task : data.tasks()) {
      const Trial* t = data.find(s, task);
      if (t == nullptr) continue;
      matvar_t* trial_node = nullptr;
      if (task.activity == Activity::kWalk) {
        matvar_t* by_speed =
            child_struct(child_struct(node, kWalkMode), speed_key(task.speed_mps).c_str());
        trial_node = child_struct(by_speed, incline_key(task.incline_deg).c_str());
      } else {
        const char* key = task.activity == Activity::kSitToStand ? kSitStandKeys[0].first
                                                                 : kSitStandKeys[1].first;
        trial_node = child_struct(child_struct(node, kSitStandMode), key);
      }
      write_trial(trial_node, *t, subject.mass_kg, signs, gravity);
    }
  }
  return root;
}

}  // namespace

std::optional<double> parse_speed_key(std::string_view key) {
  if (!key.starts_with('s')) return std::nullopt;
  const auto v = parse_key_number(key.substr(1));
  if (!v || *v <= 0.0) return std::nullopt;
  return v;
}

std::optional<double> parse_incline_key(std::string_view key) {
  if (key.starts_with("in")) {
    const auto v = parse_key_number(key.substr(2));
    if (!v || *v == 0.0) return std::nullopt;
    return -*v;
  }
  if (key.starts_with('i')) return parse_key_number(key.substr(1));
  return std::nullopt;
}

// Appended rather than "s" + string: GCC 12 warns falsely (-Wrestrict) on literal + rvalue.
std::string speed_key(double speed_mps) {
  std::string key = "s";
  key += key_number(speed_mps);
  return key;
}
std::string incline_key(double incline_deg) {
  std::string key = incline_deg < 0 ? "in" : "i";
  key += key_number(incline_deg);
  return key;
}

namespace {

/// What the file's subjects hold, in the file's order.
struct FileContents {
  std::vector<Subject> subjects;
  std::vector<Trial> trials;
  bool any_sit_stand_mode = false;
};

FileContents read_subjects(matvar_t* root, ReadContext& ctx, MassSource& masses) {
  FileContents out;
  for (const std::string& id : field_names(root)) {
    matvar_t* node = field(root, id.c_str());
    if (node == nullptr || node->class_type != MAT_C_STRUCT) {
      ctx.skipped.push_back(id + " (not a subject struct)");
      continue;
    }
    const SubjectRead s{id, node, out.subjects.size(), masses.mass_kg(id, node)};
    const std::size_t before = out.trials.size();
    read_walk(s, ctx, out.trials);
    out.any_sit_stand_mode = out.any_sit_stand_mode || field(node, kSitStandMode) != nullptr;
    read_sit_stand(s, ctx, out.trials);
    if (out.trials.size() == before) {
      ctx.skipped.push_back(id + " (no trials)");
      continue;
    }
    out.subjects.push_back({id, s.mass_kg});
  }
  if (out.trials.empty()) {
    throw_unexpected(ctx.file, "Normalized",
                     "subjects with Walk.<speed>.<incline> or SitStand trials", "no trial data");
  }
  return out;
}

/// What the reader derived, assumed, skipped or dropped, said in the data set's notes.
void add_reading_notes(Dataset& data, const ReadContext& ctx, const MassSource& masses,
                       bool any_sit_stand_mode) {
  for (auto& n : masses.notes()) data.add_note(std::move(n));
  for (auto& n : ctx.missing.notes()) data.add_note(std::move(n));
  if (ctx.thigh_derived > 0) {
    data.add_note(
        "thigh_angle derived as hip angle - sagittal pelvis tilt (jointAngles.PelvisAngles) "
        "in " +
        std::to_string(ctx.thigh_derived) + " trials; the file has no thigh angle");
  }
  if (ctx.missing.trials_by_field.count(std::string("jointAngles.") + kPelvisField) > 0) {
    data.add_note("thigh_angle is missing wherever jointAngles.PelvisAngles is");
  }
  if (!any_sit_stand_mode) {
    data.add_note("no SitStand mode in the file: no sit-stand trials loaded");
  }
  if (!ctx.skipped.empty()) {
    std::string list;
    for (const auto& s : ctx.skipped) list += (list.empty() ? "" : ", ") + s;
    data.add_note("skipped entries outside the layout (e.g. accelerations): " + list);
  }
  if (ctx.dropped_strides > 0) {
    data.add_note(std::to_string(ctx.dropped_strides) +
                  " strides with NaN or Inf samples dropped (non_finite_strides = drop)");
  }
}

}  // namespace

Dataset read_reznick_mat(const std::filesystem::path& path, const LoadSettings& settings) {
  validate(settings);
  const MatVar root = read_normalized(path);
  ReadContext ctx{path.string(), settings, {}, 0, 0, {}};
  MassSource masses(settings);
  FileContents contents = read_subjects(root.get(), ctx, masses);
  detail::ToeOffTally toe_off;
  std::size_t strides = 0;
  for (Trial& t : contents.trials) {
    detail::fill_toe_off(t, toe_off);
    strides += t.stride_count();
  }
  Dataset data(std::move(contents.subjects), std::move(contents.trials), ctx.file, false);
  detail::check_plausible(data, settings);
  data.add_note("Normalized.mat read with sign convention " +
                std::string(to_string(settings.mat_sign_convention)) +
                " (angles deg -> rad; moments N*m/kg; vertical force = -Force(:,2,:) / (mass * " +
                format_number(settings.gravity_mps2) + " m/s^2))");
  data.add_note(detail::duration_note(strides, "are not in Normalized.mat", settings));
  add_reading_notes(data, ctx, masses, contents.any_sit_stand_mode);
  for (auto& n : detail::toe_off_notes(toe_off)) data.add_note(std::move(n));
  for (auto& n : sign_check_notes(check_signs(data))) data.add_note(std::move(n));
  return data;
}

void write_reznick_mat(const Dataset& data, const std::filesystem::path& path, MatVersion version,
                       MatSignConvention signs, double gravity_mps2) {
  if (!(gravity_mps2 > 0.0))
    throw_out_of_bounds("write_reznick_mat", "gravity_mps2", gravity_mps2, 0, 100);
  const MatVar root = build_normalized(data, signs, gravity_mps2);
  const auto fail = [&](const std::string& what) {
    throw Error(path.string() + ": cannot write MAT file (" + what + ")");
  };
  replace_file_atomically(path, [&](const std::filesystem::path& tmp) {
    MatFile mat(Mat_CreateVer(tmp.c_str(), nullptr,
                              version == MatVersion::kV73 ? MAT_FT_MAT73 : MAT_FT_MAT5));
    if (!mat) fail("matio could not create the file");
    const auto compression =
        version == MatVersion::kV73 ? MAT_COMPRESSION_NONE : MAT_COMPRESSION_ZLIB;
    if (Mat_VarWrite(mat.get(), root.get(), compression) != 0)
      fail("matio could not write Normalized");
  });
}

}  // namespace legtune::data
