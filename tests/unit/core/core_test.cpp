#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/core/hash.hpp"
#include "legtune/core/task.hpp"
#include "legtune/core/units.hpp"

namespace legtune {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("legtune-core-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The published FNV-1a 64 test vectors (Fowler, Noll, Vo: the FNV test suite).
TEST(Hash, Fnv1a64MatchesPublishedVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(Units, DegreesRoundTrip) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(37.5)), 37.5, 1e-12);
  EXPECT_DOUBLE_EQ(percent_to_scale(25.0), 1.25);
  EXPECT_DOUBLE_EQ(percent_to_scale(-50.0), 0.5);
}

TEST(Error, OutOfBoundsNamesFieldValueAndBound) {
  try {
    throw_out_of_bounds("profile.json", "push_off_pct", 75, -50, 60);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "profile.json: push_off_pct = 75 is outside [-50, 60]");
  }
}

TEST(Task, ParseAndDescribe) {
  EXPECT_EQ(parse_activity("sit_to_stand"), Activity::kSitToStand);
  EXPECT_EQ(parse_activity("run"), std::nullopt);
  EXPECT_EQ(parse_joint("ankle"), Joint::kAnkle);
  EXPECT_EQ(describe(walking_task(1.0, -5.0)), "walk 1.0 m/s -5 deg");
  EXPECT_LT(walking_task(0.8, 10.0), walking_task(1.0, -10.0));
}

TEST(AtomicFile, ReplacesWholeFile) {
  const auto dir = fresh_dir("replace");
  const auto path = dir / "model.json";
  write_file_atomically(path, "first");
  write_file_atomically(path, "second, longer content");
  EXPECT_EQ(read_file(path), "second, longer content");
  // No temporary files are left beside the target.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, FailureLeavesNothingAndNamesPath) {
  const auto dir = fresh_dir("fail");
  const auto path = dir / "missing-folder" / "x.json";
  try {
    write_file_atomically(path, "content");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(read_file(dir / "absent"), Error);
}

/// The names in `dir`, hidden ones included.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFile, ReplaceGivesTheWriterAHiddenTemporaryAndKeepsTheMode) {
  const fs::path dir = fresh_dir("replace");
  const fs::path target = dir / "data.mat";
  write_file_atomically(target, "old");
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::path seen;
  replace_file_atomically(target, [&](const fs::path& tmp) {
    seen = tmp;
    EXPECT_FALSE(fs::exists(tmp));  // the writer creates it, as matio does
    std::ofstream(tmp) << "new";
  });
  EXPECT_EQ(seen.parent_path(), dir);
  EXPECT_EQ(seen.filename().string().rfind(".data.mat.tmp-", 0), 0u) << seen;
  std::ifstream in(target);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "new");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"data.mat"});
}

TEST(AtomicFile, AWriterThatThrowsLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = fresh_dir("replace-throws");
  const fs::path target = dir / "data.mat";
  write_file_atomically(target, "old");
  EXPECT_THROW(replace_file_atomically(target,
                                       [](const fs::path& tmp) {
                                         std::ofstream(tmp) << "half";
                                         throw Error("matio could not write");
                                       }),
               Error);
  std::ifstream in(target);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "old");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"data.mat"});
}

