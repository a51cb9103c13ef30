#include "legtune/data/reznick_mat.hpp"

#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "loader_test_support.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/load.hpp"

namespace legtune::data {
namespace {

// ---- A Normalized.mat built with matio directly, independently of write_reznick_mat ----------

using Fill = std::function<double(std::size_t k, std::size_t plane, std::size_t stride)>;

/// Owns a matio variable tree under construction.
struct Node {
  matvar_t* var;
  static Node strukt(const char* name) {
    size_t dims[2] = {1, 1};
    const char* const none[] = {nullptr};
    return Node{Mat_VarCreateStruct2(name, 2, dims, none)};
  }
  Node& add(const char* name, matvar_t* child) {
    Mat_VarAddStructField(var, name);
    Mat_VarSetStructFieldByName(var, name, 0, child);
    return *this;
  }
  Node& add(const char* name, Node child) { return add(name, child.var); }
};

matvar_t* array(const char* name, std::vector<size_t> dims, const Fill& fill) {
  const std::size_t points = dims[0], planes = dims.size() > 1 ? dims[1] : 1,
                    strides = dims.size() > 2 ? dims[2] : 1;
  std::vector<double> v(points * planes * strides);
  for (std::size_t j = 0; j < strides; ++j)
    for (std::size_t p = 0; p < planes; ++p)
      for (std::size_t k = 0; k < points; ++k) v[k + points * (p + planes * j)] = fill(k, p, j);
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, static_cast<int>(dims.size()), dims.data(),
                       v.data(), 0);
}

matvar_t* stride_array(const char* name, std::size_t strides, const Fill& fill) {
  return array(name, {150, 3, strides}, fill);
}

matvar_t* text(const char* s) {
  size_t dims[2] = {1, std::strlen(s)};
  return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s), 0);
}

matvar_t* details(double mass_kg) {
  // Two rows, as the real files carry several: {'Age', 30, 'years'; 'Bodymass', mass, 'kg'}.
  double age = 30;
  size_t one[2] = {1, 1};
  matvar_t* cells[6] = {text("Age"),
                        text("Bodymass"),
                        Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &age, 0),
                        Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &mass_kg, 0),
                        text("years"),
                        text("kg")};
  size_t dims[2] = {2, 3};
  return Mat_VarCreate("ParticipantDetails", MAT_C_CELL, MAT_T_CELL, 2, dims, cells, 0);
}

// Known curves (degrees / N·m/kg, as stored), distinct per stride.
double hip_deg(std::size_t k, std::size_t j) {
  return 25 * std::cos(2 * kPi * phase_at(k)) + j;
}
double knee_deg(std::size_t k, std::size_t j) {
  return 5 + 55 * std::exp(-std::pow((phase_at(k) - 0.72) / 0.1, 2)) + 0.5 * j;
}
double ankle_deg(std::size_t k, std::size_t) {
  return 10 * std::sin(2 * kPi * phase_at(k));
}
double pelvis_deg(std::size_t k, std::size_t) {
  return 8 + 2 * std::sin(4 * kPi * phase_at(k));
}
double ankle_moment(std::size_t k, std::size_t) {
  return -1.5 * std::exp(-std::pow((phase_at(k) - 0.5) / 0.08, 2));
}
double knee_moment(std::size_t k, std::size_t) {
  return -0.6 * std::exp(-std::pow((phase_at(k) - 0.12) / 0.05, 2));
}
double hip_moment(std::size_t k, std::size_t) {
  return 0.8 * std::sin(2 * kPi * phase_at(k));
}
/// Vertical force in N, upward, zero after toe-off at 0.6.
double force_up_N(std::size_t k, double mass_kg) {
  return phase_at(k) < 0.6 ? mass_kg * 9.80665 * (0.5 + std::sin(kPi * phase_at(k) / 0.6)) : 0.0;
}

struct TrialSpec {
  std::size_t strides = 3;
  bool force = true;
  bool pelvis = true;
  double knee_sign = 1.0;  ///< −1 stores the knee angle and moment extension-positive
};