TEST(AtomicFile, AReadOnlyTargetIsRefusedBeforeTheWriterRuns) {
  const fs::path dir = fresh_dir("replace-readonly");
  const fs::path target = dir / "data.mat";
  write_file_atomically(target, "old");
  fs::permissions(target, fs::perms::owner_read);
  bool ran = false;
  try {
    replace_file_atomically(target, [&](const fs::path&) { ran = true; });
    FAIL() << "a read-only target was replaced";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("read-only (mode 0400)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(ran);
  fs::permissions(target, fs::perms::owner_all);
}

TEST(Bases, ShiftedLegendreMatchesClosedForms) {
  double p[5];
  for (double x : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    shifted_legendre(x, 4, p);
    const double t = 2 * x - 1;
    EXPECT_NEAR(p[0], 1.0, 1e-15);
    EXPECT_NEAR(p[1], t, 1e-15);
    EXPECT_NEAR(p[2], 0.5 * (3 * t * t - 1), 1e-14);
    EXPECT_NEAR(p[3], 0.5 * (5 * t * t * t - 3 * t), 1e-14);
    EXPECT_NEAR(p[4], (35 * t * t * t * t - 30 * t * t + 3) / 8, 1e-14);
  }
}

TEST(Bases, BernsteinPartitionOfUnityAndValues) {
  double b[4];
  bernstein(0.3, 3, b);
  EXPECT_NEAR(b[0], 0.343, 1e-15);
  EXPECT_NEAR(b[1], 3 * 0.3 * 0.49, 1e-15);
  EXPECT_NEAR(b[2], 3 * 0.09 * 0.7, 1e-15);
  EXPECT_NEAR(b[3], 0.027, 1e-15);
  EXPECT_NEAR(b[0] + b[1] + b[2] + b[3], 1.0, 1e-15);
}

TEST(TaskWeights, BilinearAndClamped) {
  const std::vector<double> speeds = {0.8, 1.0, 1.2}, inclines = {-10, 0, 10};
  // value = speed + incline at every node: bilinear interpolation reproduces it exactly inside.
  std::vector<double> values;
  for (double v : speeds) {
    for (double g : inclines) values.push_back(v + g);
  }
  const auto w = task_weights(speeds, inclines, 0.9, 2.5);
  EXPECT_FALSE(w.clamped);
  EXPECT_NEAR(interpolate_nodes(w, 3, values, 1, 0), 0.9 + 2.5, 1e-12);
  const auto c = task_weights(speeds, inclines, 1.5, -20);
  EXPECT_TRUE(c.clamped);
  EXPECT_NEAR(interpolate_nodes(c, 3, values, 1, 0), 1.2 - 10, 1e-12);
}

TEST(GaitModel, StanceEvaluationRecoversEquilibriumAndProjects) {
  StanceJointModel m;
  m.order = 1;
  m.speeds_mps = {1.0};
  m.inclines_deg = {0.0};
  m.toe_off_phase = {0.6};
  // K(x) = 3 + 1·P̃1 → K(0) = 2, K(1) = 4; P = 0.2 K-constant-ish; B = 0.05.
  m.stiffness = {3.0, 1.0};
  m.equilibrium_torque = {0.3, 0.0};
  m.damping = {0.05, 0.0};
  auto at0 = evaluate_stance(m, 0.0, 1.0, 0.0);
  EXPECT_NEAR(at0.stiffness, 2.0, 1e-12);
  EXPECT_NEAR(at0.equilibrium, 0.15, 1e-12);
  auto end = evaluate_stance(m, 0.9, 1.0, 0.0);  // beyond toe-off: evaluated at toe-off
  EXPECT_NEAR(end.stiffness, 4.0, 1e-12);
  m.stiffness_min = {2.5, 2.5};
  EXPECT_NEAR(evaluate_stance(m, 0.0, 1.0, 0.0).stiffness, 2.5, 1e-12);
  EXPECT_NEAR(at0.torque(0.25, 1.0), -2.0 * (0.25 - 0.15) - 0.05, 1e-12);
}

TEST(GaitModel, SitStandVelocityDependentEquilibrium) {
  SitStandJointModel m;
  m.order = 0;
  m.stiffness = {2.0};
  m.damping = {0.1};
  m.equilibrium_torque_1 = {1.0};
  m.equilibrium_torque_2 = {0.4};
  m.saturation_velocity_rad_s = 2.0;
  m.velocity_direction = 1.0;
  EXPECT_NEAR(evaluate_sit_stand(m, 0.5, -1.0).equilibrium, 0.5, 1e-12);  // f = 0
  EXPECT_NEAR(evaluate_sit_stand(m, 0.5, 1.0).equilibrium, 0.6, 1e-12);   // f = 0.5
  EXPECT_NEAR(evaluate_sit_stand(m, 0.5, 9.0).equilibrium, 0.7, 1e-12);   // saturated
  m.velocity_dependent = false;
  EXPECT_NEAR(evaluate_sit_stand(m, 0.5, 9.0).equilibrium, 0.5, 1e-12);
}

TEST(GaitModel, SitStandPhaseMapClamps) {
  SitStandPhaseMap map{deg_to_rad(90), deg_to_rad(0)};
  EXPECT_NEAR(map.phase(deg_to_rad(45)), 0.5, 1e-12);
  EXPECT_EQ(map.phase(deg_to_rad(120)), 0.0);
  EXPECT_EQ(map.phase(deg_to_rad(-10)), 1.0);
}

}  // namespace
}  // namespace legtune