Node trial_node(const TrialSpec& spec, double mass_kg) {
  const double ks = spec.knee_sign;
  Node angles = Node::strukt("jointAngles");
  angles
      .add("HipAngles",
           stride_array("HipAngles", spec.strides,
                        [](auto k, auto p, auto j) { return p == 0 ? hip_deg(k, j) : 99.0; }))
      .add("KneeAngles", stride_array("KneeAngles", spec.strides,
                                      [ks](auto k, auto p, auto j) {
                                        return p == 0 ? ks * knee_deg(k, j) : 99.0;
                                      }))
      .add("AnkleAngles", stride_array("AnkleAngles", spec.strides, [](auto k, auto p, auto j) {
             return p == 0 ? ankle_deg(k, j) : 99.0;
           }));
  if (spec.pelvis) {
    angles.add("PelvisAngles",
               stride_array("PelvisAngles", spec.strides, [](auto k, auto p, auto j) {
                 return p == 0 ? pelvis_deg(k, j) : 99.0;
               }));
  }
  Node moments = Node::strukt("jointMoments");
  moments
      .add("HipMoment",
           stride_array("HipMoment", spec.strides,
                        [](auto k, auto p, auto j) { return p == 0 ? hip_moment(k, j) : 9.0; }))
      .add("KneeMoment", stride_array("KneeMoment", spec.strides,
                                      [ks](auto k, auto p, auto j) {
                                        return p == 0 ? ks * knee_moment(k, j) : 9.0;
                                      }))
      .add("AnkleMoment", stride_array("AnkleMoment", spec.strides, [](auto k, auto p, auto j) {
             return p == 0 ? ankle_moment(k, j) : 9.0;
           }));
  Node trial = Node::strukt("trial");
  trial.add("jointAngles", angles).add("jointMoments", moments);
  if (spec.force) {
    Node plates = Node::strukt("forceplates");
    plates.add("Force", stride_array("Force", spec.strides, [mass_kg](auto k, auto p, auto) {
                 return p == 1 ? -force_up_N(k, mass_kg) : 50.0;  // column 2, downward-negative
               }));
    trial.add("forceplates", plates);
  }
  return trial;
}

void write_root(const std::filesystem::path& path, Node root, mat_ft version) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(mat, nullptr) << "matio cannot create " << path;
  EXPECT_EQ(Mat_VarWrite(mat, root.var, MAT_COMPRESSION_NONE), 0);
  Mat_Close(mat);
  Mat_VarFree(root.var);
}

constexpr double kMass = 70.0;

/// AB01 (with ParticipantDetails): Walk.s1.i0 (full), Walk.s0x8.in5 (no force plates, no
/// pelvis), Walk.a0x2 (an acceleration, to be skipped); AB02 (no details): Walk.s1x2.i10.
Node reference_file(double knee_sign = 1.0, bool sit_stand = false) {
  Node walk1 = Node::strukt("Walk");
  Node s1 = Node::strukt("s1");
  s1.add("i0", trial_node({3, true, true, knee_sign}, kMass));
  Node s08 = Node::strukt("s0x8");
  s08.add("in5", trial_node({2, false, false, knee_sign}, kMass));
  Node acc = Node::strukt("a0x2");
  acc.add("i0", trial_node({2, true, true, knee_sign}, kMass));
  walk1.add("s1", s1).add("s0x8", s08).add("a0x2", acc);
  Node ab01 = Node::strukt("AB01");
  ab01.add("ParticipantDetails", details(kMass)).add("Walk", walk1);
  if (sit_stand) {
    Node ss = Node::strukt("SitStand");
    ss.add("sitToStand", trial_node({4, true, true, 1.0}, kMass));
    ab01.add("SitStand", ss);
  }
  Node walk2 = Node::strukt("Walk");
  Node s12 = Node::strukt("s1x2");
  s12.add("i10", trial_node({2, true, true, knee_sign}, 75.0));
  walk2.add("s1x2", s12);
  Node ab02 = Node::strukt("AB02");
  ab02.add("Walk", walk2);
  Node root = Node::strukt("Normalized");
  root.add("AB01", ab01).add("AB02", ab02);
  return root;
}

struct Version {
  mat_ft ft;
  MatVersion version;
  const char* name;
};
const Version kVersions[] = {{MAT_FT_MAT5, MatVersion::kV5, "v5"},
                             {MAT_FT_MAT73, MatVersion::kV73, "v73"}};

class ReznickMat : public test::ScratchDir, public ::testing::WithParamInterface<Version> {
 protected:
  std::filesystem::path write(Node root, const std::string& name = "Normalized.mat") {
    const auto p = path(name);
    write_root(p, root, GetParam().ft);
    return p;
  }
};

std::string all_notes(const Dataset& d) {
  std::string s;
  for (const auto& n : d.notes()) s += n + "\n";
  return s;
}

TEST_P(ReznickMat, ReadsValuesUnitsAndLayout) {
  const Dataset d = read_reznick_mat(write(reference_file()));
  ASSERT_EQ(d.subjects().size(), 2u);
  EXPECT_EQ(d.subjects()[0].id, "AB01");
  EXPECT_DOUBLE_EQ(d.subjects()[0].mass_kg, kMass);  // from ParticipantDetails
  EXPECT_DOUBLE_EQ(d.subjects()[1].mass_kg, 75.0);   // the default, with a note
  ASSERT_EQ(d.tasks().size(), 3u);                   // a0x2 skipped
  EXPECT_EQ(d.tasks()[0], walking_task(0.8, -5));
  EXPECT_EQ(d.tasks()[1], walking_task(1.0, 0));
  EXPECT_EQ(d.tasks()[2], walking_task(1.2, 10));
  const Trial& t = *d.find(0, walking_task(1.0, 0));
  ASSERT_EQ(t.stride_count(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {
    for (std::size_t k = 0; k < kPhasePoints; k += 7) {
      const auto r = static_cast<Eigen::Index>(k), c = static_cast<Eigen::Index>(j);
      EXPECT_NEAR(t.channel(Channel::kHipAngle)(r, c), deg_to_rad(hip_deg(k, j)), 1e-15);
      EXPECT_NEAR(t.channel(Channel::kKneeAngle)(r, c), deg_to_rad(knee_deg(k, j)), 1e-15);
      EXPECT_NEAR(t.channel(Channel::kThighAngle)(r, c),
                  deg_to_rad(hip_deg(k, j) - pelvis_deg(k, j)), 1e-14);
      EXPECT_DOUBLE_EQ(t.channel(Channel::kAnkleMoment)(r, c), ankle_moment(k, j));
      EXPECT_NEAR(t.channel(Channel::kVerticalGrf)(r, c), force_up_N(k, kMass) / (kMass * 9.80665),
                  1e-14);
    }
    // Toe-off from the force plate: the first sample ≥ 0.2 where the force is below 0.05 BW.
    EXPECT_DOUBLE_EQ(t.toe_off_phase[static_cast<Eigen::Index>(j)], phase_at(90));
    EXPECT_DOUBLE_EQ(t.stride_duration_s[static_cast<Eigen::Index>(j)],
                     estimated_stride_duration_s(1.0));
  }
  const std::string notes = all_notes(d);
  EXPECT_NE(notes.find("stride durations are not in Normalized.mat"), std::string::npos) << notes;
  EXPECT_NE(notes.find("assumed 75 kg"), std::string::npos) << notes;
  EXPECT_NE(notes.find("AB02"), std::string::npos) << notes;
  EXPECT_NE(notes.find("Walk.a0x2"), std::string::npos) << notes;
  EXPECT_NE(notes.find("no SitStand mode"), std::string::npos) << notes;
  EXPECT_EQ(notes.find("look flipped"), std::string::npos) << notes;
}

TEST_P(ReznickMat, MissingFieldsAreReportedNotInvented) {
  const Dataset d = read_reznick_mat(write(reference_file()));
  const Trial& t = *d.find(0, walking_task(0.8, -5));
  EXPECT_FALSE(t.has(Channel::kVerticalGrf));
  EXPECT_FALSE(t.has(Channel::kThighAngle));
  EXPECT_TRUE(t.has(Channel::kKneeAngle));
  EXPECT_DOUBLE_EQ(t.toe_off_phase[0], estimated_toe_off_phase(0.8));
  const auto partial = d.partially_missing_channels();
  EXPECT_EQ(partial, (std::vector<Channel>{Channel::kThighAngle, Channel::kVerticalGrf}));
  const std::string notes = all_notes(d);
  EXPECT_NE(notes.find("forceplates.Force missing in 1 trials (AB01 walk 0.8 m/s -5 deg)"),
            std::string::npos)
      << notes;
  EXPECT_NE(notes.find("jointAngles.PelvisAngles missing in 1 trials"), std::string::npos) << notes;
  EXPECT_NE(notes.find("thigh_angle derived as hip angle - sagittal pelvis tilt"),
            std::string::npos)
      << notes;
  EXPECT_NE(notes.find("toe-off phase estimated"), std::string::npos) << notes;
}

TEST_P(ReznickMat, SignConventionSettingAndFlipWarning) {
  const auto file = write(reference_file(-1.0));
  const Dataset as_stored = read_reznick_mat(file);
  EXPECT_LT(as_stored.find(0, walking_task(1.0, 0))->channel(Channel::kKneeAngle).maxCoeff(), 0.0);
  const std::string notes = all_notes(as_stored);
  EXPECT_NE(notes.find("peak swing knee flexion is negative"), std::string::npos) << notes;
  EXPECT_NE(notes.find("loading-response knee moment is flexor"), std::string::npos) << notes;

  LoadSettings fix;
  fix.mat_sign_convention = MatSignConvention::kNegateKneeAngleAndMoment;
  const Dataset fixed = read_reznick_mat(file, fix);
  const Trial& t = *fixed.find(0, walking_task(1.0, 0));
  EXPECT_NEAR(t.channel(Channel::kKneeAngle)(108, 0), deg_to_rad(knee_deg(108, 0)), 1e-15);
  EXPECT_DOUBLE_EQ(t.channel(Channel::kKneeMoment)(18, 0), knee_moment(18, 0));
  EXPECT_EQ(all_notes(fixed).find("look flipped"), std::string::npos);

  LoadSettings hip_knee;
  hip_knee.mat_sign_convention = MatSignConvention::kNegateHipAndKneeMoments;
  const Dataset other = read_reznick_mat(file, hip_knee);
  const Trial& o = *other.find(0, walking_task(1.0, 0));
  EXPECT_DOUBLE_EQ(o.channel(Channel::kHipMoment)(10, 0), -hip_moment(10, 0));
  EXPECT_DOUBLE_EQ(o.channel(Channel::kKneeMoment)(18, 0), knee_moment(18, 0));
  EXPECT_NEAR(o.channel(Channel::kKneeAngle)(108, 0), -deg_to_rad(knee_deg(108, 0)), 1e-15);
  EXPECT_DOUBLE_EQ(o.channel(Channel::kAnkleMoment)(75, 0), ankle_moment(75, 0));
}

TEST_P(ReznickMat, MassFromSettingsWhenTheFileHasNone) {
  LoadSettings s;
  s.subject_mass_kg["AB02"] = 81.5;
  const Dataset d = read_reznick_mat(write(reference_file()), s);
  EXPECT_DOUBLE_EQ(d.subjects()[1].mass_kg, 81.5);
  const Trial& t = *d.find(1, walking_task(1.2, 10));
  // The file's force was made with 75 kg: read with 81.5 kg the body weights scale by 75/81.5.
  EXPECT_NEAR(t.channel(Channel::kVerticalGrf)(10, 0), force_up_N(10, 75.0) / (81.5 * 9.80665),
              1e-14);
  EXPECT_NE(all_notes(d).find("from the loader settings"), std::string::npos);
}

TEST_P(ReznickMat, SitStandModeIsRead) {
  const Dataset d = read_reznick_mat(write(reference_file(1.0, true)));
  const Trial* t = d.find(0, sit_stand_task(Activity::kSitToStand));
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->stride_count(), 4u);
  EXPECT_TRUE(std::isnan(t->toe_off_phase[0]));
  EXPECT_DOUBLE_EQ(t->stride_duration_s[0], LoadSettings{}.sit_stand_duration_s);
  EXPECT_EQ(d.find(0, sit_stand_task(Activity::kStandToSit)), nullptr);
  EXPECT_EQ(all_notes(d).find("no SitStand mode"), std::string::npos);
}

TEST_P(ReznickMat, WrongShapeNamesTheField) {
  Node trial = Node::strukt("i0");
  Node angles = Node::strukt("jointAngles");
  angles.add("KneeAngles", array("KneeAngles", {100, 3, 2}, [](auto, auto, auto) { return 1.0; }));
  trial.add("jointAngles", angles);
  Node s1 = Node::strukt("s1");
  s1.add("i0", trial);
  Node walk = Node::strukt("Walk");
  walk.add("s1", s1);
  Node ab = Node::strukt("AB01");
  ab.add("Walk", walk);
  Node root = Node::strukt("Normalized");
  root.add("AB01", ab);
  const auto file = write(root);
  test::expect_error([&] { read_reznick_mat(file); },
                     {file.string(), "Normalized.AB01.Walk.s1.i0.jointAngles.KneeAngles", "shape",
                      "[150 x 3 x strides]", "[100 x 3 x 2]"});
}

TEST_P(ReznickMat, StrideCountsMustAgree) {
  Node trial = trial_node({3, true, true, 1.0}, kMass);
  Node extra = Node::strukt("forceplates");
  Node s1 = Node::strukt("s1");
  Node angles = Node::strukt("jointAngles");
  angles.add("HipAngles", stride_array("HipAngles", 3, [](auto, auto, auto) { return 1.0; }))
      .add("KneeAngles", stride_array("KneeAngles", 2, [](auto, auto, auto) { return 1.0; }));
  Node t = Node::strukt("i0");
  t.add("jointAngles", angles);
  s1.add("i0", t);
  Node walk = Node::strukt("Walk");
  walk.add("s1", s1);
  Node ab = Node::strukt("AB01");
  ab.add("Walk", walk);
  Node root = Node::strukt("Normalized");
  root.add("AB01", ab);
  Mat_VarFree(trial.var);
  Mat_VarFree(extra.var);
  const auto file = write(root);
  test::expect_error([&] { read_reznick_mat(file); },
                     {"jointAngles.KneeAngles", "strides", "3 strides as", "HipAngles", "got 2"});
}

TEST_P(ReznickMat, NanSamplesFailOrAreDropped) {
  Node angles = Node::strukt("jointAngles");
  angles.add("KneeAngles", stride_array("KneeAngles", 3, [](auto k, auto p, auto j) {
               return (j == 1 && k == 40 && p == 0) ? std::nan("") : knee_deg(k, j);
             }));
  Node t = Node::strukt("i0");
  t.add("jointAngles", angles);
  Node s1 = Node::strukt("s1");
  s1.add("i0", t);
  Node walk = Node::strukt("Walk");
  walk.add("s1", s1);
  Node ab = Node::strukt("AB01");
  ab.add("Walk", walk);
  Node root = Node::strukt("Normalized");
  root.add("AB01", ab);
  const auto file = write(root);
  test::expect_error([&] { read_reznick_mat(file); },
                     {file.string(), "jointAngles.KneeAngles", "stride 2", "finite", "NaN or Inf"});
  LoadSettings drop;
  drop.non_finite_strides = NonFiniteStrides::kDrop;
  const Dataset d = read_reznick_mat(file, drop);
  const Trial& trial = d.trials()[0];
  ASSERT_EQ(trial.stride_count(), 2u);
  EXPECT_NEAR(trial.channel(Channel::kKneeAngle)(40, 1), deg_to_rad(knee_deg(40, 2)), 1e-15);
  EXPECT_NE(all_notes(d).find("1 strides with NaN or Inf samples dropped"), std::string::npos);
}

TEST_P(ReznickMat, TwoDimensionalArrayIsOneStride) {
  // MATLAB drops a trailing singleton dimension: one stride is stored [150 x 3].
  Node angles = Node::strukt("jointAngles");
  angles.add("KneeAngles", array("KneeAngles", {150, 3}, [](auto k, auto p, auto) {
               return p == 0 ? knee_deg(k, 0) : 0.0;
             }));
  Node t = Node::strukt("i5");
  t.add("jointAngles", angles);
  Node s1 = Node::strukt("s1");
  s1.add("i5", t);
  Node walk = Node::strukt("Walk");
  walk.add("s1", s1);
  Node ab = Node::strukt("AB07");
  ab.add("Walk", walk);
  Node root = Node::strukt("Normalized");
  root.add("AB07", ab);
  const Dataset d = read_reznick_mat(write(root));
  const Trial& trial = *d.find(0, walking_task(1.0, 5.0));
  ASSERT_EQ(trial.stride_count(), 1u);
  EXPECT_NEAR(trial.channel(Channel::kKneeAngle)(108, 0), deg_to_rad(knee_deg(108, 0)), 1e-15);
  EXPECT_FALSE(trial.has(Channel::kAnkleMoment));
  EXPECT_EQ(d.missing_channels().size(), 7u);
}

TEST_P(ReznickMat, NoNormalizedVariable) {
  Node other = Node::strukt("Streaming");
  other.add("x", array("x", {1, 1}, [](auto, auto, auto) { return 1.0; }));
  const auto file = write(other);
  test::expect_error([&] { read_reznick_mat(file); },
                     {file.string(), "Normalized", "expected a struct"});
}

TEST_P(ReznickMat, TruncatedFile) {
  const auto file = write(reference_file());
  const std::string bytes = read_file(file);
  const auto cut = path("truncated.mat");
  write_file_atomically(cut, std::string_view(bytes).substr(0, bytes.size() / 3));
  test::expect_error([&] { read_reznick_mat(cut); }, {cut.string(), "file"});
  // The writer's v5 output is zlib-compressed: cut that one too.
  const auto written = path("written.mat");
  write_reznick_mat(test::small_population(1, 2), written, GetParam().version);
  const std::string w = read_file(written);
  write_file_atomically(cut, std::string_view(w).substr(0, w.size() / 2));
  test::expect_error([&] { read_reznick_mat(cut); }, {cut.string(), "file"});
}

TEST_P(ReznickMat, WriterRoundTripKeepsValuesAndToeOff) {
  const Dataset original = test::small_population(2, 3);
  const auto file = path("roundtrip.mat");
  write_reznick_mat(original, file, GetParam().version);
  const Dataset back = read_reznick_mat(file);
  ASSERT_EQ(back.tasks(), original.tasks());
  ASSERT_EQ(back.subjects().size(), original.subjects().size());
  for (std::size_t s = 0; s < original.subjects().size(); ++s) {
    EXPECT_DOUBLE_EQ(back.subjects()[s].mass_kg, original.subjects()[s].mass_kg);
    for (const Task& task : original.tasks()) {
      const Trial& a = *original.find(s, task);
      const Trial& b = *back.find(s, task);
      ASSERT_EQ(a.stride_count(), b.stride_count());
      for (Channel c : kAllChannels) {
        const double scale = a.channel(c).cwiseAbs().maxCoeff();
        EXPECT_LE((a.channel(c) - b.channel(c)).cwiseAbs().maxCoeff(), 1e-12 * scale)
            << to_string(c) << " " << describe(task);
      }
      if (task.activity == Activity::kWalk) {
        EXPECT_EQ(a.toe_off_phase, b.toe_off_phase) << describe(task);
        EXPECT_DOUBLE_EQ(b.stride_duration_s[0], estimated_stride_duration_s(task.speed_mps));
      }
    }
  }
  EXPECT_TRUE(back.missing_channels().empty());
}

TEST_P(ReznickMat, WriterAppliesTheSignConvention) {
  const Dataset original = test::small_population(1, 2);
  const auto file = path("signs.mat");
  write_reznick_mat(original, file, GetParam().version,
                    MatSignConvention::kNegateHipAndKneeMoments);
  const Trial& a = original.trials()[0];
  const Dataset raw = read_reznick_mat(file);
  const Trial& r = *raw.find(0, a.task);
  EXPECT_NEAR(r.channel(Channel::kKneeMoment)(20, 0), -a.channel(Channel::kKneeMoment)(20, 0),
              1e-15);
  EXPECT_NEAR(r.channel(Channel::kHipMoment)(20, 0), -a.channel(Channel::kHipMoment)(20, 0), 1e-15);
  EXPECT_NE(all_notes(raw).find("loading-response knee moment is flexor"), std::string::npos);
  LoadSettings s;
  s.mat_sign_convention = MatSignConvention::kNegateHipAndKneeMoments;
  const Dataset fixed = read_reznick_mat(file, s);  // kept: find() points into it
  const Trial& f = *fixed.find(0, a.task);
  EXPECT_NEAR(f.channel(Channel::kKneeMoment)(20, 0), a.channel(Channel::kKneeMoment)(20, 0),
              1e-15);
}

TEST_P(ReznickMat, LoadDatasetDispatchesByExtension) {
  const auto file = write(reference_file(), "Data.MAT");
  EXPECT_EQ(load_dataset(file.string()).subjects().size(), 2u);
}

INSTANTIATE_TEST_SUITE_P(BothVersions, ReznickMat, ::testing::ValuesIn(kVersions),
                         [](const auto& info) { return std::string(info.param.name); });

class MatBadInput : public test::ScratchDir {};

TEST_F(MatBadInput, MissingFile) {
  test::expect_error([] { read_reznick_mat("/nonexistent/Normalized.mat"); },
                     {"/nonexistent/Normalized.mat", "No such file or directory"});
}

TEST_F(MatBadInput, NotAMatlabFile) {
  const auto file = path("Normalized.mat");
  write_file_atomically(file, "subject,mass_kg\nthis is text, not MATLAB\n");
  test::expect_error([&] { read_reznick_mat(file); }, {file.string(), "file", "MATLAB MAT file"});
}

TEST_F(MatBadInput, InvalidSettings) {
  LoadSettings s;
  s.default_mass_kg = 0;
  test::expect_error([&] { read_reznick_mat(path("x.mat"), s); }, {"default_mass_kg", "outside"});
  s = {};
  s.subject_mass_kg["AB01"] = -70;
  test::expect_error([&] { read_reznick_mat(path("x.mat"), s); }, {"subject_mass_kg[AB01]"});
}

TEST_F(MatBadInput, UnknownExtension) {
  const auto file = path("data.txt");
  write_file_atomically(file, "x");
  test::expect_error([&] { load_dataset(file.string()); },
                     {file.string(), "extension", ".mat", ".csv"});
}

TEST(ReznickKeys, SpeedAndInclineKeys) {
  EXPECT_EQ(parse_speed_key("s0x8"), 0.8);
  EXPECT_EQ(parse_speed_key("s1"), 1.0);
  EXPECT_EQ(parse_speed_key("s1x2"), 1.2);
  EXPECT_EQ(parse_speed_key("a0x2"), std::nullopt);
  EXPECT_EQ(parse_speed_key("s"), std::nullopt);
  EXPECT_EQ(parse_incline_key("in10"), -10.0);
  EXPECT_EQ(parse_incline_key("in5"), -5.0);
  EXPECT_EQ(parse_incline_key("i0"), 0.0);
  EXPECT_EQ(parse_incline_key("i10"), 10.0);
  EXPECT_EQ(parse_incline_key("d5"), std::nullopt);
  for (double v : {0.8, 1.0, 1.2}) EXPECT_EQ(parse_speed_key(speed_key(v)), v);
  for (double g : {-10.0, -5.0, 0.0, 5.0, 10.0}) EXPECT_EQ(parse_incline_key(incline_key(g)), g);
  EXPECT_EQ(speed_key(0.8), "s0x8");
  EXPECT_EQ(incline_key(-10), "in10");
}

}  // namespace
}  // namespace legtune::data
